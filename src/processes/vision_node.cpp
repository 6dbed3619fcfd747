#include "gk/processes/vision_node.hpp"

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/messages/convert.hpp"
#include "gk/processes/peer_watch.hpp"
#include "gk/vision/calibration.hpp"

namespace gk {

VisionNode::VisionNode(const Config& config, lcm::LCM& lcm, lcm::LCM* frames)
    : lcm_(lcm), frames_(frames), vision_(config.vision) {
  cameras_.emplace(config.camera.name, config.camera);
  for (const CameraConfig& c : config.extra_cameras) cameras_.emplace(c.name, c);
  for (const auto& [name, c] : cameras_) detectors_.emplace(name, BallDetector(c, vision_));
  calibration_sub_ = subscribeLcm<VisionNode, &VisionNode::onCalibration>(lcm_, msg::kCalibrationChannel, this);
  // A few frames at most: when detection falls behind, the oldest frames are the ones to drop.
  if (frames_) frames_sub_ = subscribeLcm<VisionNode, &VisionNode::onFrame>(*frames_, msg::kFramesChannel, this, 4);
}

bool VisionNode::process(const RgbdFrame& frame) {
  const std::lock_guard lock(mutex_);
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
  {
    const std::lock_guard lock(mutex_);
    if (refused(f, channel, stats_.rejected)) return;
  }
  process(*f.value);
}

const CameraConfig* VisionNode::camera(const std::string& name) const {
  const std::lock_guard lock(mutex_);
  const auto it = cameras_.find(name);
  return it == cameras_.end() ? nullptr : &it->second;
}

void VisionNode::onCalibration(const void* data, std::size_t size, const std::string& channel) {
  const std::lock_guard lock(mutex_);
  const msg::Decoded<msg::CameraCalibration> c = msg::decodeCalibration(data, size);
  if (refused(c, channel, stats_.rejected)) return;
  const auto it = cameras_.find(c.value->camera);
  if (it == cameras_.end()) {
    spdlog::warn("{}: camera '{}' is not configured here; calibration ignored", channel, c.value->camera);
    return;
  }
  CameraConfig calibrated = it->second;
  applyCalibration(calibrated, c.value->result);
  try {
    detectors_.insert_or_assign(calibrated.name, BallDetector(calibrated, vision_));
  } catch (const std::exception& e) {
    ++stats_.rejected;
    spdlog::warn("{}: camera '{}': the calibrated pose is refused: {}", channel, calibrated.name, e.what());
    return;
  }
  it->second = calibrated;
  ++stats_.calibrations;
  spdlog::info("{}: camera '{}' calibrated: at ({:.3f}, {:.3f}, {:.3f}) m, roll {:.2f}, pitch {:.2f}, yaw {:.2f} deg "
               "(not saved: write it with calibrate --out)",
               channel, calibrated.name, calibrated.position[0], calibrated.position[1], calibrated.position[2],
               calibrated.roll_deg, calibrated.pitch_deg, calibrated.yaw_deg);
}

bool VisionNode::spinOnce(double timeout) {
  // Nothing is subscribed on lcm_; draining it keeps its queue from holding what others publish.
  const bool ok = spinLcm(lcm_, 0.0);
  return (frames_ ? spinLcm(*frames_, timeout) : spinLcm(lcm_, timeout)) && ok;
}

} // namespace gk
