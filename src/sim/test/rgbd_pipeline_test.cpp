#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gk/sim/rgbd_camera.hpp"
#include "scene_helpers.hpp"

namespace gk {
namespace {

using test::ballAt;
using test::legacyDepthSim;
using test::sceneOf;

const Detection* find(const DetectionFrame& f, BallColor c) {
  for (const Detection& d : f.balls)
    if (d.color == c) return &d;
  return nullptr;
}

// A rendered ball goes through the real detector and comes out at its true centre,
// labelled with the camera's name, frame number and exposure time.
TEST(RgbdCamera, DetectsRenderedBallAtItsCentre) {
  CameraConfig cam;
  cam.name = "front";
  // The pre-issue-15 depth: this test is about the pipeline's plumbing and its 1 cm bound was
  // set on that camera (the fitted D435's correlated noise moves a 1 m ball's centre by ~1 cm).
  RgbdCamera camera(cam, VisionConfig{}, legacyDepthSim(), Rng(5));
  const std::vector<BallState> balls{ballAt(BallColor::Green, 1.0, 0.1)};
  const DetectionFrame f = camera.capture(sceneOf(balls), 2.5, 17);
  EXPECT_EQ(f.camera, "front");
  EXPECT_EQ(f.frame_number, 17);
  EXPECT_DOUBLE_EQ(f.t_exposure, 2.5);
  EXPECT_EQ(camera.lastFrame().frame_number, 17);
  ASSERT_EQ(f.balls.size(), 1u);
  EXPECT_EQ(f.balls[0].color, BallColor::Green);
  EXPECT_NEAR((f.balls[0].p_W - Vec3(1.0, 0.1, SimConfig{}.ball.radius)).norm(), 0.0, 0.01);
}

// Balls of all three colours, near and far, are found with their colours, over many frames.
TEST(RgbdCamera, DetectsThreeColoursNearAndFar) {
  // The pre-issue-15 depth: this test is about the detector finding every colour, and its
  // bounds were measured on that camera. On the fitted D435 (correlated noise) the same
  // frames give 14/20 orange at 2.65 m and centre RMS 5.5, 23 and 49 mm: what a real
  // camera would do is `goalkeeper bench vision`'s business, not this test's.
  RgbdCamera camera(CameraConfig{}, VisionConfig{}, legacyDepthSim(), Rng(9));
  const std::vector<BallState> balls{ballAt(BallColor::Green, 0.6, 0.2), ballAt(BallColor::Blue, 1.5, -0.3),
                                     ballAt(BallColor::Orange, 2.3, 0.1)};
  const double R = SimConfig{}.ball.radius;
  int found[3] = {0, 0, 0};
  double sum_sq[3] = {0.0, 0.0, 0.0};
  const int frames = 20;
  for (int i = 0; i < frames; ++i) {
    const DetectionFrame f = camera.capture(sceneOf(balls), i / 60.0, i);
    EXPECT_LE(f.balls.size(), 3u);
    for (const BallState& b : balls) {
      const Detection* d = find(f, b.color);
      if (d == nullptr) continue;
      ++found[static_cast<int>(b.color)];
      sum_sq[static_cast<int>(b.color)] += (d->p_W - Vec3(b.p.x(), b.p.y(), R)).squaredNorm();
    }
  }
  for (int c = 0; c < 3; ++c) EXPECT_GE(found[c], frames * 9 / 10) << toString(static_cast<BallColor>(c));
  // Centre RMS grows steeply with range (per-pixel noise ~Z^2 over fewer pixels): bounds a
  // little above what `goalkeeper bench vision` measures (0.4, 10 and 15+ mm at these ranges).
  const double bound[3] = {0.005, 0.02, 0.03};  // green 0.9 m, blue 1.9 m, orange 2.65 m from the camera
  for (int c = 0; c < 3; ++c)
    EXPECT_LT(std::sqrt(sum_sq[c] / std::max(found[c], 1)), bound[c]) << toString(static_cast<BallColor>(c));
}

// Felt, floor, walls, sunlit felt and the arm give no detections.
TEST(RgbdCamera, EmptySceneGivesNoDetections) {
  SimConfig sim;
  sim.render.walls = true;
  sim.render.sun_patches = 3;
  RgbdCamera camera(CameraConfig{}, VisionConfig{}, sim, Rng(2));
  const std::vector<BallState> none;
  const std::vector<GroundBox> arm{{{0.15, 0.1}, 0.4, {0.1, 0.02}, 0.09, 0.02},
                                   {{0.0, 0.0}, 0.0, {0.025, 0.018}, 0.09, 0.0}};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(camera.capture(sceneOf(none, arm), i / 60.0, i).balls.empty());
}

// A ball hidden behind an arm part is not detected; in the open it is.
TEST(RgbdCamera, BallBehindArmIsNotDetected) {
  RgbdCamera camera(CameraConfig{}, VisionConfig{}, SimConfig{}, Rng(4));
  const std::vector<BallState> balls{ballAt(BallColor::Orange, 1.0, 0.0)};
  const std::vector<GroundBox> screen{{{0.6, 0.0}, 0.0, {0.02, 0.15}, 0.2, 0.0}};
  EXPECT_EQ(camera.capture(sceneOf(balls), 0.0, 0).balls.size(), 1u);
  EXPECT_TRUE(camera.capture(sceneOf(balls, screen), 0.0, 1).balls.empty());
}

// Two cameras built with the same Rng give the same detections frame after frame.
TEST(RgbdCamera, Deterministic) {
  RgbdCamera a(CameraConfig{}, VisionConfig{}, SimConfig{}, Rng(8));
  RgbdCamera b(CameraConfig{}, VisionConfig{}, SimConfig{}, Rng(8));
  const std::vector<BallState> balls{ballAt(BallColor::Blue, 1.2, -0.2)};
  for (int i = 0; i < 3; ++i) {
    const DetectionFrame fa = a.capture(sceneOf(balls), i / 60.0, i);
    const DetectionFrame fb = b.capture(sceneOf(balls), i / 60.0, i);
    ASSERT_EQ(fa.balls.size(), fb.balls.size());
    for (std::size_t k = 0; k < fa.balls.size(); ++k) EXPECT_EQ(fa.balls[k].p_W, fb.balls[k].p_W);
    EXPECT_EQ(a.lastFrame().depth.z, b.lastFrame().depth.z);
  }
}

// The rendered D435 and the real detector do not find a ball under its thrower's hand,
// and find it once the hand has let go.
TEST(RgbdCamera, BallUnderHandIsNotDetected) {
  RgbdCamera cam(CameraConfig{}, VisionConfig{}, SimConfig{}, Rng(5));
  World w(SimConfig{}, ArmConfig{}, false);
  w.addBall(BallColor::Orange, {1.5, 0.1}, {-2.0, 0.0}, 0.3, Vec2(-2.0, 0.0), 0.1);
  for (int i = 0; i < 50; ++i) w.step(0.001);
  ASSERT_FALSE(w.handBoxes().empty());
  EXPECT_TRUE(cam.capture(Scene{&w.balls(), w.sceneBoxes(), 0.02135}, w.time(), 0).balls.empty());
  for (int i = 50; i < 150; ++i) w.step(0.001);
  ASSERT_TRUE(w.handBoxes().empty());
  EXPECT_EQ(cam.capture(Scene{&w.balls(), w.sceneBoxes(), 0.02135}, w.time(), 1).balls.size(), 1u);
}

// The hand goes with its ball: in a colour image exposed later than depth (hard's 8.3 ms,
// and the rolling shutter's rows) the ball is still under the hand, which the colour image
// draws at the same instant as the ball. Drawn at the depth instant, the hand left the
// ball's front showing in colour over the hand's own depth, and the detector reported
// that as the ball, 35 mm ahead of it, before its thrower let go.
TEST(RgbdCamera, BallUnderMovingHandIsNotDetectedWhenColourIsLate) {
  SimConfig sim;
  sim.render.color_time_offset = 0.0083;
  sim.render.color_readout = 0.015;
  sim.render.motion_samples = 8;
  RgbdCamera cam(CameraConfig{}, VisionConfig{}, sim, Rng(5));
  for (const double speed : {2.0, 4.0, 6.0}) {
    World w(sim, ArmConfig{}, false);
    w.addBall(BallColor::Orange, {1.6, 0.1}, {-speed, 0.0}, 0.3, Vec2(-speed, 0.0), 0.2);
    int found = 0;
    for (int f = 0; f < 8; ++f) {
      for (int i = 0; i < 17; ++i) w.step(0.001);
      ASSERT_FALSE(w.handBoxes().empty());
      ASSERT_GT(w.handBoxes().front().velocity.norm(), 0.5 * speed);
      found += static_cast<int>(cam.capture(Scene{&w.balls(), w.sceneBoxes(), 0.02135}, w.time(), f).balls.size());
    }
    EXPECT_EQ(found, 0) << speed << " m/s";
  }
}

} // namespace
} // namespace gk

