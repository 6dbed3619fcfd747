#include "gk/processes/arm_node.hpp"

#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "gk/messages/convert.hpp"
#include "gk/sim/sim_servo_bus.hpp"

namespace gk {
namespace {

struct StatusListener {
  std::vector<msg::TimedArmStatus> heard;
  void on(const void* data, std::size_t size, const std::string&) {
    const msg::Decoded<msg::TimedArmStatus> s = msg::decodeArmStatus(data, size);
    if (s.value) heard.push_back(*s.value);
  }
};

// A plan over LCM moves the arm there and every cycle's status goes out; when plans stop
// for lcm.plan_timeout the arm goes home, and a new plan brings it back.
TEST(ArmNode, FollowsPlansAndGoesHomeWithout) {
  Config config;
  // memq: LCM's in-process provider, so the test is deterministic (no sockets, no drops);
  // the node and the test's peer share it.
  lcm::LCM bus_lcm("memq://");
  ASSERT_TRUE(bus_lcm.good());
  lcm::LCM& peer = bus_lcm;
  SimServoBus servos(config.arm);
  {
    SimServoBus scratch(config.arm);
    servos.reset(*ArmController(config.arm, scratch).readyAngles());  // the arm starts ready, as in a match
  }
  ArmNode node(config, bus_lcm, servos);
  StatusListener status;
  const LcmSubscription sub = subscribeLcm<StatusListener, &StatusListener::on>(peer, msg::kArmStatusChannel, &status);

  const Pose2 target{Vec2(0.16, 0.05), 0.0};
  const auto send_plan = [&] {
    const std::vector<std::uint8_t> p = msg::encodePlan(Plan{PlanTarget{target, 3, 1.0}}, 0);
    const long before = node.plansReceived();
    peer.publish(msg::kPlanChannel, p.data(), static_cast<unsigned>(p.size()));
    // The node's own status messages may be queued ahead of it: spin until it is in.
    for (int i = 0; i < 50 && node.plansReceived() == before; ++i) node.spinOnce(0.02);
    ASSERT_GT(node.plansReceived(), before);
  };
  const double dt = 1.0 / config.arm.control_rate;
  double t = 0.0;
  const auto run = [&](double seconds) {
    ArmStatus last;
    for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
      servos.setTime(t);
      last = node.cycle(t);
      servos.step(dt);
      t += dt;
    }
    return last;
  };
  send_plan();
  ArmStatus s = run(0.3);
  EXPECT_EQ(s.code, ArmStatusCode::Moving);
  EXPECT_FALSE(node.home());
  const ArmPose pose = forwardKinematics(ArmGeometry::from(config.arm), servos.truePositions());
  EXPECT_LT((pose.p_BPaddle - target.p).norm(), 0.01) << "the paddle went where the plan said";

  s = run(config.lcm.plan_timeout + 0.5);
  EXPECT_TRUE(node.home());
  EXPECT_NEAR(s.q_goal.shoulder, degToRad(config.arm.home.shoulder_deg), 1e-9);
  EXPECT_NEAR(s.q_goal.elbow, degToRad(config.arm.home.elbow_deg), 1e-9);

  send_plan();
  run(0.05);
  EXPECT_FALSE(node.home()) << "a new plan takes the arm back";

  node.spinOnce(0.0);
  EXPECT_GT(status.heard.size(), 10u);

  const char junk[] = "junk";
  peer.publish(msg::kPlanChannel, junk, sizeof junk);
  for (int i = 0; i < 50 && node.rejected() == 0; ++i) node.spinOnce(0.02);
  EXPECT_EQ(node.rejected(), 1);
}

} // namespace
} // namespace gk
