#include "gk/arm/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace gk {

JointAngles homeAngles(const ArmConfig& arm) {
  return {degToRad(arm.home.shoulder_deg), degToRad(arm.home.elbow_deg), degToRad(arm.home.wrist_deg)};
}
namespace {

bool allFinite(const JointAngles& q) {
  return std::isfinite(q.shoulder) && std::isfinite(q.elbow) && std::isfinite(q.wrist);
}

/// Checks what the kinematics and the Way choice rely on; throws with every offending value.
const ArmConfig& validated(const ArmConfig& c) {
  std::ostringstream why;
  const auto positive = [&](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) why << ' ' << name << " = " << v << " m is not positive;";
  };
  positive("upper_length", c.upper_length);
  positive("fore_length", c.fore_length);
  if (!(c.paddle_offset >= 0.0) || !std::isfinite(c.paddle_offset)) {
    why << " paddle_offset = " << c.paddle_offset << " m is negative;";
  }
  if (!(c.way_tie_tolerance_deg >= 0.0)) why << " way_tie_tolerance_deg = " << c.way_tie_tolerance_deg << " is negative;";
  const auto joint = [&](const char* name, const JointConfig& j) {
    if (!(j.min_deg <= j.max_deg)) {
      why << ' ' << name << " min_deg = " << j.min_deg << " > max_deg = " << j.max_deg << ';';
    }
    if (j.direction != 1 && j.direction != -1) why << ' ' << name << " direction = " << j.direction << " is not +1 or -1;";
  };
  if (!(c.keepout.radius >= 0.0) || !std::isfinite(c.keepout.radius)) {
    why << " keepout.radius = " << c.keepout.radius << " m is negative;";
  }
  if (!std::isfinite(c.keepout.x_min)) why << " keepout.x_min = " << c.keepout.x_min << " m is not finite;";
  if (c.keepout.path_samples < 1) why << " keepout.path_samples = " << c.keepout.path_samples << " is below 1;";
  joint("shoulder", c.shoulder);
  joint("elbow", c.elbow);
  joint("wrist", c.wrist);
  if (!why.str().empty()) throw std::invalid_argument("ArmController: invalid configuration:" + why.str());
  return c;
}

/// A bus that breaks its no-throw promise must not take the control loop down with it.
template <class F>
BusResult guarded(const char* what, F&& call) {
  try {
    return call();
  } catch (const std::exception& e) {
    return {BusStatus::ServoError, std::string(what) + " threw: " + e.what()};
  } catch (...) {
    return {BusStatus::ServoError, std::string(what) + " threw a non-standard exception"};
  }
}

/// Metres from p to the segment a-b.
double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Metres to millimetre precision, e.g. "-0.034".
std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

} // namespace

std::optional<KeepOutViolation> keepOutViolation(const ArmConfig& c, const JointAngles& q) {
  // Non-finite angles put every part nowhere: refuse them rather than let NaN compare false.
  if (!allFinite(q)) return KeepOutViolation{"joint angles are not finite"};
  const ArmPose pose = forwardKinematics(ArmGeometry::from(c), q);
  const Vec2 y_E(-std::sin(pose.phi), std::cos(pose.phi));
  const Vec2 face_a = pose.p_BPaddle - 0.5 * c.paddle_width * y_E;
  const Vec2 face_b = pose.p_BPaddle + 0.5 * c.paddle_width * y_E;
  const Vec2 origin(0.0, 0.0);

  if (c.keepout.radius > 0.0) {
    // The upper arm is mounted on the shoulder servo and is exempt.
    const struct {
      const char* name;
      Vec2 a, b;
    } segments[] = {{"forearm", pose.p_BElbow, pose.p_BWrist},
                    {"paddle mount", pose.p_BWrist, pose.p_BPaddle},
                    {"paddle face", face_a, face_b}};
    for (const auto& s : segments) {
      const double d = segmentDistance(origin, s.a, s.b);
      if (d < c.keepout.radius) {
        return KeepOutViolation{std::string(s.name) + ' ' + metres(d) + " m from the shoulder axis (keep-out radius " +
                                metres(c.keepout.radius) + " m)"};
      }
    }
  }
  // Straight links: if their ends are in front of the line, all of them is.
  const std::pair<const char*, Vec2> points[] = {{"elbow", pose.p_BElbow},
                                                 {"wrist", pose.p_BWrist},
                                                 {"paddle face end", face_a},
                                                 {"paddle face end", face_b}};
  for (const auto& [name, p] : points) {
    if (p.x() < c.keepout.x_min) {
      return KeepOutViolation{std::string(name) + " at x = " + metres(p.x()) + " m, behind keepout.x_min = " +
                              metres(c.keepout.x_min) + " m"};
    }
  }
  return std::nullopt;
}