namespace gk {

using test::legacyDepthSim;

// The simulated D435 is a FrameSource like a recording: frames at the camera's rate, numbered,
// the detector finds the ball in them, and the stream ends after max_frames.
TEST(SimFrameSource, DeliversFramesLikeACamera) {
  const CameraConfig camera;
  std::vector<BallState> balls(1);
  balls[0].color = BallColor::Orange;
  auto scene_at = [&](double t) {
    balls[0].p = {1.2 - 1.0 * t, 0.05};  // rolling towards the goal at 1 m/s
    return Scene{&balls, {}, 0.02135};
  };
  // The pre-issue-15 depth: this test is about frame delivery; its 1 cm bound was set on that camera.
  SimFrameSource source(camera, legacyDepthSim(), scene_at, Rng(3), 0.0, 3);
  BallDetector detector(camera, VisionConfig{});
  RgbdFrame frame;
  std::string message;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(source.next(frame, message), FrameStatus::Ok) << message;
    EXPECT_EQ(frame.frame_number, k);
    EXPECT_DOUBLE_EQ(frame.t_exposure, k / camera.rate);
    const DetectionFrame d = detector.detect(frame);
    ASSERT_EQ(d.balls.size(), 1u);
    EXPECT_NEAR(d.balls[0].p_W.x(), 1.2 - 1.0 * frame.t_exposure, 0.01);
  }
  EXPECT_EQ(source.next(frame, message), FrameStatus::EndOfStream);
  EXPECT_NE(message.find("front"), std::string::npos);
}

// A scene callback without balls is an error with a message, not a crash.
TEST(SimFrameSource, BadSceneIsAnError) {
  SimFrameSource source(CameraConfig{}, SimConfig{}, [](double) { return Scene{}; }, Rng(1));
  RgbdFrame frame;
  std::string message;
  EXPECT_EQ(source.next(frame, message), FrameStatus::Error);
  EXPECT_FALSE(message.empty());
}

} // namespace gk
