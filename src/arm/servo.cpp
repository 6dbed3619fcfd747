#include "gk/arm/servo.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gk {
namespace {

constexpr double rpmToRadPerSec(double rpm) { return rpm * 2.0 * kPi / 60.0; }

// ROBOTIS e-manual (ax-12a, mx-28) at 12 V; see shared/reference.md.
constexpr ServoModelData kAx12a{"AX-12A", 12, 1024, degToRad(300.0), rpmToRadPerSec(59.0), 1.5};
constexpr ServoModelData kMx28{"MX-28", 29, 4096, degToRad(360.0), rpmToRadPerSec(55.0), 2.5};

/// Longest integration sub-step, seconds. The stiffest default joint (wrist:
/// a_max / band ~ 2900 s^-2, omega_n ~ 54 rad/s; damping a_max / w0 ~ 76 s^-1)
/// has omega_n * h ~ 0.013 here, far inside semi-implicit Euler's stability
/// limit of 2 and accurate to well under a millisecond of move time.
constexpr double kMaxSubstep = 0.25e-3;

/// Seconds of slack when deciding whether a queued goal is due, so that a goal due
/// at exactly t + command_delay is not pushed a sub-step late by rounding in t + i*h.
constexpr double kDueSlack = 1e-9;

/// Tick counts are whole numbers far below 2^53, so they are carried as doubles.
/// A limit that lands on a tick (within this many ticks) keeps that tick.
constexpr double kTickSlack = 1e-9;

double servoAngle(const JointConfig& j, double q) {
  return static_cast<double>(j.direction) * q + degToRad(j.zero_offset_deg);
}

double jointAngle(const JointConfig& j, double servo_angle) {
  return static_cast<double>(j.direction) * (servo_angle - degToRad(j.zero_offset_deg));
}

/// Nearest position tick to joint angle q, within the servo's 0..ticks-1.
double nearestTick(const ServoModelData& m, const JointConfig& j, double q) {
  const double max_tick = static_cast<double>(m.ticks - 1);
  return std::clamp(std::round(servoAngle(j, q) / m.radPerTick()), 0.0, max_tick);
}

void validate(const ServoModelData& m, const JointConfig& j) {
  std::ostringstream why;
  if (!(j.min_deg <= j.max_deg)) why << " min_deg " << j.min_deg << " > max_deg " << j.max_deg << ';';
  if (j.direction != 1 && j.direction != -1) why << " direction " << j.direction << " is not +1 or -1;";
  if (!(j.max_acceleration > 0.0)) why << " max_acceleration " << j.max_acceleration << " <= 0;";
  if (!(j.proportional_band_deg > 0.0)) why << " proportional_band_deg " << j.proportional_band_deg << " <= 0;";
  if (!(j.command_delay >= 0.0)) why << " command_delay " << j.command_delay << " < 0;";
  if (m.ticks < 2 || !(m.range_rad > 0.0) || !(m.no_load_speed > 0.0)) why << " bad model data for " << m.name << ';';
  if (!why.str().empty()) throw std::invalid_argument("ServoMotion: joint id " + std::to_string(j.id) + ":" + why.str());
}

} // namespace

const ServoModelData& servoModelData(ServoModelId id) {
  switch (id) {
    case ServoModelId::AX12A: return kAx12a;
    case ServoModelId::MX28: return kMx28;
  }
  throw std::invalid_argument("servoModelData: unknown ServoModelId");
}

ServoMotion::ServoMotion(const ServoModelData& model, const JointConfig& joint)
    : datasheet_(model), configured_(joint), model_(model), joint_(joint) {
  validate(model_, joint_);
  reset(0.0);
}

void ServoMotion::setPlantError(const ServoPlantError& e) {
  const bool finite = std::isfinite(e.speed_scale) && std::isfinite(e.acceleration_scale) && std::isfinite(e.backlash);
  if (!finite || !(e.speed_scale > 0.0) || !(e.acceleration_scale > 0.0) || !(e.backlash >= 0.0))
    throw std::invalid_argument("ServoMotion::setPlantError: joint id " + std::to_string(joint_.id) + ": speed scale " +
                                std::to_string(e.speed_scale) + " and acceleration scale " +
                                std::to_string(e.acceleration_scale) + " must be > 0, backlash " +
                                std::to_string(e.backlash) + " rad >= 0");
  model_.no_load_speed = datasheet_.no_load_speed * e.speed_scale;
  joint_.max_acceleration = configured_.max_acceleration * e.acceleration_scale;
  backlash_ = e.backlash;
  dragOutput();
}

