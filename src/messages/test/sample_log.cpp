// Test helper: one message of every type, encoded by gk::msg, in an LCM log.
//   lcm_sample_log OUT
#include <cstdio>
#include <string>
#include <vector>

#include <lcm/eventlog.h>

#include "gk/messages/convert.hpp"

namespace {

void put(lcm_eventlog_t* log, const char* channel, const std::vector<std::uint8_t>& bytes) {
  lcm_eventlog_event_t e{};
  e.timestamp = gk::msg::utimeNow();
  e.channellen = static_cast<std::int32_t>(std::string(channel).size());
  e.datalen = static_cast<std::int32_t>(bytes.size());
  e.channel = const_cast<char*>(channel);
  e.data = const_cast<std::uint8_t*>(bytes.data());
  lcm_eventlog_write_event(log, &e);
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lcm_sample_log OUT\n");
    return 2;
  }
  lcm_eventlog_t* log = lcm_eventlog_create(argv[1], "w");
  if (!log) {
    std::fprintf(stderr, "lcm_sample_log: cannot write %s\n", argv[1]);
    return 1;
  }
  gk::DetectionFrame f;
  f.camera = "front";
  gk::Detection d;
  d.p_W = gk::Vec3(1.0, 0.1, 0.02);
  f.balls = {d, d};
  put(log, gk::msg::kDetectionsChannel, gk::msg::encodeDetections(f, 1));
  gk::RgbdFrame frame;
  frame.camera = "front";
  frame.color.resize(64, 48);
  frame.depth.resize(64, 48);
  put(log, gk::msg::kFramesChannel, gk::msg::encodeFrame(frame, 2));
  gk::Plan plan;
  plan.target = gk::PlanTarget{gk::Pose2{gk::Vec2(0.2, 0.0), 0.1}, 1, 3.0};
  put(log, gk::msg::kPlanChannel, gk::msg::encodePlan(plan, 3));
  gk::msg::WorldState world;
  world.balls.resize(3);
  put(log, gk::msg::kWorldChannel, gk::msg::encodeWorld(world, 4));
  put(log, gk::msg::kArmStatusChannel, gk::msg::encodeArmStatus(gk::ArmStatus{}, 5.0, 5));
  gk::CalibrationResult cal;
  put(log, gk::msg::kCalibrationChannel, gk::msg::encodeCalibration("front", cal, 6));
  lcm_eventlog_destroy(log);
  return 0;
}
