#include "gk/planner/intercept.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "frames.hpp"
#include "gk/common/rng.hpp"
#include "gk/planner/kalman_planner.hpp"
#include "gk/planner/line_fit.hpp"
#include "gk/planner/planner.hpp"

namespace gk {
namespace {

std::shared_ptr<const ReachModel> reach() {
  static const auto model = makeReachModel(PlannerConfig{}, ArmConfig{});
  return model;
}

PlannerConfig blockConfig() {
  PlannerConfig c;
  c.rebound.mode = ReboundMode::Block;
  return c;
}

/// The arm's ready pose in joint angles.
JointAngles ready() {
  const ArmConfig arm;
  return solvePaddleTarget(arm, {}, Pose2{Vec2(arm.ready.x, arm.ready.y), degToRad(arm.ready.heading_deg)}).q;
}

/// A ball rolled from (x0, y0) at `speed` towards the goal-line point (0, aim_y).
Threat shot(int id, double x0, double y0, double aim_y, double speed, double t0 = 0.0, double decel = 0.3) {
  const Vec2 p0(x0, y0);
  const Vec2 v0 = (Vec2(0.0, aim_y) - p0).normalized() * speed;
  return Threat{id, RollingBall{t0, p0, v0, decel}, p0, {}};
}

// A path that misses the goal mouth, stops short of it, or rolls away is no threat; one
// into the mouth is, and a slow one just short of the line counts with a deceleration margin.
TEST(InterceptPlanner, Threats) {
  const InterceptPlanner ip(blockConfig(), reach());
  EXPECT_TRUE(ip.threatens(shot(1, 2.0, 0.3, 0.05, 2.0).path));
  EXPECT_FALSE(ip.threatens(shot(1, 2.0, 0.3, 0.5, 2.0).path)) << "wide";
  EXPECT_FALSE(ip.threatens(RollingBall{0.0, Vec2(1.0, 0.0), Vec2(1.0, 0.0), 0.3})) << "rolling away";
  // 1.0 m/s at 0.3 m/s^2 stops after 1.67 m: 1.8 m out it stops short of the line.
  const RollingBall slow = shot(1, 1.8, 0.0, 0.0, 1.0).path;
  EXPECT_FALSE(ip.threatens(slow));
  EXPECT_TRUE(ip.threatens(slow, 0.1)) << "with 0.1 m/s^2 less deceleration it reaches the line";
}

// Candidates lie on the path every sample_step, inside the arm's reach, in the ball's
// order; each faces the ball (mode block) with its face centre one radius in front.
TEST(InterceptPlanner, CandidatesAlongThePath) {
  const PlannerConfig cfg = blockConfig();
  const InterceptPlanner ip(cfg, reach());
  const Threat th = shot(1, 2.0, 0.2, 0.0, 2.0);
  const std::vector<Intercept> c = ip.candidates(th, ready(), 0.0);
  ASSERT_GT(c.size(), 10u);
  const double max_reach = 0.10 + 0.10 + 0.03 + cfg.intercept.ball_radius;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_LE(c[i].p_ball.norm(), max_reach + 1e-9);
    EXPECT_GE(c[i].p_ball.x(), 0.0);
    EXPECT_NEAR(th.path.direction().dot(Vec2(-std::sin(c[i].paddle.theta), std::cos(c[i].paddle.theta))), 0.0, 1e-9)
        << "the face is across the path";
    EXPECT_NEAR((c[i].paddle.p + unitVector(c[i].paddle.theta) * cfg.intercept.ball_radius - c[i].p_ball).norm(), 0.0, 1e-9);
    if (i > 0) {
      EXPECT_GT(c[i].t_ball, c[i - 1].t_ball);
      EXPECT_NEAR((c[i].p_ball - c[i - 1].p_ball).norm(), cfg.intercept.sample_step, 1e-6);
    }
    EXPECT_EQ(c[i].in_time, c[i].t_ready + cfg.intercept.time_margin <= c[i].t_ball);
  }
}

// A slow ball: every point is in time, and the earliest rule takes the first the ball reaches.
TEST(InterceptPlanner, SlowBallEarliestPoint) {
  InterceptPlanner ip(blockConfig(), reach());
  const Threat th = shot(1, 1.5, 0.3, 0.1, 1.5);
  const std::vector<Intercept> c = ip.candidates(th, ready(), 0.0);
  const Threat threats[] = {th};
  const std::optional<Intercept> x = ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  EXPECT_TRUE(x->in_time);
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(c.front().in_time);
  EXPECT_DOUBLE_EQ(x->t_ball, c.front().t_ball);
}

// A fast ball aimed at the far post: the points where it enters reach come too soon for
// the arm, so the plan is a later point, still in time; the soonest-arm rule picks the
// one with the shortest move among those in time.
TEST(InterceptPlanner, FastBallLaterPoint) {
  InterceptPlanner ip(blockConfig(), reach());
  const Threat th = shot(1, 1.0, 0.6, -0.16, 3.0);
  const std::vector<Intercept> c = ip.candidates(th, ready(), 0.0);
  ASSERT_FALSE(c.empty());
  EXPECT_FALSE(c.front().in_time) << "the first points are not reachable in time";
  const Threat threats[] = {th};
  const std::optional<Intercept> x = ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  EXPECT_TRUE(x->in_time);
  EXPECT_GT(x->t_ball, c.front().t_ball);
  for (const Intercept& y : c)
    if (y.t_ball < x->t_ball) {
      EXPECT_FALSE(y.in_time) << "an earlier point in time was skipped";
    }
  ip.reset();
  const std::optional<Intercept> s = ip.plan(threats, ready(), 0.0, InterceptRule::SoonestArm);
  ASSERT_TRUE(s);
  for (const Intercept& y : c)
    if (y.in_time) {
      EXPECT_GE(y.t_ready, s->t_ready - 1e-12);
    }
}

// Out of reach: a path that passes 0.5 m from the base has no candidate and no plan.
TEST(InterceptPlanner, OutOfReach) {
  InterceptPlanner ip(blockConfig(), reach());
  const Threat th{1, RollingBall{0.0, Vec2(2.0, 0.5), Vec2(-2.0, 0.0), 0.0}, Vec2(2.0, 0.5), {}};
  EXPECT_TRUE(ip.candidates(th, ready(), 0.0).empty());
  const Threat threats[] = {th};
  EXPECT_FALSE(ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall));
}