void ServoMotion::reset(double q) {
  q_ = std::clamp(q, degToRad(joint_.min_deg), degToRad(joint_.max_deg));
  out_ = q_;  // at rest with the play centred: the first move in either direction takes up half of it
  out_w_ = 0.0;
  w_ = 0.0;
  goal_ = q_;  // unquantised on purpose: "at rest" means no drive at all
  pending_.clear();
}

void ServoMotion::dragOutput() {
  // A massless output in a dead band: it stays put until the motor reaches either side of the play.
  const double half = 0.5 * backlash_;
  out_ = std::clamp(out_, q_ - half, q_ + half);
}

std::pair<double, double> limitTicks(const ServoModelData& model, const JointConfig& joint) {
  const double res = model.radPerTick();
  const double s_a = servoAngle(joint, degToRad(joint.min_deg)) / res;
  const double s_b = servoAngle(joint, degToRad(joint.max_deg)) / res;
  return {std::ceil(std::min(s_a, s_b) - kTickSlack), std::floor(std::max(s_a, s_b) + kTickSlack)};
}

double ServoMotion::quantise(double q) const {
  // The goal register holds whole ticks, and the angle limit registers keep it
  // inside the joint's range, so the goal is the nearest tick that is not beyond
  // a limit (the limits themselves rarely fall on a tick).
  const double res = model_.radPerTick();
  const auto [lo_limit, hi_limit] = limitTicks(model_, joint_);
  double lo = std::max(0.0, lo_limit);
  double hi = std::min(static_cast<double>(model_.ticks - 1), hi_limit);
  if (lo > hi) lo = hi = nearestTick(model_, joint_, q);  // no tick between the limits
  const double tick = std::clamp(nearestTick(model_, joint_, q), lo, hi);
  return jointAngle(joint_, tick * res);
}

void ServoMotion::command(double t, double q_goal) {
  // A non-finite goal cannot be encoded in a Goal Position register; the servo never sees it.
  if (!std::isfinite(q_goal) || !std::isfinite(t)) return;
  const double g = quantise(std::clamp(q_goal, degToRad(joint_.min_deg), degToRad(joint_.max_deg)));
  const double due = t + joint_.command_delay;
  // Keep the queue ordered by due time; goals due together act in the order written.
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), due,
                                   [](double d, const std::pair<double, double>& p) { return d < p.first; });
  pending_.insert(at, {due, g});
}

void ServoMotion::step(double t, double dt) {
  const auto apply_due = [this](double now) {
    while (!pending_.empty() && pending_.front().first <= now + kDueSlack) {
      goal_ = pending_.front().second;
      pending_.pop_front();
    }
  };
  apply_due(t);
  if (!(dt > 0.0) || !std::isfinite(dt)) return;

  const double q_min = degToRad(joint_.min_deg);
  const double q_max = degToRad(joint_.max_deg);
  const double band = degToRad(joint_.proportional_band_deg);
  const double w0 = model_.no_load_speed;
  const double a_max = joint_.max_acceleration;

  // The slack keeps dt = 1 ms at four sub-steps despite 1e-3 / 0.25e-3 rounding up.
  const double n = std::max(1.0, std::ceil(dt / kMaxSubstep - 1e-9));
  const double h = dt / n;
  for (double i = 0.0; i < n; i += 1.0) {
    // Goals that fall due inside [t, t + dt) take effect at the next sub-step
    // boundary rather than waiting for the next call: the motion then does not
    // depend on the caller's dt by more than a sub-step.
    if (i > 0.0) apply_due(t + i * h);
    // Saturating P drive on the DC motor's torque-speed line: full torque at
    // standstill, none at the no-load speed (rad/s^2).
    // The servo closes its loop on the output shaft's sensor, through the play.
    const double u = std::clamp((goal_ - out_) / band, -1.0, 1.0);
    const double alpha = a_max * (u - w_ / w0);
    w_ += alpha * h;  // semi-implicit Euler: velocity first, then position with the new velocity
    q_ += w_ * h;
    const double out_before = out_;
    // Mechanical stop / angle limit on the output shaft: the joint stops dead, no bounce,
    // with the motor at most half the play beyond it (so that the output can reach it).
    const double half = 0.5 * backlash_;
    if (q_ < q_min - half || q_ > q_max + half) {
      q_ = std::clamp(q_, q_min - half, q_max + half);
      w_ = 0.0;
    }
    dragOutput();
    out_ = std::clamp(out_, q_min, q_max);
    out_w_ = (out_ - out_before) / h;
  }
}

double ServoMotion::presentPosition() const {
  return jointAngle(joint_, nearestTick(model_, joint_, out_) * model_.radPerTick());
}

} // namespace gk
