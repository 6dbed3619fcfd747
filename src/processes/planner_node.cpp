#include "gk/processes/planner_node.hpp"

#include <chrono>
#include <cmath>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "gk/messages/convert.hpp"
#include "gk/processes/peer_watch.hpp"
#include "gk/planner/planner.hpp"

namespace gk {

PlannerNode::PlannerNode(const Config& config, lcm::LCM& lcm, std::function<double()> clock)
    : config_(config), lcm_(lcm), clock_(std::move(clock)), planner_(makePlanner(config.planner, config.arm)),
      detections_watch_(msg::kDetectionsChannel, "detections", "is `goalkeeper vision` (or `sim --lcm`) running?",
                        config.lcm.peer_timeout),
      arm_watch_(msg::kArmStatusChannel, "arm status messages", "is `goalkeeper arm` running? Planning on with its last state.",
                 config.lcm.peer_timeout) {
  detections_sub_ = subscribeLcm<PlannerNode, &PlannerNode::onDetections>(lcm_, msg::kDetectionsChannel, this);
  arm_sub_ = subscribeLcm<PlannerNode, &PlannerNode::onArmStatus>(lcm_, msg::kArmStatusChannel, this);
}

PlannerNode::~PlannerNode() = default;


void PlannerNode::onDetections(const void* data, std::size_t size, const std::string& channel) {
  const msg::Decoded<DetectionFrame> d = msg::decodeDetections(data, size);
  if (refused(d, channel, stats_.rejected)) return;
  // Planned at the time the frame was published, on the sender's clock (the one its
  // t_exposure is on): the decision is a function of the messages alone, so a log played
  // back into the planner gives the same plans.
  const double now = msg::secondsOfUtime(d.utime);
  detections_watch_.heard(clock_());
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
  if (refused(s, channel, stats_.rejected)) return;
  ++stats_.arm_status;
  arm_watch_.heard(clock_());
  planner_->armState(s.value->status.q_present, s.value->t);
}

void PlannerNode::checkPeers() {
  detections_watch_.check(clock_());
  arm_watch_.check(clock_());
}

bool PlannerNode::spinOnce(double timeout) {
  const bool ok = spinLcm(lcm_, timeout);
  checkPeers();
  return ok;
}

} // namespace gk