// Two balls: the one due first is met first when both can be saved that way; the plan's
// schedule meets the most balls, not simply the nearest.
TEST(InterceptPlanner, SchedulesTwoBalls) {
  InterceptPlanner ip(blockConfig(), reach());
  const Threat early = shot(1, 1.2, -0.3, -0.1, 2.0);
  const Threat late = shot(2, 2.0, 0.4, 0.1, 2.0, 0.4);
  const Threat threats[] = {late, early};
  const std::optional<Intercept> x = ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  EXPECT_EQ(x->ball_id, 1);
  // And the second is still reachable in time from where the first leaves the arm.
  bool second = false;
  for (const Intercept& y : ip.candidates(late, x->q_goal, x->t_ball + 0.02)) second = second || y.in_time;
  EXPECT_TRUE(second);
}

// Two balls the arm cannot both meet: by count it goes for the sooner; when the sooner is
// heading for a post (a 30 % chance of scoring) and the later for the middle, it goes for
// the later, the one worth more saves.
TEST(InterceptPlanner, SchedulesForTheMostSaves) {
  InterceptPlanner ip(blockConfig(), reach());
  Threat post = shot(1, 1.0, -0.5, -0.16, 2.0);
  Threat middle = shot(2, 1.0, 0.5, 0.12, 2.0, 0.05);
  {
    const Threat threats[] = {post, middle};
    const std::optional<Intercept> x = ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall);
    ASSERT_TRUE(x);
    ASSERT_EQ(ip.schedule().size(), 1u) << "the arm can meet both: the test needs it not to";
    EXPECT_EQ(x->ball_id, 1);
  }
  ip.reset();
  post.on_target = 0.3;
  middle.on_target = 0.95;
  const Threat threats[] = {post, middle};
  const std::optional<Intercept> x = ip.plan(threats, ready(), 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  EXPECT_EQ(x->ball_id, 2);
}

