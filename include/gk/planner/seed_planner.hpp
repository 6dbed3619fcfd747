#pragma once
/// The report's central planner, faithfully (II.B): the tracker, the 5-sample
/// velocity, the least-squares line, and the target zone between two semicircles.
#include "gk/planner/planner.hpp"
#include "gk/planner/tracker.hpp"
#include "gk/planner/zone.hpp"

namespace gk {

/// The report's tracker's balls as TrackSummary: its line's goal-line crossing, no deceleration.
std::vector<TrackSummary> seedTracks(const Tracker& tracker);

class SeedPlanner final : public Planner {
public:
  explicit SeedPlanner(const PlannerConfig& config);

  /// Targets the confirmed ball that reaches the inner radius first (for a ball
  /// whose line passes outside the inner circle: its closest approach) and sends
  /// the point where it crosses the outer circle, the paddle facing the ball.
  Plan update(const DetectionFrame& frame, double now) override;
  void reset() override { tracker_.reset(); }
  const Tracker& tracker() const { return tracker_; }
  std::vector<TrackSummary> tracks() const override;

  /// The prediction for one ball, as the report's prediction.hpp holds it.
  std::optional<ZonePrediction> predict(const TrackedBall& b) const;

private:
  PlannerConfig config_;
  Tracker tracker_;
};

} // namespace gk
