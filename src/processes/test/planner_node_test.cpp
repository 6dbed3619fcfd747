#include "gk/processes/planner_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "gk/messages/convert.hpp"
#include "gk/planner/ball_model.hpp"

namespace gk {
namespace {

struct Listener {
  std::vector<Plan> plans;
  std::vector<msg::WorldState> worlds;
  void onPlan(const void* data, std::size_t size, const std::string&) {
    const msg::Decoded<Plan> p = msg::decodePlan(data, size);
    if (p.value) plans.push_back(*p.value);
  }
  void onWorld(const void* data, std::size_t size, const std::string&) {
    const msg::Decoded<msg::WorldState> w = msg::decodeWorld(data, size);
    if (w.value) worlds.push_back(*w.value);
  }
};

// Detections in over LCM, a plan and a world state out for every frame; junk on the
// detections channel is refused and counted, and the node keeps planning.
TEST(PlannerNode, PlansOverLcm) {
  Config config;
  // memq: LCM's in-process provider, so the test is deterministic (no sockets, no drops);
  // the node and the test's peer share it.
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  double now = 0.0;
  PlannerNode node(config, bus, [&] { return now; });
  lcm::LCM& peer = bus;
  Listener heard;
  const LcmSubscription plans = subscribeLcm<Listener, &Listener::onPlan>(peer, msg::kPlanChannel, &heard);
  const LcmSubscription worlds = subscribeLcm<Listener, &Listener::onWorld>(peer, msg::kWorldChannel, &heard);

  const RollingBall ball{0.0, Vec2(2.0, 0.1), Vec2(-2.5, 0.0), 0.3};
  constexpr int kFrames = 20;
  for (int k = 0; k < kFrames; ++k) {
    DetectionFrame f;
    f.camera = "front";
    f.frame_number = k;
    f.t_exposure = k / 60.0;
    Detection d;
    d.color = BallColor::Blue;
    d.p_W = Vec3(ball.position(f.t_exposure).x(), ball.position(f.t_exposure).y(), 0.021);
    d.cov_W = Mat3::Identity() * 1e-6;
    f.balls.push_back(d);
    now = f.t_exposure + 0.04;
    const std::vector<std::uint8_t> bytes = msg::encodeDetections(f, std::llround(now * 1e6));
    peer.publish(msg::kDetectionsChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
    if (k == 10) {
      const char junk[] = "not a detections_t";
      peer.publish(msg::kDetectionsChannel, junk, sizeof junk);
    }
    node.spinOnce(0.0);
  }
  node.spinOnce(0.0);
  EXPECT_EQ(node.stats().frames, kFrames);
  EXPECT_EQ(node.stats().rejected, 1);
  ASSERT_EQ(heard.plans.size(), static_cast<std::size_t>(kFrames));
  ASSERT_FALSE(heard.worlds.empty());
  EXPECT_EQ(heard.worlds.back().balls.size(), 1u);
  ASSERT_TRUE(heard.plans.back().target);
  EXPECT_NE(heard.plans.back().target->ball_id, 0) << "it goes for the ball";
}

/// The plans a node publishes for a fixed stream of detections, its own clock at `offset` seconds from the stream's.
std::vector<Plan> plansFor(double offset) {
  Config config;
  lcm::LCM bus("memq://");
  PlannerNode node(config, bus, [&] { return offset; });
  Listener heard;
  const LcmSubscription plans = subscribeLcm<Listener, &Listener::onPlan>(bus, msg::kPlanChannel, &heard);
  const RollingBall ball{0.0, Vec2(2.0, -0.05), Vec2(-3.0, 0.2), 0.3};
  for (int k = 0; k < 30; ++k) {
    DetectionFrame f;
    f.camera = "front";
    f.frame_number = k;
    f.t_exposure = 1000.0 + k / 60.0;
    Detection d;
    d.color = BallColor::Orange;
    const Vec2 p = ball.position(k / 60.0);
    d.p_W = Vec3(p.x(), p.y(), 0.021);
    d.cov_W = Mat3::Identity() * 1e-6;
    f.balls.push_back(d);
    const std::vector<std::uint8_t> bytes = msg::encodeDetections(f, std::llround((f.t_exposure + 0.045) * 1e6));
    bus.publish(msg::kDetectionsChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
    node.spinOnce(0.0);
  }
  return heard.plans;
}

// A node plans on the messages' own times, not on when it happens to hear them: a log
// played back hours later gives the same plans (what lcm-logplayer into the planner needs).
TEST(PlannerNode, DecisionsDependOnlyOnTheMessages) {
  const std::vector<Plan> live = plansFor(1000.5);
  const std::vector<Plan> later = plansFor(1e9);
  ASSERT_EQ(live.size(), later.size());
  int targets = 0;
  for (std::size_t i = 0; i < live.size(); ++i) {
    ASSERT_EQ(live[i].target.has_value(), later[i].target.has_value()) << "plan " << i;
    if (!live[i].target) continue;
    ++targets;
    EXPECT_EQ(live[i].target->paddle.p, later[i].target->paddle.p) << "plan " << i;
    EXPECT_EQ(live[i].target->paddle.theta, later[i].target->paddle.theta) << "plan " << i;
    EXPECT_EQ(live[i].target->t_arrival, later[i].target->t_arrival) << "plan " << i;
  }
  EXPECT_GT(targets, 10) << "the ball threatens the goal, so most frames have a target";
}

} // namespace
} // namespace gk