// The kalman planner weighs each ball by its own chance of scoring (goalMouthProbability
// from its filter): of two balls it cannot both meet, it goes for the later one heading in,
// not for the sooner one heading for the post (a chance of one half).
TEST(KalmanPlanner, GoesForTheBallLikelierToScore) {
  KalmanPlanner planner(blockConfig(), ArmConfig{}, reach());
  // Both seen from the first frame; the one heading in arrives 50 ms later.
  const Threat post = shot(1, 1.0, -0.5, -0.175, 1.5);
  const Threat middle = shot(2, 1.1, 0.5, 0.12, 1.5);
  constexpr double kDt = 1.0 / 60.0;
  Plan plan;
  for (int k = 0; k < 12; ++k) {
    const double t = k * kDt;
    std::vector<Detection> ds;
    for (const Threat* th : {&post, &middle}) {
      if (t < th->path.t0) continue;
      Detection d;
      d.color = BallColor::Green;
      d.p_W = Vec3(th->path.position(t).x(), th->path.position(t).y(), 0.021);
      d.cov_W = Mat3::Identity() * 1e-6;
      ds.push_back(d);
    }
    plan = planner.update(test::frame(t, ds), t + 0.04);
  }
  ASSERT_EQ(planner.threats().size(), 2u);
  const auto& th = planner.threats();
  const Threat& a = th[0].path.p0.y() < 0.0 ? th[0] : th[1];
  const Threat& b = th[0].path.p0.y() < 0.0 ? th[1] : th[0];
  EXPECT_NEAR(a.on_target, 0.5, 0.2);
  EXPECT_GT(b.on_target, 0.99);
  ASSERT_TRUE(plan.target);
  EXPECT_EQ(plan.target->ball_id, b.id) << "by count it would go for the sooner ball (InterceptPlanner.SchedulesForTheMostSaves)";
}

// The chance of a path crossing the mouth, against a Monte Carlo of the same Gaussian
// position and velocity (fixed seed, 20000 draws): within 0.015 for paths heading in, at a
// post and wide; a path moving away scores 0 and one known exactly 1 or 0.
TEST(GoalMouthProbability, MatchesMonteCarlo) {
  Eigen::Matrix4d L = Eigen::Matrix4d::Zero();  // Cholesky factor of the covariance
  L.diagonal() << 0.01, 0.008, 0.3, 0.25;
  L(2, 0) = 0.05;
  L(3, 1) = 0.04;
  const Eigen::Matrix4d P = L * L.transpose();
  constexpr double kHalf = 0.175;
  for (const double aim : {0.0, 0.17, 0.3}) {
    const Vec2 p(1.0, 0.2);
    const Vec2 v = (Vec2(0.0, aim) - p).normalized() * 2.5;
    Rng rng(31);
    int in = 0;
    constexpr int kDraws = 20000;
    for (int k = 0; k < kDraws; ++k) {
      Eigen::Vector4d n;
      for (int i = 0; i < 4; ++i) n(i) = rng.normal();
      const Eigen::Vector4d x = Eigen::Vector4d(p.x(), p.y(), v.x(), v.y()) + L * n;
      const double y = x(1) - x(0) * x(3) / x(2);
      in += std::abs(y) <= kHalf ? 1 : 0;
    }
    EXPECT_NEAR(goalMouthProbability(p, v, P, kHalf), static_cast<double>(in) / kDraws, 0.015) << "aim " << aim;
  }
  EXPECT_EQ(goalMouthProbability(Vec2(1.0, 0.0), Vec2(1.0, 0.0), P, kHalf), 0.0);
  EXPECT_EQ(goalMouthProbability(Vec2(1.0, 0.0), Vec2(-1.0, 0.0), Eigen::Matrix4d::Zero(), kHalf), 1.0);
  EXPECT_EQ(goalMouthProbability(Vec2(1.0, 0.0), Vec2(-1.0, 0.3), Eigen::Matrix4d::Zero(), kHalf), 0.0);
}

