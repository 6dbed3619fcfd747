#include "gk/sim/camera_model.hpp"

#include <gtest/gtest.h>

namespace gk {
namespace {

BallState ballAt(double x, double y, int id = 1) {
  BallState b;
  b.id = id;
  b.p = {x, y};
  return b;
}

DetectionCamera perfectCamera(const CameraConfig& cam = CameraConfig{}) {
  CameraModelConfig m;
  m.miss_probability = 0.0;
  m.depth_noise_scale = 0.0;
  m.lateral_noise_px = 0.0;
  return DetectionCamera(cam, VisionConfig{}, m, Rng(1));
}

}  // namespace

// A ball in front of the camera is reported at its centre, one radius above the ground.
TEST(DetectionCamera, ReportsVisibleBall) {
  auto cam = perfectCamera();
  std::vector<BallState> balls{ballAt(1.0, 0.1)};
  Scene scene{&balls, {}, 0.02135};
  const DetectionFrame f = cam.capture(scene, 0.5, 7);
  ASSERT_EQ(f.balls.size(), 1u);
  EXPECT_NEAR((f.balls[0].p_W - Vec3(1.0, 0.1, 0.02135)).norm(), 0.0, 1e-9);
  EXPECT_EQ(f.frame_number, 7);
  EXPECT_DOUBLE_EQ(f.t_exposure, 0.5);
  EXPECT_DOUBLE_EQ(f.balls[0].quality, 1.0);
}

// Outside the colour image (too far to the side, or below the bottom edge near the base) nothing is reported.
TEST(DetectionCamera, FieldOfView) {
  auto cam = perfectCamera();
  std::vector<BallState> balls{ballAt(1.0, 1.0), ballAt(0.05, 0.0, 2)};
  Scene scene{&balls, {}, 0.02135};
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 0), 0.0);  // 55 degree wide image: y = 1 at 1.33 m is outside
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 1), 0.0);  // the image's bottom edge meets the ball-centre plane at x ~ 0.07 m
  EXPECT_TRUE(cam.capture(scene, 0.0, 0).balls.empty());
}

// A ball directly behind another, as the camera looks, is hidden; one beside it is not.
TEST(DetectionCamera, OcclusionByBall) {
  CameraConfig c;
  c.pitch_deg = 0.0;
  c.position = {-0.33, 0.0, 0.02135};  // level with the ball centres
  auto cam = perfectCamera(c);
  std::vector<BallState> balls{ballAt(1.0, 0.0, 1), ballAt(1.3, 0.0, 2), ballAt(1.3, 0.2, 3)};
  Scene scene{&balls, {}, 0.02135};
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 0), 1.0);
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 1), 0.0);
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 2), 1.0);
  const DetectionFrame f = cam.capture(scene, 0.0, 0);
  EXPECT_EQ(f.balls.size(), 2u);
}

// From the report's 0.35 m high mount, a ball 0.3 m behind another is seen over it.
TEST(DetectionCamera, SeenOverNearerBall) {
  auto cam = perfectCamera();
  std::vector<BallState> balls{ballAt(1.0, 0.0, 1), ballAt(1.3, 0.0, 2)};
  Scene scene{&balls, {}, 0.02135};
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 1), 1.0);
}

// The arm between the camera and a ball hides it; a part too low to cut the line of sight does not.
TEST(DetectionCamera, OcclusionByArm) {
  auto cam = perfectCamera();
  std::vector<BallState> balls{ballAt(0.5, 0.0)};
  // A wall across the view at x = 0.3 m, higher than the line of sight there (about 0.1 m).
  Scene scene{&balls, {GroundBox{{0.3, 0.0}, 0.0, {0.01, 0.2}, 0.2}}, 0.02135};
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 0), 0.0);
  scene.arm[0].height = 0.03;
  EXPECT_DOUBLE_EQ(cam.visibleFraction(scene, 0), 1.0);
}

