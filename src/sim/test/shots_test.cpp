#include "gk/sim/shots.hpp"

#include <gtest/gtest.h>

#include <string>

#include <algorithm>
#include <cmath>

namespace gk {

// Every shot starts in the release ring, inside the volume mask, aimed into the goal mouth at a speed in range.
TEST(Shots, WithinConfiguredRanges) {
  SimConfig sim;
  const CameraConfig cam;
  const VisionConfig vision;
  const Iso3 X_CW = cam.X_WC().inverse();
  for (int i = 0; i < 500; ++i) {
    const Shot s = makeShot(sim, cam, vision, 3, i);
    ASSERT_EQ(s.balls.size(), 1u);
    const BallRelease& b = s.balls[0];
    EXPECT_GE(b.p0.norm(), sim.shots.release_distance_min);
    EXPECT_LE(b.p0.norm(), sim.shots.release_distance_max);
    EXPECT_TRUE(vision.volume.contains(Vec3(b.p0.x(), b.p0.y(), sim.ball.radius)));
    EXPECT_TRUE(cam.color.inImage(cam.color.project(X_CW * Vec3(b.p0.x(), b.p0.y(), sim.ball.radius))));
    EXPECT_LE(std::abs(b.aim_y), sim.shots.goal_half_width);
    EXPECT_GE(b.speed, sim.shots.speed_min);
    EXPECT_LE(b.speed, sim.shots.speed_max);
    EXPECT_NEAR(b.v0.norm(), b.speed, 1e-12);
    // The velocity points at (0, aim_y).
    const Vec2 to_aim = (Vec2(0.0, b.aim_y) - b.p0).normalized();
    EXPECT_NEAR(to_aim.dot(b.v0.normalized()), 1.0, 1e-12);
    EXPECT_GE(b.rolling_decel, sim.ball.rolling_decel_min);
    EXPECT_LE(b.rolling_decel, sim.ball.rolling_decel_max);
  }
}

// A shot depends only on the seed and its index, not on the shots drawn before it.
TEST(Shots, DeterministicPerIndex) {
  SimConfig sim;
  const Shot a = makeShot(sim, CameraConfig{}, VisionConfig{}, 7, 42);
  for (int i = 0; i < 10; ++i) (void)makeShot(sim, CameraConfig{}, VisionConfig{}, 7, i);
  const Shot b = makeShot(sim, CameraConfig{}, VisionConfig{}, 7, 42);
  EXPECT_EQ(a.balls[0].p0, b.balls[0].p0);
  EXPECT_EQ(a.balls[0].v0, b.balls[0].v0);
  const Shot c = makeShot(sim, CameraConfig{}, VisionConfig{}, 8, 42);
  EXPECT_NE(a.balls[0].p0, c.balls[0].p0);
}

// Several balls per shot get distinct colours, start apart, and are released within the spread.
TEST(Shots, SeveralBalls) {
  SimConfig sim;
  sim.shots.balls_per_shot_min = sim.shots.balls_per_shot_max = 3;
  for (int i = 0; i < 50; ++i) {
    const Shot s = makeShot(sim, CameraConfig{}, VisionConfig{}, 1, i);
    ASSERT_EQ(s.balls.size(), 3u);
    EXPECT_NE(s.balls[0].color, s.balls[1].color);
    EXPECT_NE(s.balls[1].color, s.balls[2].color);
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = a + 1; b < 3; ++b) EXPECT_GT((s.balls[a].p0 - s.balls[b].p0).norm(), 2.0 * sim.ball.radius);
    for (const auto& b : s.balls) {
      EXPECT_GE(b.t_release, kFirstReleaseTime);
      EXPECT_LE(b.t_release, kFirstReleaseTime + sim.shots.release_spread);
    }
    EXPECT_LE(s.balls[1].t_release, s.balls[2].t_release) << "released in order";
  }
}

// A camera that cannot see the release ring gives an error naming the settings, not an endless loop.
TEST(Shots, ImpossibleReleaseIsAnError) {
  SimConfig sim;
  CameraConfig cam;
  cam.yaw_deg = 180.0;  // looking away from the felt
  EXPECT_THROW(makeShot(sim, cam, VisionConfig{}, 1, 0), std::runtime_error);
}

