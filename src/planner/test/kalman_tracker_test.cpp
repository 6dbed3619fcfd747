#include "gk/planner/kalman_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "frames.hpp"
#include "gk/common/rng.hpp"
#include "gk/planner/ball_model.hpp"

namespace gk {
namespace {

using test::frame;

constexpr double kDt = 1.0 / 60.0;
constexpr double kSigma = 0.004;  // metres, detection noise in these tests

Detection det(BallColor c, const Vec2& p, Rng* rng = nullptr) {
  Detection d;
  d.color = c;
  d.p_W = Vec3(p.x() + (rng ? rng->normal(0.0, kSigma) : 0.0), p.y() + (rng ? rng->normal(0.0, kSigma) : 0.0), 0.021);
  d.cov_W = Mat3::Identity() * kSigma * kSigma;
  return d;
}

const FilteredBall* byId(const KalmanTracker& t, int id) {
  for (const FilteredBall& b : t.balls())
    if (b.id == id) return &b;
  return nullptr;
}

// One ball seen frame after frame: one track, confirmed, its filter near the truth.
TEST(KalmanTracker, FollowsOneBall) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  const RollingBall truth{0.0, Vec2(2.0, 0.3), Vec2(-2.5, -0.2), 0.35};
  Rng rng(1);
  for (int k = 0; k < 40; ++k) tracker.update(frame(k * kDt, {det(BallColor::Blue, truth.position(k * kDt), &rng)}), k * kDt);
  ASSERT_EQ(tracker.balls().size(), 1u);
  const FilteredBall& b = tracker.balls()[0];
  EXPECT_TRUE(tracker.confirmed(b));
  ASSERT_TRUE(b.filter);
  EXPECT_LT((b.filter->velocity() - truth.velocity(39 * kDt)).norm(), 0.1);
  EXPECT_NEAR((b.p_first - truth.p0).norm(), 0.0, 5 * kSigma);
}

// A rolling ball is told from rest (filter.moving_chi2) at once: at 3 m/s from its second
// detection in every run, at 1 m/s (a speed 3 sigma of the two-point estimate with 4 mm
// of noise at 60 fps) within its fourth; a ball at rest is taken for moving in at most
// 1 % of its frames.
TEST(KalmanTracker, TellsARollingBallFromOneAtRest) {
  const auto firstMoving = [](double speed, std::uint64_t seed) {
    KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
    const RollingBall truth{0.0, Vec2(2.0, 0.3), Vec2(-speed, 0.0), 0.35};
    Rng rng(seed);
    for (int k = 0; k < 40; ++k) {
      tracker.update(frame(k * kDt, {det(BallColor::Blue, truth.position(k * kDt), &rng)}), k * kDt);
      if (tracker.balls().size() == 1 && tracker.moving(tracker.balls()[0])) return k + 1;
    }
    return 1000;
  };
  int worst_fast = 0;
  int worst_slow = 0;
  for (std::uint64_t run = 0; run < 100; ++run) {
    worst_fast = std::max(worst_fast, firstMoving(3.0, run + 1));
    worst_slow = std::max(worst_slow, firstMoving(1.0, run + 1));
  }
  EXPECT_EQ(worst_fast, 2);
  EXPECT_LE(worst_slow, 4);
  int moving = 0;
  for (std::uint64_t run = 0; run < 100; ++run) {
    KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
    Rng rng(run + 500);
    for (int k = 0; k < 40; ++k) {
      tracker.update(frame(k * kDt, {det(BallColor::Blue, Vec2(1.0, 0.1), &rng)}), k * kDt);
      for (const FilteredBall& b : tracker.balls()) moving += tracker.moving(b) ? 1 : 0;
    }
  }
  EXPECT_LE(moving, 40) << "of 4000 frames";
}

// The gate (gate_chi2 13.8, 99.9 % of a chi-square with 2 dof) keeps true detections:
// over 100 balls of 40 frames each, at most 0.25 % of the detections fail it and start a
// track of their own (the ball's old track then fades out by its odds).
TEST(KalmanTracker, GateKeepsTrueDetections) {
  const RollingBall truth{0.0, Vec2(2.0, 0.3), Vec2(-2.5, -0.2), 0.35};
  int splits = 0;
  for (int run = 0; run < 100; ++run) {
    KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
    Rng rng(static_cast<std::uint64_t>(run) + 1);
    int max_id = 1;
    for (int k = 0; k < 40; ++k) {
      tracker.update(frame(k * kDt, {det(BallColor::Blue, truth.position(k * kDt), &rng)}), k * kDt);
      for (const FilteredBall& b : tracker.balls()) max_id = std::max(max_id, b.id);
    }
    splits += max_id - 1;
  }
  EXPECT_LE(splits, 10) << splits << " of 4000 detections started a second track";
}

// A camera twice as noisy as its detections' covariance says: the learnt noise scale keeps
// the tracks whole (few splits, scale near 4), where trusting the covariance splits many.
TEST(KalmanTracker, LearnsANoisierCamera) {
  const RollingBall truth{0.0, Vec2(2.0, 0.3), Vec2(-2.5, -0.2), 0.35};
  const auto splits = [&](double rate, double* scale) {
    FilterConfig cfg;
    cfg.noise_adapt_rate = rate;
    int total = 0;
    double scale_sum = 0.0;
    for (int run = 0; run < 100; ++run) {
      KalmanTracker tracker(TrackerConfig{}, cfg);
      Rng rng(static_cast<std::uint64_t>(run) + 1000);
      int max_id = 1;
      for (int k = 0; k < 40; ++k) {
        Detection d = det(BallColor::Blue, truth.position(k * kDt));
        d.p_W.x() += rng.normal(0.0, 2.0 * kSigma);
        d.p_W.y() += rng.normal(0.0, 2.0 * kSigma);
        tracker.update(frame(k * kDt, {d}), k * kDt);
        for (const FilteredBall& b : tracker.balls()) max_id = std::max(max_id, b.id);
      }
      total += max_id - 1;
      if (const FilteredBall* b = byId(tracker, 1)) scale_sum += b->noise_scale;
    }
    if (scale) *scale = scale_sum / 100.0;
    return total;
  };
  double scale = 0.0;
  const int adaptive = splits(FilterConfig{}.noise_adapt_rate, &scale);
  const int trusting = splits(0.0, nullptr);
  EXPECT_LT(adaptive, trusting / 3) << adaptive << " splits learning the noise, " << trusting << " trusting it";
  EXPECT_GT(scale, 2.0);
  EXPECT_LT(scale, 8.0);
}

// Two balls of one colour whose paths cross (an X) keep their identities through the
// crossing: each track's velocity still points along its own ball's path afterwards.
TEST(KalmanTracker, CrossingBallsKeepIdentity) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  // They meet at (1.0, 0.0) at t = 0.5 s, 13 cm apart in y a frame before.
  const RollingBall a{0.0, Vec2(2.0, 0.5), Vec2(-2.0, -1.0), 0.0};
  const RollingBall b{0.0, Vec2(2.0, -0.5), Vec2(-2.0, 1.0), 0.0};
  Rng rng(2);
  int id_a = 0;
  int id_b = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k * kDt;
    // Balls of one colour at the same spot are one blob to the detector: skip the frames
    // where they overlap (centres within a diameter), as a real detector would merge them.
    std::vector<Detection> d;
    if ((a.position(t) - b.position(t)).norm() > 0.045) {
      d.push_back(det(BallColor::Green, a.position(t), &rng));
      d.push_back(det(BallColor::Green, b.position(t), &rng));
    }
    tracker.update(frame(t, d), t);
    if (k == 10) {
      for (const FilteredBall& f : tracker.balls()) (f.p_last.y() > 0.0 ? id_a : id_b) = f.id;
    }
  }
  ASSERT_NE(id_a, 0);
  ASSERT_NE(id_b, 0);
  const FilteredBall* ta = byId(tracker, id_a);
  const FilteredBall* tb = byId(tracker, id_b);
  ASSERT_TRUE(ta && tb) << "both tracks survive the crossing";
  EXPECT_LT((ta->filter->position() - a.position(59 * kDt)).norm(), 0.02);
  EXPECT_LT((tb->filter->position() - b.position(59 * kDt)).norm(), 0.02);
  EXPECT_EQ(tracker.balls().size(), 2u) << "no extra tracks were started";
}

