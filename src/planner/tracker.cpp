#include "gk/planner/tracker.hpp"

#include "assign.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gk {

Tracker::Tracker(const TrackerConfig& config) : config_(config) {
  if (config_.coordinate_history < 2 || config_.velocity_history < 1)
    throw std::invalid_argument("tracker: coordinate_history must be >= 2 and velocity_history >= 1, got " +
                                std::to_string(config_.coordinate_history) + " and " +
                                std::to_string(config_.velocity_history));
  if (!(config_.odds_remove < config_.odds_max))
    throw std::invalid_argument("tracker: odds_remove (" + std::to_string(config_.odds_remove) +
                                ") must be below odds_max (" + std::to_string(config_.odds_max) + ")");
}

void Tracker::reset() {
  balls_.clear();
  next_id_ = 1;
}

void Tracker::addSample(TrackedBall& b, double t, const Vec2& p) {
  if (!b.coordinate_history.empty()) {
    const double dt = t - b.t_coordinate;
    // Two detections of one exposure time carry no velocity; skip rather than divide by zero.
    if (dt > 1e-9) {
      b.velocity_history.push_back((p - b.coordinate) / dt);
      while (b.velocity_history.size() > static_cast<std::size_t>(config_.velocity_history))
        b.velocity_history.pop_front();
      Vec2 sum{0.0, 0.0};
      for (const Vec2& v : b.velocity_history) sum += v;
      b.velocity = sum / static_cast<double>(b.velocity_history.size());
    }
  }
  b.coordinate = p;
  b.t_coordinate = t;
  b.coordinate_history.push_back({t, p});
  while (b.coordinate_history.size() > static_cast<std::size_t>(config_.coordinate_history))
    b.coordinate_history.pop_front();
  std::vector<Vec2> pts;
  pts.reserve(b.coordinate_history.size());
  for (const auto& s : b.coordinate_history) pts.push_back(s.p);
  b.best_fit_line = fitLine(pts);
}

void Tracker::update(const DetectionFrame& frame) {
  const double t = frame.t_exposure;
  std::vector<detail::AssignPair> pairs;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    const Vec2 expected = balls_[i].extrapolate(t);
    const double gate = balls_[i].velocity_history.empty()
                            ? config_.match_radius + config_.max_speed * std::max(0.0, t - balls_[i].t_coordinate)
                            : config_.match_radius;
    for (std::size_t j = 0; j < frame.balls.size(); ++j) {
      const Detection& d = frame.balls[j];
      if (d.color != balls_[i].color) continue;
      const double dist = (d.p_W.head<2>() - expected).norm();
      if (dist <= gate) pairs.push_back({dist, i, j});
    }
  }
  const detail::Assignment assigned = detail::assignGreedy(std::move(pairs), balls_.size(), frame.balls.size());
  const std::vector<bool>& ball_matched = assigned.ball_matched;
  const std::vector<bool>& det_matched = assigned.detection_matched;
  for (const detail::AssignPair& pr : assigned.matches) {
    TrackedBall& b = balls_[pr.ball];
    addSample(b, t, frame.balls[pr.detection].p_W.head<2>());
    b.odds = std::min(b.odds + config_.odds_hit, config_.odds_max);
    ++b.hits;
  }
  for (std::size_t i = 0; i < balls_.size(); ++i)
    if (!ball_matched[i]) balls_[i].odds -= config_.odds_miss;
  std::erase_if(balls_, [&](const TrackedBall& b) { return b.odds < config_.odds_remove; });
  for (std::size_t j = 0; j < frame.balls.size(); ++j) {
    if (det_matched[j]) continue;
    TrackedBall b;
    b.id = next_id_++;
    b.color = frame.balls[j].color;
    b.odds = config_.odds_initial;
    b.hits = 1;
    addSample(b, t, frame.balls[j].p_W.head<2>());
    balls_.push_back(std::move(b));
  }
}

} // namespace gk
