#include "gk/planner/ball_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "gk/common/rng.hpp"
#include "gk/planner/ball_model.hpp"

namespace gk {
namespace {

using State = BallFilter::State;
using Cov = BallFilter::Covariance;

constexpr double kDt = 1.0 / 60.0;

/// A draw from N(0, S) (S positive semi-definite).
template <int N>
Eigen::Matrix<double, N, 1> gaussian(Rng& rng, const Eigen::Matrix<double, N, N>& S) {
  Eigen::Matrix<double, N, 1> w;
  for (int i = 0; i < N; ++i) w(i) = rng.normal();
  const Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt(S);
  // S = P^T L D L^T P: x = P^T L sqrt(D) w has covariance S.
  const Eigen::Matrix<double, N, 1> d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  Eigen::Matrix<double, N, 1> x = ldlt.matrixL() * (d.asDiagonal() * w);
  return ldlt.transpositionsP().transpose() * x;
}

/// Process noise over dt as BallFilter::predict adds it.
Cov processNoise(const FilterConfig& c, double dt) {
  Cov Q = Cov::Zero();
  const double q = c.accel_noise;
  Q.topLeftCorner<2, 2>() = Mat2::Identity() * q * dt * dt * dt / 3.0;
  Q.block<2, 2>(0, 2) = Mat2::Identity() * q * dt * dt / 2.0;
  Q.block<2, 2>(2, 0) = Mat2::Identity() * q * dt * dt / 2.0;
  Q.block<2, 2>(2, 2) = Mat2::Identity() * q * dt;
  Q(4, 4) = c.decel_noise * dt;
  return Q;
}

/// Range-dependent measurement noise like the D435's: 1 mm plus 3 mm per metre from a camera at (-0.3, 0).
/// The rolling model alone: the tests of its consistency (NEES, rest, late frames).
FilterConfig rollingOnly() {
  FilterConfig c;
  c.manoeuvre_accel_noise = 0.0;
  return c;
}

Mat2 noiseAt(const Vec2& p) {
  const double sigma = 0.001 + 0.003 * (p - Vec2(-0.3, 0.0)).norm();
  return Mat2::Identity() * sigma * sigma;
}

// The model: a rolling ball slows along its velocity and stops where v^2 / 2a says.
TEST(BallFilter, PropagateMatchesTheRollingBall) {
  const RollingBall ball{0.0, Vec2(2.0, 0.3), Vec2(-1.5, 0.4), 0.35};
  State x;
  x << ball.p0, ball.v0, ball.decel;
  for (int k = 0; k < 300; ++k) x = BallFilter::propagate(x, kDt, nullptr);
  const double t = 300 * kDt;
  EXPECT_NEAR((x.head<2>() - ball.position(t)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(x.segment<2>(2).norm(), 0.0, 1e-12) << "stopped after " << ball.stopAfter() << " s";
  EXPECT_NEAR((x.head<2>() - ball.p0).norm(), ball.stopDistance(), 1e-9);
}

// The analytic Jacobian agrees with central differences of the model.
TEST(BallFilter, JacobianMatchesFiniteDifferences) {
  State x;
  x << 1.0, -0.2, -2.0, 0.7, 0.4;
  for (const double dt : {kDt, 0.1, -0.05}) {
    Cov F;
    BallFilter::propagate(x, dt, &F);
    for (int j = 0; j < 5; ++j) {
      State e = State::Zero();
      e(j) = 1e-6;
      const State d = (BallFilter::propagate(x + e, dt, nullptr) - BallFilter::propagate(x - e, dt, nullptr)) / 2e-6;
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(F(i, j), d(i), 1e-6) << "dt " << dt << " F(" << i << "," << j << ")";
    }
  }
}

// Consistency: on tracks drawn from the filter's own model (process noise Q, range-dependent
// measurement noise, deceleration from its prior), the normalised estimation error squared
// averages to the state dimension, 5, within its 95 % band at nearly every step.
TEST(BallFilter, NeesWithinBounds) {
  const FilterConfig cfg = rollingOnly();
  constexpr int kRuns = 300;
  constexpr int kSteps = 45;
  std::vector<double> nees_sum(kSteps, 0.0);
  Rng rng(2024);
  const Cov Q = processNoise(cfg, kDt);
  for (int r = 0; r < kRuns; ++r) {
    // Speeds 1-3 m/s towards the goal from 1.5-2.5 m: none stops within the 0.75 s.
    const double speed = rng.uniform(1.0, 3.0);
    const double heading = kPi + rng.uniform(-0.4, 0.4);
    State truth;
    truth << rng.uniform(1.5, 2.5), rng.uniform(-0.5, 0.5), speed * std::cos(heading), speed * std::sin(heading),
        std::max(0.0, rng.normal(cfg.decel_prior, cfg.decel_prior_sigma));
    const auto measure = [&](const State& s) {
      const Vec2 p = s.head<2>();
      return std::pair<Vec2, Mat2>{p + gaussian<2>(rng, noiseAt(p)), noiseAt(p)};
    };
    const auto advance = [&](State s) {
      s = BallFilter::propagate(s, kDt, nullptr) + gaussian<5>(rng, Q);
      s(4) = std::max(0.0, s(4));
      return s;
    };
    // The two-detection start takes its velocity over one frame, as the tracker does.
    // Start the truth one frame earlier so that the first detection is of it.
    const auto [z1, R1] = measure(truth);
    truth = advance(truth);
    const auto [z2, R2] = measure(truth);
    BallFilter f = BallFilter::fromTwo(cfg, 0.0, z1, R1, kDt, z2, R2);
    for (int k = 0; k < kSteps; ++k) {
      truth = advance(truth);
      f.predict((k + 2) * kDt);
      const auto [z, R] = measure(truth);
      f.update(z, R);
      const State e = truth - f.state();
      nees_sum[static_cast<std::size_t>(k)] += e.dot(f.covariance().ldlt().solve(e));
    }
  }
  // chi2(5 * kRuns) / kRuns: mean 5, standard deviation sqrt(10 / kRuns).
  const double half_band = 1.96 * std::sqrt(10.0 / kRuns);
  int inside = 0;
  double total = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double mean = nees_sum[static_cast<std::size_t>(k)] / kRuns;
    total += mean;
    if (std::abs(mean - 5.0) <= half_band) ++inside;
  }
  EXPECT_NEAR(total / kSteps, 5.0, 0.5) << "mean NEES over all steps";
  // 95 % bands: a handful of steps outside is chance; a biased filter fails most.
  EXPECT_GE(inside, kSteps * 8 / 10) << inside << " of " << kSteps << " steps inside the 95 % band";
}

// From a start 0.2 m and 1.5 m/s off with a covariance that admits it, the estimate
// converges to the truth: within 5 mm and 0.05 m/s after half a second of detections.
TEST(BallFilter, ConvergesFromABadStart) {
  const FilterConfig cfg;
  const RollingBall truth{0.0, Vec2(2.0, 0.2), Vec2(-2.0, -0.1), 0.3};
  State x0;
  x0 << 2.2, 0.0, -0.5, 0.5, 0.1;
  Cov P0 = Cov::Zero();
  P0.diagonal() << 0.3 * 0.3, 0.3 * 0.3, 2.0 * 2.0, 2.0 * 2.0, 0.3 * 0.3;
  BallFilter f(cfg, 0.0, x0, P0);
  Rng rng(5);
  for (int k = 1; k <= 30; ++k) {
    const double t = k * kDt;
    f.predict(t);
    const Vec2 p = truth.position(t);
    f.update(p + gaussian<2>(rng, noiseAt(p)), noiseAt(p));
  }
  const double t = 30 * kDt;
  EXPECT_LT((f.position() - truth.position(t)).norm(), 0.005);
  EXPECT_LT((f.velocity() - truth.velocity(t)).norm(), 0.05);
}

// The deceleration is learnt online: a ball rolling 1.5 s from a prior of 0.35 m/s^2
// ends, in the rolling model, within 0.05 m/s^2 of its true 0.25, its uncertainty shrunk.
TEST(BallFilter, EstimatesTheDeceleration) {
  const FilterConfig cfg;
  const RollingBall truth{0.0, Vec2(2.4, 0.0), Vec2(-1.8, 0.0), 0.25};
  Rng rng(9);
  const auto z = [&](double t) {
    const Vec2 p = truth.position(t);
    return Vec2(p + gaussian<2>(rng, noiseAt(p)));
  };
  const Vec2 z0 = z(0.0);
  const Vec2 z1 = z(kDt);
  BallFilter f = BallFilter::fromTwo(cfg, 0.0, z0, noiseAt(z0), kDt, z1, noiseAt(z1));
  for (int k = 2; k <= 90; ++k) {
    f.predict(k * kDt);
    const Vec2 p = z(k * kDt);
    f.update(p, noiseAt(p));
  }
  EXPECT_NEAR(f.rollingDecel(), 0.25, 0.05);
  // Shrunk from the prior; less than the rolling model alone would (0.5x), for the mixing
  // with the manoeuvring model keeps some of its doubt in the rolling model's estimate.
  EXPECT_LT(std::sqrt(f.rollingDecelVariance()), 0.8 * cfg.decel_prior_sigma);
  EXPECT_LT(f.manoeuvreProbability(), 0.2) << "a steady roll is the rolling model's";
}

// A hit (the velocity turned 60 degrees and slowed to 1.2 m/s, inside the gate) is taken
// up by the manoeuvring model: its probability rises, and five frames on the two-model
// estimate is nearer the new path than the rolling model's alone.
TEST(BallFilter, ManoeuvreModelTakesUpAHit) {
  const FilterConfig both;
  const FilterConfig one = rollingOnly();
  const RollingBall before{0.0, Vec2(2.0, 0.0), Vec2(-2.0, 0.0), 0.3};
  const double t_hit = 0.5;
  const RollingBall after{t_hit, before.position(t_hit), Vec2(-0.6, 1.04), 0.3};
  const auto truth = [&](double t) { return t < t_hit ? before.position(t) : after.position(t); };
  Rng rng(17);
  const Mat2 R = Mat2::Identity() * 1e-6;  // 1 mm
  std::vector<Vec2> z;
  for (int k = 0; k <= 36; ++k) z.push_back(truth(k * kDt) + gaussian<2>(rng, R));
  BallFilter a = BallFilter::fromTwo(both, 0.0, z[0], R, kDt, z[1], R);
  BallFilter b = BallFilter::fromTwo(one, 0.0, z[0], R, kDt, z[1], R);
  double mu_before = 1.0;
  double mu_max_after = 0.0;
  for (int k = 2; k <= 35; ++k) {
    const double t = k * kDt;
    a.predict(t);
    b.predict(t);
    a.update(z[static_cast<std::size_t>(k)], R);
    b.update(z[static_cast<std::size_t>(k)], R);
    if (t < t_hit && t > 0.3) mu_before = std::min(mu_before, a.manoeuvreProbability());
    if (t > t_hit) mu_max_after = std::max(mu_max_after, a.manoeuvreProbability());
  }
  EXPECT_LT(mu_before, 0.2);
  EXPECT_GT(mu_max_after, 0.5);
  const double t_end = 35 * kDt;
  const double err_both = (a.ball().position(t_end + 0.1) - after.position(t_end + 0.1)).norm();
  const double err_one = (b.ball().position(t_end + 0.1) - after.position(t_end + 0.1)).norm();
  EXPECT_LT(err_both, 0.5 * err_one) << err_both << " m vs " << err_one << " m, 100 ms ahead";
}

// A ball at rest stays at rest: its speed estimate stays near zero, and it never moves away.
TEST(BallFilter, BallAtRest) {
  const FilterConfig cfg = rollingOnly();
  const Vec2 p(1.0, 0.1);
  Rng rng(3);
  const auto z = [&] { return Vec2(p + gaussian<2>(rng, noiseAt(p))); };
  const Vec2 z0 = z();
  const Vec2 z1 = z();
  BallFilter f = BallFilter::fromTwo(cfg, 0.0, z0, noiseAt(p), kDt, z1, noiseAt(p));
  for (int k = 2; k <= 120; ++k) {
    f.predict(k * kDt);
    f.update(z(), noiseAt(p));
    ASSERT_TRUE(f.state().allFinite());
  }
  EXPECT_LT(f.velocity().norm(), 0.02);
  EXPECT_LT((f.position() - p).norm(), 0.003);
  EXPECT_LT((f.ball().position(10.0) - p).norm(), 0.01) << "predicted to stay put";
}

// A late measurement (an earlier exposure from a second camera) folded in by predicting
// back gives nearly what taking the frames in order gives, and clearly more than leaving
// the late frame out: over 200 noisy tracks the late-frame estimate stays within a fifth of
// the in-order one's error of it while dropping the frame is off by much more.
TEST(BallFilter, OutOfOrderMeasurement) {
  const FilterConfig cfg = rollingOnly();
  Rng rng(17);
  double late_vs_ordered = 0.0;
  double dropped_vs_ordered = 0.0;
  for (int run = 0; run < 200; ++run) {
    const RollingBall truth{0.0, Vec2(2.0, 0.0), Vec2(-2.0, 0.3), 0.3};
    const Mat2 R = Mat2::Identity() * 0.004 * 0.004;
    // Two cameras: one at 0, 1/60, 2/60 ...; the other half a frame later, arriving late.
    std::vector<std::pair<double, Vec2>> z;
    for (int k = 0; k < 8; ++k) {
      for (const double t : {k * kDt, (k + 0.5) * kDt}) z.emplace_back(t, truth.position(t) + gaussian<2>(rng, R));
    }
    const auto run_filter = [&](bool late_in_order, bool drop_last_late) {
      BallFilter f = BallFilter::fromTwo(cfg, z[0].first, z[0].second, R, z[1].first, z[1].second, R);
      for (std::size_t i = 2; i + 2 < z.size(); ++i) {
        f.predict(z[i].first);
        f.update(z[i].second, R);
      }
      // The last pair: camera 2's frame (earlier exposure) after camera 1's.
      const auto& early = z[z.size() - 2];
      const auto& later = z[z.size() - 1];
      if (late_in_order) {
        f.predict(early.first);
        f.update(early.second, R);
        f.predict(later.first);
        f.update(later.second, R);
      } else {
        f.predict(later.first);
        f.update(later.second, R);
        if (!drop_last_late) {
          f.predict(early.first);
          f.update(early.second, R);
        }
      }
      f.predict(0.3);
      return f.position();
    };
    const Vec2 ordered = run_filter(true, false);
    late_vs_ordered += (run_filter(false, false) - ordered).squaredNorm();
    dropped_vs_ordered += (run_filter(false, true) - ordered).squaredNorm();
  }
  EXPECT_LT(std::sqrt(late_vs_ordered), 0.2 * std::sqrt(dropped_vs_ordered))
      << "late " << std::sqrt(late_vs_ordered / 200) << " m, dropped " << std::sqrt(dropped_vs_ordered / 200) << " m";
}

} // namespace
} // namespace gk
