#pragma once
/// The planner process's shell (report Fig. 3): detections and arm status in over LCM,
/// the configured planner (gk::Planner) in between, the plan and the world state out.
/// Everything it decides is the planner library's; this only moves messages.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "gk/config/config.hpp"

#include "gk/processes/lcm_subscribe.hpp"
#include "gk/processes/peer_watch.hpp"

namespace gk {

class Planner;

class PlannerNode {
public:
  /// `clock` gives seconds on the clock the detections' t_exposure use (on hardware and in
  /// `sim --lcm` the wall clock). Throws ConfigError / std::invalid_argument on settings
  /// the planner refuses.
  PlannerNode(const Config& config, lcm::LCM& lcm, std::function<double()> clock);
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Handles what arrives within `timeout` seconds; false if LCM itself failed.
  bool spinOnce(double timeout);

  struct Stats {
    long frames = 0;     ///< Detection frames planned on.
    long rejected = 0;   ///< Messages refused (malformed, oversized, bad values), each logged.
    long plans = 0;      ///< Plans published.
    long arm_status = 0; ///< Arm status messages taken.
  };
  const Stats& stats() const { return stats_; }

private:
  void onDetections(const void* data, std::size_t size, const std::string& channel);
  void onArmStatus(const void* data, std::size_t size, const std::string& channel);
  void checkPeers();

  Config config_;
  lcm::LCM& lcm_;
  std::function<double()> clock_;
  std::unique_ptr<Planner> planner_;
  Stats stats_;
  PeerWatch detections_watch_;
  PeerWatch arm_watch_;
  LcmSubscription detections_sub_;
  LcmSubscription arm_sub_;
};

} // namespace gk