// Replanning with a path a little different (a new estimate) holds the point the arm is
// going to rather than jumping to the new earliest one.
TEST(InterceptPlanner, HoldsItsPoint) {
  InterceptPlanner ip(blockConfig(), reach());
  const Threat a = shot(1, 1.5, 0.2, 0.02, 1.5);
  const Threat first[] = {a};
  const std::optional<Intercept> x = ip.plan(first, ready(), 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  // A later estimate, 5 mm to the side: the sample grid shifts; the new earliest point is
  // a few samples sooner than the old one.
  Threat b = a;
  b.path.p0 += Vec2(0.0, 0.005);
  b.path.t0 = 0.1;
  b.path.p0 = a.path.position(0.1) + Vec2(0.0, 0.005) + a.path.direction() * 0.02;
  b.path.v0 = a.path.velocity(0.1);
  const Threat second[] = {b};
  const std::optional<Intercept> y = ip.plan(second, x->q_goal, 0.1, InterceptRule::EarliestBall);
  ASSERT_TRUE(y);
  EXPECT_LT((y->p_ball - x->p_ball).norm(), 0.03);
}

// Aiming: with no limit the reflection sends the ball where asked; mode block and a zero
// limit face the ball; the limit caps the turn.
TEST(Rebound, AimFacing) {
  const Vec2 v_in(-2.0, 0.5);
  const Vec2 want = Vec2(1.0, 1.0).normalized();
  const double e = 0.6;
  const double theta = aimFacing(v_in, want, e, degToRad(80.0));
  const Vec2 n = unitVector(theta);
  const Vec2 v_out = v_in - (1.0 + e) * v_in.dot(n) * n;
  const Vec2 v_rolled = (5.0 * v_out + 2.0 * v_in) / 7.0;
  EXPECT_GT(v_rolled.normalized().dot(want), std::cos(degToRad(0.5)));
  const double facing = std::atan2(-v_in.y(), -v_in.x());
  EXPECT_DOUBLE_EQ(aimFacing(v_in, Vec2(0.0, 0.0), e, degToRad(30.0)), facing);
  EXPECT_DOUBLE_EQ(aimFacing(v_in, want, e, 0.0), facing);
  const double capped = aimFacing(v_in, Vec2(0.0, -1.0), e, degToRad(10.0));
  EXPECT_LE(std::abs(wrapAngle(capped - facing)), degToRad(10.0) + 1e-9);
}

// Rebound directions: thrower points back to the origin, away from the goal's centre, point at the point.
TEST(Rebound, Directions) {
  ReboundConfig c;
  const Vec2 p(0.2, -0.1);
  c.mode = ReboundMode::Thrower;
  EXPECT_NEAR(reboundDirection(c, p, Vec2(2.0, 0.5)).dot((Vec2(2.0, 0.5) - p).normalized()), 1.0, 1e-12);
  c.mode = ReboundMode::Away;
  EXPECT_NEAR(reboundDirection(c, p, Vec2(2.0, 0.5)).dot(p.normalized()), 1.0, 1e-12);
  c.mode = ReboundMode::Point;
  c.x = 1.0;
  c.y = 1.0;
  EXPECT_NEAR(reboundDirection(c, p, Vec2(2.0, 0.5)).dot((Vec2(1.0, 1.0) - p).normalized()), 1.0, 1e-12);
  c.mode = ReboundMode::Block;
  EXPECT_EQ(reboundDirection(c, p, Vec2(2.0, 0.5)).norm(), 0.0);
}

/// Feeds the planner the threat's exact detections at 60 fps, frames k0 to k1 - 1, each
/// arriving 40 ms after its exposure; the last plan.
Plan feed(KalmanPlanner& planner, const Threat& th, int k0, int k1) {
  constexpr double kDt = 1.0 / 60.0;
  Plan plan;
  for (int k = k0; k < k1; ++k) {
    const double t = k * kDt;
    Detection d;
    d.color = BallColor::Green;
    d.p_W = Vec3(th.path.position(t).x(), th.path.position(t).y(), 0.021);
    d.cov_W = Mat3::Identity() * 1e-6;
    plan = planner.update(test::frame(t, {d}), t + 0.04);
  }
  return plan;
}

// The kalman planner, fed a ball's detections, sends the paddle across its path in time;
// with nothing threatening it sends the ready pose.
TEST(KalmanPlanner, PlansAnInterceptThenReady) {
  PlannerConfig cfg;
  KalmanPlanner planner(cfg, ArmConfig{}, reach());
  const Threat th = shot(1, 2.0, 0.2, 0.05, 2.5);
  constexpr double kDt = 1.0 / 60.0;
  Plan plan = feed(planner, th, 0, 20);
  ASSERT_TRUE(plan.target);
  EXPECT_NE(plan.target->ball_id, 0);
  // The paddle's face line passes within a centimetre of the ball's path.
  const Vec2 face = plan.target->paddle.p + unitVector(plan.target->paddle.theta) * cfg.intercept.ball_radius;
  const Line2 path{th.path.p0, th.path.direction()};
  EXPECT_LT(path.distance(face), 0.01);
  ASSERT_EQ(planner.threats().size(), 1u);
  // A frame later nothing is seen and much later the ball is forgotten: ready pose.
  for (int k = 20; k < 200; ++k) plan = planner.update(test::frame(k * kDt, {}), k * kDt + 0.04);
  ASSERT_TRUE(plan.target);
  EXPECT_EQ(plan.target->ball_id, 0);
  EXPECT_DOUBLE_EQ(plan.target->paddle.p.x(), ArmConfig{}.ready.x);
}

// A ball at rest on the felt in front of the goal, seen for 5 s with 2 mm of noise, is
// never taken for a threat: its noisy speed is no path to the goal.
TEST(KalmanPlanner, BallAtRestIsNoThreat) {
  KalmanPlanner planner(PlannerConfig{}, ArmConfig{}, reach());
  Rng rng(12);
  constexpr double kDt = 1.0 / 60.0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * kDt;
    Detection d;
    d.color = BallColor::Orange;
    d.p_W = Vec3(0.6 + rng.normal(0.0, 0.002), 0.05 + rng.normal(0.0, 0.002), 0.021);
    d.cov_W = Mat3::Identity() * 4e-6;
    const Plan plan = planner.update(test::frame(t, {d}), t + 0.04);
    ASSERT_TRUE(planner.threats().empty()) << "frame " << k;
    ASSERT_TRUE(plan.target);
    EXPECT_EQ(plan.target->ball_id, 0) << "frame " << k;
  }
}

