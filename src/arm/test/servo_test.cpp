#include "gk/arm/servo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "gk/common/rng.hpp"

namespace gk {
namespace {

// Datasheet figures typed in again here (ROBOTIS e-manual, 12 V), so that a
// slip in servo.cpp (rpm taken for rad/s, degrees for radians) shows up as a
// disagreement rather than cancelling out.
constexpr double kMxNoLoad = 55.0 * 2.0 * kPi / 60.0;  // rad/s
constexpr double kAxNoLoad = 59.0 * 2.0 * kPi / 60.0;  // rad/s
constexpr double kMxTick = degToRad(360.0 / 4096.0);    // rad, 0.088 deg
constexpr double kAxTick = degToRad(300.0 / 1024.0);    // rad, 0.293 deg

struct Joint {
  const char* name;
  JointConfig config;
  double no_load;  // rad/s
  double tick;     // rad
};

std::vector<Joint> defaultJoints() {
  const ArmConfig c;
  return {{"shoulder", c.shoulder, kMxNoLoad, kMxTick},
          {"elbow", c.elbow, kMxNoLoad, kMxTick},
          {"wrist", c.wrist, kAxNoLoad, kAxTick}};
}

ServoMotion motionFor(const JointConfig& j) { return ServoMotion(servoModelData(j.model), j); }

/// What the model predicts for a step of `distance` (rad) from rest, worked out
/// in closed form instead of by integration. While the error exceeds the band
/// the drive is saturated and the motor runs up its torque-speed line,
///   w(t) = w0 (1 - exp(-t / tau)), tau = w0 / a_max;
/// inside the band the error e = goal - q obeys the linear equation
///   e'' + (a_max / w0) e' + (a_max / band) e = 0,
/// started from e = band at the speed reached.
struct Prediction {
  double peak_speed = 0.0;  // rad/s
  double settle_time = 0.0; // s from the command until |e| stays below tol
  double overshoot = 0.0;   // rad past the goal
};

Prediction predictStep(double w0, double a_max, double band, double delay, double distance, double tol) {
  const double tau = w0 / a_max;
  const auto q_sat = [&](double t) { return w0 * (t - tau * (1.0 - std::exp(-t / tau))); };
  double lo = 0.0;
  double hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (q_sat(mid) < distance - band ? lo : hi) = mid;
  }
  const double t1 = lo;
  const double w1 = w0 * (1.0 - std::exp(-t1 / tau));

  using C = std::complex<double>;
  const double c = a_max / w0;
  const double k = a_max / band;
  const C disc = std::sqrt(C(c * c - 4.0 * k, 0.0));
  const C r1 = 0.5 * (-c + disc);
  const C r2 = 0.5 * (-c - disc);
  const double e0 = band;
  const double v0 = -w1;
  const C c1 = (v0 - r2 * e0) / (r1 - r2);
  const C c2 = e0 - c1;

