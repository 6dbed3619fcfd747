#include "gk/sim/model_error.hpp"

#include <gtest/gtest.h>

#include "gk/sim/camera_model.hpp"
#include "gk/sim/match.hpp"
#include "gk/sim/sim_servo_bus.hpp"

#include <cmath>

namespace gk {

// With sim.model_error at its defaults the true plant is the model: scale 1 and the configured camera.
TEST(ModelError, DefaultsAreTheModel) {
  const Config c;
  const TruePlant p = drawTruePlant(c);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.servos[i].speed_scale, 1.0);
    EXPECT_EQ(p.servos[i].acceleration_scale, 1.0);
    EXPECT_EQ(p.servos[i].backlash, 0.0);
  }
  ASSERT_EQ(p.cameras.size(), 1u);
  EXPECT_EQ(p.cameras[0].position, c.camera.position);
  EXPECT_EQ(p.cameras[0].pitch_deg, c.camera.pitch_deg);
}

// Each joint's true speed and acceleration lie within the configured spread, drawn once per match from the seed.
TEST(ModelError, ServoSpreadWithinBoundsAndPerSeed) {
  Config c;
  c.sim.model_error.servo_speed = 0.2;
  c.sim.model_error.servo_acceleration = 0.2;
  const TruePlant a = drawTruePlant(c);
  const TruePlant b = drawTruePlant(c);
  c.sim.seed = 2;
  const TruePlant other = drawTruePlant(c);
  bool differs = false;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(a.servos[i].speed_scale, 0.8);
    EXPECT_LE(a.servos[i].speed_scale, 1.2);
    EXPECT_GE(a.servos[i].acceleration_scale, 0.8);
    EXPECT_LE(a.servos[i].acceleration_scale, 1.2);
    EXPECT_EQ(a.servos[i].speed_scale, b.servos[i].speed_scale);
    differs = differs || a.servos[i].speed_scale != other.servos[i].speed_scale;
  }
  EXPECT_TRUE(differs);
}

// At 11.1 V the servos are 9 % slower and 8 % weaker than at 12 V (the MX-28's datasheet pair, reference.md).
TEST(ModelError, SupplyVoltageSlowsTheServos) {
  Config c;
  c.sim.model_error.supply_voltage = 11.1;
  const TruePlant p = drawTruePlant(c);
  EXPECT_NEAR(p.servos[0].speed_scale, 50.0 / 55.0, 1e-9);
  EXPECT_NEAR(p.servos[0].acceleration_scale, 2.3 / 2.5, 1e-9);
}

// sim.model_error.backlash_deg gives every joint's servo that much play, in radians.
TEST(ModelError, BacklashReachesEveryJoint) {
  Config c;
  c.sim.model_error.backlash_deg = 0.33;
  const TruePlant p = drawTruePlant(c);
  for (const ServoPlantError& e : p.servos) EXPECT_NEAR(e.backlash, 0.33 * kPi / 180.0, 1e-12);
}

// A camera that is not where its calibration says reports a ball displaced by about the pose error.
TEST(ModelError, CameraPoseErrorDisplacesDetections) {
  CameraModelConfig m;
  m.miss_probability = 0.0;
  m.depth_noise_scale = 0.0;
  m.lateral_noise_px = 0.0;
  const CameraConfig configured;
  CameraConfig truth = configured;
  truth.position[1] += 0.03;  // truly 3 cm to the left
  DetectionCamera cam(configured, VisionConfig{}, m, Rng(1), &truth);
  // Built in place: copying a BallState with unset optionals trips GCC 12's -Wmaybe-uninitialized at -O1.
  std::vector<BallState> balls(1);
  balls[0].id = 1;
  balls[0].p = {1.0, 0.0};
  const Scene scene{&balls, {}, 0.02135};
  const DetectionFrame f = cam.capture(scene, 0.0, 0);
  ASSERT_EQ(f.balls.size(), 1u);
  // Seen from 3 cm further left, the ball seems 3 cm further right of where it is.
  EXPECT_NEAR(f.balls[0].p_W.y(), -0.03, 1e-6);
  EXPECT_NEAR(f.balls[0].p_W.x(), 1.0, 1e-6);
}

// A servo given half its speed takes longer to reach the same goal: the true plant is what moves the arm.
TEST(ModelError, ScaledServoReachesLater) {
  const ArmConfig arm;
  const auto time_to_reach = [&](double speed_scale) {
    SimServoBus bus(arm);
    bus.reset({0.0, 0.0, 0.0});
    const ServoPlantError e{speed_scale, 1.0, 0.0};
    bus.setPlantError({e, e, e});
    bus.setTime(0.0);
    (void)bus.writeGoals({1.0, 0.0, 0.0});
    double t = 0.0;
    while (std::abs(bus.truePositions()[0] - 1.0) > 0.01 && t < 5.0) {
      bus.setTime(t);
      bus.step(0.001);
      t += 0.001;
    }
    return t;
  };
  const double nominal = time_to_reach(1.0);
  const double slow = time_to_reach(0.5);
  EXPECT_LT(nominal, 5.0);
  // Mostly at top speed over one radian: nearly twice the time.
  EXPECT_GT(slow, 1.6 * nominal);
}

} // namespace gk
