#include "gk/processes/arm_node.hpp"

#include <chrono>
#include <cmath>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/messages/convert.hpp"
#include "gk/processes/peer_watch.hpp"

namespace gk {

ArmNode::ArmNode(const Config& config, lcm::LCM& lcm, ServoBus& bus)
    : config_(config), lcm_(lcm), controller_(config.arm, bus) {
  plan_sub_ = subscribeLcm<ArmNode, &ArmNode::onPlan>(lcm_, msg::kPlanChannel, this);
}

void ArmNode::onPlan(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<Plan> p = msg::decodePlan(data, size);
  if (refused(p, channel, rejected_)) return;
  plan_ = *p.value;
  t_plan_received_ = t_now_;
  ++plans_;
}

bool ArmNode::spinOnce(double timeout) { return spinLcm(lcm_, timeout); }

ArmStatus ArmNode::cycle(double t) {
  t_now_ = t;
  const bool stale = t_plan_received_ < 0.0 || t - t_plan_received_ > config_.lcm.plan_timeout;
  if (stale) {
    if (!homing_ && t_plan_received_ >= 0.0)
      spdlog::warn("{}: no plan for {:.2f} s: the arm goes home until the planner is back", msg::kPlanChannel,
                   t - t_plan_received_);
    homing_ = true;
    return park(t);
  }
  if (homing_) spdlog::info("{}: {}", msg::kPlanChannel, followed_ ? "plans are back" : "following the planner");
  followed_ = true;
  homing_ = false;
  std::optional<Pose2> target;
  if (plan_ && plan_->target) target = plan_->target->paddle;
  const ArmStatus status = controller_.cycle(target);
  publish(status, t);
  return status;
}

ArmStatus ArmNode::park(double t) {
  t_now_ = t;
  const ArmStatus status = controller_.moveJoints(homeAngles(config_.arm));
  publish(status, t);
  return status;
}

void ArmNode::publish(const ArmStatus& status, double t) {
  const std::vector<std::uint8_t> bytes = msg::encodeArmStatus(status, t, msg::utimeNow());
  lcm_.publish(msg::kArmStatusChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

} // namespace gk