namespace {

/// Every effect of issue 15's "throws" on.
SimConfig throwsOn() {
  SimConfig sim;
  sim.shots.release_slip_min = 0.2;
  sim.shots.release_slip_max = 0.8;
  sim.shots.hand_time_min = 0.05;
  sim.shots.hand_time_max = 0.2;
  sim.shots.lying_balls_min = 1;
  sim.shots.lying_balls_max = 2;
  sim.ball.felt_tilt_max_deg = 1.0;
  sim.ball.seam_kick_max = 0.05;
  return sim;
}

}  // namespace

// The throws' effects draw from their own streams: turning them on leaves every draw of
// today's balls as it was, so with them off shots are what they were.
TEST(Shots, NewEffectsLeaveTodaysDrawsAlone) {
  const SimConfig off;
  const SimConfig on = throwsOn();
  for (int i = 0; i < 50; ++i) {
    const Shot a = makeShot(off, CameraConfig{}, VisionConfig{}, 1, i);
    const Shot b = makeShot(on, CameraConfig{}, VisionConfig{}, 1, i);
    ASSERT_EQ(a.balls.size(), 1u);
    ASSERT_EQ(b.balls.size(), 1u);
    EXPECT_EQ(a.balls[0].p0, b.balls[0].p0);
    EXPECT_EQ(a.balls[0].v0, b.balls[0].v0);
    EXPECT_EQ(a.balls[0].rolling_decel, b.balls[0].rolling_decel);
    EXPECT_EQ(a.balls[0].t_release, b.balls[0].t_release);
    EXPECT_EQ(a.balls[0].slip, 0.0);
    EXPECT_EQ(a.balls[0].v_spin0(), a.balls[0].v0);
    EXPECT_EQ(a.balls[0].hand_time, 0.0);
    EXPECT_TRUE(a.lying.empty());
    EXPECT_EQ(a.felt.g_slope, Vec2(0.0, 0.0));
    EXPECT_FALSE(a.felt.seam);
  }
}

// With every effect on, slips, hand times, tilt and seam are drawn in their ranges.
TEST(Shots, ThrowEffectsWithinRanges) {
  const SimConfig sim = throwsOn();
  double tilt_max = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Shot s = makeShot(sim, CameraConfig{}, VisionConfig{}, 2, i);
    for (const BallRelease& b : s.balls) {
      EXPECT_GE(b.slip, 0.2);
      EXPECT_LE(b.slip, 0.8);
      EXPECT_NEAR((b.v_spin0() - (1.0 - b.slip) * b.v0).norm(), 0.0, 1e-12);
      EXPECT_GE(b.hand_time, 0.05);
      EXPECT_LE(b.hand_time, 0.2);
    }
    const double g_s = s.felt.g_slope.norm();
    EXPECT_LE(g_s, 9.81 * std::sin(degToRad(1.0)) + 1e-12);
    tilt_max = std::max(tilt_max, g_s);
    ASSERT_TRUE(s.felt.seam);
    EXPECT_GE(s.felt.seam_x, sim.ball.seam_x_min);
    EXPECT_LE(s.felt.seam_x, sim.ball.seam_x_max);
    EXPECT_LE(std::abs(s.felt.seam_kick), sim.ball.seam_kick_max);
  }
  EXPECT_GT(tilt_max, 0.9 * 9.81 * std::sin(degToRad(1.0)));
}

// 1-3 balls per shot: every count turns up, each ball its own colour, releases in order.
TEST(Shots, BallsPerShotRange) {
  SimConfig sim;
  sim.shots.balls_per_shot_min = 1;
  sim.shots.balls_per_shot_max = 3;
  sim.shots.release_spread = 1.0;
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const Shot s = makeShot(sim, CameraConfig{}, VisionConfig{}, 1, i);
    ASSERT_GE(s.balls.size(), 1u);
    ASSERT_LE(s.balls.size(), 3u);
    ++counts[s.balls.size()];
    for (std::size_t k = 1; k < s.balls.size(); ++k) {
      EXPECT_NE(s.balls[k].color, s.balls[k - 1].color);
      EXPECT_GE(s.balls[k].t_release, s.balls[k - 1].t_release);
      EXPECT_LE(s.balls[k].t_release, kFirstReleaseTime + 1.0);
    }
  }
  for (int n = 1; n <= 3; ++n) EXPECT_GT(counts[n], 70) << n << " balls";
}

