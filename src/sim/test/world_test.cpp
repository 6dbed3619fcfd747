#include "gk/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gk {
namespace {

double runUntilSettled(World& w, double dt, double t_max) {
  double t = 0.0;
  while (t < t_max && !w.allSettled()) {
    w.step(dt);
    t += dt;
  }
  return t;
}

}  // namespace

// A ball at v0 with rolling deceleration a stops after v0^2 / 2a metres and v0 / a seconds.
TEST(World, BallStopsWhereDecelerationSays) {
  SimConfig sim;
  World w(sim, ArmConfig{}, false);
  const double v0 = 1.2, a = 0.35;
  w.addBall(BallColor::Orange, {3.0, 0.5}, {-v0, 0.0}, a);
  const double t = runUntilSettled(w, 0.001, 10.0);
  ASSERT_EQ(w.balls()[0].fate, BallFate::Stopped);
  EXPECT_NEAR(w.balls()[0].p.x(), 3.0 - v0 * v0 / (2.0 * a), 0.002);  // one step of travel
  EXPECT_NEAR(w.balls()[0].p.y(), 0.5, 1e-6);
  EXPECT_NEAR(t, v0 / a, 0.002);
}

// A ball rolled through the goal mouth with nobody there is a goal; one rolled beside it is wide.
TEST(World, GoalAndWide) {
  World w(SimConfig{}, ArmConfig{}, false);
  w.addBall(BallColor::Orange, {1.0, 0.0}, {-2.0, 0.1}, 0.3);
  w.addBall(BallColor::Green, {1.0, 0.5}, {-2.0, 0.0}, 0.3);
  runUntilSettled(w, 0.001, 5.0);
  EXPECT_EQ(w.balls()[0].fate, BallFate::Goal);
  EXPECT_EQ(w.balls()[1].fate, BallFate::Wide);
}

// At 5 m/s a ball does not tunnel through the 12 mm paddle, even with a 20 ms step in which it
// moves 10 cm, farther than paddle and ball together (55 mm): continuous collision catches it.
TEST(World, NoTunnellingAt5mps) {
  for (double dt : {0.001, 0.005, 0.02}) {
    World w(SimConfig{}, ArmConfig{}, true);
    // Arm stretched along +x: the paddle face is 0.23 m out, facing +x.
    w.placeArm({0.0, 0.0, 0.0});
    w.addBall(BallColor::Orange, {1.0, 0.02}, {-5.0, 0.0}, 0.3);
    runUntilSettled(w, dt, 3.0);
    const BallState& b = w.balls()[0];
    EXPECT_NE(b.fate, BallFate::Goal) << "dt " << dt;
    EXPECT_GT(b.arm_contacts, 0) << "dt " << dt;
    EXPECT_GT(b.p.x(), 0.2) << "dt " << dt;
  }
}

// The control case: without continuous collision the same 20 ms step lets the ball pass through.
TEST(World, TunnelsWithoutContinuousCollision) {
  SimConfig sim;
  sim.continuous_collision = false;
  World w(sim, ArmConfig{}, true);
  w.placeArm({0.0, 0.0, 0.0});
  w.addBall(BallColor::Orange, {1.0, 0.02}, {-5.0, 0.0}, 0.3);
  runUntilSettled(w, 0.02, 3.0);
  EXPECT_EQ(w.balls()[0].fate, BallFate::Goal);
}

// A ball meeting the still paddle head-on bounces back at the configured restitution times its speed.
TEST(World, PaddleRestitution) {
  SimConfig sim;
  sim.ball.sliding_decel = 0.0;  // isolate the contact from the felt's friction afterwards
  World w(sim, ArmConfig{}, true);
  w.placeArm({0.0, 0.0, 0.0});
  w.addBall(BallColor::Orange, {0.6, 0.0}, {-2.0, 0.0}, 0.0);
  for (int i = 0; i < 400; ++i) w.step(0.001);
  const BallState& b = w.balls()[0];
  ASSERT_GT(b.arm_contacts, 0);
  EXPECT_NEAR(b.v.x(), 2.0 * sim.ball.restitution_arm, 0.02);
  EXPECT_NEAR(b.v.y(), 0.0, 0.01);
}