  Prediction p;
  p.peak_speed = w1;
  double last_outside = 0.0;
  double min_e = e0;
  for (double t = 0.0; t < 3.0; t += 1e-5) {
    const double e = (c1 * std::exp(r1 * t) + c2 * std::exp(r2 * t)).real();
    const double de = (c1 * r1 * std::exp(r1 * t) + c2 * r2 * std::exp(r2 * t)).real();
    p.peak_speed = std::max(p.peak_speed, -de);
    min_e = std::min(min_e, e);
    if (std::abs(e) >= tol) last_outside = t;
  }
  p.overshoot = std::max(0.0, -min_e);
  p.settle_time = delay + t1 + last_outside;
  return p;
}

struct Observed {
  double peak_speed = 0.0;   // rad/s
  double settle_time = 0.0;  // s from the command until |e| stays below tol
  double overshoot = 0.0;    // rad past the goal, in the direction of travel
  double final_error = 0.0;  // rad at the end
  double final_speed = 0.0;  // rad/s at the end
};

/// Steps the motion at 1 ms (the simulator's physics_dt) after a goal written at t = 0.
Observed runStep(ServoMotion& m, double start, double goal, double tol, double duration = 1.5) {
  m.reset(start);
  m.command(0.0, goal);
  const double dt = 1e-3;
  Observed o;
  double direction = 0.0;
  for (int i = 0; i < static_cast<int>(duration / dt); ++i) {
    const double t = i * dt;
    m.step(t, dt);
    if (direction == 0.0 && m.activeGoal() != start) direction = m.activeGoal() > start ? 1.0 : -1.0;
    const double e = m.activeGoal() - m.position();
    o.peak_speed = std::max(o.peak_speed, std::abs(m.velocity()));
    o.overshoot = std::max(o.overshoot, -direction * e);
    if (std::abs(e) >= tol || direction == 0.0) o.settle_time = t + dt;
  }
  o.final_error = m.activeGoal() - m.position();
  o.final_speed = m.velocity();
  return o;
}

// Model numbers, resolution, no-load speed and stall torque at 12 V as the e-manual gives them.
TEST(ServoModel, DatasheetFigures) {
  const ServoModelData& ax = servoModelData(ServoModelId::AX12A);
  const ServoModelData& mx = servoModelData(ServoModelId::MX28);
  EXPECT_EQ(ax.model_number, 12);
  EXPECT_EQ(mx.model_number, 29);
  EXPECT_EQ(ax.ticks, 1024);
  EXPECT_EQ(mx.ticks, 4096);
  EXPECT_NEAR(radToDeg(ax.radPerTick()), 0.293, 5e-4);
  EXPECT_NEAR(radToDeg(mx.radPerTick()), 0.088, 5e-4);
  EXPECT_NEAR(radToDeg(ax.range_rad), 300.0, 1e-12);
  EXPECT_NEAR(radToDeg(mx.range_rad), 360.0, 1e-12);
  EXPECT_NEAR(ax.no_load_speed, 6.18, 0.01);  // 59 rpm
  EXPECT_NEAR(mx.no_load_speed, 5.76, 0.01);  // 55 rpm
  EXPECT_DOUBLE_EQ(ax.stall_torque, 1.5);
  EXPECT_DOUBLE_EQ(mx.stall_torque, 2.5);
  EXPECT_EQ(ax.name, "AX-12A");
  EXPECT_EQ(mx.name, "MX-28");
}

// A goal acts only after command_delay: until then the joint does not move at all.
TEST(ServoMotion, NothingMovesBeforeCommandDelay) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.shoulder);
  m.reset(0.0);
  m.command(0.0, degToRad(45.0));
  const double dt = 0.5e-3;
  int i = 0;
  for (; (i + 1) * dt <= c.shoulder.command_delay - 1e-12; ++i) {
    m.step(i * dt, dt);
    ASSERT_EQ(m.position(), 0.0) << "t " << (i + 1) * dt;
    ASSERT_EQ(m.velocity(), 0.0);
    ASSERT_EQ(m.activeGoal(), 0.0);
  }
  for (int k = 0; k < 4; ++k, ++i) m.step(i * dt, dt);
  EXPECT_GT(m.velocity(), 0.0);
  EXPECT_NEAR(m.activeGoal(), degToRad(45.0), kMxTick);
}

// Goals land on the servo's ticks: 0.088 deg (MX-28) and 0.293 deg (AX-12A), whatever the direction and zero offset.
TEST(ServoMotion, GoalsQuantisedToTicks) {
  Rng rng(42);
  for (Joint j : defaultJoints()) {
    for (int direction : {1, -1}) {
      j.config.direction = direction;
      ServoMotion m = motionFor(j.config);
      for (int i = 0; i < 500; ++i) {
        const double goal = degToRad(rng.uniform(j.config.min_deg, j.config.max_deg));
        m.reset(0.0);
        m.command(0.0, goal);
        m.step(1.0, 1e-3);
        const double servo_ticks = (direction * m.activeGoal() + degToRad(j.config.zero_offset_deg)) / j.tick;
        ASSERT_NEAR(servo_ticks, std::round(servo_ticks), 1e-9) << j.name;
        ASSERT_LE(std::abs(m.activeGoal() - goal), 0.5 * j.tick + 1e-12) << j.name;
      }
    }
  }
}

