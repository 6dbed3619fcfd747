// `goalkeeper planner`: the central planner as its own process over LCM (report Fig. 3).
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
  // by detection frames alone; kDrainMax bounds it whatever comes.
  constexpr double kDrainQuiet = 0.25; // seconds
  constexpr double kDrainMax = 2.0;    // seconds
  const double t_stop = epochSeconds();
  double t_last_frame = t_stop;
  const long frames_before_drain = node->stats().frames;
  long frames_seen = frames_before_drain;
  while (epochSeconds() - t_last_frame < kDrainQuiet && epochSeconds() - t_stop < kDrainMax) {
    if (!node->spinOnce(0.05)) break;
    if (node->stats().frames != frames_seen) {
      frames_seen = node->stats().frames;
      t_last_frame = epochSeconds();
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
