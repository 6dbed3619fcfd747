#include "gk/processes/planner_node.hpp"

#include <chrono>
#include <cmath>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/messages/convert.hpp"
#include "gk/planner/planner.hpp"

namespace gk {

PlannerNode::PlannerNode(const Config& config, lcm::LCM& lcm, std::function<double()> clock)
    : config_(config), lcm_(lcm), clock_(std::move(clock)), planner_(makePlanner(config.planner, config.arm)) {
  detections_sub_ = subscribeLcm<PlannerNode, &PlannerNode::onDetections>(lcm_, msg::kDetectionsChannel, this);
  arm_sub_ = subscribeLcm<PlannerNode, &PlannerNode::onArmStatus>(lcm_, msg::kArmStatusChannel, this);
}

PlannerNode::~PlannerNode() = default;


void PlannerNode::onDetections(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<DetectionFrame> d = msg::decodeDetections(data, size);
  if (!d.value) {
    ++stats_.rejected;
    spdlog::warn("{}: message refused: {}", channel, d.error);
    return;
  }
  // Planned at the time the frame was published, on the sender's clock (the one its
  // t_exposure is on): the decision is a function of the messages alone, so a log played
  // back into the planner gives the same plans.
  const double now = msg::secondsOfUtime(d.utime);
  if (detections_gone_) spdlog::info("{}: detections are back", channel);
  detections_gone_ = false;
  last_detections_ = clock_();
  const Plan plan = planner_->update(*d.value, now);
  ++stats_.frames;
  const std::int64_t utime = msg::utimeNow();
  const std::vector<std::uint8_t> p = msg::encodePlan(plan, utime);
  lcm_.publish(msg::kPlanChannel, p.data(), static_cast<unsigned>(p.size()));
  ++stats_.plans;
  const std::vector<std::uint8_t> w = msg::encodeWorld(msg::WorldState{now, planner_->tracks(), plan}, utime);
  lcm_.publish(msg::kWorldChannel, w.data(), static_cast<unsigned>(w.size()));
}

void PlannerNode::onArmStatus(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<msg::TimedArmStatus> s = msg::decodeArmStatus(data, size);
  if (!s.value) {
    ++stats_.rejected;
    spdlog::warn("{}: message refused: {}", channel, s.error);
    return;
  }
  ++stats_.arm_status;
  if (arm_gone_) spdlog::info("{}: the arm is back", channel);
  arm_gone_ = false;
  last_arm_ = clock_();
  planner_->armState(s.value->status.q_present, s.value->t);
}

void PlannerNode::checkPeers() {
  if (last_arm_ >= 0.0 && !arm_gone_ && clock_() - last_arm_ > config_.lcm.peer_timeout) {
    arm_gone_ = true;
    spdlog::warn("{}: no arm status for {:.1f} s: is `goalkeeper arm` running? Planning on with the arm's last state.",
                 msg::kArmStatusChannel, clock_() - last_arm_);
  }
  if (last_detections_ < 0.0 || detections_gone_) return;
  const double silent = clock_() - last_detections_;
  if (silent > config_.lcm.peer_timeout) {
    detections_gone_ = true;
    spdlog::warn("{}: no detections for {:.1f} s: is `goalkeeper vision` (or `sim --lcm`) running? Waiting.",
                 msg::kDetectionsChannel, silent);
  }
}

bool PlannerNode::spinOnce(double timeout) {
  const bool ok = spinLcm(lcm_, timeout);
  checkPeers();
  return ok;
}

} // namespace gk