// The position the servo reports is the true angle rounded to a tick.
TEST(ServoMotion, PresentPositionIsQuantised) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.wrist);
  m.reset(degToRad(10.1));
  const double ticks = (m.presentPosition() + degToRad(c.wrist.zero_offset_deg)) / kAxTick;
  EXPECT_NEAR(ticks, std::round(ticks), 1e-9);
  EXPECT_LE(std::abs(m.presentPosition() - m.position()), 0.5 * kAxTick + 1e-12);
  EXPECT_NE(m.presentPosition(), m.position());
}

// A 90 deg move runs up the torque-speed line and settles as the closed-form model
// (saturated run-up, then the linear second-order approach) predicts.
TEST(ServoMotion, NinetyDegreeMoveMatchesTorqueSpeedLine) {
  for (const Joint& j : defaultJoints()) {
    ServoMotion m = motionFor(j.config);
    const double tol = degToRad(1.0);
    const Observed o = runStep(m, 0.0, degToRad(90.0), tol);
    const Prediction p = predictStep(j.no_load, j.config.max_acceleration, degToRad(j.config.proportional_band_deg),
                                     j.config.command_delay, m.activeGoal(), tol);
    // No faster than cruising the whole way at the no-load speed, no slower than that plus 0.2 s
    // for run-up and approach; rpm read as rad/s would be ~10x faster and fail.
    const double cruise = m.activeGoal() / j.no_load + j.config.command_delay;
    EXPECT_GT(o.settle_time, cruise) << j.name;
    EXPECT_LT(o.settle_time, cruise + 0.2) << j.name;
    EXPECT_NEAR(o.settle_time, p.settle_time, 3e-3) << j.name;
    EXPECT_NEAR(o.peak_speed, p.peak_speed, 1e-3 * j.no_load) << j.name;
    EXPECT_NEAR(o.overshoot, p.overshoot, 0.1 * j.tick) << j.name;
    RecordProperty(std::string(j.name) + "_90deg_within_1deg_s", std::to_string(o.settle_time));
    RecordProperty(std::string(j.name) + "_peak_rad_s", std::to_string(o.peak_speed));
  }
}

// The MX-28 in a long move approaches but never reaches its 5.76 rad/s no-load speed.
TEST(ServoMotion, LongMovePeaksJustBelowNoLoadSpeed) {
  const ArmConfig c;
  for (const JointConfig& j : {c.shoulder, c.elbow}) {
    ServoMotion m = motionFor(j);
    const Observed o = runStep(m, degToRad(-45.0), degToRad(45.0), kMxTick);
    EXPECT_GT(o.peak_speed, 0.85 * kMxNoLoad);
    EXPECT_LT(o.peak_speed, kMxNoLoad);
  }
}

// The goal is reached and held: the MX-28 joints (damping ratio ~1 and above) do not
// overshoot by a tick; the AX-12A wrist (damping ratio 0.71) overshoots by the ~2 ticks
// its linear approach predicts, then settles.
TEST(ServoMotion, SettlesOnGoal) {
  for (const Joint& j : defaultJoints()) {
    ServoMotion m = motionFor(j.config);
    const Observed o = runStep(m, 0.0, degToRad(-90.0), j.tick, 3.0);
    EXPECT_LT(std::abs(o.final_error), 1e-3 * j.tick) << j.name;
    EXPECT_LT(std::abs(o.final_speed), 1e-3) << j.name;
    const double band = degToRad(j.config.proportional_band_deg);
    const double zeta = std::sqrt(j.config.max_acceleration * band) / (2.0 * j.no_load);
    if (zeta > 0.95) {
      EXPECT_LT(o.overshoot, j.tick) << j.name << " zeta " << zeta;
    } else {
      const Prediction p = predictStep(j.no_load, j.config.max_acceleration, band, j.config.command_delay,
                                       -m.activeGoal(), j.tick);
      EXPECT_NEAR(o.overshoot, p.overshoot, 0.1 * j.tick) << j.name;
      EXPECT_GT(o.overshoot, 1.5 * j.tick) << j.name;
      EXPECT_LT(o.overshoot, 2.5 * j.tick) << j.name;
    }
  }
}

