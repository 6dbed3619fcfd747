#include "gk/planner/kalman_tracker.hpp"

#include "assign.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gk {

KalmanTracker::KalmanTracker(const TrackerConfig& tracker, const FilterConfig& filter)
    : tracker_(tracker), filter_(filter) {
  if (!(tracker_.odds_remove < tracker_.odds_max))
    throw std::invalid_argument("tracker: odds_remove (" + std::to_string(tracker_.odds_remove) +
                                ") must be below odds_max (" + std::to_string(tracker_.odds_max) + ")");
}

void KalmanTracker::reset() {
  balls_.clear();
  next_id_ = 1;
}

Mat2 KalmanTracker::measurementCovariance(const Detection& d) const {
  Mat2 R = d.cov_W.topLeftCorner<2, 2>();
  const bool usable = R.allFinite() && R(0, 0) > 0.0 && R(1, 1) > 0.0 && R.determinant() > 0.0;
  if (!usable) R = Mat2::Identity() * (filter_.fallback_sigma * filter_.fallback_sigma);
  // A floor of 0.1 mm: no detection is better than that, and it keeps S invertible.
  R += Mat2::Identity() * 1e-8;
  return R;
}

void KalmanTracker::update(const DetectionFrame& frame, double now) {
  const double t = filter_.timestamps == TimestampSource::Exposure ? frame.t_exposure : now - filter_.camera_latency;
  std::vector<detail::AssignPair> pairs;
  std::vector<Mat2> R(frame.balls.size());
  std::vector<bool> valid(frame.balls.size());
  for (std::size_t j = 0; j < frame.balls.size(); ++j) {
    R[j] = measurementCovariance(frame.balls[j]);
    valid[j] = frame.balls[j].p_W.allFinite();
    if (!valid[j]) ++rejected_;
  }
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    const FilteredBall& b = balls_[i];
    std::optional<BallFilter> predicted = b.filter;
    if (predicted) predicted->predict(t);
    const double radius = tracker_.match_radius + tracker_.max_speed * std::abs(t - b.t_last);
    for (std::size_t j = 0; j < frame.balls.size(); ++j) {
      const Detection& d = frame.balls[j];
      if (!valid[j] || d.color != b.color) continue;
      const Vec2 z = d.p_W.head<2>();
      double cost = 0.0;
      if (predicted) {
        cost = predicted->mahalanobis2(z, R[j] * b.noise_scale);
      } else {
        const double dist = (z - b.p_last).norm();
        if (dist > radius) continue;
        cost = filter_.gate_chi2 * (dist / radius) * (dist / radius);
      }
      if (cost <= filter_.gate_chi2) pairs.push_back({cost, i, j});
    }
  }
  const detail::Assignment assigned = detail::assignGreedy(std::move(pairs), balls_.size(), frame.balls.size());
  const std::vector<bool>& ball_matched = assigned.ball_matched;
  const std::vector<bool>& det_matched = assigned.detection_matched;
  for (const detail::AssignPair& pr : assigned.matches) {
    FilteredBall& b = balls_[pr.ball];
    const Vec2 z = frame.balls[pr.detection].p_W.head<2>();
    const Mat2& Rj = R[pr.detection];
    if (b.filter) {
      b.filter->predict(t);
      // pr.cost is this detection's NIS under the present scale: 2 on average when the
      // scale is right; the scale follows it, never below the covariance as given. A young
      // ball averages all its innovations so far (rate 1/n), an older one forgets at the rate.
      if (filter_.noise_adapt_rate > 0.0) {
        const double rate = std::max(filter_.noise_adapt_rate, 1.0 / static_cast<double>(std::max(1, b.hits - 1)));
        b.noise_scale =
            std::clamp(b.noise_scale * (1.0 + rate * (pr.cost / 2.0 - 1.0)), 1.0, filter_.max_noise_scale);
      }
      b.filter->update(z, Rj * b.noise_scale);
    } else if (t > b.t_last + 1e-6) {
      b.filter = BallFilter::fromTwo(filter_, b.t_last, b.p_last, b.R_last, t, z, Rj);
    }
    // A late frame (an earlier exposure from another camera) updates the filter but not
    // the latest sighting, which a ball seen once starts its filter from.
    if (t >= b.t_last) {
      b.t_last = t;
      b.p_last = z;
      b.R_last = Rj;
    }
    b.odds = std::min(b.odds + tracker_.odds_hit, tracker_.odds_max);
    ++b.hits;
  }
  for (std::size_t i = 0; i < balls_.size(); ++i)
    if (!ball_matched[i]) balls_[i].odds -= tracker_.odds_miss;
  std::erase_if(balls_, [&](const FilteredBall& b) { return b.odds < tracker_.odds_remove; });
  for (std::size_t j = 0; j < frame.balls.size(); ++j) {
    if (det_matched[j] || !valid[j]) continue;
    FilteredBall b;
    b.id = next_id_++;
    b.color = frame.balls[j].color;
    b.odds = tracker_.odds_initial;
    b.hits = 1;
    b.t_first = b.t_last = t;
    b.p_first = b.p_last = frame.balls[j].p_W.head<2>();
    b.R_last = R[j];
    balls_.push_back(std::move(b));
  }
}

} // namespace gk
