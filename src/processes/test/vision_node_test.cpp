#include "gk/processes/vision_node.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "gk/messages/convert.hpp"
#include "gk/sim/rgbd_camera.hpp"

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

} // namespace
} // namespace gk