// A goal beyond a limit is clamped to the last tick inside it: the joint stops there, never past it.
TEST(ServoMotion, GoalBeyondLimitStopsAtLimit) {
  for (Joint j : defaultJoints()) {
    for (int direction : {1, -1}) {
      j.config.direction = direction;
      for (double sign : {1.0, -1.0}) {
        ServoMotion m = motionFor(j.config);
        const double limit = degToRad(sign > 0 ? j.config.max_deg : j.config.min_deg);
        m.reset(0.0);
        m.command(0.0, sign * degToRad(179.0));
        double farthest = 0.0;
        for (int i = 0; i < 2000; ++i) {
          m.step(i * 1e-3, 1e-3);
          farthest = std::max(farthest, sign * m.position());
        }
        EXPECT_LE(farthest, sign * limit) << j.name;
        // Within a tick of the limit; 1.5 because the AX-12A's last tick, 1023, is
        // 299.71 deg, one tick short of the wrist's 150 deg limit at servo 300 deg.
        EXPECT_NEAR(m.position(), limit, 1.5 * j.tick) << j.name;
      }
    }
  }
}

// The wrist's ~0.6 deg overshoot carries it from its last tick (149.71 deg) into the 150 deg
// stop, where it stops dead (speed zeroed, no bounce) and then eases back to the goal.
TEST(ServoMotion, HardStopStopsDead) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.wrist);
  const double limit = degToRad(c.wrist.max_deg);
  m.reset(0.0);
  m.command(0.0, limit);
  int contacts = 0;
  const double dt = 0.25e-3;  // one sub-step per call, so the instant of contact is seen
  for (int i = 0; i < 4000; ++i) {
    m.step(i * dt, dt);
    ASSERT_LE(m.position(), limit);
    if (m.position() == limit) {
      ++contacts;
      EXPECT_EQ(m.velocity(), 0.0);
    }
  }
  EXPECT_GT(contacts, 0);
  EXPECT_NEAR(m.position(), m.activeGoal(), 1e-3 * kAxTick);
  EXPECT_LT(m.activeGoal(), limit);
}

// The hard stop holds a joint pushed past its limit (e.g. by reset) at the limit with zero speed.
TEST(ServoMotion, ResetClampsToLimits) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.shoulder);
  m.reset(degToRad(170.0));
  EXPECT_DOUBLE_EQ(m.position(), degToRad(110.0));
  m.step(0.0, 0.1);
  EXPECT_LE(m.position(), degToRad(110.0));
}

// Goals act in the order written, each at its own time; reset forgets the queue.
TEST(ServoMotion, QueuedGoalsActInOrder) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.elbow);
  m.reset(0.0);
  m.command(0.0, degToRad(10.0));
  m.command(0.002, degToRad(20.0));
  m.step(0.0045, 0.0);
  EXPECT_NEAR(m.activeGoal(), degToRad(10.0), kMxTick);
  m.step(0.0065, 0.0);
  EXPECT_NEAR(m.activeGoal(), degToRad(20.0), kMxTick);
  m.command(0.01, degToRad(30.0));
  m.reset(0.0);
  m.step(1.0, 1e-3);
  EXPECT_EQ(m.activeGoal(), 0.0);
  EXPECT_EQ(m.position(), 0.0);
}

// The motion does not depend on the caller's step beyond the 0.25 ms sub-step, and repeats exactly.
TEST(ServoMotion, IndependentOfCallerStepAndDeterministic) {
  const ArmConfig c;
  const auto run = [&](double dt) {
    ServoMotion m = motionFor(c.shoulder);
    m.reset(0.0);
    m.command(0.0, degToRad(60.0));
    const int n = static_cast<int>(std::lround(0.15 / dt));
    for (int i = 0; i < n; ++i) m.step(i * dt, dt);
    return m.position();
  };
  const double coarse = run(10e-3);
  const double physics = run(1e-3);
  const double fine = run(0.1e-3);
  EXPECT_NEAR(coarse, fine, degToRad(0.2));
  EXPECT_NEAR(physics, fine, degToRad(0.2));
  EXPECT_EQ(physics, run(1e-3));
}

