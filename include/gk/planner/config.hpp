#pragma once
/// Central planner configuration (report section II.B).
#include "gk/arm/config.hpp"
#include "gk/common/schema.hpp"

namespace gk {

enum class PlannerKind {
  Kalman, ///< Kalman ball filter + reachability-aware intercept (the default).
  Seed,   ///< The report's planner.
  Oracle, ///< Knows each ball's true release state (simulation only): the arm's physical limit.
  None,   ///< No planner: the arm holds its ready pose. The baseline of a keeper that never moves.
};

inline constexpr Choice<PlannerKind> kPlannerKindChoices[] = {{"kalman", PlannerKind::Kalman},
                                                              {"seed", PlannerKind::Seed},
                                                              {"oracle", PlannerKind::Oracle},
                                                              {"none", PlannerKind::None}};

/// Which clock a detection's time comes from.
enum class TimestampSource {
  Exposure, ///< DetectionFrame::t_exposure: mid-exposure, stamped by the camera (sim, RealSense metadata).
  Arrival,  ///< The time the frame reached the planner minus filter.camera_latency (no camera clock).
};

inline constexpr Choice<TimestampSource> kTimestampSourceChoices[] = {{"exposure", TimestampSource::Exposure},
                                                                      {"arrival", TimestampSource::Arrival}};

/// The extended Kalman filter of each ball: state position, velocity and rolling
/// deceleration in the ground plane (frame W), the ball decelerating along its velocity.
struct FilterConfig {
  /// m/s^2: prior mean of the rolling deceleration, refined online per ball. Felt and
  /// carpet roll golf balls at 0.25-0.45 m/s^2 (docs/physics.md); RoboCup's fields 0.3-0.4.
  double decel_prior = 0.35;
  double decel_prior_sigma = 0.15;  ///< m/s^2, standard deviation of that prior.
  /// m^2/s^3: spectral density of white acceleration noise (felt seams, bumps, the model's
  /// own error); the velocity's random walk.
  double accel_noise = 0.001;
  /// m^2/s^5: spectral density of the deceleration's random walk.
  double decel_noise = 0.01;
  /// Metres: position standard deviation assumed for a detection that carries no covariance.
  double fallback_sigma = 0.01;
  /// Squared Mahalanobis distance (2 dof) within which a detection may update a ball:
  /// 13.8 keeps 99.9 % of true detections.
  double gate_chi2 = 13.8;
  /// Squared Mahalanobis distance of a ball's velocity from rest (2 dof) from which it counts
  /// as moving: below it, the velocity may be the detections' noise alone (a ball lying on
  /// the felt, its centre jittering by a centimetre at 2 m), so the ball threatens nothing
  /// and has no goal-line crossing. 9.21 is the chi-square's 99 % point: a ball at rest is
  /// taken for a moving one in one frame of a hundred, and a rolling ball passes it from its
  /// second detection (two detections 17 ms apart, 5 mm noise: a speed 3 sigma at 0.6 m/s).
  /// 0 counts every filtered ball as moving.
  double moving_chi2 = 9.21;
  /// Per ball, the detections' covariance is scaled by a factor learnt from the detections
  /// themselves: each one's distance from the chord of its neighbours (a second difference,
  /// blind to the motion model) moves it by this fraction of (its chi-square / 2 - 1), both
  /// ways. A camera noisier than its model (another felt, light, a worn D435) widens the
  /// gate instead of splitting tracks; a better one is trusted more. 0 trusts the
  /// covariance as given.
  double noise_adapt_rate = 0.1;
  double max_noise_scale = 16.0;  ///< Upper bound of that factor (4x the standard deviation).
  /// Lower bound of that factor: 0.01 lets the 10 mm fallback learn down to 1 mm, the
  /// noise of a good overhead tracker (air hockey, carom); the 0.1 mm floor stays below it.
  double min_noise_scale = 0.01;
  /// m^2/s^3: white acceleration noise of the second, manoeuvring motion model (an
  /// interacting multiple model with the rolling one): a ball hit, bounced, spun or still
  /// sliding changes its velocity by about 0.5 m/s within 0.1 s, q = 0.5^2 / 0.1. It costs
  /// the simulated D435 some goal-line accuracy (median 200 ms error 7.4 mm against 5.4
  /// with the rolling model alone) and wins on the billiard, table-tennis and puck
  /// recordings (docs/planner.md); 0.5 split the difference but split tracks too. 0 runs
  /// the rolling model alone.
  double manoeuvre_accel_noise = 2.5;
  /// m^2/s^5: the manoeuvring model's deceleration random walk. As the rolling model's:
  /// a hit changes the velocity, not the surface, and the mixing of the two models would
  /// pour a wider walk into the rolling model's deceleration at every frame, so that it
  /// never learnt the surface (measured: a 0.17 m/s^2 posterior after 1.5 s with 10).
  double manoeuvre_decel_noise = 0.01;
  /// The balls' decelerations, each as its detections alone measured it, set the prior of
  /// the balls after them (a precision-weighted mean in which the configured prior counts
  /// as one ball and each ball's weight fades by this fraction per ball after it): the
  /// filter learns the surface it plays on, felt, carpet, a smooth table, over a match.
  /// 0 keeps decel_prior.
  double surface_adapt_rate = 0.1;
  /// Seconds: mean time the ball stays in one motion model before switching to the other
  /// (the Markov chain of the multiple model); a throw or a hit lasts a few tenths.
  double model_switch_time = 0.5;
  TimestampSource timestamps = TimestampSource::Exposure;
  /// Seconds from mid-exposure to the planner, used with timestamps: arrival (CameraConfig::latency).
  double camera_latency = 0.040;

