#include "gk/planner/seed_planner.hpp"

#include <stdexcept>
#include <string>

namespace gk {

SeedPlanner::SeedPlanner(const PlannerConfig& config) : config_(config), tracker_(config.tracker) {
  if (!(config_.inner_radius < config_.outer_radius))
    throw std::invalid_argument("planner: inner_radius (" + std::to_string(config_.inner_radius) +
                                " m) must be below outer_radius (" + std::to_string(config_.outer_radius) + " m)");
}

std::optional<ZonePrediction> SeedPlanner::predict(const TrackedBall& b) const {
  if (!b.best_fit_line || b.velocity_history.empty()) return std::nullopt;
  Line2 line = *b.best_fit_line;
  // The fitted line has no sense of motion of its own beyond the history order;
  // the mean velocity decides which way the ball travels along it.
  double speed = b.velocity.dot(line.direction);
  if (speed < 0.0) {
    line.direction = -line.direction;
    speed = -speed;
  }
  return predictZone(b.coordinate, line, speed, config_.inner_radius, config_.outer_radius);
}

std::vector<TrackSummary> seedTracks(const Tracker& tracker) {
  std::vector<TrackSummary> out;
  for (const TrackedBall& b : tracker.balls()) {
    TrackSummary s;
    s.id = b.id;
    s.color = b.color;
    s.odds = b.odds;
    s.confirmed = tracker.confirmed(b);
    s.t = b.t_coordinate;
    s.p = b.coordinate;
    s.v = b.velocity;
    if (b.best_fit_line) {
      Line2 line = *b.best_fit_line;
      if (b.velocity.dot(line.direction) < 0.0) line.direction = -line.direction;
      if (line.direction.x() < 0.0)
        s.goal_line_y = line.point.y() + line.direction.y() * (-line.point.x() / line.direction.x());
    }
    out.push_back(s);
  }
  return out;
}

std::vector<TrackSummary> SeedPlanner::tracks() const { return seedTracks(tracker_); }

Plan SeedPlanner::update(const DetectionFrame& frame, double /*now*/) {
  tracker_.update(frame);
  Plan plan;
  double best_t_inner = 0.0;  // seconds on the planner clock: balls last seen in different frames compare fairly
  for (const TrackedBall& b : tracker_.balls()) {
    if (!tracker_.confirmed(b)) continue;
    const auto z = predict(b);
    if (!z) continue;
    const double t_inner = b.t_coordinate + z->t_inner;
    if (plan.target && t_inner >= best_t_inner) continue;
    best_t_inner = t_inner;
    const double facing = std::atan2(-z->v_outer.y(), -z->v_outer.x());
    plan.target = PlanTarget{Pose2{z->p_outer, facing}, b.id, b.t_coordinate + z->t_outer};
  }
  return plan;
}

} // namespace gk
