#include "gk/arm/reach_learning.hpp"

#include <algorithm>
#include <cmath>

namespace gk {
namespace {

/// Seconds beyond which two reports are too far apart to difference into a velocity.
constexpr double kMaxVelocitySpan = 0.1;
/// Planned goals kept, seconds: far more than any goal lag.
constexpr double kGoalMemory = 1.0;

const JointConfig& jointOf(const ArmConfig& arm, int j) {
  return j == 0 ? arm.shoulder : j == 1 ? arm.elbow : arm.wrist;
}

} // namespace

ServoLearner::ServoLearner(const ArmConfig& arm, const ReachLearningConfig& config) : config_(config) {
  for (int j = 0; j < 3; ++j) {
    const JointConfig& jc = jointOf(arm, j);
    const ServoModelData& m = servoModelData(jc.model);
    Joint& jt = joints_[static_cast<std::size_t>(j)];
    jt.w_nominal = m.no_load_speed;
    jt.a_nominal = jc.max_acceleration;
    jt.band = degToRad(jc.proportional_band_deg);
    jt.tick = m.radPerTick();
  }
  reset();
}

void ServoLearner::reset() {
  for (Joint& jt : joints_) {
    jt.info = {};
    jt.rhs = {};
    jt.t_last_end = -1e300;
    solve(jt);
    jt.est.stretches = 0;
  }
  samples_.clear();
  goals_.clear();
}

const ServoEstimate& ServoLearner::estimate(int j) const { return joints_[static_cast<std::size_t>(std::clamp(j, 0, 2))].est; }

std::array<ServoPlantError, 3> ServoLearner::plant() const {
  std::array<ServoPlantError, 3> out{};
  for (std::size_t j = 0; j < 3; ++j) {
    out[j].speed_scale = joints_[j].est.speed_scale;
    out[j].acceleration_scale = joints_[j].est.acceleration_scale;
  }
  return out;
}

void ServoLearner::goal(const JointAngles& q_goal, double t) {
  if (!std::isfinite(t) || !std::isfinite(q_goal.shoulder) || !std::isfinite(q_goal.elbow) || !std::isfinite(q_goal.wrist))
    return;
  if (!goals_.empty() && t < goals_.back().first) goals_.clear();  // the clock went back: a new run
  // Only changes are kept: the planner repeats its goal every frame.
  if (goals_.empty() || std::abs(goals_.back().second.shoulder - q_goal.shoulder) > 1e-9 ||
      std::abs(goals_.back().second.elbow - q_goal.elbow) > 1e-9 || std::abs(goals_.back().second.wrist - q_goal.wrist) > 1e-9)
    goals_.emplace_back(t, q_goal);
  // The newest goal older than the memory stays: it may still be the one in force.
  while (goals_.size() > 1 && goals_[1].first < t - kGoalMemory) goals_.pop_front();
}

bool ServoLearner::saturated(int j, double ta, double tb, double q_near, double& s) const {
  const Joint& jt = joints_[static_cast<std::size_t>(j)];
  // Clear of the P band by a few ticks and half a degree: the controller solves its goal
  // from the present angles, not quite the planner's.
  const double clear = jt.band + 4.0 * jt.tick + degToRad(0.5);
  // The goal in force at time tau was planned in [tau - goal_lag, tau]; over [ta, tb] that is
  // every goal planned in (ta - goal_lag, tb] and the last one before.
  bool any = false;
  s = 0.0;
  for (std::size_t k = 0; k < goals_.size(); ++k) {
    const double tk = goals_[k].first;
    if (tk > tb) break;
    const bool last_before = k + 1 >= goals_.size() || goals_[k + 1].first > ta - config_.goal_lag;
    if (tk <= ta - config_.goal_lag && !last_before) continue;
    const double d = goals_[k].second[j] - q_near;
    if (std::abs(d) < clear) return false;
    const double sk = d > 0.0 ? 1.0 : -1.0;
    if (any && sk != s) return false;
    s = sk;
    any = true;
  }
  return any;
}

void ServoLearner::observe(const JointAngles& q_present, double t) {
  if (!std::isfinite(t) || !std::isfinite(q_present.shoulder) || !std::isfinite(q_present.elbow) ||
      !std::isfinite(q_present.wrist))
    return;
  if (!samples_.empty() && !(t > samples_.back().t)) {
    samples_.clear();
    for (Joint& jt : joints_) jt.t_last_end = -1e300;
  }
  samples_.push_back(Sample{t, q_present});
  const double keep = 2.0 * config_.window + 2.0 * kMaxVelocitySpan;
  while (samples_.size() > 3 && samples_.front().t < t - keep) samples_.pop_front();
  const std::size_t n = samples_.size();
  if (n < 4) return;
  // The stretch ends one report back (its velocity needs the report after it) and starts
  // at the latest report at least a window earlier, with a report before it.
  const std::size_t i1 = n - 2;
  std::size_t i0 = i1;
  while (i0 > 1 && samples_[i1].t - samples_[i0].t < config_.window) --i0;
  if (samples_[i1].t - samples_[i0].t < config_.window) return;
  for (int j = 0; j < 3; ++j) fitStretch(j, i0, i1);
}

void ServoLearner::fitStretch(int j, std::size_t i0, std::size_t i1) {
  Joint& jt = joints_[static_cast<std::size_t>(j)];
  if (samples_[i0].t < jt.t_last_end - 1e-9) return;
  const auto velocity = [&](std::size_t i, double& var) {
    const double span = samples_[i + 1].t - samples_[i - 1].t;
    // Each reported angle is rounded to a tick: uniform error, variance tick^2 / 12.
    var = 2.0 * jt.tick * jt.tick / 12.0 / (span * span);
    return (samples_[i + 1].q[j] - samples_[i - 1].q[j]) / span;
  };
  if (samples_[i0 + 1].t - samples_[i0 - 1].t > kMaxVelocitySpan ||
      samples_[i1 + 1].t - samples_[i1 - 1].t > kMaxVelocitySpan)
    return;
  double s = 0.0;
  if (!saturated(j, samples_[i0 - 1].t, samples_[i1 + 1].t, samples_[i1 + 1].q[j], s)) return;
  double var0 = 0.0;
  double var1 = 0.0;
  const double w0 = velocity(i0, var0);
  const double w1 = velocity(i1, var1);
  // Moving towards the goal, and not slowly: a stalled or blocked joint is not its servo.
  const double floor = config_.min_speed_fraction * jt.w_nominal;
  if (!(s * w0 >= floor) || !(s * w1 >= floor)) return;
  const double T = samples_[i1].t - samples_[i0].t;
  const double D = samples_[i1].q[j] - samples_[i0].q[j];
  // s (w1 - w0) = A T - B s D, with A = k_a a_n and B = (k_a / k_w) a_n / w_n.
  const double y = s * (w1 - w0);
  const double x0 = jt.a_nominal * T;
  const double x1 = -jt.a_nominal / jt.w_nominal * s * D;
  const double var = var0 + var1 + config_.model_noise * config_.model_noise;
  const double k_a = jt.est.acceleration_scale;
  const double b = k_a / jt.est.speed_scale;
  const double z = (y - x0 * k_a - x1 * b) / std::sqrt(var);
  const double huber = std::abs(z) <= config_.outlier_sigmas ? 1.0 : config_.outlier_sigmas / std::abs(z);
  const double fade = std::exp(-T / config_.memory);
  const double wgt = huber / var;
  jt.info = {fade * jt.info[0] + wgt * x0 * x0, fade * jt.info[1] + wgt * x0 * x1, fade * jt.info[2] + wgt * x1 * x1};
  jt.rhs = {fade * jt.rhs[0] + wgt * x0 * y, fade * jt.rhs[1] + wgt * x1 * y};
  jt.t_last_end = samples_[i1].t;
  const int stretches = jt.est.stretches + 1;
  solve(jt);
  jt.est.stretches = stretches;
}

void ServoLearner::solve(Joint& jt) const {
  // Prior: k_a and k_w independent, N(1, prior_sigma^2); in (k_a, b = k_a / k_w) linearised
  // its covariance is sigma^2 [[1, 1], [1, 2]], its information [[2, -1], [-1, 1]] / sigma^2.
  const double p = 1.0 / (config_.prior_sigma * config_.prior_sigma);
  const double m00 = 2.0 * p + jt.info[0];
  const double m01 = -p + jt.info[1];
  const double m11 = p + jt.info[2];
  const double r0 = (2.0 * p - p) + jt.rhs[0];  // prior information times its mean (1, 1)
  const double r1 = (-p + p) + jt.rhs[1];
  const double det = m00 * m11 - m01 * m01;
  const double c00 = m11 / det;
  const double c01 = -m01 / det;
  const double c11 = m00 / det;
  double k_a = c00 * r0 + c01 * r1;
  double b = c01 * r0 + c11 * r1;
  const double lo = config_.min_scale;
  const double hi = config_.max_scale;
  double k_w = b > 1e-9 ? k_a / b : hi;
  // The delta method: d k_w = d k_a / b - k_a d b / b^2.
  const double g0 = b > 1e-9 ? 1.0 / b : 0.0;
  const double g1 = b > 1e-9 ? -k_a / (b * b) : 0.0;
  const double var_w = g0 * g0 * c00 + 2.0 * g0 * g1 * c01 + g1 * g1 * c11;
  k_a = std::clamp(k_a, lo, hi);
  k_w = std::clamp(std::isfinite(k_w) ? k_w : hi, lo, hi);
  jt.est.acceleration_scale = k_a;
  jt.est.speed_scale = k_w;
  jt.est.acceleration_sigma = std::sqrt(std::max(0.0, c00));
  jt.est.speed_sigma = std::sqrt(std::max(0.0, var_w));
}

} // namespace gk
