#include "gk/arm/reach_learning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gk/arm/reach.hpp"
#include "gk/arm/servo.hpp"
#include "gk/common/rng.hpp"

namespace gk {
namespace {

const JointConfig& jointOf(const ArmConfig& arm, int j) { return j == 0 ? arm.shoulder : j == 1 ? arm.elbow : arm.wrist; }

struct Bench {
  double plan_lag = 0.007;      ///< Seconds from a goal planned to written (a control cycle and the bus).
  double noise_ticks = 0.0;     ///< Std dev of extra noise on each report, in position ticks.
  std::array<bool, 3> stalled{};///< A joint whose link is held: it reports where it started.
};

/// Drives the three servos under `plant` through `moves` random moves (each to a goal 10 to
/// 90 degrees away, held 0.4 s), reporting their quantised angles at 200 Hz to `learner`.
void drive(ServoLearner& learner, const ArmConfig& arm, const std::array<ServoPlantError, 3>& plant, int moves,
           Rng& rng, const Bench& bench = {}) {
  std::array<ServoMotion, 3> servos{ServoMotion(servoModelData(arm.shoulder.model), arm.shoulder),
                                    ServoMotion(servoModelData(arm.elbow.model), arm.elbow),
                                    ServoMotion(servoModelData(arm.wrist.model), arm.wrist)};
  JointAngles goal{};
  for (int j = 0; j < 3; ++j) {
    servos[static_cast<std::size_t>(j)].setPlantError(plant[static_cast<std::size_t>(j)]);
    servos[static_cast<std::size_t>(j)].reset(0.0);
  }
  learner.goal(goal, 0.0);
  const double dt = 0.005;
  double t = 0.0;
  for (int m = 0; m < moves; ++m) {
    for (int j = 0; j < 3; ++j) {
      const JointConfig& jc = jointOf(arm, j);
      const double lo = degToRad(jc.min_deg + 5.0);
      const double hi = degToRad(jc.max_deg - 5.0);
      double g = goal[j];
      do {
        g = goal[j] + (rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * degToRad(rng.uniform(10.0, 90.0));
      } while (g < lo || g > hi);
      goal[j] = g;
    }
    learner.goal(goal, t);
    for (int j = 0; j < 3; ++j) servos[static_cast<std::size_t>(j)].command(t + bench.plan_lag, goal[j]);
    for (int k = 0; k < 80; ++k) {
      JointAngles q{};
      for (int j = 0; j < 3; ++j) {
        ServoMotion& s = servos[static_cast<std::size_t>(j)];
        s.step(t, dt);
        const double tick = servoModelData(jointOf(arm, j).model).radPerTick();
        q[j] = bench.stalled[static_cast<std::size_t>(j)] ? 0.0 : s.presentPosition() + bench.noise_ticks * tick * rng.normal();
      }
      t += dt;
      learner.observe(q, t);
    }
  }
}

std::array<ServoPlantError, 3> uniformPlant(double speed, double accel) {
  std::array<ServoPlantError, 3> p{};
  for (ServoPlantError& e : p) {
    e.speed_scale = speed;
    e.acceleration_scale = accel;
  }
  return p;
}

// Before any evidence the learner is the datasheet.
TEST(ServoLearner, StartsFromTheDatasheet) {
  const ArmConfig arm;
  const ServoLearner learner(arm, ReachLearningConfig{});
  for (int j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(learner.estimate(j).speed_scale, 1.0);
    EXPECT_DOUBLE_EQ(learner.estimate(j).acceleration_scale, 1.0);
    EXPECT_EQ(learner.estimate(j).stretches, 0);
    EXPECT_NEAR(learner.estimate(j).speed_sigma, ReachLearningConfig{}.prior_sigma, 1e-9);
  }
}

// Servos 20 % slower than their datasheet are learnt to within 3 % in five moves.
TEST(ServoLearner, LearnsAServoTwentyPercentSlow) {
  const ArmConfig arm;
  ServoLearner learner(arm, ReachLearningConfig{});
  Rng rng(11);
  drive(learner, arm, uniformPlant(0.8, 0.8), 5, rng);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(learner.estimate(j).speed_scale, 0.8, 0.03) << "joint " << j;
    EXPECT_NEAR(learner.estimate(j).acceleration_scale, 0.8, 0.2) << "joint " << j;
    EXPECT_LT(learner.estimate(j).speed_sigma, 0.03) << "joint " << j;
    EXPECT_GT(learner.estimate(j).stretches, 10) << "joint " << j;
  }
}

// Speed and acceleration are told apart: a fast-accelerating slow servo and the reverse.
// The wrist's acceleration is seen loosely: its ramp lasts ~12 ms, two or three reports of
// 0.29-degree ticks (a 30 % error in it is ~4 ms of reach time).
TEST(ServoLearner, SeparatesSpeedFromAcceleration) {
  const ArmConfig arm;
  std::array<ServoPlantError, 3> plant = uniformPlant(0.85, 1.15);
  plant[1] = ServoPlantError{1.1, 0.8, 0.0};
  ServoLearner learner(arm, ReachLearningConfig{});
  Rng rng(12);
  drive(learner, arm, plant, 20, rng);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(learner.estimate(j).speed_scale, plant[static_cast<std::size_t>(j)].speed_scale, 0.03) << "joint " << j;
    EXPECT_NEAR(learner.estimate(j).acceleration_scale, plant[static_cast<std::size_t>(j)].acceleration_scale,
                j == 2 ? 0.35 : 0.15)
        << "joint " << j;
  }
}

// A joint held still while its goal is far (blocked, stalled, its goal refused) learns
// nothing: its estimate stays the datasheet's, not zero; the free joints still learn.
TEST(ServoLearner, AStalledJointIsNotLearntAsSlow) {
  const ArmConfig arm;
  ServoLearner learner(arm, ReachLearningConfig{});
  Rng rng(13);
  Bench bench;
  bench.stalled = {false, true, false};
  drive(learner, arm, uniformPlant(0.8, 0.8), 10, rng, bench);
  EXPECT_EQ(learner.estimate(1).stretches, 0);
  EXPECT_DOUBLE_EQ(learner.estimate(1).speed_scale, 1.0);
  EXPECT_NEAR(learner.estimate(0).speed_scale, 0.8, 0.03);
}

// Reports noisier than their ticks (a tick of white noise on top) bias the speed by under 3 %.
TEST(ServoLearner, NoiseDoesNotBiasTheSpeed) {
  const ArmConfig arm;
  ServoLearner learner(arm, ReachLearningConfig{});
  Rng rng(14);
  Bench bench;
  bench.noise_ticks = 1.0;
  drive(learner, arm, uniformPlant(0.8, 0.8), 30, rng, bench);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(learner.estimate(j).speed_scale, 0.8, 0.03) << "joint " << j;
}

// Datasheet servos stay within 2 % of the datasheet.
TEST(ServoLearner, ADatasheetServoStaysTheDatasheet) {
  const ArmConfig arm;
  ServoLearner learner(arm, ReachLearningConfig{});
  Rng rng(15);
  drive(learner, arm, uniformPlant(1.0, 1.0), 20, rng);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(learner.estimate(j).speed_scale, 1.0, 0.02) << "joint " << j;
}

// Learnt scales never leave [min_scale, max_scale], however slow the servo.
TEST(ServoLearner, ScalesAreBounded) {
  const ArmConfig arm;
  ReachLearningConfig c;
  c.min_scale = 0.5;
  c.min_speed_fraction = 0.05;
  ServoLearner learner(arm, c);
  Rng rng(16);
  drive(learner, arm, uniformPlant(0.2, 0.2), 20, rng);
  for (int j = 0; j < 3; ++j) {
    EXPECT_GE(learner.estimate(j).speed_scale, 0.5);
    EXPECT_GE(learner.estimate(j).acceleration_scale, 0.5);
  }
}

// The reach model retimed with the learnt plant times moves as the true plant's model does.
TEST(ReachModel, RetimedMatchesTheTruePlant) {
  const ArmConfig arm;
  const double tol = degToRad(1.5);
  const ReachModel datasheet(arm, tol);
  const std::array<ServoPlantError, 3> plant = uniformPlant(0.8, 0.85);
  const ReachModel truth(arm, tol, plant);
  const ReachModel retimed = datasheet.retimed(plant);
  for (int j = 0; j < 3; ++j)
    for (double dq : {0.05, 0.2, 0.5, 1.0, 2.0}) {
      EXPECT_NEAR(retimed.jointTime(j, dq), truth.jointTime(j, dq), 0.004) << "joint " << j << " travel " << dq;
      EXPECT_GT(retimed.jointTime(j, dq), datasheet.jointTime(j, dq)) << "joint " << j << " travel " << dq;
    }
  EXPECT_DOUBLE_EQ(retimed.plant()[0].speed_scale, 0.8);
}

// The cheap retiming (speed scaled out exactly, acceleration from cached knot times)
// against the full re-simulation of every table entry (ReachModel's own timing of the
// plant), for the slow servos the learner meets, speed and acceleration off apart: every
// joint time within 5 % + 4 ms, and never faster for a slower servo. Known limit (of the
// knot ratios, as before the cache): a servo much more damped than its datasheet
// (acceleration / speed^2 below ~0.75) has wrist times at 20-40 deg up to ~40 ms short.
TEST(ReachModel, RetimedTracksTheFullResimulation) {
  const ArmConfig arm;
  const double tol = degToRad(1.5);
  const ReachModel datasheet(arm, tol);
  for (double s : {0.7, 0.8, 0.9})
    for (double a : {0.7, 0.8, 0.9, 1.0, 1.1}) {
      const std::array<ServoPlantError, 3> plant = uniformPlant(s, a);
      const ReachModel truth(arm, tol, plant);
      const ReachModel retimed = datasheet.retimed(plant);
      for (int j = 0; j < 3; ++j)
        for (double dq = 0.0; dq <= 3.0; dq += 0.01) {
          const double want = truth.jointTime(j, dq);
          EXPECT_NEAR(retimed.jointTime(j, dq), want, 0.05 * want + 0.004)
              << "speed " << s << " accel " << a << " joint " << j << " travel " << dq;
          if (s < 1.0 && a < 1.0) {
            EXPECT_GE(retimed.jointTime(j, dq), datasheet.jointTime(j, dq));
          }
        }
      // Retiming a retimed model goes where retiming the datasheet does.
      const ReachModel twice = datasheet.retimed(uniformPlant(0.9, 0.9)).retimed(plant);
      for (int j = 0; j < 3; ++j)
        for (double dq : {0.05, 0.5, 2.0}) EXPECT_NEAR(twice.jointTime(j, dq), retimed.jointTime(j, dq), 1e-3);
    }
}

} // namespace
} // namespace gk
