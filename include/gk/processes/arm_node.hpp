#pragma once
/// The arm process's shell: plans in over LCM, the arm controller on a servo bus, the arm
/// status out after every control cycle. With no plan for lcm.plan_timeout it sends the
/// arm home (arm.home) and says so; the next plan takes it back.
#include <functional>
#include <optional>
#include <string>

#include "gk/arm/controller.hpp"
#include "gk/config/config.hpp"
#include "gk/planner/planner.hpp"

#include "gk/processes/lcm_subscribe.hpp"

namespace gk {

class ArmNode {
public:
  /// Throws std::invalid_argument on an arm configuration the controller refuses.
  ArmNode(const Config& config, lcm::LCM& lcm, ServoBus& bus);
  ArmNode(const ArmNode&) = delete;
  ArmNode& operator=(const ArmNode&) = delete;

  /// One control cycle at time t (seconds, the planner's clock): the latest plan (or home
  /// if it is stale), goals written, status published. Never throws.
  ArmStatus cycle(double t);
  /// Shutdown: one cycle towards arm.home whatever the plans say, status published. Never throws.
  ArmStatus park(double t);
  /// Handles the LCM messages that have arrived, waiting at most `timeout` seconds.
  bool spinOnce(double timeout);

  bool home() const { return homing_; }   ///< Whether the last cycle sent the arm home.
  long rejected() const { return rejected_; } ///< Plans refused (malformed, bad values).
  long plansReceived() const { return plans_; } ///< Plans taken.

private:
  void publish(const ArmStatus& status, double t);
  void onPlan(const void* data, std::size_t size, const std::string& channel);

  Config config_;
  lcm::LCM& lcm_;
  ArmController controller_;
  std::optional<Plan> plan_;
  double t_plan_received_ = -1.0; ///< Seconds (cycle clock); negative before any plan.
  double t_now_ = 0.0;            ///< Seconds, the last cycle's time.
  bool homing_ = false;
  bool followed_ = false;         ///< Some cycle has followed a plan.
  long rejected_ = 0;
  long plans_ = 0;
  LcmSubscription plan_sub_;
};

} // namespace gk
