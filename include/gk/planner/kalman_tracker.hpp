#pragma once
/// Balls tracked with one BallFilter each: the report's odds (II.B.2) for creating,
/// confirming and dropping balls; Mahalanobis gating and nearest-neighbour association
/// on the filters' predictions, so crossing balls and missed frames keep their identity.
#include <optional>
#include <vector>

#include "gk/planner/ball_filter.hpp"
#include "gk/planner/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

struct FilteredBall {
  int id = 0;
  BallColor color = BallColor::Green;
  double odds = 0.0;
  int hits = 0;                     ///< Detections matched so far.
  double t_first = 0.0;             ///< Seconds, first detection.
  Vec2 p_first{0.0, 0.0};           ///< Metres, frame W: where it was first seen (the thrower's side).
  double t_last = 0.0;              ///< Seconds, latest detection.
  Vec2 p_last{0.0, 0.0};            ///< Metres, latest detection.
  Mat2 R_last = Mat2::Identity();   ///< m^2, its covariance.
  std::optional<BallFilter> filter; ///< From the second detection on.
  double t_prev = 0.0;              ///< Seconds, the detection before the latest.
  Vec2 p_prev{0.0, 0.0};            ///< Metres, frame W.
  Mat2 R_prev = Mat2::Identity();   ///< m^2.
  /// Multiplies the detections' covariances for this ball, learnt from the second
  /// differences of its detections (filter.noise_adapt_rate); 1 while the camera is as
  /// noisy as its model says, below 1 when it is better.
  double noise_scale = 1.0;
  int noise_samples = 0;            ///< Second differences that noise_scale has learnt from.
  double decel_prior = 0.0;         ///< m/s^2: the deceleration prior its filter started from.
  /// Its velocity has been told from rest (filter.moving_chi2) at some update: it stays a
  /// moving ball for the rest of its track, so that a ball whose velocity covariance grows
  /// (hidden behind the arm, coasting) does not flicker in and out of the threats.
  bool told_moving = false;
};

class KalmanTracker {
public:
  /// Throws std::invalid_argument on inconsistent odds.
  KalmanTracker(const TrackerConfig& tracker, const FilterConfig& filter);

  /// Folds in one frame that reached the planner at `now` (seconds). Detections are
  /// timed by filter.timestamps. Each detection goes to at most one ball of its colour
  /// and each ball takes at most one detection, cheapest pairs first: for a filtered
  /// ball its squared Mahalanobis distance within gate_chi2, for a ball seen once its
  /// distance within match_radius + max_speed * time since, scaled to the same gate.
  /// Unmatched detections start balls; unmatched balls lose odds and go below odds_remove.
  void update(const DetectionFrame& frame, double now);
  /// Forgets the balls; keeps what was learnt of the surface (surfaceDecel).
  void reset();
  /// m/s^2: the deceleration prior new balls start with, learnt from the balls before
  /// (filter.surface_adapt_rate); filter.decel_prior until a ball has taught it.
  double surfaceDecel() const { return surface_decel_; }
  /// Balls the surface has learnt from.
  int surfaceSamples() const { return surface_samples_; }

  const std::vector<FilteredBall>& balls() const { return balls_; }
  bool confirmed(const FilteredBall& b) const { return b.filter.has_value() && b.odds >= tracker_.odds_confirm; }
  /// Its velocity is, or once was, told from rest (filter.moving_chi2; FilteredBall::
  /// told_moving): only a moving ball has a path to the goal line. A ball without a filter
  /// (seen once) is not moving.
  bool moving(const FilteredBall& b) const { return b.filter.has_value() && b.told_moving; }
  /// The confirmed ball the evidence supports best: the latest seen, then the higher odds,
  /// then the smaller position covariance; not the one with most hits, which after a hit
  /// or a bounce is the stale track. nullptr if none is confirmed.
  const FilteredBall* mostEvident() const;
  /// Metres^2 covariance of a detection's ground-plane position (its own, or filter.fallback_sigma).
  Mat2 measurementCovariance(const Detection& d) const;
  /// Detections dropped because their position was not finite, since construction.
  long rejectedDetections() const { return rejected_; }

private:
  /// Moves the noise scale of ball b by one second difference, its latest two detections
  /// and the new one z (covariance R, m^2) at time t.
  void learnNoise(FilteredBall& b, double t, const Vec2& z, const Mat2& R) const;
  /// A ball about to be dropped teaches the surface its deceleration, if it pinned it down.
  void learnSurface(const FilteredBall& b);

  TrackerConfig tracker_;
  FilterConfig filter_;
  std::vector<FilteredBall> balls_;
  int next_id_ = 1;
  long rejected_ = 0;
  double surface_decel_ = 0.0;   ///< m/s^2.
  double surface_weight_ = 0.0;  ///< (m/s^2)^-2: the precision behind surface_decel_, fading.
  int surface_samples_ = 0;
};

} // namespace gk