// Missed frames: five frames without the ball lower its odds but keep it, and the
// detection after the gap lands on the same track (the filter predicted across it).
TEST(KalmanTracker, SurvivesMissedFrames) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  const RollingBall truth{0.0, Vec2(2.0, 0.0), Vec2(-3.5, 0.3), 0.3};
  Rng rng(3);
  for (int k = 0; k < 30; ++k) {
    const double t = k * kDt;
    const bool missed = k >= 15 && k < 20;
    tracker.update(frame(t, missed ? std::vector<Detection>{} : std::vector{det(BallColor::Orange, truth.position(t), &rng)}), t);
    if (k == 19) {
      ASSERT_EQ(tracker.balls().size(), 1u);
      EXPECT_LT(tracker.balls()[0].odds, TrackerConfig{}.odds_max);
    }
  }
  ASSERT_EQ(tracker.balls().size(), 1u);
  EXPECT_EQ(tracker.balls()[0].id, 1);
  EXPECT_EQ(tracker.balls()[0].hits, 25);
}

// A ball seen once goes if it is not seen again; a ball gone for good is removed.
TEST(KalmanTracker, DropsVanishedBalls) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  tracker.update(frame(0.0, {det(BallColor::Green, Vec2(1.0, 0.0))}), 0.0);
  for (int k = 1; k < 10; ++k) tracker.update(frame(k * kDt, {}), k * kDt);
  EXPECT_TRUE(tracker.balls().empty());
}