  template <class V>
  void visit(V& v) {
    v.value("decel_prior", decel_prior, Range{0.0, 20.0}, "m/s^2, prior mean of the rolling deceleration");
    v.value("decel_prior_sigma", decel_prior_sigma, Range{0.0, 20.0}, "m/s^2, prior standard deviation of it");
    v.value("accel_noise", accel_noise, Range{0.0, 100.0}, "m^2/s^3, white acceleration noise density");
    v.value("decel_noise", decel_noise, Range{0.0, 100.0}, "m^2/s^5, random walk density of the deceleration");
    v.value("fallback_sigma", fallback_sigma, Range{1e-5, 1.0}, "m, detection sigma when it carries no covariance");
    v.value("gate_chi2", gate_chi2, Range{0.1, 1000.0}, "squared Mahalanobis gate of a detection (2 dof)");
    v.value("moving_chi2", moving_chi2, Range{0.0, 1000.0},
            "squared Mahalanobis distance of the velocity from rest (2 dof) from which a ball counts as moving (0: always)");
    v.value("noise_adapt_rate", noise_adapt_rate, Range{0.0, 1.0},
            "rate the per-ball detection noise scale follows the innovations (0: off)");
    v.value("max_noise_scale", max_noise_scale, Range{1.0, 10000.0}, "upper bound of the detection noise scale");
    v.value("min_noise_scale", min_noise_scale, Range{1e-6, 1.0}, "lower bound of the detection noise scale");
    v.value("manoeuvre_accel_noise", manoeuvre_accel_noise, Range{0.0, 1000.0},
            "m^2/s^3, acceleration noise of the manoeuvring model (0: rolling model alone)");
    v.value("manoeuvre_decel_noise", manoeuvre_decel_noise, Range{0.0, 1000.0},
            "m^2/s^5, deceleration random walk of the manoeuvring model");
    v.value("surface_adapt_rate", surface_adapt_rate, Range{0.0, 1.0},
            "rate each well-observed ball moves the deceleration prior of the next (0: off)");
    v.value("model_switch_time", model_switch_time, Range{0.001, 100.0},
            "s, mean time between switches of the motion model");
    v.choice("timestamps", timestamps, std::span{kTimestampSourceChoices},
             "exposure (frame's mid-exposure time) or arrival (arrival minus camera_latency)");
    v.value("camera_latency", camera_latency, Range{0.0, 1.0}, "s, mid-exposure to arrival, for timestamps: arrival");
  }
};

/// How the kalman planner ranks the points of a path it can reach in time.
enum class InterceptChoice {
  Earliest, ///< The first the ball gets to (TIGERs' goalie): least prediction, room to correct.
  Slack,    ///< The one the arm gets to soonest: most time to spare (the oracle's rule).
};

inline constexpr Choice<InterceptChoice> kInterceptChoiceChoices[] = {{"earliest", InterceptChoice::Earliest},
                                                                      {"slack", InterceptChoice::Slack}};

/// Where the kalman and oracle planners meet a ball.
struct InterceptConfig {
  InterceptChoice choice = InterceptChoice::Earliest; ///< kalman only; the oracle always takes the most slack.
  double sample_step = 0.01;   ///< Metres between candidate points along a predicted path (TIGERs: 10 mm).
  double time_margin = 0.03;   ///< Seconds the paddle must be in place before the ball: the floor of the margin.
  /// kalman: the margin grows to this many standard deviations of the uncertainty of
  /// "ball there minus paddle there": the ball's arrival time at the point (its filter's
  /// along-track position covariance, propagated to then, over its speed there) and the
  /// reach time's (the learnt servo speed's relative standard deviation times the reach
  /// time). 0: time_margin alone.
  double margin_sigmas = 1.0;
  double reach_tolerance_deg = 1.5; ///< Degrees: a joint within this of its goal has arrived.
  /// Seconds from a plan to its goals reaching the servos: the wait for the next control
  /// cycle (5 ms at 200 Hz) and the bus write. The servos' own command delay is in arm.*.
  double command_latency = 0.006;
  double goal_half_width = 0.175; ///< Metres: the goal mouth is x = 0, |y| <= this.
  /// Metres beyond the goal's half width (ball radius included) that a path may pass and
  /// still be treated as a threat.
  double threat_margin = 0.03;
  /// Seconds: a new intercept point replaces the one the arm is going to only if the
  /// ball reaches it this much sooner (or the old one is no longer reachable in time).
  double hold_time = 0.05;
  double horizon = 3.0;        ///< Seconds of predicted path considered.
  double ball_radius = 0.02135;///< Metres.