// Inconsistent joint settings are refused when the motion is built.
TEST(ServoMotion, RejectsInvalidJoint) {
  JointConfig j;
  j.min_deg = 10.0;
  j.max_deg = -10.0;
  EXPECT_THROW(motionFor(j), std::invalid_argument);
  j = JointConfig{};
  j.direction = 0;
  EXPECT_THROW(motionFor(j), std::invalid_argument);
  j = JointConfig{};
  j.proportional_band_deg = 0.0;
  EXPECT_THROW(motionFor(j), std::invalid_argument);
}

// With gear play the servo still settles its output shaft on the goal (it senses the output),
// and the output never strays more than half the play from the motor.
TEST(ServoMotion, BacklashStillSettlesOnGoal) {
  for (const Joint& j : defaultJoints()) {
    ServoMotion m = motionFor(j.config);
    const double play = degToRad(0.33);
    m.setPlantError({1.0, 1.0, play});
    m.reset(0.0);
    m.command(0.0, degToRad(30.0));
    for (int i = 0; i < 3000; ++i) m.step(i * 1e-3, 1e-3);
    EXPECT_NEAR(m.position(), m.activeGoal(), 0.5 * j.tick) << j.name;
  }
}

// After a reversal the motor turns through the play before the link moves: the link starts
// back later than a servo without play, by about the time to cross it.
TEST(ServoMotion, BacklashDelaysTheLinkAfterAReversal) {
  const ArmConfig c;
  const auto first_move = [&](double play) {
    ServoMotion m = motionFor(c.shoulder);
    m.setPlantError({1.0, 1.0, play});
    m.reset(0.0);
    m.command(0.0, degToRad(20.0));
    double t = 0.0;
    for (; t < 2.0; t += 1e-4) m.step(t, 1e-4);
    const double settled = m.position();
    m.command(t, degToRad(-20.0));
    const double t_reverse = t;
    for (; t < 4.0; t += 1e-4) {
      m.step(t, 1e-4);
      if (settled - m.position() > 1e-6) break;
    }
    return t - t_reverse;
  };
  const double none = first_move(0.0);
  const double some = first_move(degToRad(0.33));
  const double lots = first_move(degToRad(2.0));
  EXPECT_GT(some, none + 1e-4);
  EXPECT_GT(lots, some + 1e-3);
  EXPECT_LT(lots, none + 0.05);  // 2 degrees at full acceleration from rest: a few tens of ms at most
}

// The output shaft's speed (what the sensor reports) is zero while the motor crosses the play
// after a reversal, and the motor's own speed without play.
TEST(ServoMotion, OutputVelocityStaysZeroInThePlay) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.shoulder);
  m.setPlantError({1.0, 1.0, degToRad(2.0)});
  m.reset(0.0);
  m.command(0.0, degToRad(20.0));
  double t = 0.0;
  for (; t < 2.0; t += 1e-4) m.step(t, 1e-4);
  m.command(t, degToRad(-20.0));
  bool motor_moved_alone = false;
  for (int i = 0; i < 2000; ++i, t += 1e-4) {
    const double before = m.position();
    m.step(t, 1e-4);
    if (m.position() == before && std::abs(m.velocity()) > 0.1) {
      motor_moved_alone = true;
      EXPECT_EQ(m.outputVelocity(), 0.0);
    }
  }
  EXPECT_TRUE(motor_moved_alone);
  ServoMotion plain = motionFor(c.shoulder);
  plain.command(0.0, 1.0);
  plain.step(0.0, 0.05);
  EXPECT_EQ(plain.outputVelocity(), plain.velocity());
}

// Bad plant errors are refused with the joint named: a zero scale, a negative or NaN backlash.
TEST(ServoMotion, RejectsInvalidPlantError) {
  const ArmConfig c;
  ServoMotion m = motionFor(c.elbow);
  EXPECT_THROW(m.setPlantError({0.0, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(m.setPlantError({1.0, 1.0, -0.01}), std::invalid_argument);
  try {
    m.setPlantError({1.0, 1.0, std::nan("")});
    ADD_FAILURE() << "a NaN backlash was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint id " + std::to_string(c.elbow.id)), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace gk