// A rolling ball blocked head-on keeps its forward spin: felt friction then leaves it rolling
// at (5 v_after + 2 v_before) / 7 = v (2 - 5 e) / 7, backwards for e = 0.6, forwards again for e = 0.2.
TEST(World, SpinAfterBlock) {
  for (double e : {0.6, 0.2}) {
    SimConfig sim;
    sim.ball.restitution_arm = e;
    World w(sim, ArmConfig{}, true);
    w.placeArm({0.0, 0.0, 0.0});
    const double v0 = 2.0;
    w.addBall(BallColor::Orange, {0.6, 0.0}, {-v0, 0.0}, 0.0);
    const BallState& b = w.balls()[0];
    int steps = 0;
    while (b.arm_contacts == 0 && steps++ < 1000) w.step(0.001);
    ASSERT_GT(b.arm_contacts, 0);
    w.step(0.001);
    ASSERT_GT((b.v - b.v_spin).norm(), 0.5) << "sliding just after the contact";
    while ((b.v - b.v_spin).norm() > 0.0 && steps++ < 2000) w.step(0.001);
    EXPECT_NEAR(b.v.x(), -v0 * (2.0 - 5.0 * e) / 7.0, 0.02) << "e " << e;
    EXPECT_NEAR((b.v - b.v_spin).norm(), 0.0, 1e-9) << "rolling again, e " << e;
  }
}

// Two equal balls in a head-on collision exchange momentum; total momentum is conserved.
TEST(World, BallBallMomentum) {
  SimConfig sim;
  sim.ball.sliding_decel = 0.0;  // isolate the contact from the felt's friction afterwards
  World w(sim, ArmConfig{}, false);
  w.addBall(BallColor::Orange, {1.0, 0.0}, {1.0, 0.0}, 0.0);
  w.addBall(BallColor::Green, {1.5, 0.0}, {-1.0, 0.0}, 0.0);
  for (int i = 0; i < 500; ++i) w.step(0.001);
  const double p_total = w.balls()[0].v.x() + w.balls()[1].v.x();
  EXPECT_NEAR(p_total, 0.0, 1e-3);
  EXPECT_NEAR(w.balls()[0].v.x(), -sim.ball.restitution_ball, 0.02);
  EXPECT_NEAR(w.balls()[1].v.x(), sim.ball.restitution_ball, 0.02);
}

// A swinging paddle pushes a resting ball away: the kinematic arm carries its velocity into contacts.
TEST(World, MovingPaddleHitsBall) {
  World w(SimConfig{}, ArmConfig{}, true);
  w.placeArm({0.0, 0.0, 0.0});
  // A resting ball just to the left of the paddle; the arm swings left (positive shoulder angle).
  w.addBall(BallColor::Blue, {0.215, 0.07}, {0.0, 0.0}, 0.3);
  double q = 0.0;
  for (int i = 0; i < 100; ++i) {
    q += 0.004;  // 4 rad/s
    w.moveArm({q, 0.0, 0.0});
    w.step(0.001);
  }
  EXPECT_GT(w.balls()[0].arm_contacts, 0);
  EXPECT_GT(w.balls()[0].v.y(), 0.3);
}

// The arm's parts are reported as boxes where the kinematics puts them.
TEST(World, ArmBoxesFollowKinematics) {
  World w(SimConfig{}, ArmConfig{}, true);
  w.placeArm({kPi / 2.0, 0.0, 0.0});
  const auto boxes = w.armBoxes();
  ASSERT_EQ(boxes.size(), 4u);  // upper link, forearm, paddle, base
  EXPECT_NEAR(boxes[0].center.x(), 0.0, 1e-12);
  EXPECT_NEAR(boxes[0].center.y(), 0.05, 1e-12);
  EXPECT_NEAR(boxes[1].center.y(), 0.15, 1e-12);
  World none(SimConfig{}, ArmConfig{}, false);
  EXPECT_TRUE(none.armBoxes().empty());
}

