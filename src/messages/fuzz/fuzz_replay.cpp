// Runs the decode fuzz target without libFuzzer on random inputs: valid messages of every
// type, cut, with bytes overwritten and counts made hostile. Every build runs it under
// ctest; the `fuzz` preset does the coverage-guided search.
//   messages_fuzz_replay [--random N]
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "gk/messages/convert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  long runs = 20000;
  if (argc == 3 && std::string(argv[1]) == "--random") runs = std::stol(argv[2]);
  namespace msg = gk::msg;
  gk::DetectionFrame f;
  f.camera = "front";
  f.balls.resize(3);
  gk::RgbdFrame frame;
  frame.camera = "front";
  frame.color.resize(16, 12);
  frame.depth.resize(16, 12);
  frame.color_intrinsics.width = frame.depth_intrinsics.width = 16;
  frame.color_intrinsics.height = frame.depth_intrinsics.height = 12;
  msg::WorldState world;
  world.balls.resize(2);
  gk::Plan plan;
  plan.target = gk::PlanTarget{gk::Pose2{gk::Vec2(0.2, 0.1), 0.3}, 2, 1.0};
  // Each without its 8-byte fingerprint, as the target prefixes it, behind the type byte.
  const std::vector<std::pair<std::uint8_t, std::vector<std::uint8_t>>> valid = {
      {0, msg::encodeDetections(f, 1)}, {1, msg::encodePlan(plan, 2)},
      {2, msg::encodeArmStatus(gk::ArmStatus{}, 1.0, 3)}, {3, msg::encodeWorld(world, 4)},
      {4, msg::encodeCalibration("front", gk::CalibrationResult{}, 6)}, {5, msg::encodeFrame(frame, 5)}};
  std::mt19937 rng(1);
  for (long r = 0; r < runs; ++r) {
    const auto& [type, bytes] = valid[rng() % valid.size()];
    std::vector<std::uint8_t> in{type};
    in.insert(in.end(), bytes.begin() + 8, bytes.end());
    const int edits = static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && in.size() > 1; ++e) {
      const std::size_t at = 1 + rng() % (in.size() - 1);
      switch (rng() % 3) {
      case 0: in[at] = static_cast<std::uint8_t>(rng()); break;
      case 1: in[at] = (rng() % 2) ? 0xff : 0x7f; break;  // counts and lengths turned hostile
      default: in.resize(at); break;                      // cut short
      }
    }
    LLVMFuzzerTestOneInput(in.data(), in.size());
  }
  std::printf("messages_fuzz_replay: %ld inputs decoded or refused\n", runs);
  return 0;
}
