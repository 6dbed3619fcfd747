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
  const PlannerNode::Stats& s = node->stats();
  spdlog::info("planner: {} frames, {} plans, {} arm status messages, {} messages refused", s.frames, s.plans,
               s.arm_status, s.rejected);
  return kExitOk;
}

} // namespace gk::app