// Lying balls lie in their ring, on the felt, apart from each other and from every release point.
TEST(Shots, LyingBallsPlaced) {
  SimConfig sim;
  sim.shots.lying_balls_min = 2;
  sim.shots.lying_balls_max = 3;
  sim.shots.balls_per_shot_min = sim.shots.balls_per_shot_max = 2;
  const VisionConfig vision;
  for (int i = 0; i < 100; ++i) {
    const Shot s = makeShot(sim, CameraConfig{}, vision, 4, i);
    ASSERT_GE(s.lying.size(), 2u);
    ASSERT_LE(s.lying.size(), 3u);
    for (std::size_t k = 0; k < s.lying.size(); ++k) {
      const LyingBall& l = s.lying[k];
      EXPECT_GE(l.p.norm(), sim.shots.lying_distance_min);
      EXPECT_LE(l.p.norm(), sim.shots.lying_distance_max);
      EXPECT_TRUE(vision.volume.contains(Vec3(l.p.x(), l.p.y(), sim.ball.radius)));
      for (const BallRelease& b : s.balls) EXPECT_GT((b.p0 - l.p).norm(), 2.0 * sim.ball.radius);
      for (std::size_t j = 0; j < k; ++j) EXPECT_GT((s.lying[j].p - l.p).norm(), 2.0 * sim.ball.radius);
    }
  }
}

// A long arm's sweep reaches past lying_distance_min: lying balls are placed beyond it
// (none starts inside the arm), and a ring the sweep covers whole is an error naming the keys.
TEST(Shots, LyingBallsClearALongArm) {
  SimConfig sim;
  sim.shots.lying_balls_min = sim.shots.lying_balls_max = 2;
  ArmConfig arm;
  arm.upper_length = arm.fore_length = 0.35;
  const double keep_clear = lyingKeepClear(arm, sim.ball);
  ASSERT_GT(keep_clear, sim.shots.lying_distance_min);
  for (int i = 0; i < 50; ++i) {
    const Shot s = makeShot(sim, CameraConfig{}, VisionConfig{}, 4, i, keep_clear);
    ASSERT_EQ(s.lying.size(), 2u);
    for (const LyingBall& l : s.lying) EXPECT_GT(l.p.norm(), keep_clear);
  }
  // A ring of one radius beyond the sweep is a place.
  sim.shots.lying_distance_min = sim.shots.lying_distance_max = keep_clear + 0.5;
  EXPECT_EQ(makeShot(sim, CameraConfig{}, VisionConfig{}, 4, 0, keep_clear).lying.size(), 2u);
  sim.shots.lying_distance_min = 0.4;
  sim.shots.lying_distance_max = keep_clear - 0.01;
  try {
    (void)makeShot(sim, CameraConfig{}, VisionConfig{}, 4, 0, keep_clear);
    ADD_FAILURE() << "no room beyond the sweep, yet lying balls were placed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lying_distance_min/max"), std::string::npos) << e.what();
  }
}

// 6 m/s from 0.8 m: release points in view and the speed in range.
TEST(Shots, FastAndClose) {
  SimConfig sim;
  sim.shots.speed_min = 5.0;
  sim.shots.speed_max = 6.0;
  sim.shots.release_distance_min = 0.8;
  sim.shots.release_distance_max = 1.0;
  const CameraConfig cam;
  const Iso3 X_CW = cam.X_WC().inverse();
  for (int i = 0; i < 200; ++i) {
    const Shot s = makeShot(sim, cam, VisionConfig{}, 1, i);
    const BallRelease& b = s.balls[0];
    EXPECT_GE(b.p0.norm(), 0.8);
    EXPECT_LE(b.p0.norm(), 1.0);
    EXPECT_LE(b.speed, 6.0);
    EXPECT_TRUE(cam.color.inImage(cam.color.project(X_CW * Vec3(b.p0.x(), b.p0.y(), sim.ball.radius))));
  }
}

} // namespace gk