// A ball thrown with half the spin its speed needs (slip 0.5) first slides, losing speed at
// sliding_decel, until spin and speed agree at (1 - 2 slip / 7) v0 after slip v0 / (7/2 a);
// from then on it rolls, losing only rolling_decel.
TEST(World, SlidReleaseDeceleratesFasterThenRolls) {
  SimConfig sim;
  World w(sim, ArmConfig{}, false);
  const double v0 = 3.0, slip = 0.5, a_roll = 0.3, a_slide = sim.ball.sliding_decel;
  w.addBall(BallColor::Orange, {3.0, 0.0}, {-v0, 0.0}, a_roll, Vec2(-(1.0 - slip) * v0, 0.0), 0.0);
  const BallState& b = w.balls()[0];
  for (int i = 0; i < 50; ++i) w.step(0.001);
  EXPECT_NEAR(b.v.norm(), v0 - a_slide * 0.05, 1e-3) << "sliding";
  EXPECT_GT((b.v - b.v_spin).norm(), 0.5);
  const double t_slide = slip * v0 / (3.5 * a_slide);
  const double v_roll = v0 * (1.0 - 2.0 * slip / 7.0);
  for (int i = 50; i < 300; ++i) w.step(0.001);
  EXPECT_LT((b.v - b.v_spin).norm(), 1e-6) << "rolling again (v passes through Box2D's floats)";
  EXPECT_NEAR(b.v.norm(), v_roll - a_roll * (0.3 - t_slide), 2e-3);
}

// On a felt tilted 1 degree across the path a rolling ball (no resistance) drifts downhill
// by (5/7) g sin(tilt) t^2 / 2 while it keeps its speed along the path.
TEST(World, SlopeCurvesPathByPredictedAmount) {
  World w(SimConfig{}, ArmConfig{}, false);
  FeltState felt;
  const double g_s = 9.81 * std::sin(degToRad(1.0));
  felt.g_slope = {0.0, g_s};
  w.setFelt(felt);
  w.addBall(BallColor::Orange, {3.0, 0.0}, {-2.0, 0.0}, 0.0);
  for (int i = 0; i < 1000; ++i) w.step(0.001);
  const BallState& b = w.balls()[0];
  EXPECT_NEAR(b.p.y(), 0.5 * (5.0 / 7.0) * g_s * 1.0, 2e-4);  // 61 mm
  EXPECT_NEAR(b.p.x(), 1.0, 1e-3);
  EXPECT_NEAR(b.v.y(), (5.0 / 7.0) * g_s, 1e-6);
  EXPECT_LT((b.v - b.v_spin).norm(), 1e-6);
}

// A ball at rest stays at rest on a gentle slope: 5/7 g sin(1 deg) = 0.12 m/s^2 is less than
// its rolling resistance.
TEST(World, RestingBallStaysOnGentleSlope) {
  World w(SimConfig{}, ArmConfig{}, false);
  FeltState felt;
  felt.g_slope = {9.81 * std::sin(degToRad(1.0)), 0.0};
  w.setFelt(felt);
  w.addBall(BallColor::Green, {1.0, 0.3}, {0.0, 0.0}, 0.25);
  for (int i = 0; i < 2000; ++i) w.step(0.001);
  EXPECT_EQ(w.balls()[0].p, Vec2(1.0, 0.3));
  EXPECT_EQ(w.balls()[0].fate, BallFate::Stopped);
}

// Crossing the seam changes the ball's sideways velocity by the kick, once, and it keeps rolling.
TEST(World, SeamKicksSideways) {
  World w(SimConfig{}, ArmConfig{}, false);
  FeltState felt;
  felt.seam = true;
  felt.seam_x = 1.5;
  felt.seam_kick = 0.05;
  w.setFelt(felt);
  w.addBall(BallColor::Orange, {2.0, 0.0}, {-2.0, 0.0}, 0.0);
  const BallState& b = w.balls()[0];
  for (int i = 0; i < 200; ++i) w.step(0.001);  // at x = 1.6
  EXPECT_EQ(b.v.y(), 0.0);
  for (int i = 0; i < 200; ++i) w.step(0.001);  // at x = 1.2
  EXPECT_NEAR(b.v.y(), 0.05, 1e-6);
  EXPECT_NEAR(b.v.x(), -2.0, 1e-6);
  EXPECT_LT((b.v - b.v_spin).norm(), 1e-6);
  EXPECT_NEAR(b.p.y(), 0.05 * 0.15, 1e-3);  // crossed 0.25 s after release
}

