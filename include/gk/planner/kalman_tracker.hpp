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
  /// Multiplies the detections' covariances for this ball, learnt from its innovations
  /// (filter.noise_adapt_rate); 1 while the camera is as noisy as its model says.
  double noise_scale = 1.0;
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
  void reset();

  const std::vector<FilteredBall>& balls() const { return balls_; }
  bool confirmed(const FilteredBall& b) const { return b.filter.has_value() && b.odds >= tracker_.odds_confirm; }
  /// Metres^2 covariance of a detection's ground-plane position (its own, or filter.fallback_sigma).
  Mat2 measurementCovariance(const Detection& d) const;
  /// Detections dropped because their position was not finite, since construction.
  long rejectedDetections() const { return rejected_; }

private:
  TrackerConfig tracker_;
  FilterConfig filter_;
  std::vector<FilteredBall> balls_;
  int next_id_ = 1;
  long rejected_ = 0;
};

} // namespace gk
