#include "gk/arm/reach.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "gk/arm/servo.hpp"
#include "gk/common/rng.hpp"

namespace gk {
namespace {

constexpr double kTolerance = degToRad(1.5);

// Seconds until a servo started at rest at `from` stays within kTolerance of `to`,
// stepped at 0.1 ms: an independent timing of the same motion model.
double timeByHand(const JointConfig& j, double from, double to) {
  ServoMotion m(servoModelData(j.model), j);
  m.reset(from);
  m.command(0.0, to);
  double t = 0.0;
  double last_out = 0.0;
  while (t < 3.0) {
    m.step(t, 1e-4);
    t += 1e-4;
    if (std::abs(m.position() - to) > kTolerance) last_out = t;
  }
  return last_out;
}

// The table reproduces the servo model's own move times, mid-range travels included.
TEST(ReachModel, JointTimesMatchTheServoModel) {
  const ArmConfig arm;
  const ReachModel model(arm, kTolerance);
  const JointConfig* joints[] = {&arm.shoulder, &arm.elbow, &arm.wrist};
  Rng rng(7);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 5; ++k) {
      const double dq = rng.uniform(0.05, 2.0);
      const double from = rng.uniform(degToRad(joints[j]->min_deg), degToRad(joints[j]->max_deg) - dq);
      const double expected = timeByHand(*joints[j], from, from + dq);
      EXPECT_NEAR(model.jointTime(j, dq), expected, 0.004) << "joint " << j << " travel " << dq << " rad";
      EXPECT_NEAR(model.jointTime(j, -dq), expected, 0.004) << "the sign of the travel does not matter";
    }
  }
}

// Longer travels never take less time; no travel takes only the command delay.
TEST(ReachModel, TimesGrowWithTravel) {
  const ArmConfig arm;
  const ReachModel model(arm, kTolerance);
  for (int j = 0; j < 3; ++j) {
    EXPECT_LE(model.jointTime(j, 0.0), arm.shoulder.command_delay + 1e-3);
    double last = 0.0;
    for (double dq = 0.0; dq < 3.0; dq += 0.01) {
      const double t = model.jointTime(j, dq);
      EXPECT_GE(t, last) << "joint " << j << " at " << dq << " rad";
      last = t;
    }
  }
  // 90 degrees of MX-28 shoulder: it cannot beat its no-load speed (5.76 rad/s) over the travel.
  EXPECT_GT(model.jointTime(0, kPi / 2.0), (kPi / 2.0) / (55.0 * 2.0 * kPi / 60.0));
}

// reach() answers as the controller would: same goals and Way, refusals where it refuses.
TEST(ReachModel, AgreesWithTheController) {
  const ArmConfig arm;
  const ReachModel model(arm, kTolerance);
  Rng rng(11);
  const JointAngles from{0.3, -1.2, 0.9};
  int reachable = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose2 target{Vec2(rng.uniform(-0.05, 0.3), rng.uniform(-0.3, 0.3)), rng.uniform(-kPi, kPi)};
    const TargetSolution s = solvePaddleTarget(arm, from, target);
    const std::optional<Reach> r = model.reach(from, target);
    ASSERT_EQ(r.has_value(), s.code == ArmStatusCode::Moving);
    if (!r) continue;
    ++reachable;
    EXPECT_EQ(r->way, s.way);
    EXPECT_DOUBLE_EQ(r->q_goal.elbow, s.q.elbow);
    EXPECT_DOUBLE_EQ(r->time, model.moveTime(from, s.q));
  }
  EXPECT_GT(reachable, 30);
}

// Bad settings are refused with the value.
TEST(ReachModel, RejectsBadTolerance) {
  EXPECT_THROW(ReachModel(ArmConfig{}, 0.0), std::invalid_argument);
  EXPECT_THROW(ReachModel(ArmConfig{}, kTolerance, -1.0), std::invalid_argument);
}

// Timed on the true plant (the oracle's), a slower servo with play takes longer than the
// datasheet's, and a plant without error gives exactly the datasheet's times.
TEST(ReachModel, TrueServosTimeTheirOwnMoves) {
  const ArmConfig arm;
  const double tol = degToRad(1.5);
  const ReachModel datasheet(arm, tol);
  const ReachModel same(arm, tol, std::array<ServoPlantError, 3>{});
  const ServoPlantError slow{0.8, 0.8, degToRad(0.5)};
  const ReachModel truth(arm, tol, {slow, slow, slow});
  for (int j = 0; j < 3; ++j) {
    for (double dq : {0.05, 0.5, 1.5}) {
      EXPECT_EQ(same.jointTime(j, dq), datasheet.jointTime(j, dq)) << j << " " << dq;
      EXPECT_GT(truth.jointTime(j, dq), datasheet.jointTime(j, dq)) << j << " " << dq;
    }
  }
  // A long move is mostly at top speed: about 1 / 0.8 of the time.
  EXPECT_GT(truth.jointTime(0, 1.5), 1.15 * datasheet.jointTime(0, 1.5));
}

} // namespace
} // namespace gk