// Detections are gated: one far off the predicted path starts a new ball instead of
// dragging the filter (a ball that bounced off the paddle).
TEST(KalmanTracker, GatesOutliers) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  const RollingBall truth{0.0, Vec2(1.5, 0.0), Vec2(-2.0, 0.0), 0.3};
  for (int k = 0; k < 20; ++k) tracker.update(frame(k * kDt, {det(BallColor::Blue, truth.position(k * kDt))}), k * kDt);
  const double t = 20 * kDt;
  tracker.update(frame(t, {det(BallColor::Blue, truth.position(t) + Vec2(0.0, 0.08))}), t);
  ASSERT_EQ(tracker.balls().size(), 2u);
  EXPECT_LT((tracker.balls()[0].filter->ball().position(t) - truth.position(t)).norm(), 0.01);
}

// Non-finite detections are dropped and counted, never fed to a filter.
TEST(KalmanTracker, RejectsNonFiniteDetections) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  Detection bad = det(BallColor::Blue, Vec2(1.0, 0.0));
  bad.p_W.x() = std::numeric_limits<double>::quiet_NaN();
  tracker.update(frame(0.0, {bad}), 0.0);
  EXPECT_TRUE(tracker.balls().empty());
  EXPECT_EQ(tracker.rejectedDetections(), 1);
  // A covariance that is not positive definite falls back to fallback_sigma.
  Detection odd = det(BallColor::Blue, Vec2(1.0, 0.0));
  odd.cov_W = Mat3::Zero();
  const Mat2 R = tracker.measurementCovariance(odd);
  EXPECT_NEAR(R(0, 0), FilterConfig{}.fallback_sigma * FilterConfig{}.fallback_sigma, 1e-7);
}