// A ball lying 0.6 m in front of the goal, seen by a camera as noisy as a D435 at 2 m
// (15 mm, the detections' covariance honest): a filter started from two such detections
// has a speed of a metre a second, often towards the goal, and is confirmed at once.
// Told from rest (filter.moving_chi2), it is a threat in at most one frame in two hundred
// over 200 such balls of half a second each; counted as moving, in far more.
TEST(KalmanPlanner, NoisyBallAtRestIsNoThreat) {
  constexpr double kDt = 1.0 / 60.0;
  constexpr double kSigma = 0.015;
  const auto threatFrames = [&](double moving_chi2) {
    PlannerConfig cfg;
    cfg.filter.moving_chi2 = moving_chi2;
    int frames = 0;
    for (int run = 0; run < 200; ++run) {
      KalmanPlanner planner(cfg, ArmConfig{}, reach());
      Rng rng(static_cast<std::uint64_t>(run) + 700);
      for (int k = 0; k < 30; ++k) {
        const double t = k * kDt;
        Detection d;
        d.color = BallColor::Orange;
        d.p_W = Vec3(0.6 + rng.normal(0.0, kSigma), 0.05 + rng.normal(0.0, kSigma), 0.021);
        d.cov_W = Mat3::Identity() * kSigma * kSigma;
        const Plan plan = planner.update(test::frame(t, {d}), t + 0.04);
        if (!planner.threats().empty() || (plan.target && plan.target->ball_id != 0)) ++frames;
      }
    }
    return frames;
  };
  const int told = threatFrames(PlannerConfig{}.filter.moving_chi2);
  const int always = threatFrames(0.0);
  EXPECT_LE(told, 30) << "of 6000 frames";
  EXPECT_GT(always, 100) << "of 6000 frames: without the test the noise is no threat either, so this tests nothing";
}

// A ball first seen 0.2 s after its release (under the hand, out of view) is still met:
// the track starts from its first two sightings and the paddle crosses its path in time.
TEST(KalmanPlanner, LateFirstSightingIsStillMet) {
  KalmanPlanner planner(PlannerConfig{}, ArmConfig{}, reach());
  const Threat th = shot(1, 2.0, 0.1, 0.03, 3.0);
  const Plan plan = feed(planner, th, 12, 24);
  ASSERT_TRUE(plan.target);
  EXPECT_EQ(plan.target->ball_id, 1);
  const Vec2 face = plan.target->paddle.p + unitVector(plan.target->paddle.theta) * PlannerConfig{}.intercept.ball_radius;
  EXPECT_LT((Line2{th.path.p0, th.path.direction()}).distance(face), 0.01);
}