std::optional<KeepOutViolation> keepOutPathViolation(const ArmConfig& c, const JointAngles& from,
                                                     const JointAngles& to) {
  const int n = std::max(1, c.keepout.path_samples);
  bool leaving = keepOutViolation(c, from).has_value();
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const JointAngles q{from.shoulder + s * (to.shoulder - from.shoulder), from.elbow + s * (to.elbow - from.elbow),
                        from.wrist + s * (to.wrist - from.wrist)};
    std::optional<KeepOutViolation> v = keepOutViolation(c, q);
    if (!v) {
      leaving = false;
      continue;
    }
    // The goal itself must always be clear; on the way, only re-entering counts.
    if (leaving && i < n) continue;
    if (i < n) v->what = "on the way (pose " + std::to_string(i) + " of " + std::to_string(n) + "): " + v->what;
    return v;
  }
  return std::nullopt;
}

TargetSolution solvePaddleTarget(const ArmConfig& config, const JointAngles& present, const Pose2& paddle_target) {
  TargetSolution out;
  const IkResult ik = inverseKinematics(ArmGeometry::from(config), paddle_target);
  if (ik.status != IkStatus::Ok) {
    out.code = ArmStatusCode::Unreachable;
    return out;
  }
  const JointLimits limits = JointLimits::from(config);
  // Ranked against where the joints are, not where they were last sent: the
  // travel still to go is what decides which way is faster.
  const std::optional<int> way = chooseWay(ik, present, limits, degToRad(config.way_tie_tolerance_deg));
  if (!way) {
    out.code = ArmStatusCode::JointLimit;
    return out;
  }
  // The preferred Way first; the other one is a fallback if it is within the limits
  // and clear, since a target the other elbow configuration reaches safely is not forbidden.
  for (const int k : {*way, 1 - *way}) {
    const JointAngles& goal = ik.ways[static_cast<std::size_t>(k)];
    if (k != *way && !limits.contains(goal)) continue;
    std::optional<KeepOutViolation> v = keepOutViolation(config, goal);
    if (!v) v = keepOutPathViolation(config, present, goal);
    if (!v) {
      out.code = ArmStatusCode::Moving;
      out.q = goal;
      out.way = k + 1;
      return out;
    }
    if (out.detail.empty()) out.detail = "way " + std::to_string(k + 1) + ": " + v->what;
  }
  out.code = ArmStatusCode::KeepOut;
  return out;
}

ArmController::ArmController(const ArmConfig& config, ServoBus& bus)
    : config_(validated(config)),
      geometry_(ArmGeometry::from(config)),
      limits_(JointLimits::from(config)),
      bus_(bus) {}

bool ArmController::readPresent() {
  status_.detail.clear();
  JointAngles present;
  BusResult read = guarded("readPositions", [&] { return bus_.readPositions(present); });
  if (read.ok() && !allFinite(present)) read = {BusStatus::CorruptReply, "readPositions returned a non-finite angle"};
  status_.bus = read;
  if (!read.ok()) {
    status_.code = ArmStatusCode::BusError;
    return false;
  }
  status_.q_present = present;
  return true;
}

ArmStatus ArmController::write(const JointAngles& goal, int way) {
  const BusResult write = guarded("writeGoals", [&] { return bus_.writeGoals(goal); });
  status_.bus = write;
  if (!write.ok()) {
    // Whether any servo took the goal is unknown; q_goal keeps the last goals known to be sent.
    status_.code = ArmStatusCode::BusError;
    return status_;
  }
  status_.q_goal = goal;
  status_.way = way;
  status_.code = ArmStatusCode::Moving;
  return status_;
}

ArmStatus ArmController::cycle(const std::optional<Pose2>& paddle_target) {
  if (!readPresent()) return status_;
  const JointAngles present = status_.q_present;

  if (!paddle_target) {
    status_.code = ArmStatusCode::Idle;
    return status_;
  }

  TargetSolution solution = solvePaddleTarget(config_, present, *paddle_target);
  if (solution.code == ArmStatusCode::Moving) return write(solution.q, solution.way);
  status_.code = solution.code;
  status_.detail = std::move(solution.detail);
  return status_;
}

ArmStatus ArmController::moveJoints(const JointAngles& goal) {
  if (!readPresent()) return status_;
  if (!allFinite(goal) || !limits_.contains(goal)) {
    status_.code = ArmStatusCode::JointLimit;
    return status_;
  }
  std::optional<KeepOutViolation> v = keepOutViolation(config_, goal);
  if (!v) v = keepOutPathViolation(config_, status_.q_present, goal);
  if (v) {
    status_.code = ArmStatusCode::KeepOut;
    status_.detail = v->what;
    return status_;
  }
  // Joint-space goals have no Way; keep the last one for the next target's context.
  return write(goal, status_.way);
}

std::optional<JointAngles> ArmController::readyAngles() const {
  const ReadyPose& r = config_.ready;
  const IkResult ik = inverseKinematics(geometry_, Pose2{Vec2(r.x, r.y), degToRad(r.heading_deg)});
  const std::optional<int> way = chooseWay(ik, JointAngles{}, limits_, degToRad(config_.way_tie_tolerance_deg));
  if (!way) return std::nullopt;
  for (const int k : {*way, 1 - *way}) {
    const JointAngles& q = ik.ways[static_cast<std::size_t>(k)];
    if (limits_.contains(q) && !keepOutViolation(config_, q)) return q;
  }
  return std::nullopt;
}

} // namespace gk
