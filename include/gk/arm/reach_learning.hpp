#pragma once
/// Learning how fast the arm's servos really are from the positions they report, so that
/// the reach model times intercepts with the servos the robot has, not their datasheet.
#include <array>
#include <deque>
#include <utility>

#include "gk/arm/config.hpp"
#include "gk/arm/kinematics.hpp"
#include "gk/arm/servo.hpp"

namespace gk {

/// What ServoLearner believes of one joint's servo, against its datasheet.
struct ServoEstimate {
  double speed_scale = 1.0;        ///< True no-load speed over the datasheet's (fraction).
  double acceleration_scale = 1.0; ///< True acceleration over arm.*.max_acceleration (fraction).
  double speed_sigma = 0.0;        ///< Standard deviation of speed_scale (fraction).
  double acceleration_sigma = 0.0; ///< Standard deviation of acceleration_scale (fraction).
  int stretches = 0;               ///< Saturated stretches fitted so far.
};

/// Fits each joint's servo to the model ServoMotion runs, dw/dt = a (u - w / w0), on the
/// stretches of its moves where the drive is saturated (u = +-1: the goal farther than the
/// P band). Over a stretch [t0, t1] of reported positions, s (w1 - w0) = A T - B s D with
/// s the drive's sign, T = t1 - t0, D = q1 - q0 and the velocities from central
/// differences: linear in A = a and B = a / w0, fitted by Bayesian least squares with the
/// datasheet's figures as the prior (ReachLearningConfig::prior_sigma), each stretch weighed
/// by its position ticks' noise, Huber-weighted against outliers and fading over
/// `memory`. A joint that is not moving towards its goal at min_speed_fraction of its
/// datasheet speed (stalled, blocked, at a stop, its goal refused) teaches nothing.
/// Scales are bounded to [min_scale, max_scale]. Pure and deterministic; time is passed in.
class ServoLearner {
public:
  ServoLearner(const ArmConfig& arm, const ReachLearningConfig& config);

  /// The joint goals (radians) planned at time t (seconds): they act on the servos up to
  /// goal_lag later.
  void goal(const JointAngles& q_goal, double t);
  /// The arm's reported joint angles (radians) at time t (seconds), after a control cycle.
  /// A time not after the last report starts the position history afresh.
  void observe(const JointAngles& q_present, double t);

  /// Joint j (0 shoulder, 1 elbow, 2 wrist).
  const ServoEstimate& estimate(int j) const;
  /// The estimates as a plant error (no backlash), for ReachModel::retimed.
  std::array<ServoPlantError, 3> plant() const;
  /// Back to the datasheet, forgetting all evidence.
  void reset();

private:
  struct Joint {
    double w_nominal = 1.0;   ///< Rad/s, datasheet no-load speed.
    double a_nominal = 1.0;   ///< Rad/s^2, configured max_acceleration.
    double band = 0.0;        ///< Radians, P band.
    double tick = 0.0;        ///< Radians per position tick.
    std::array<double, 3> info{};  ///< Data information matrix (xx, xy, yy) in (k_a, k_a / k_w).
    std::array<double, 2> rhs{};   ///< Data information vector.
    double t_last_end = -1e300;    ///< Seconds: the last fitted stretch's end (stretches do not overlap).
    ServoEstimate est;
  };
  struct Sample {
    double t;
    JointAngles q;
  };

  void fitStretch(int j, std::size_t i0, std::size_t i1);
  void solve(Joint& jt) const;
  /// Whether every goal that may act on joint j over [ta, tb] drives it saturated in
  /// direction s from position q (radians) onwards; s is set from the last goal.
  bool saturated(int j, double ta, double tb, double q_near, double& s) const;

  ReachLearningConfig config_;
  std::array<Joint, 3> joints_;
  std::deque<Sample> samples_;
  std::deque<std::pair<double, JointAngles>> goals_;  ///< (time planned, goals), oldest first.
};

} // namespace gk
