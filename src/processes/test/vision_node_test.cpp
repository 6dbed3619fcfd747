#include "gk/processes/vision_node.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "gk/messages/convert.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "gk/vision/calibration.hpp"

namespace gk {
namespace {

struct DetectionsHeard {
  std::vector<DetectionFrame> frames;
  void on(const void* data, std::size_t size, const std::string&) {
    const msg::Decoded<DetectionFrame> d = msg::decodeDetections(data, size);
    if (d.value) frames.push_back(*d.value);
  }
};

// A rendered D435 frame in on the frames LCM comes out as the ball's detection on the
// other, with the frame's camera, number and exposure time; a frame of a camera the
// configuration does not have, and one whose images disagree with the camera, are refused.
TEST(VisionNode, DetectsFramesFromLcm) {
  Config config;
  lcm::LCM bus("memq://");
  lcm::LCM frames("memq://");
  ASSERT_TRUE(bus.good() && frames.good());
  VisionNode node(config, bus, &frames);
  DetectionsHeard heard;
  const LcmSubscription sub = subscribeLcm<DetectionsHeard, &DetectionsHeard::on>(bus, msg::kDetectionsChannel, &heard);

  std::vector<BallState> balls(1);
  balls[0].color = BallColor::Orange;
  balls[0].p = Vec2(1.0, 0.05);
  const Scene scene{&balls, {}, config.sim.ball.radius};
  D435Renderer renderer(config.camera, config.sim);
  Rng rng(3);
  RgbdFrame frame;
  renderer.render(scene, 1.8e9 + 0.5, 17, rng, frame);
  frame.camera = config.camera.name;
  const auto send = [&](const RgbdFrame& f) {
    const std::vector<std::uint8_t> bytes = msg::encodeFrame(f, msg::utimeNow());
    frames.publish(msg::kFramesChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
    node.spinOnce(0.0);
    spinLcm(bus, 0.0);
  };
  send(frame);
  ASSERT_EQ(heard.frames.size(), 1u);
  EXPECT_EQ(heard.frames[0].camera, config.camera.name);
  EXPECT_EQ(heard.frames[0].frame_number, 17);
  EXPECT_EQ(heard.frames[0].t_exposure, 1.8e9 + 0.5);
  ASSERT_EQ(heard.frames[0].balls.size(), 1u);
  EXPECT_EQ(heard.frames[0].balls[0].color, BallColor::Orange);
  EXPECT_NEAR(heard.frames[0].balls[0].p_W.x(), 1.0, 0.01);
  EXPECT_NEAR(heard.frames[0].balls[0].p_W.y(), 0.05, 0.01);

  RgbdFrame other = frame;
  other.camera = "no-such-camera";
  send(other);
  RgbdFrame small = frame;
  small.color.resize(320, 240);
  send(small);
  EXPECT_EQ(heard.frames.size(), 1u);
  EXPECT_EQ(node.stats().frames, 1);
  EXPECT_EQ(node.stats().rejected, 2);
}

// A calibration on GK_CALIBRATION moves that camera for the frames after it: the same
// frame detected with the camera 10 cm further left puts the ball 10 cm further left.
TEST(VisionNode, TakesACalibrationFromLcm) {
  Config config;
  lcm::LCM bus("memq://");
  lcm::LCM frames("memq://");
  VisionNode node(config, bus, &frames);
  DetectionsHeard heard;
  const LcmSubscription sub = subscribeLcm<DetectionsHeard, &DetectionsHeard::on>(bus, msg::kDetectionsChannel, &heard);
  std::vector<BallState> balls(1);
  balls[0].color = BallColor::Blue;
  balls[0].p = Vec2(1.1, -0.1);
  D435Renderer renderer(config.camera, config.sim);
  Rng rng(5);
  RgbdFrame frame;
  renderer.render(Scene{&balls, {}, config.sim.ball.radius}, 1.0, 1, rng, frame);
  frame.camera = config.camera.name;
  const std::vector<std::uint8_t> f = msg::encodeFrame(frame, 1);
  frames.publish(msg::kFramesChannel, f.data(), static_cast<unsigned>(f.size()));
  node.spinOnce(0.0);

  CalibrationResult r;
  r.R_WC = config.camera.R_WC();
  r.p_WC = Vec3(config.camera.position[0], config.camera.position[1] + 0.1, config.camera.position[2]);
  r.roll = degToRad(config.camera.roll_deg);
  r.pitch = degToRad(config.camera.pitch_deg);
  r.yaw = degToRad(config.camera.yaw_deg);
  const std::vector<std::uint8_t> c = msg::encodeCalibration(config.camera.name, r, 2);
  bus.publish(msg::kCalibrationChannel, c.data(), static_cast<unsigned>(c.size()));
  const std::vector<std::uint8_t> other = msg::encodeCalibration("no-such-camera", r, 3);
  bus.publish(msg::kCalibrationChannel, other.data(), static_cast<unsigned>(other.size()));
  node.spinOnce(0.0);
  EXPECT_EQ(node.stats().calibrations, 1);
  ASSERT_NE(node.camera(config.camera.name), nullptr);
  EXPECT_NEAR(node.camera(config.camera.name)->position[1], config.camera.position[1] + 0.1, 1e-12);

  frames.publish(msg::kFramesChannel, f.data(), static_cast<unsigned>(f.size()));
  node.spinOnce(0.0);
  spinLcm(bus, 0.0);
  ASSERT_EQ(heard.frames.size(), 2u);
  ASSERT_EQ(heard.frames[0].balls.size(), 1u);
  ASSERT_EQ(heard.frames[1].balls.size(), 1u);
  const Vec3 moved = heard.frames[1].balls[0].p_W - heard.frames[0].balls[0].p_W;
  EXPECT_NEAR(moved.x(), 0.0, 1e-9);
  EXPECT_NEAR(moved.y(), 0.1, 1e-9);
}

} // namespace
} // namespace gk
