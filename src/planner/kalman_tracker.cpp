#include "gk/planner/kalman_tracker.hpp"

#include "assign.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gk {

KalmanTracker::KalmanTracker(const TrackerConfig& tracker, const FilterConfig& filter)
    : tracker_(tracker), filter_(filter), surface_decel_(filter.decel_prior) {
  if (!(tracker_.odds_remove < tracker_.odds_max))
    throw std::invalid_argument("tracker: odds_remove (" + std::to_string(tracker_.odds_remove) +
                                ") must be below odds_max (" + std::to_string(tracker_.odds_max) + ")");
}

void KalmanTracker::reset() {
  for (const FilteredBall& b : balls_) learnSurface(b);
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
    if (t > b.t_last + 1e-6 && b.hits >= 2 && b.t_last > b.t_prev + 1e-6) learnNoise(b, t, z, Rj);
    if (b.filter) {
      b.filter->predict(t);
      b.filter->update(z, Rj * b.noise_scale);
    } else if (t > b.t_last + 1e-6) {
      b.decel_prior = surface_decel_;
      b.filter = BallFilter::fromTwo(filter_, b.t_last, b.p_last, b.R_last * b.noise_scale, t, z, Rj * b.noise_scale,
                                     b.decel_prior);
    }
    // A late frame (an earlier exposure from another camera) updates the filter but not
    // the latest sighting, which a ball seen once starts its filter from.
    if (t >= b.t_last) {
      b.t_prev = b.t_last;
      b.p_prev = b.p_last;
      b.R_prev = b.R_last;
      b.t_last = t;
      b.p_last = z;
      b.R_last = Rj;
    }
    b.odds = std::min(b.odds + tracker_.odds_hit, tracker_.odds_max);
    ++b.hits;
    if (!b.told_moving && b.filter)
      b.told_moving = filter_.moving_chi2 <= 0.0 || b.filter->speedChi2() >= filter_.moving_chi2;
  }
  for (std::size_t i = 0; i < balls_.size(); ++i)
    if (!ball_matched[i]) balls_[i].odds -= tracker_.odds_miss;
  for (const FilteredBall& b : balls_)
    if (b.odds < tracker_.odds_remove) learnSurface(b);
  std::erase_if(balls_, [&](const FilteredBall& b) { return b.odds < tracker_.odds_remove; });
  for (std::size_t j = 0; j < frame.balls.size(); ++j) {
    if (det_matched[j] || !valid[j]) continue;
    FilteredBall b;
    b.id = next_id_++;
    b.color = frame.balls[j].color;
    b.odds = tracker_.odds_initial;
    b.hits = 1;
    b.t_first = b.t_last = b.t_prev = t;
    b.p_first = b.p_last = b.p_prev = frame.balls[j].p_W.head<2>();
    b.R_last = b.R_prev = R[j];
    balls_.push_back(std::move(b));
  }
}

void KalmanTracker::learnSurface(const FilteredBall& b) {
  if (!(filter_.surface_adapt_rate > 0.0) || !b.filter || !std::isfinite(b.odds)) return;
  const double var0 = filter_.decel_prior_sigma * filter_.decel_prior_sigma;
  const double var_post = b.filter->rollingDecelVariance();
  // What the detections alone say of this ball's deceleration: its posterior without the
  // prior it started from (information form). A ball that taught little (at rest, seen
  // briefly, its deceleration hidden by the random walk) is skipped.
  if (!(var0 > 0.0) || !(var_post > 0.0) || !(var_post < 0.8 * var0)) return;
  const double info = 1.0 / var_post - 1.0 / var0;
  const double var_data = 1.0 / info;
  const double decel_data = var_data * (b.filter->rollingDecel() / var_post - b.decel_prior / var0);
  // Balls differ about their surface's mean by the prior's spread, so a ball's weight
  // is its data's precision with that spread added. The configured prior weighs as one
  // ball; each ball's weight fades at surface_adapt_rate, so the surface can change.
  const double w = 1.0 / (var_data + var0);
  if (surface_samples_ == 0) surface_weight_ = 1.0 / (2.0 * var0);
  surface_decel_ = std::clamp((surface_weight_ * surface_decel_ + w * decel_data) / (surface_weight_ + w), 0.0, 20.0);
  surface_weight_ = (1.0 - filter_.surface_adapt_rate) * (surface_weight_ + w);
  ++surface_samples_;
}

void KalmanTracker::learnNoise(FilteredBall& b, double t, const Vec2& z, const Mat2& R) const {
  if (!(filter_.noise_adapt_rate > 0.0)) return;
  // The middle of three detections against the chord of the other two: for a ball moving
  // at any steady velocity the difference is noise alone, Cov = R_mid + wa^2 R_prev + wb^2 R_new,
  // and a manoeuvre over two frames adds millimetres at most (a / 2 dt^2 = 0.1 mm at
  // 60 fps for 3 m/s^2), so this learns the camera and not the motion model.
  const double wa = (t - b.t_last) / (t - b.t_prev);
  const double wb = 1.0 - wa;
  const Vec2 e = b.p_last - (wa * b.p_prev + wb * z);
  const Mat2 C = b.R_last + wa * wa * b.R_prev + wb * wb * R;
  const double y = 0.5 * e.dot(C.ldlt().solve(e)); // chi-square(2) / 2: its mean is the true scale
  // In logs, so one bounce in the chord (a chi-square of thousands) moves it by a bounded
  // step and a camera ten times better than its model is learnt in a few frames. The
  // log of a chi-square(2) / 2 averages -0.5772 (Euler's gamma) below the log of its mean.
  constexpr double kEulerGamma = 0.5772156649;
  constexpr double kPriorSamples = 2.0; // the covariance as given counts as two samples
  constexpr double kMaxStep = 2.302585; // ln 10: one sample moves the scale at most tenfold
  const double rate = std::max(filter_.noise_adapt_rate, 1.0 / (b.noise_samples + 1 + kPriorSamples));
  const double log_s = std::log(b.noise_scale);
  const double sample = std::log(std::max(y, 1e-12)) + kEulerGamma;
  const double step = std::clamp(sample - log_s, -kMaxStep, kMaxStep);
  b.noise_scale = std::clamp(std::exp(log_s + rate * step), filter_.min_noise_scale, filter_.max_noise_scale);
  ++b.noise_samples;
}

const FilteredBall* KalmanTracker::mostEvident() const {
  const FilteredBall* best = nullptr;
  for (const FilteredBall& b : balls_) {
    if (!confirmed(b)) continue;
    if (!best) {
      best = &b;
      continue;
    }
    if (b.t_last != best->t_last) {
      if (b.t_last > best->t_last) best = &b;
      continue;
    }
    if (b.odds != best->odds) {
      if (b.odds > best->odds) best = &b;
      continue;
    }
    if (b.filter->covariance().topLeftCorner<2, 2>().trace() < best->filter->covariance().topLeftCorner<2, 2>().trace())
      best = &b;
  }
  return best;
}

} // namespace gk