// Two balls the arm can meet one after the other: the schedule lists both, the sooner
// first, and the planner's tracks carry their ranks (the world state shows the order).
TEST(InterceptPlanner, ScheduleListsTheBallsInOrder) {
  InterceptPlanner ip(blockConfig(), reach());
  const std::vector<Threat> threats{shot(1, 2.0, 0.4, 0.08, 1.5), shot(2, 1.2, -0.3, -0.08, 1.5)};
  const std::optional<Intercept> x = ip.plan(threats, JointAngles{}, 0.0, InterceptRule::EarliestBall);
  ASSERT_TRUE(x);
  ASSERT_EQ(ip.schedule().size(), 2u);
  EXPECT_EQ(ip.schedule()[0].ball_id, x->ball_id);
  EXPECT_EQ(ip.schedule()[0].ball_id, 2) << "the nearer ball is met first";
  EXPECT_LT(ip.schedule()[0].t_ball, ip.schedule()[1].t_ball);
  ip.plan({}, JointAngles{}, 0.1, InterceptRule::EarliestBall);
  EXPECT_TRUE(ip.schedule().empty());
}

// The oracle plans at the release from the truth alone, before any frame.
TEST(OraclePlanner, PlansFromTheTruth) {
  OraclePlanner oracle(blockConfig(), ArmConfig{}, reach());
  const Threat th = shot(1, 1.0, 0.6, -0.16, 3.0);
  const Plan plan = oracle.onTruth(BallTruth{1, BallColor::Blue, th.path}, 0.0);
  ASSERT_TRUE(plan.target);
  EXPECT_EQ(plan.target->ball_id, 1);
  // Past the contact, with no other ball, back to the ready pose.
  const Plan later = oracle.update(DetectionFrame{}, plan.target->t_arrival + 0.1);
  ASSERT_TRUE(later.target);
  EXPECT_EQ(later.target->ball_id, 0);
}

} // namespace
} // namespace gk

namespace gk {
namespace {

// An uncertain arrival time widens the margin: a ball whose along-track position is known
// only to more than the largest slack (at under 2 m/s, two sigma of time exceed it) is in
// time nowhere, where a well-known one was; with margin_sigmas 0 the fixed time_margin
// decides as before.
TEST(InterceptPlanner, MarginGrowsWithTheBallsUncertainty) {
  PlannerConfig cfg = blockConfig();
  cfg.intercept.margin_sigmas = 2.0;
  const InterceptPlanner ip(cfg, reach());
  const Threat known = shot(1, 1.5, 0.1, 0.0, 2.0);
  const std::vector<Intercept> a = ip.candidates(known, ready(), 0.0);
  double max_slack = 0.0;
  int in_time = 0;
  for (const Intercept& x : a)
    if (x.in_time) {
      max_slack = std::max(max_slack, x.slack());
      ++in_time;
    }
  ASSERT_GT(in_time, 0);
  Threat vague = known;
  vague.along.ss = (max_slack + 0.01) * (max_slack + 0.01);
  const std::vector<Intercept> b = ip.candidates(vague, ready(), 0.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_FALSE(b[k].in_time) << k;
  cfg.intercept.margin_sigmas = 0.0;
  const InterceptPlanner fixed(cfg, reach());
  const std::vector<Intercept> c = fixed.candidates(vague, ready(), 0.0);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(c[k].in_time, a[k].in_time) << k;
}

// A reach model retimed for slower servos makes intercepts later: the planner's times are
// the learnt servos', and their uncertainty widens the margin.
TEST(InterceptPlanner, RetimedReachIsSlower) {
  const PlannerConfig cfg = blockConfig();
  InterceptPlanner ip(cfg, reach());
  const Threat th = shot(1, 1.5, 0.1, 0.0, 2.0);
  const std::vector<Intercept> a = ip.candidates(th, ready(), 0.0);
  std::array<ServoPlantError, 3> slow{};
  for (ServoPlantError& e : slow) e.speed_scale = 0.8;
  ip.setReach(std::make_shared<const ReachModel>(reach()->retimed(slow)), 0.0);
  const std::vector<Intercept> b = ip.candidates(th, ready(), 0.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_GE(b[k].t_ready, a[k].t_ready) << k;
  EXPECT_GT(b.back().t_ready - a.back().t_ready, 0.01);
}

} // namespace
} // namespace gk