// The thrower's hand is two boxes over and behind the ball that follow it until hand_time, then go.
TEST(World, HandFollowsBallUntilItLetsGo) {
  World w(SimConfig{}, ArmConfig{}, true);
  w.placeArm({0.0, 0.0, 0.0});
  w.addBall(BallColor::Orange, {2.0, 0.0}, {-2.0, 0.0}, 0.0, Vec2(-2.0, 0.0), 0.1);
  ASSERT_EQ(w.handBoxes().size(), 2u);
  for (int i = 0; i < 50; ++i) w.step(0.001);
  const auto hands = w.handBoxes();
  ASSERT_EQ(hands.size(), 2u);
  EXPECT_NEAR(hands[0].center.x(), w.balls()[0].p.x() + 0.01, 1e-9);  // the palm, just behind the centre
  EXPECT_GT(hands[1].center.x(), hands[0].center.x());                // the forearm, behind it
  EXPECT_EQ(w.sceneBoxes().size(), w.armBoxes().size() + 2);
  for (int i = 50; i < 101; ++i) w.step(0.001);
  EXPECT_TRUE(w.handBoxes().empty());
  EXPECT_EQ(w.sceneBoxes().size(), w.armBoxes().size());
}

// A ball lying on the felt does not move until a rolling ball hits it; then it rolls on.
TEST(World, LyingBallStillUntilHit) {
  World w(SimConfig{}, ArmConfig{}, false);
  w.addBall(BallColor::Green, {1.0, 0.0}, {0.0, 0.0}, 0.3);
  w.addBall(BallColor::Orange, {2.0, 0.0}, {-2.0, 0.0}, 0.3);
  const BallState& lying = w.balls()[0];
  const BallState& thrown = w.balls()[1];
  int steps = 0;
  while (thrown.p.x() - lying.p.x() > 0.05 && steps++ < 2000) {
    w.step(0.001);
    ASSERT_EQ(lying.p, Vec2(1.0, 0.0)) << "step " << steps;
  }
  for (int i = 0; i < 100; ++i) w.step(0.001);
  EXPECT_LT(lying.p.x(), 0.95);
  EXPECT_LT(lying.v.x(), -1.0);
}

// On a slope a rolling ball still meets its rolling resistance: rolling straight uphill it
// slows at rolling_decel + 5/7 g sin(tilt); a slid release on the slope ends rolling too.
TEST(World, SlopeKeepsRollingResistance) {
  World w(SimConfig{}, ArmConfig{}, false);
  FeltState felt;
  const double g_s = 9.81 * std::sin(degToRad(1.0));
  felt.g_slope = {g_s, 0.0};  // downhill towards +x: the balls roll uphill
  w.setFelt(felt);
  w.addBall(BallColor::Orange, {3.0, 0.3}, {-2.0, 0.0}, 0.3);
  w.addBall(BallColor::Green, {3.0, -0.3}, {-2.0, 0.0}, 0.3, Vec2(-1.0, 0.0), 0.0);
  for (int i = 0; i < 1000; ++i) w.step(0.001);
  EXPECT_NEAR(w.balls()[0].v.x(), -(2.0 - (0.3 + 5.0 / 7.0 * g_s) * 1.0), 1e-3);
  EXPECT_LT((w.balls()[1].v - w.balls()[1].v_spin).norm(), 1e-4) << "the slid ball rolls again";
  const double v1 = w.balls()[1].v.x();
  for (int i = 0; i < 100; ++i) w.step(0.001);
  EXPECT_NEAR(w.balls()[1].v.x() - v1, (0.3 + 5.0 / 7.0 * g_s) * 0.1, 1e-4);
}

} // namespace gk
