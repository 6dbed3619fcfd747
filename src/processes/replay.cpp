#include "gk/processes/replay.hpp"

#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "gk/arm/controller.hpp"
#include "gk/common/json.hpp"
#include "gk/messages/convert.hpp"
#include "gk/planner/planner.hpp"
#include "gk/sim/sim_servo_bus.hpp"

namespace gk {
namespace {

/// Decisions are the same when they command the same: no target, or the same paddle pose
/// (1 um, 1 urad). Not the ball ids: one frame more or less in a log shifts every track id
/// after it while the arm does exactly the same.
bool samePlan(const ReplayDecision& d, const Plan& logged) {
  if (d.has_target != logged.target.has_value()) return false;
  if (!d.has_target) return true;
  const PlanTarget& t = *logged.target;
  return (t.paddle.p - d.paddle.p).norm() < 1e-6 && std::abs(t.paddle.theta - d.paddle.theta) < 1e-6;
}


} // namespace

ReplayReport replayLog(const Config& config, LcmLogReader& log, ReplayOptions options) {
  ReplayReport report;
  std::unique_ptr<Planner> planner = makePlanner(config.planner, config.arm);
  SimServoBus bus(config.arm);
  ArmController controller(config.arm, bus);
  if (const std::optional<JointAngles> ready = controller.readyAngles()) bus.reset(*ready);
  const JointAngles q_home = homeAngles(config.arm);
  const double period = 1.0 / config.arm.control_rate;

  std::optional<double> t_control;    // seconds (log clock), the next controller cycle
  std::optional<double> t_last_plan;  // seconds (log clock), the last decision
  std::optional<Pose2> target;
  // The last decision no logged plan has answered yet, -1 for none (a plain index: GCC 12
  // misreads an optional here as maybe uninitialised).
  long unanswered = -1;
  // Plans paired by order (GK_PLAN), used only when the log holds no world states.
  long compared_by_order = 0;
  long agreeing_by_order = 0;
  std::optional<long> first_by_order;
  // Decisions by their frame's publish time (us), and the logged world states: each world
  // state names the frame it answered by that time, whatever order the log holds them in.
  std::multimap<std::int64_t, std::size_t> decision_at;
  std::vector<std::pair<std::int64_t, Plan>> worlds;
  const auto refuse = [&](const LogEvent& e, const std::string& why) {
    ++report.rejected;
    if (report.rejected <= 10) spdlog::warn("log event {} ({}, byte {}): message refused: {}", e.eventnum, e.channel, e.offset, why);
  };

  LogEvent e;
  for (;;) {
    const LcmLogReader::Status s = log.next(e, report.error);
    if (s != LcmLogReader::Status::Ok) break;
    ++report.events;
    const double t = msg::secondsOfUtime(e.timestamp);
    if (report.events == 1) report.t_first = t;
    report.t_last = t;
    // The controller runs on the log's clock up to this event, as the arm process would have.
    // A gap of more than a minute (the logger paused, logs appended) is not simulated through.
    // A jump either way (a flipped bit, a clock set back) restarts the controller's clock at
    // the event, or one huge timestamp would leave every later event in its past.
    if (!t_control || std::abs(t - *t_control) > 60.0) t_control = t;
    while (*t_control <= t) {
      const bool stale = !t_last_plan || *t_control - *t_last_plan > config.lcm.plan_timeout;
      bus.setTime(*t_control);
      const ArmStatus a = stale ? controller.moveJoints(q_home) : controller.cycle(target);
      ++report.cycles;
      if (stale) ++report.home_cycles;
      if (a.code == ArmStatusCode::Unreachable || a.code == ArmStatusCode::JointLimit || a.code == ArmStatusCode::KeepOut)
        ++report.unreachable;
      if (!options.arm_from_log) planner->armState(a.q_present, *t_control);
      bus.step(period);
      const double next = *t_control + period;
      // Beyond ~1e12 s a cycle of 1/1024 s is below the clock's resolution: t + period == t,
      // and the loop would never end. Such a time is one cycle, then on to the next event.
      if (!(next > *t_control)) {
        *t_control = std::nextafter(t, std::numeric_limits<double>::infinity());
        break;
      }
      *t_control = next;
    }
    if (e.channel == msg::kDetectionsChannel) {
      const msg::Decoded<DetectionFrame> d = msg::decodeDetections(e.data.data(), e.data.size());
      if (!d.value) {
        refuse(e, d.error);
        continue;
      }
      const double now = msg::secondsOfUtime(d.utime);
      const Plan plan = planner->update(*d.value, now);
      ++report.frames;
      ReplayDecision dec;
      dec.t = now;
      dec.camera = d.value->camera;
      dec.frame_number = d.value->frame_number;
      if (plan.target) {
        dec.has_target = true;
        dec.ball_id = plan.target->ball_id;
        dec.paddle = plan.target->paddle;
        dec.t_arrival = plan.target->t_arrival;
        target = plan.target->paddle;
      } else {
        target.reset();
      }
      t_last_plan = t;
      unanswered = static_cast<long>(report.decisions.size());
      decision_at.emplace(d.utime, report.decisions.size());
      report.decisions.push_back(dec);
    } else if (e.channel == msg::kArmStatusChannel) {
      const msg::Decoded<msg::TimedArmStatus> a = msg::decodeArmStatus(e.data.data(), e.data.size());
      if (!a.value) {
        refuse(e, a.error);
        continue;
      }
      ++report.arm_status;
      if (options.arm_from_log) planner->armState(a.value->status.q_present, a.value->t);
    } else if (e.channel == msg::kPlanChannel) {
      const msg::Decoded<Plan> p = msg::decodePlan(e.data.data(), e.data.size());
      if (!p.value) {
        refuse(e, p.error);
        continue;
      }
      ++report.logged_plans;
      // A plan answers the last detection frame before it in the log; a plan with none
      // unanswered before it (its frame was not recorded) is not compared.
      if (unanswered >= 0) {
        ++compared_by_order;
        if (samePlan(report.decisions[static_cast<std::size_t>(unanswered)], *p.value)) ++agreeing_by_order;
        else if (!first_by_order) first_by_order = unanswered;
        unanswered = -1;
      }
    } else if (e.channel == msg::kWorldChannel) {
      const msg::Decoded<msg::WorldState> w = msg::decodeWorld(e.data.data(), e.data.size());
      if (!w.value) {
        refuse(e, w.error);
        continue;
      }
      ++report.logged_worlds;
      worlds.emplace_back(std::llround(w.value->t * 1e6), w.value->plan);
    } else {
      ++report.other;
    }
  }
  if (worlds.empty()) {
    report.compared = compared_by_order;
    report.agreeing = agreeing_by_order;
    report.first_disagreement = first_by_order;
    return report;
  }
  // With world states: each is paired with the decision for the same frame.
  for (const auto& [utime, plan] : worlds) {
    const auto it = decision_at.find(utime);
    if (it == decision_at.end()) continue;  // its frame was not logged
    const std::size_t i = it->second;
    decision_at.erase(it);
    ++report.compared;
    if (samePlan(report.decisions[i], plan)) ++report.agreeing;
    else if (!report.first_disagreement || static_cast<long>(i) < *report.first_disagreement)
      report.first_disagreement = static_cast<long>(i);
  }
  return report;
}

std::string replayJson(const ReplayReport& r) {
  std::string out = "{\n";
  out += fmt::format("  \"events\": {},\n  \"frames\": {},\n  \"arm_status\": {},\n  \"logged_plans\": {},\n", r.events,
                     r.frames, r.arm_status, r.logged_plans);
  out += fmt::format("  \"logged_worlds\": {},\n", r.logged_worlds);
  out += fmt::format("  \"other\": {},\n  \"rejected\": {},\n  \"compared\": {},\n  \"agreeing\": {},\n", r.other,
                     r.rejected, r.compared, r.agreeing);
  out += fmt::format("  \"first_disagreement\": {},\n", r.first_disagreement ? std::to_string(*r.first_disagreement) : "null");
  out += fmt::format("  \"controller\": {{\"cycles\": {}, \"unreachable\": {}, \"home_cycles\": {}}},\n", r.cycles,
                     r.unreachable, r.home_cycles);
  out += fmt::format("  \"duration\": {:.6f},\n", r.t_last - r.t_first);
  out += fmt::format("  \"error\": \"{}\",\n", r.error.empty() ? "" : "corrupt log (see the message)");
  out += "  \"decisions\": [\n";
  for (std::size_t i = 0; i < r.decisions.size(); ++i) {
    const ReplayDecision& d = r.decisions[i];
    out += fmt::format("    {{\"t\": {:.6f}, \"camera\": {}, \"frame\": {}, \"target\": {}", d.t, jsonString(d.camera),
                       d.frame_number, d.has_target ? "true" : "false");
    if (d.has_target)
      out += fmt::format(", \"ball\": {}, \"x\": {:.9f}, \"y\": {:.9f}, \"theta\": {:.9f}, \"t_arrival\": {:.6f}", d.ball_id,
                         d.paddle.p.x(), d.paddle.p.y(), d.paddle.theta, d.t_arrival);
    out += i + 1 < r.decisions.size() ? "},\n" : "}\n";
  }
  out += "  ]\n}\n";
  return out;
}

} // namespace gk