  template <class V>
  void visit(V& v) {
    v.choice("choice", choice, std::span{kInterceptChoiceChoices},
             "kalman: earliest (first point the ball reaches in time) or slack (the one the arm reaches soonest)");
    v.value("sample_step", sample_step, Range{0.001, 0.2}, "m between candidate points on a path");
    v.value("time_margin", time_margin, Range{0.0, 1.0}, "s the paddle must be in place before the ball (the floor)");
    v.value("margin_sigmas", margin_sigmas, Range{0.0, 10.0},
            "kalman: margin of this many std devs of ball arrival time and reach time (0: time_margin alone)");
    v.value("reach_tolerance_deg", reach_tolerance_deg, Range{0.05, 20.0}, "degrees, a joint within this has arrived");
    v.value("command_latency", command_latency, Range{0.0, 1.0}, "s, plan to goals at the servos");
    v.value("goal_half_width", goal_half_width, Range{0.01, 5.0}, "m, half width of the goal mouth");
    v.value("threat_margin", threat_margin, Range{0.0, 1.0}, "m beyond the goal a path still threatens");
    v.value("hold_time", hold_time, Range{0.0, 1.0}, "s sooner a new point must be to replace the current one");
    v.value("horizon", horizon, Range{0.1, 30.0}, "s of predicted path considered");
    v.value("ball_radius", ball_radius, Range{0.005, 0.2}, "m, ball radius");
  }
};

/// Where a blocked ball should go (the report's future work: aiming the rebound).
enum class ReboundMode {
  Block,   ///< No aim: the paddle faces the ball.
  Thrower, ///< Back to where the ball was first seen.
  Away,    ///< Straight away from the goal's centre.
  Point,   ///< Towards rebound.x, rebound.y.
};

inline constexpr Choice<ReboundMode> kReboundModeChoices[] = {{"block", ReboundMode::Block},
                                                              {"thrower", ReboundMode::Thrower},
                                                              {"away", ReboundMode::Away},
                                                              {"point", ReboundMode::Point}};

struct ReboundConfig {
  ReboundMode mode = ReboundMode::Away;
  double x = 1.5;               ///< Metres, frame W: the target with mode point.
  double y = 0.0;               ///< Metres, frame W.
  /// Degrees the paddle may turn from facing the ball: more aims wider but narrows the
  /// paddle the ball sees (its width times the cosine).
  double max_angle_deg = 30.0;
  /// Restitution the aim assumes for ball on paddle (the simulator's physics.md figure).
  double restitution = 0.6;

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, std::span{kReboundModeChoices}, "block, thrower, away or point");
    v.value("x", x, Range{-20.0, 20.0}, "m, world frame, rebound target for mode point");
    v.value("y", y, Range{-20.0, 20.0}, "m, world frame, rebound target for mode point");
    v.value("max_angle_deg", max_angle_deg, Range{0.0, 80.0}, "degrees the paddle may turn from facing the ball");
    v.value("restitution", restitution, Range{0.0, 1.0}, "ball-on-paddle restitution the aim assumes");
  }
};

