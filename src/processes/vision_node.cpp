#include "gk/processes/vision_node.hpp"

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/messages/convert.hpp"

namespace gk {

VisionNode::VisionNode(const Config& config, lcm::LCM& lcm, lcm::LCM* frames) : lcm_(lcm), frames_(frames) {
  detectors_.emplace(config.camera.name, BallDetector(config.camera, config.vision));
  for (const CameraConfig& c : config.extra_cameras) detectors_.emplace(c.name, BallDetector(c, config.vision));
  // A few frames at most: when detection falls behind, the oldest frames are the ones to drop.
  if (frames_) frames_sub_ = subscribeLcm<VisionNode, &VisionNode::onFrame>(*frames_, msg::kFramesChannel, this, 4);
}

bool VisionNode::process(const RgbdFrame& frame) {
  const auto it = detectors_.find(frame.camera);
  if (it == detectors_.end()) {
    ++stats_.rejected;
    if (unknown_cameras_.insert(frame.camera).second)
      spdlog::warn("frames of camera '{}' are ignored: the configuration has no camera of that name", frame.camera);
    return false;
  }
  std::string error;
  const DetectionFrame detections = it->second.detect(frame, nullptr, &error);
  if (!error.empty()) {
    ++stats_.rejected;
    spdlog::warn("camera '{}' frame {}: {}", frame.camera, frame.frame_number, error);
    return false;
  }
  const std::vector<std::uint8_t> bytes = msg::encodeDetections(detections, msg::utimeNow());
  lcm_.publish(msg::kDetectionsChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  ++stats_.frames;
  stats_.balls += static_cast<long>(detections.balls.size());
  return true;
}

void VisionNode::onFrame(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<RgbdFrame> f = msg::decodeFrame(data, size);
  if (!f.value) {
    ++stats_.rejected;
    spdlog::warn("{}: message refused: {}", channel, f.error);
    return;
  }
  process(*f.value);
}

bool VisionNode::spinOnce(double timeout) {
  // Nothing is subscribed on lcm_; draining it keeps its queue from holding what others publish.
  const bool ok = spinLcm(lcm_, 0.0);
  return (frames_ ? spinLcm(*frames_, timeout) : spinLcm(lcm_, timeout)) && ok;
}

} // namespace gk
