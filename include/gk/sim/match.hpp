#pragma once
/// A simulated match: shots rolled at the goalkeeper, each run twice on the virtual
/// clock (without the keeper, to know whether it was on target; with it, to score).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gk/arm/reach.hpp"
#include "gk/arm/reach_learning.hpp"
#include "gk/config/config.hpp"
#include "gk/sim/model_error.hpp"
#include "gk/sim/shots.hpp"
#include "gk/sim/world.hpp"

namespace gk {

struct BallOutcome {
  BallRelease release;
  bool on_target = false;              ///< With nobody in goal it would have crossed the mouth.
  BallFate fate = BallFate::Rolling;   ///< What happened with the keeper.
  BallFate fate_unguarded = BallFate::Rolling; ///< What happened without it.
  int arm_contacts = 0;                ///< Contacts with the paddle, links or base.
  /// Radians, frame W: heading the ball left its last arm contact with; unset without contact.
  std::optional<double> rebound_heading;
  /// Radians: rebound_heading minus the heading planner.rebound asked for from the contact
  /// point, wrapped to (-pi, pi]; unset without contact or with rebound mode block.
  std::optional<double> aim_error;
  Vec2 p_final{0.0, 0.0};              ///< Metres, frame W: where it was when the shot ended.

  bool goal() const { return fate == BallFate::Goal; }
  bool saved() const { return on_target && !goal(); }
};

/// What became of a ball that lay on the pitch when the shot started (Shot::lying). Not
/// scored: it was nobody's shot.
struct LyingOutcome {
  LyingBall ball;
  BallFate fate = BallFate::Stopped;  ///< With the keeper.
  Vec2 p_final{0.0, 0.0};             ///< Metres, frame W: where it was when the shot ended.

  /// Something (a thrown ball, the arm) set it rolling: it is more than a micrometre from
  /// where it lay (Box2D keeps positions in single precision).
  bool moved() const { return (p_final - ball.p).norm() > 1e-6; }
};

/// Counters of one shot's keeper run, for diagnosing a planner.
struct ShotStats {
  int frames = 0;          ///< Camera frames delivered to the planner.
  int detections = 0;      ///< Ball detections in them.
  int plans = 0;           ///< Frames after which the planner had a target.
  /// Seconds of simulated time: when a frame first left the planner aiming at a ball, not at
  /// its ready pose (unset: never).
  std::optional<double> first_intercept;
  /// Controller cycles whose target was out of reach, beyond the joint limits or in a keep-out zone.
  int unreachable = 0;
  double duration = 0.0;   ///< Seconds of simulated time.
  int frames_dropped = 0;  ///< Real time only: exposures skipped because that camera's thread was still busy.
  int frames_lost = 0;     ///< Exposures the camera pipeline lost (sim.timing's bursts of lost frames).
  double max_processing = 0.0; ///< Real time only: longest capture (render + detect), seconds.
};

struct ShotResult {
  int index = 0;
  std::vector<BallOutcome> balls;   ///< The thrown balls only: the ones scored.
  std::vector<LyingOutcome> lying;  ///< Balls that lay on the pitch, not scored.
  ShotStats stats;
};

/// What the report's least-squares line and the Kalman filter predicted, frame by frame,
/// for where a ball would cross the goal line, and where it did (MatchRunner::tracePrediction).
struct PredictionTrace {
  struct Sample {
    double t = 0.0;                  ///< Seconds: the frame reached the planner.
    std::optional<double> y_seed;    ///< Metres: the seed tracker's line at x = 0.
    std::optional<double> y_kalman;  ///< Metres: the filter's path at x = 0, from a track told from rest (filter.moving_chi2).
  };
  BallRelease release;
  bool crossed = false;   ///< The ball reached the goal line (x = 0) within the shot.
  double t_cross = 0.0;   ///< Seconds.
  double y_cross = 0.0;   ///< Metres, where its centre crossed.
  std::vector<Sample> samples;
};

class MatchRunner {
public:
  /// Throws ConfigError / std::invalid_argument on settings no shot can run with
  /// (e.g. an unreachable ready pose).
  explicit MatchRunner(const Config& config);

  /// Runs shot `index` of the configured seed. Deterministic, independent of other
  /// shots, and safe to call from several threads at once.
  ShotResult runShot(int index) const;

  /// Runs shot `index` paced to the wall clock, each camera capturing on its own thread:
  /// a frame reaches the planner at mid-exposure + latency or when its thread has finished
  /// with it, whichever is later, and an exposure that finds its thread still busy is
  /// dropped, as a real camera pipeline does. Not deterministic (it depends on the machine).
  ShotResult runShotRealTime(int index) const;

  /// Shot `index` without a keeper (so no arm hides the ball), its camera frames fed to
  /// the seed's tracker and to the Kalman tracker: each one's goal-line prediction for the
  /// shot's first ball after every frame. Deterministic.
  PredictionTrace tracePrediction(int index) const;

  const Config& config() const { return config_; }
  /// The robot as it truly is this match (sim.model_error).
  const TruePlant& plant() const { return plant_; }
  /// What the kalman planner learnt of the servos before the first shot
  /// (sim.arm_warmup_moves); null when it does not learn.
  const ServoLearner* learnt() const { return learnt_.get(); }

private:
  ShotResult run(int index, bool real_time) const;
  /// sim.arm_warmup_moves of the arm under `plant`, reported to `learner` as the planner would.
  static void warmUpArm(const Config& c, const TruePlant& plant, ServoLearner& learner);

  Config config_;
  std::shared_ptr<const ReachModel> reach_; ///< Shared by every shot's planner: the datasheet's, the true plant's for the oracle.
  TruePlant plant_; ///< The robot as it truly is this match (sim.model_error).
  /// What the kalman planner learnt of the servos in sim.arm_warmup_moves; null without.
  std::shared_ptr<const ServoLearner> learnt_;
  std::shared_ptr<const ReachModel> learnt_reach_; ///< reach_ retimed for learnt_.
};

/// Lays out shot's felt (slope, seam) and the balls lying on it in a new world, before any
/// ball is thrown: world ball k < shot.lying.size() is lying ball k, thrown ball i is
/// world ball shot.lying.size() + i.
void prepareWorld(World& world, const Shot& shot);

/// Puts thrown ball `b` in play now, with its slip and its thrower's hand. Returns its id.
int throwBall(World& world, const BallRelease& b);

/// The time step loop shared by both runs of a shot ends when every ball has been
/// released and has settled (stopped, crossed the goal line, or left), or at shots.max_duration.
/// The fates of the thrown balls, in release order.
std::vector<BallFate> runUnguarded(const Config& config, const Shot& shot);

/// The outcome of every thrown ball of `shot` once the keeper's run in `world` has ended,
/// given the fates of its run without the keeper (runUnguarded). Balls lying on the pitch
/// are not among them (lyingOutcomes).
std::vector<BallOutcome> scoreShot(const Config& config, const Shot& shot, const std::vector<BallFate>& unguarded,
                                   const World& world);

/// What became of the balls lying on the pitch in the keeper's run in `world`.
std::vector<LyingOutcome> lyingOutcomes(const Shot& shot, const World& world);

} // namespace gk
