// Test helper: publishes bad messages on every goalkeeper channel of an LCM URL, to check
// that the processes refuse them with a log line and keep running; and sends, on each udpm
// group, the LC03 fragment datagram that makes liblcm 1.3.1 write outside its buffer
// (issue 18 item 1), which the processes' receive filter must drop (gk/processes/lcm_guard.hpp).
//   lcm_inject URL FRAMES_URL
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "gk/messages/convert.hpp"
#include "gklcm/detections_t.hpp"
#include "hostile_lcm.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: lcm_inject URL FRAMES_URL\n");
    return 2;
  }
  lcm::LCM bus(argv[1]);
  lcm::LCM frames_bus(argv[2]);
  if (!bus.good() || !frames_bus.good()) {
    std::fprintf(stderr, "lcm_inject: cannot open %s or %s\n", argv[1], argv[2]);
    return 1;
  }
  const std::string junk = "not a goalkeeper message";
  const std::vector<std::uint8_t> oversized(gk::msg::kMaxMessageBytes + 1000, 0x5a);
  gk::DetectionFrame f;
  f.camera = "front";
  const std::vector<std::uint8_t> detections = gk::msg::encodeDetections(f, gk::msg::utimeNow());
  for (const char* channel : {gk::msg::kDetectionsChannel, gk::msg::kPlanChannel, gk::msg::kArmStatusChannel}) {
    bus.publish(channel, junk.data(), static_cast<unsigned>(junk.size()));
    bus.publish(channel, oversized.data(), static_cast<unsigned>(oversized.size()));
    // Another type's bytes, cut short: decodes as nothing.
    bus.publish(channel, detections.data(), static_cast<unsigned>(detections.size() - 3));
  }
  // The right fingerprint with a hostile count: lcm-gen's decoder would size by it.
  gklcm::detections_t hostile;
  hostile.camera = "front";
  hostile.num_balls = -1;
  std::vector<std::uint8_t> h(static_cast<std::size_t>(hostile.getEncodedSize()));
  hostile.encode(h.data(), 0, static_cast<int>(h.size()));
  bus.publish(gk::msg::kDetectionsChannel, h.data(), static_cast<unsigned>(h.size()));
  // A frame whose colour image is shorter than its intrinsics say.
  gk::RgbdFrame frame;
  frame.camera = "front";
  frame.color.resize(640, 480);
  frame.depth.resize(640, 480);
  frame.color.bgr.resize(100);
  const std::vector<std::uint8_t> bad_frame = gk::msg::encodeFrame(frame, gk::msg::utimeNow());
  frames_bus.publish(gk::msg::kFramesChannel, bad_frame.data(), static_cast<unsigned>(bad_frame.size()));
  frames_bus.publish(gk::msg::kFramesChannel, junk.data(), static_cast<unsigned>(junk.size()));
  // liblcm keeps a fragment's buffer only for a channel the process subscribes to: the
  // fragments go on every channel a goalkeeper process listens to.
  const std::vector<std::pair<const char*, std::vector<const char*>>> targets = {
      {argv[1],
       {gk::msg::kPlanChannel, gk::msg::kDetectionsChannel, gk::msg::kArmStatusChannel, gk::msg::kCalibrationChannel}},
      {argv[2], {gk::msg::kFramesChannel}}};
  for (const auto& [url, channels] : targets) {
    for (const char* channel : channels) {
      if (!gk::test::sendToUdpmGroup(url, gk::test::hostileLcmFragments(channel))) {
        std::fprintf(stderr, "lcm_inject: cannot send the hostile fragments to %s\n", url);
        return 1;
      }
    }
  }
  std::printf("lcm_inject: bad messages published on %s, hostile LC03 fragments sent to both groups\n", argv[1]);
  return 0;
}