// The range noise is Intel's RMS model averaged over the ball's depth pixels: at range z it is
// depth_noise_scale * depthRms(z) / sqrt(pi (fx R / z)^2), eight times larger at 2 m than at 1 m.
TEST(DetectionCamera, RangeNoiseFollowsDepthRms) {
  CameraConfig c;
  c.pitch_deg = 0.0;
  c.position = {0.0, 0.0, 0.02135};  // level with the ball centres: range is x
  CameraModelConfig m;
  m.miss_probability = 0.0;
  m.lateral_noise_px = 0.0;
  DetectionCamera cam(c, VisionConfig{}, m, Rng(5));
  std::vector<double> rms_at;
  for (double range : {1.0, 2.0}) {
    const double r_px = c.depth.fx * 0.02135 / range;
    const double expected = m.depth_noise_scale * depthRms(c, range) / std::sqrt(kPi * r_px * r_px);
    std::vector<BallState> balls{ballAt(range, 0.0)};
    Scene scene{&balls, {}, 0.02135};
    double sum = 0.0, sum_sq = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const auto f = cam.capture(scene, 0.0, i);
      ASSERT_EQ(f.balls.size(), 1u);
      const double e = f.balls[0].p_W.x() - range;
      sum += e;
      sum_sq += e * e;
    }
    const double rms = std::sqrt(sum_sq / n);
    EXPECT_NEAR(sum / n, 0.0, 4.0 * expected / std::sqrt(n));
    EXPECT_NEAR(rms, expected, 0.05 * expected);
    rms_at.push_back(rms);
  }
  EXPECT_NEAR(rms_at[1] / rms_at[0], 8.0, 0.8);
}

// A ball too far away to cover min_depth_pixels is not detected: the detector could not find it.
TEST(DetectionCamera, TooFewDepthPixels) {
  auto cam = perfectCamera();
  std::vector<BallState> near_ball{ballAt(2.4, 0.0)}, far_ball{ballAt(3.3, 0.0)};
  EXPECT_EQ(cam.capture(Scene{&near_ball, {}, 0.02135}, 0.0, 0).balls.size(), 1u);
  EXPECT_TRUE(cam.capture(Scene{&far_ball, {}, 0.02135}, 0.0, 0).balls.empty());
}

// A soft reach: a ball covering exactly min_depth_pixels is found in half the frames, one
// covering many more in every frame.
TEST(DetectionCamera, SoftReachIsALogisticInDepthPixels) {
  const CameraConfig c;
  const double R = 0.02135;
  const Vec3 c_C = c.X_WC().inverse() * Vec3(2.2, 0.0, R);
  const double r_px = c.depth.fx * R / c_C.z();
  CameraModelConfig m;
  m.miss_probability = 0.0;
  m.min_depth_pixels = kPi * r_px * r_px;
  m.min_depth_pixels_width = 3.0;
  DetectionCamera cam(c, VisionConfig{}, m, Rng(11));
  std::vector<BallState> at_half{ballAt(2.2, 0.0)}, near_ball{ballAt(1.0, 0.0)};
  int seen = 0, seen_near = 0;
  for (int i = 0; i < 4000; ++i) {
    seen += static_cast<int>(cam.capture(Scene{&at_half, {}, R}, 0.0, i).balls.size());
    seen_near += static_cast<int>(cam.capture(Scene{&near_ball, {}, R}, 0.0, i).balls.size());
  }
  EXPECT_NEAR(seen / 4000.0, 0.5, 0.03);
  EXPECT_EQ(seen_near, 4000);
}

// With the blur misses on, the run's colour-depth offset lengthens the blur: a fast ball low
// in the image (near) is missed more when colour is exposed after depth than without offset.
TEST(DetectionCamera, ColourOffsetAddsBlurMisses) {
  SimConfig sim;
  sim.camera_model.miss_probability = 0.0;
  sim.camera_model.blur_exposure = 0.00645;
  sim.camera_model.miss_blur_half_px = 26.0;
  sim.camera_model.miss_blur_width_px = 4.0;
  sim.render.color_readout = 0.015;
  BallState b = ballAt(0.6, 0.0);
  b.v = {-4.0, 0.0};
  std::vector<BallState> balls{b};
  const auto seen = [&](double offset) {
    sim.render.color_time_offset = offset;
    DetectionCamera cam(CameraConfig{}, VisionConfig{}, sim, Rng(12));
    int n = 0;
    for (int i = 0; i < 2000; ++i) n += static_cast<int>(cam.capture(Scene{&balls, {}, 0.02135}, 0.0, i).balls.size());
    return n;
  };
  const int none = seen(0.0), late = seen(0.0083);
  EXPECT_LT(late, none - 200);
}

