#pragma once
/// The central planner interface: detections in, a paddle target out. Pure: no
/// threads, clocks or transport; the caller passes time in.
#include <memory>
#include <optional>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/arm/kinematics.hpp"
#include "gk/arm/reach.hpp"
#include "gk/arm/reach_learning.hpp"
#include "gk/common/geometry.hpp"
#include "gk/planner/ball_model.hpp"
#include "gk/planner/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

/// Where the arm should put its paddle, and why.
struct PlanTarget {
  Pose2 paddle;           ///< Paddle face centre (metres) and facing (radians), frame W.
  int ball_id = 0;        ///< Tracked ball it answers; 0 for the ready pose.
  double t_arrival = 0.0; ///< Seconds (planner clock): when the ball is predicted to get there.
};

struct Plan {
  std::optional<PlanTarget> target; ///< Empty: nothing to do, the arm holds its goals.
};

/// A tracked ball as any planner reports it (for logs, displays and the LCM world state).
struct TrackSummary {
  int id = 0;
  BallColor color = BallColor::Green;
  double odds = 0.0;
  bool confirmed = false;
  double t = 0.0;            ///< Seconds, the time p and v hold for.
  Vec2 p{0.0, 0.0};          ///< Metres, frame W.
  Vec2 v{0.0, 0.0};          ///< m/s, frame W.
  double decel = 0.0;        ///< m/s^2 (kalman: estimated; seed: 0, it assumes constant speed).
  std::optional<double> goal_line_y; ///< Metres: where its predicted line crosses x = 0 (kalman: unset for a ball not told from rest).
  /// Its place in the arm's schedule: 1 the ball the arm goes for now, 2 the one after,
  /// ...; 0 not planned for (no threat, or not reachable in time after the others).
  int schedule_rank = 0;
  double t_meet = 0.0;       ///< Seconds, planner clock: when the schedule meets it (rank > 0).
};

/// A ball's true release, which only a simulator knows (the oracle planner's input).
struct BallTruth {
  int id = 0;             ///< Ball index within the shot, from 1.
  BallColor color = BallColor::Green;
  RollingBall path;       ///< From its release: t0, p0, v0 and its true deceleration.
};

class Planner {
public:
  virtual ~Planner() = default;
  /// One camera frame delivered at time `now` (seconds, same clock as frame.t_exposure).
  virtual Plan update(const DetectionFrame& frame, double now) = 0;
  /// The arm's present joint angles (radians) at time t (seconds), after each control
  /// cycle: intercept planning times the arm's motion from them.
  virtual void armState(const JointAngles& /*q_present*/, double /*t*/) {}
  /// A ball released at `now`, known exactly (simulation only). Only the oracle uses it.
  /// Called at a ball's release and, in a match, again with its true state at every frame
  /// (the same id: a new path replaces the old one).
  virtual Plan onTruth(const BallTruth& /*ball*/, double /*now*/) { return {}; }
  /// Forgets every ball (between independent shots).
  virtual void reset() = 0;
  /// What is known of the servos already (planner.reach_learning), and the reach model
  /// retimed for it if at hand (null: the planner retimes). Only kalman learns.
  virtual void learntServos(const ServoLearner& /*learner*/, std::shared_ptr<const ReachModel> /*timed*/) {}
  virtual std::vector<TrackSummary> tracks() const = 0;
};

/// The planner named by config.kind. `reach` times the arm's motion for kalman and oracle
/// (built from `arm` and intercept.reach_tolerance_deg when null; building one takes
/// ~50 ms, so share it). Throws std::invalid_argument on bad settings.
std::unique_ptr<Planner> makePlanner(const PlannerConfig& config, const ArmConfig& arm,
                                     std::shared_ptr<const ReachModel> reach = nullptr);

/// The reach model makePlanner would build for these settings.
std::shared_ptr<const ReachModel> makeReachModel(const PlannerConfig& config, const ArmConfig& arm);

} // namespace gk
