// `goalkeeper planner`: the central planner as its own process over LCM (report Fig. 3).
#include <atomic>
#include <chrono>
#include <csignal>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "gk/processes/planner_node.hpp"

namespace gk::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*sig*/) { g_stop = true; }

} // namespace

int runPlannerProcess(const ProcessOptions& o) {
  std::optional<Config> loaded = loadCommandConfig(o.config);
  if (!loaded) return kExitUsage;
  Config config = *loaded;
  if (!o.lcm_url.empty()) config.lcm.url = o.lcm_url;
  lcm::LCM bus(config.lcm.url);
  if (!bus.good()) {
    spdlog::error("lcm.url {}: cannot open the LCM provider (for udpm, is multicast routed on this machine?)",
                  config.lcm.url);
    return kExitFailure;
  }
  // The planner clock is the wall clock: detections carry their mid-exposure time on it.
  const auto wall = [] {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  };
  std::optional<PlannerNode> node;
  try {
    node.emplace(config, bus, wall);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  spdlog::info("planner ({}) on {}: listening", choiceName(kPlannerKindChoices, config.planner.kind), config.lcm.url);
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (o.seconds > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.seconds)
      break;
    if (!node->spinOnce(0.1)) {
      spdlog::error("lcm.url {}: the LCM provider failed", config.lcm.url);
      return kExitFailure;
    }
  }
  const PlannerNode::Stats& s = node->stats();
  spdlog::info("planner: {} frames, {} plans, {} arm status messages, {} messages refused", s.frames, s.plans,
               s.arm_status, s.rejected);
  return kExitOk;
}

} // namespace gk::app