// Balls are missed at the configured rate.
TEST(DetectionCamera, MissProbability) {
  CameraModelConfig m;
  m.miss_probability = 0.2;
  DetectionCamera cam(CameraConfig{}, VisionConfig{}, m, Rng(9));
  std::vector<BallState> balls{ballAt(1.0, 0.0)};
  Scene scene{&balls, {}, 0.02135};
  int seen = 0;
  for (int i = 0; i < 5000; ++i) seen += static_cast<int>(cam.capture(scene, 0.0, i).balls.size());
  EXPECT_NEAR(seen / 5000.0, 0.8, 0.02);
}

// A thrown ball under its thrower's hand is not detected; once the hand lets go it is.
TEST(DetectionCamera, HiddenByHandUntilItLetsGo) {
  auto cam = perfectCamera();
  World w(SimConfig{}, ArmConfig{}, false);
  w.addBall(BallColor::Orange, {1.5, 0.1}, {-2.0, 0.0}, 0.3, Vec2(-2.0, 0.0), 0.1);
  int frames_under_hand = 0, seen_under_hand = 0, frames_after = 0, seen_after = 0;
  for (int i = 1; i <= 200; ++i) {
    w.step(0.001);
    if (i % 10 != 0) continue;
    const Scene scene{&w.balls(), w.sceneBoxes(), 0.02135};
    const int n = static_cast<int>(cam.capture(scene, w.time(), i).balls.size());
    if (!w.handBoxes().empty()) {
      ++frames_under_hand;
      seen_under_hand += n;
      EXPECT_LT(cam.visibleFraction(scene, 0), 0.5) << "t " << w.time();
    } else {
      ++frames_after;
      seen_after += n;
    }
  }
  EXPECT_GE(frames_under_hand, 9);  // t = 0.01 ... 0.09 s at least
  EXPECT_EQ(seen_under_hand, 0);
  EXPECT_GE(frames_after, 10);
  EXPECT_EQ(seen_after, frames_after);
}

} // namespace gk

namespace gk {

// Bursty misses keep the long-run miss rate and have the configured lag-1 correlation; a ball's first frame misses at the long-run rate.
TEST(DetectionCamera, MissesInBursts) {
  CameraModelConfig m;
  m.miss_probability = 0.2;
  m.miss_correlation = 0.6;
  // Built in place: copying a BallState with unset optionals trips GCC 12's -Wmaybe-uninitialized at -O1.
  std::vector<BallState> balls(1);
  balls[0].id = 1;
  balls[0].p = {1.0, 0.0};
  const Scene scene{&balls, {}, 0.02135};
  DetectionCamera cam(CameraConfig{}, VisionConfig{}, m, Rng(3));
  std::vector<double> miss;
  for (int k = 0; k < 40000; ++k) miss.push_back(cam.capture(scene, k / 60.0, k).balls.empty() ? 1.0 : 0.0);
  double mean = 0.0;
  for (const double x : miss) mean += x;
  mean /= static_cast<double>(miss.size());
  double c0 = 0.0;
  double c1 = 0.0;
  for (std::size_t k = 0; k + 1 < miss.size(); ++k) {
    c0 += (miss[k] - mean) * (miss[k] - mean);
    c1 += (miss[k] - mean) * (miss[k + 1] - mean);
  }
  EXPECT_NEAR(mean, 0.2, 0.01);
  EXPECT_NEAR(c1 / c0, 0.6, 0.03);
  // First sightings: fresh cameras, one frame each.
  int first_missed = 0;
  for (std::uint64_t s = 0; s < 4000; ++s) {
    DetectionCamera fresh(CameraConfig{}, VisionConfig{}, m, Rng(100 + s));
    first_missed += fresh.capture(scene, 0.0, 0).balls.empty() ? 1 : 0;
  }
  EXPECT_NEAR(first_missed / 4000.0, 0.2, 0.02);
}

} // namespace gk
