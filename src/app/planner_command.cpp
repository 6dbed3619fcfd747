// `goalkeeper planner`: the central planner as its own process over LCM (report Fig. 3).
#include <chrono>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "process_io.hpp"
#include "gk/processes/planner_node.hpp"

namespace gk::app {

int runPlannerProcess(const ProcessOptions& o) {
  const std::optional<Config> config = loadProcessConfig(o);
  if (!config) return kExitUsage;
  const std::unique_ptr<lcm::LCM> bus = openLcm(*config);
  if (!bus) return kExitFailure;
  std::optional<PlannerNode> node;
  try {
    node.emplace(*config, *bus, epochSeconds);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  installStopSignals();
  spdlog::info("planner ({}) on {}: listening", choiceName(kPlannerKindChoices, config->planner.kind), config->lcm.url);
  const double start = epochSeconds();
  while (!stopRequested() && !timeUp(o, start)) {
    if (!node->spinOnce(0.1)) {
      spdlog::error("lcm.url {}: the LCM provider failed", config->lcm.url);
      return kExitFailure;
    }
  }
  // A stop ends listening, not the frames already on their way: detections sent before it
  // (vision stopped first, or a recording played to its end) are still planned on, until
  // none has come for kDrainQuiet. Arm status keeps arriving meanwhile, so quiet is judged
  // by detection frames alone; kDrainMax bounds it (a live camera never goes quiet), on the
  // steady clock, which a wall-clock step cannot stretch.
  using Steady = std::chrono::steady_clock;
  constexpr std::chrono::milliseconds kDrainQuiet{250};
  constexpr std::chrono::milliseconds kDrainMax{500};
  const Steady::time_point t_stop = Steady::now();
  Steady::time_point t_last_frame = t_stop;
  const long frames_before_drain = node->stats().frames;
  long frames_seen = frames_before_drain;
  while (Steady::now() - t_last_frame < kDrainQuiet && Steady::now() - t_stop < kDrainMax) {
    if (!node->spinOnce(0.02)) break;
    if (node->stats().frames != frames_seen) {
      frames_seen = node->stats().frames;
      t_last_frame = Steady::now();
    }
  }
  if (frames_seen != frames_before_drain)
    spdlog::info("planner: {} detection frames planned on after the stop", frames_seen - frames_before_drain);
  const PlannerNode::Stats& s = node->stats();
  spdlog::info("planner: {} frames, {} plans, {} arm status messages, {} messages refused", s.frames, s.plans,
               s.arm_status, s.rejected);
  return kExitOk;
}

} // namespace gk::app
