#include "gk/planner/seed_planner.hpp"

#include <gtest/gtest.h>

#include "frames.hpp"

namespace gk {
namespace {

using test::frame;

}  // namespace

// A ball rolling at the goal is intercepted where its line crosses the outer circle, the paddle facing it.
TEST(SeedPlanner, TargetsOuterCircleCrossing) {
  SeedPlanner planner(PlannerConfig{});
  const Vec2 start(1.5, 0.3);
  const Vec2 aim(0.0, 0.05);
  const Vec2 v = (aim - start).normalized() * 2.0;
  const double dt = 1.0 / 60.0;
  Plan plan;
  for (int k = 0; k < 6; ++k) {
    const Vec2 p = start + v * (k * dt);
    plan = planner.update(frame(k * dt, {{BallColor::Orange, Vec3(p.x(), p.y(), 0.021), 1.0}}), k * dt);
  }
  ASSERT_TRUE(plan.target);
  const Vec2 hit = plan.target->paddle.p;
  EXPECT_NEAR(hit.norm(), 0.175, 1e-9);
  // On the ball's line: the cross product with the direction vanishes.
  const Vec2 d = v.normalized();
  EXPECT_NEAR(d.x() * (hit - start).y() - d.y() * (hit - start).x(), 0.0, 1e-9);
  EXPECT_NEAR(wrapAngle(plan.target->paddle.theta - std::atan2(-d.y(), -d.x())), 0.0, 1e-9);
  // The arrival time is when the ball gets there at its measured speed.
  const double t_last = 5 * dt;
  const Vec2 p_last = start + v * t_last;
  EXPECT_NEAR(plan.target->t_arrival, t_last + (hit - p_last).norm() / 2.0, 1e-9);
}

// With two balls the one reaching the inner circle first is the target, even if the other is nearer the outer circle now.
TEST(SeedPlanner, TargetsFirstToInnerRadius) {
  SeedPlanner planner(PlannerConfig{});
  const double dt = 1.0 / 60.0;
  Plan plan;
  // Green: 0.6 m out, 1 m/s, straight in.  Orange: 1.2 m out, 3 m/s, straight in: reaches 0.1 m first.
  for (int k = 0; k < 6; ++k) {
    const double t = k * dt;
    plan = planner.update(frame(t, {{BallColor::Green, Vec3(0.6 - 1.0 * t, 0.0, 0.021), 1.0},
                                    {BallColor::Orange, Vec3(1.2 - 3.0 * t, 0.05, 0.021), 1.0}}),
                          t);
  }
  ASSERT_TRUE(plan.target);
  const TrackedBall* orange = nullptr;
  for (const auto& b : planner.tracker().balls())
    if (b.color == BallColor::Orange) orange = &b;
  ASSERT_TRUE(orange);
  EXPECT_EQ(plan.target->ball_id, orange->id);
  EXPECT_NEAR(plan.target->paddle.p.y(), 0.05, 1e-9);
}

// A ball seen once (odds below odds_confirm) or rolling away gives no target.
TEST(SeedPlanner, NoTargetWithoutThreat) {
  SeedPlanner planner(PlannerConfig{});
  Plan plan = planner.update(frame(0.0, {{BallColor::Blue, Vec3(1.0, 0.0, 0.021), 1.0}}), 0.0);
  EXPECT_FALSE(plan.target);
  for (int k = 1; k < 6; ++k) {
    const double t = k / 60.0;
    plan = planner.update(frame(t, {{BallColor::Blue, Vec3(1.0 + 2.0 * t, 0.0, 0.021), 1.0}}), t);
  }
  EXPECT_FALSE(plan.target);
}

// The "none" planner tracks balls but never sends a target: the baseline of a keeper that never moves.
TEST(NonePlanner, NeverTargets) {
  PlannerConfig cfg;
  cfg.kind = PlannerKind::None;
  auto planner = makePlanner(cfg, ArmConfig{});
  Plan plan;
  for (int k = 0; k < 10; ++k) {
    const double t = k / 60.0;
    plan = planner->update(frame(t, {{BallColor::Blue, Vec3(1.0 - 2.0 * t, 0.0, 0.021), 1.0}}), t);
  }
  EXPECT_FALSE(plan.target);
  EXPECT_EQ(planner->tracks().size(), 1u);
}

// makePlanner builds the configured kind and rejects an inner radius outside the outer one.
TEST(SeedPlanner, Factory) {
  PlannerConfig cfg;
  cfg.kind = PlannerKind::Seed;
  EXPECT_NE(makePlanner(cfg, ArmConfig{}), nullptr);
  cfg.inner_radius = 0.3;
  EXPECT_THROW(makePlanner(cfg, ArmConfig{}), std::invalid_argument);
}

} // namespace gk