/// The report's tracker: balls with odds and histories (II.B.2).
struct TrackerConfig {
  int coordinate_history = 5;  ///< Samples kept; the best-fit line uses them all.
  int velocity_history = 5;    ///< Samples averaged into the ball's velocity.
  double match_radius = 0.12;  ///< Metres: a detection farther than this from a ball's expected position starts a new ball.
  /// m/s: a ball seen only once has no velocity yet, so its gate also grows by this speed
  /// times the time since it was seen (a fast ball moves 13 cm between frames at 30 fps).
  double max_speed = 5.0;
  double odds_initial = 0.0;   ///< Odds of a newly seen ball.
  double odds_hit = 1.0;       ///< Added when a detection matches.
  double odds_miss = 1.0;      ///< Subtracted when a frame has no match.
  double odds_max = 5.0;       ///< Odds never rise above this, so a vanished ball is dropped promptly.
  double odds_remove = -2.0;   ///< A ball whose odds fall below this is removed.
  double odds_confirm = 1.0;   ///< A ball is acted on once its odds reach this.

  template <class V>
  void visit(V& v) {
    v.value("coordinate_history", coordinate_history, Range{2, 1000}, "samples in the coordinate history");
    v.value("velocity_history", velocity_history, Range{1, 1000}, "samples averaged into the velocity");
    v.value("match_radius", match_radius, Range{0.001, 5.0}, "m, detection-to-ball correspondence gate");
    v.value("max_speed", max_speed, Range{0.0, 50.0}, "m/s, fastest ball a new track's gate allows for");
    v.value("odds_initial", odds_initial, Range{-100.0, 100.0}, "odds of a new ball");
    v.value("odds_hit", odds_hit, Range{0.0, 100.0}, "odds added on a matched detection");
    v.value("odds_miss", odds_miss, Range{0.0, 100.0}, "odds subtracted on a frame without a match");
    v.value("odds_max", odds_max, Range{-100.0, 100.0}, "upper bound of the odds");
    v.value("odds_remove", odds_remove, Range{-100.0, 100.0}, "a ball is removed below these odds");
    v.value("odds_confirm", odds_confirm, Range{-100.0, 100.0}, "a ball is acted on from these odds");
  }
};

struct PlannerConfig {
  PlannerKind kind = PlannerKind::Kalman;
  double inner_radius = 0.10;  ///< Metres, inner semicircle of the target zone (II.B.3).
  double outer_radius = 0.175; ///< Metres, outer semicircle: where the arm intercepts.
  TrackerConfig tracker;
  FilterConfig filter;
  InterceptConfig intercept;
  ReboundConfig rebound;
  ReachLearningConfig reach_learning;

  template <class V>
  void visit(V& v) {
    v.choice("kind", kind, std::span{kPlannerKindChoices},
             "kalman (filter + intercept), seed (the report's), oracle (true ball states, sim only) or none");
    v.value("inner_radius", inner_radius, Range{0.0, 2.0}, "m, inner semicircle of the target zone");
    v.value("outer_radius", outer_radius, Range{0.01, 2.0}, "m, outer semicircle of the target zone");
    v.section("tracker", tracker, "ball tracker (report II.B.2); kalman uses its odds and first-sighting gate");
    v.section("filter", filter, "kalman: extended Kalman filter per ball");
    v.section("intercept", intercept, "kalman and oracle: choosing where the paddle meets the ball");
    v.section("rebound", rebound, "kalman and oracle: where a blocked ball is sent");
    v.section("reach_learning", reach_learning,
              "kalman: the servos' real speed and acceleration learnt from the arm's reported angles");
  }
};

} // namespace gk