// With timestamps: arrival, a frame is timed at arrival minus camera_latency.
TEST(KalmanTracker, ArrivalTimestamps) {
  FilterConfig cfg;
  cfg.timestamps = TimestampSource::Arrival;
  cfg.camera_latency = 0.04;
  KalmanTracker tracker(TrackerConfig{}, cfg);
  tracker.update(frame(123.0, {det(BallColor::Blue, Vec2(1.0, 0.0))}), 1.0);
  ASSERT_EQ(tracker.balls().size(), 1u);
  EXPECT_DOUBLE_EQ(tracker.balls()[0].t_last, 0.96);
}

// A camera ten times better than the 10 mm assumed for a detection without a covariance
// (a recorded track, another tracker): the noise scale learns down towards (1 mm / 10 mm)^2.
TEST(KalmanTracker, LearnsABetterCamera) {
  const RollingBall truth{0.0, Vec2(2.0, 0.3), Vec2(-2.5, -0.2), 0.35};
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  Rng rng(31);
  for (int k = 0; k < 60; ++k) {
    Detection d;
    d.color = BallColor::Blue;
    const Vec2 p = truth.position(k * kDt);
    d.p_W = Vec3(p.x() + rng.normal(0.0, 0.001), p.y() + rng.normal(0.0, 0.001), 0.021);
    d.cov_W = Mat3::Constant(std::nan(""));  // no covariance: the 10 mm fallback
    tracker.update(frame(k * kDt, {d}), k * kDt);
  }
  const FilteredBall* b = byId(tracker, 1);
  ASSERT_NE(b, nullptr);
  EXPECT_LT(b->noise_scale, 0.05);
  EXPECT_GT(b->noise_scale, 0.003);
}

// Balls rolling on a smooth table (0.08 m/s^2) teach the surface: the prior of the balls
// after them moves from the felt's 0.35 to near 0.08, and a reset keeps it.
TEST(KalmanTracker, LearnsTheSurface) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  Rng rng(8);
  for (int ball = 0; ball < 12; ++ball) {
    const RollingBall truth{0.0, Vec2(2.0, rng.uniform(-0.3, 0.3)), Vec2(-rng.uniform(1.0, 2.5), 0.0), 0.08};
    for (int k = 0; k < 60; ++k)
      tracker.update(frame(k * kDt, {det(BallColor::Orange, truth.position(k * kDt), &rng)}), k * kDt);
    tracker.reset();
  }
  EXPECT_GT(tracker.surfaceSamples(), 6);
  EXPECT_NEAR(tracker.surfaceDecel(), 0.08, 0.06);
  FilterConfig off;
  off.surface_adapt_rate = 0.0;
  KalmanTracker fixed(TrackerConfig{}, off);
  for (int k = 0; k < 60; ++k)
    fixed.update(frame(k * kDt, {det(BallColor::Orange, Vec2(2.0 - 2.0 * k * kDt, 0.0), &rng)}), k * kDt);
  fixed.reset();
  EXPECT_DOUBLE_EQ(fixed.surfaceDecel(), off.decel_prior) << "0 keeps the configured prior";
}

// The ball the evidence supports is the one seen last, not the one seen most: a long
// track that has lost its ball gives way to a young one that is seen now.
TEST(KalmanTracker, MostEvidentIsTheLatestSeen) {
  KalmanTracker tracker(TrackerConfig{}, FilterConfig{});
  for (int k = 0; k < 30; ++k)
    tracker.update(frame(k * kDt, {det(BallColor::Green, Vec2(2.0 - 1.5 * k * kDt, 0.0))}), k * kDt);
  // The ball is knocked sideways: 30 cm off, outside the old track's gate.
  for (int k = 30; k < 33; ++k)
    tracker.update(frame(k * kDt, {det(BallColor::Green, Vec2(1.25, 0.3 + 1.0 * (k - 30) * kDt))}), k * kDt);
  const FilteredBall* best = tracker.mostEvident();
  ASSERT_NE(best, nullptr);
  EXPECT_NE(best->id, 1);
  EXPECT_GT(best->p_last.y(), 0.29);
}

} // namespace
} // namespace gk
