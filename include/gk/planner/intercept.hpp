#pragma once
/// Where and when the paddle meets a ball: candidate points every sample_step along its
/// predicted path, each timed for the arm by the reach model (the servos' own motion),
/// the earliest one the arm reaches with margin chosen, several balls scheduled to save
/// the most, the paddle turned to send the ball where ReboundConfig says.
#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "gk/arm/reach.hpp"
#include "gk/planner/ball_model.hpp"
#include "gk/planner/config.hpp"

namespace gk {

/// The covariance of a ball's along-track state at its path's t0: position s along the
/// path's direction, speed along it, and deceleration.
struct AlongTrackCovariance {
  double ss = 0.0; ///< m^2.
  double sv = 0.0; ///< m^2/s.
  double vv = 0.0; ///< m^2/s^2.
  double sa = 0.0; ///< m^2/s^2.
  double va = 0.0; ///< m^2/s^3.
  double aa = 0.0; ///< m^2/s^4.

  /// m^2: the variance of the distance travelled dt seconds after t0 (linearised,
  /// s + v dt - a dt^2 / 2).
  double distanceVariance(double dt) const {
    const double h = 0.5 * dt * dt;
    return std::max(0.0, ss + 2.0 * dt * sv + dt * dt * vv - 2.0 * h * sa - 2.0 * h * dt * va + h * h * aa);
  }
};

/// A ball that will cross the goal mouth unless stopped.
struct Threat {
  int id = 0;
  RollingBall path;          ///< Predicted motion, frame W.
  Vec2 origin{0.0, 0.0};     ///< Metres, frame W: where it was first seen (rebound mode thrower).
  /// Along-track uncertainty of path at path.t0; all zero (a known ball: the oracle) leaves
  /// the margin at time_margin.
  AlongTrackCovariance along;
  /// Probability that its path crosses the goal mouth, what meeting it is worth to the
  /// schedule: 1 for a known ball (the oracle), less for a ball whose predicted crossing is
  /// uncertain near a post (goalMouthProbability).
  double on_target = 1.0;
};

/// Probability that a straight path from p (m) along velocity v (m/s), both frame W and
/// Gaussian with covariance P_pv (the 4x4 of px py vx vy, SI units), crosses the goal line
/// x = 0 within |y| <= half_width (m). The crossing y = p_y - p_x v_y / v_x, linearised:
/// the path's line, not its deceleration, decides where. 0 for a path that does not head
/// for the line.
double goalMouthProbability(const Vec2& p, const Vec2& v, const Eigen::Matrix4d& P_pv, double half_width);

/// One way of meeting a ball.
struct Intercept {
  int ball_id = 0;
  Pose2 paddle;              ///< Paddle face centre and facing, frame W.
  Vec2 p_ball{0.0, 0.0};     ///< Metres: the ball's centre when it touches the paddle.
  double t_ball = 0.0;       ///< Seconds (planner clock): when it gets there.
  double t_ready = 0.0;      ///< Seconds: when the paddle is there (command latency + reach time).
  JointAngles q_goal{};      ///< Radians.
  bool in_time = false;      ///< t_ready + time_margin <= t_ball.
  double slack() const { return t_ball - t_ready; }
};

/// One ball in the order the arm will meet them.
struct ScheduledBall {
  int ball_id = 0;
  double t_ball = 0.0;  ///< Seconds (planner clock): when the ball reaches its planned point.
  bool in_time = false; ///< Whether the arm gets there with the margin.
};

/// How to rank the points the arm reaches in time.
enum class InterceptRule {
  EarliestBall, ///< The first the ball gets to (kalman: less prediction, more room to correct).
  SoonestArm,   ///< The one the arm reaches soonest (the oracle: most slack).
};

/// The paddle facing (radians, frame W) that sends a ball arriving with velocity v_in
/// towards direction d_out: reflection with restitution e about the paddle normal, then the
/// slide back into rolling ((5 v_out + 2 v_in) / 7, the spin unchanged by the contact);
/// turned at most max_angle (radians) from facing the ball. Faces the ball when d_out is zero.
double aimFacing(const Vec2& v_in, const Vec2& d_out, double restitution, double max_angle);

/// The direction (unit, frame W) a ball met at p should leave in, for the rebound mode;
/// zero for mode block. `origin` is where the ball was first seen.
Vec2 reboundDirection(const ReboundConfig& config, const Vec2& p, const Vec2& origin);

class InterceptPlanner {
public:
  /// Throws std::invalid_argument if `reach` is null.
  InterceptPlanner(const PlannerConfig& config, std::shared_ptr<const ReachModel> reach);

  /// Whether the path crosses the goal mouth (widened by ball radius and threat_margin)
  /// before it stops; `decel_margin` (m/s^2) is taken off its deceleration first, so an
  /// uncertain slow ball counts as a threat.
  bool threatens(const RollingBall& path, double decel_margin = 0.0) const;

  /// Every candidate on the threat's path that the arm can take from `q_from` (moving at
  /// `w_from` rad/s if given), the goals being sent at `t_start` (seconds), in the order the
  /// ball reaches them; in time means ready `margin` seconds before the ball (default
  /// intercept.time_margin, widened to margin_sigmas standard deviations of the ball's
  /// arrival and the reach time where that is more).
  std::vector<Intercept> candidates(const Threat& threat, const JointAngles& q_from, double t_start,
                                    std::optional<double> margin = std::nullopt,
                                    const JointAngles* w_from = nullptr) const;

  /// The intercept to go for now: over the orders of the threats (up to four, soonest
  /// first), the one that saves the most, the sum of Threat::on_target over the balls it
  /// meets in time, each from where the last left the arm; ties to the earlier first
  /// contact. With none in time, the least late point of the first ball to arrive. The ball it went for last time is judged without the time
  /// margin (the arm already on its way is faster than from rest), and keeps its point while
  /// that is still in time and no other is hold_time sooner. `w_now` (rad/s), the joints'
  /// present velocities, times a joint that must reverse. nullopt with no threats or
  /// nothing in reach.
  std::optional<Intercept> plan(std::span<const Threat> threats, const JointAngles& q_now, double t_now,
                                InterceptRule rule, const JointAngles* w_now = nullptr);

  /// The order of the last plan(): the balls met in time, first the one planned for now,
  /// each from where the one before left the arm; with none in time, the least late one.
  /// Empty with no threats or nothing in reach.
  const std::vector<ScheduledBall>& schedule() const { return schedule_; }

  /// Forgets the last choice.
  void reset() {
    last_.reset();
    schedule_.clear();
  }

  /// Times the arm with `reach` from now on (the same arm, retimed for learnt servos), whose
  /// times have relative standard deviation `reach_sigma` (fraction; it widens the margin by
  /// intercept.margin_sigmas). Throws std::invalid_argument if `reach` is null.
  void setReach(std::shared_ptr<const ReachModel> reach, double reach_sigma);

private:
  std::optional<Intercept> pick(const std::vector<Intercept>& c, InterceptRule rule, double after) const;

  PlannerConfig config_;
  std::shared_ptr<const ReachModel> reach_;
  double reach_sigma_ = 0.0; ///< Fraction: relative standard deviation of reach times.
  double max_reach_ = 0.0; ///< Metres from the shoulder axis beyond which no ball centre is met.
  std::optional<Intercept> last_;
  std::vector<ScheduledBall> schedule_;
};

} // namespace gk
