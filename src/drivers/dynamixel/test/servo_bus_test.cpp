// The arm's ServoBus over the emulated servos: bring-up, the control cycle and its bus
// time, the error paths, and equivalence with the simulator's direct bus.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "gk/arm/controller.hpp"
#include "gk/drivers/dynamixel/emulated_arm_bus.hpp"
#include "gk/drivers/dynamixel/memory_transport.hpp"
#include "gk/drivers/dynamixel/protocol1.hpp"
#include "gk/drivers/dynamixel/servo_bus.hpp"

namespace gk::dxl {
namespace {

/// What gk::SimServoBus does (src/sim/sim_servo_bus.cpp), restated on gk::ServoMotion so
/// that this test does not pull in the simulator.
struct DirectBus {
  std::array<ServoMotion, 3> servos;
  double t = 0.0;
  explicit DirectBus(const ArmConfig& a)
      : servos{ServoMotion(servoModelData(a.shoulder.model), a.shoulder),
               ServoMotion(servoModelData(a.elbow.model), a.elbow), ServoMotion(servoModelData(a.wrist.model), a.wrist)} {}
  void write(const JointAngles& q) {
    for (int i = 0; i < 3; ++i) servos[static_cast<std::size_t>(i)].command(t, q[i]);
  }
  JointAngles read() const {
    return {servos[0].presentPosition(), servos[1].presentPosition(), servos[2].presentPosition()};
  }
  JointAngles truth() const { return {servos[0].position(), servos[1].position(), servos[2].position()}; }
  void step(double dt) {
    for (ServoMotion& s : servos) s.step(t, dt);
  }
};

TEST(DynamixelServoBus, BringUpConfiguresEveryServo) {
  const ArmConfig arm;
  EmulatedArmBus bus(arm);
  for (int j = 0; j < 3; ++j) {
    const EmulatedServo& s = bus.servo(j);
    EXPECT_EQ(s.value("return_delay_time"), 0);
    EXPECT_EQ(s.value("torque_enable"), 1);
    EXPECT_EQ(s.value("moving_speed"), 0);
    const auto [lo, hi] = bus.driver().tickLimits(j);
    EXPECT_EQ(s.value("cw_angle_limit"), lo);
    EXPECT_EQ(s.value("ccw_angle_limit"), hi);
  }
  // Shoulder 180 -+ 110 deg on 0.0879 deg ticks; wrist 150 - 150 .. 150 + 149.7 deg on 0.293 deg ticks.
  EXPECT_EQ(bus.driver().tickLimits(0), std::make_pair(797, 3299));
  EXPECT_EQ(bus.driver().tickLimits(2), std::make_pair(0, 1022));  // 149.7 deg is just short of tick 1023 (299.71 deg)
  // The defaults' bands are the servos' defaults: P 32 (22.5 deg), compliance slope 32 (9.4 deg).
  EXPECT_EQ(bus.servo(0).value("p_gain"), 32);
  EXPECT_EQ(bus.servo(2).value("cw_compliance_slope"), 32);
  EXPECT_EQ(bus.servo(2).value("ccw_compliance_slope"), 32);

  // MX-28s on 2.0 firmware: position mode, position limits, P gain for the same band
  // (128 x 885 / 256 ticks, an estimate; see servo_bus.cpp).
  EmulatedArmBusOptions o;
  o.mx28_protocol = Protocol::V2;
  EmulatedArmBus bus2(arm, o);
  for (int j = 0; j < 2; ++j) {
    const EmulatedServo& s = bus2.servo(j);
    EXPECT_EQ(s.model().kind, ModelKind::MX28V2);
    EXPECT_EQ(s.value("operating_mode"), 3);
    EXPECT_EQ(s.value("min_position_limit"), bus2.driver().tickLimits(j).first);
    EXPECT_EQ(s.value("max_position_limit"), bus2.driver().tickLimits(j).second);
    EXPECT_EQ(s.value("profile_velocity"), 0);
    EXPECT_EQ(s.value("position_p_gain"), 443);
    EXPECT_EQ(s.value("return_delay_time"), 0);
    EXPECT_EQ(s.value("torque_enable"), 1);
  }
  EXPECT_EQ(bus2.servo(2).model().kind, ModelKind::AX12A);
}

// On 2.0 the driver arms each MX-28's Bus Watchdog at bring-up (arm.bus_watchdog_ms, 100 ms
// = 5 steps; the 1.0 AX-12A has none). A loop cycling at 200 Hz never trips it; a loop
// silent for 0.3 s does, the servos stop, and within watchdog_check_cycles cycles the
// driver reports it naming the joint, re-arms, and goals are followed again.
TEST(DynamixelServoBus, ArmsTheBusWatchdogAndRecoversFromATrip) {
  const ArmConfig arm;
  EmulatedArmBusOptions o;
  o.mx28_protocol = Protocol::V2;
  EmulatedArmBus bus(arm, o);
  EXPECT_EQ(bus.servo(0).value("bus_watchdog"), 5);
  EXPECT_EQ(bus.servo(1).value("bus_watchdog"), 5);
  EXPECT_EQ(bus.servo(2).model().find("bus_watchdog"), nullptr);
  double t = 0.0;
  JointAngles q;
  int errors = 0;
  std::string detail;
  const auto cycles = [&](int n, const JointAngles& goal) {
    for (int k = 0; k < n; ++k) {
      bus.setTime(t);
      const BusResult r = bus.readPositions(q);
      if (!r.ok()) {
        ++errors;
        detail = r.detail;
      }
      EXPECT_TRUE(bus.writeGoals(goal).ok());
      bus.step(0.005);
      t += 0.005;
    }
  };
  cycles(100, {0.0, 0.0, 0.0});
  EXPECT_EQ(errors, 0) << detail;
  EXPECT_EQ(bus.servo(0).value("bus_watchdog"), 5);
  // The loop stalls for 0.3 s: the servos hear nothing and stop.
  for (int k = 0; k < 60; ++k) {
    bus.setTime(t);
    bus.step(0.005);
    t += 0.005;
  }
  EXPECT_EQ(bus.servo(0).value("bus_watchdog"), -1);
  EXPECT_EQ(bus.servo(1).value("bus_watchdog"), -1);
  cycles(30, {0.5, 0.3, 0.0});
  EXPECT_EQ(errors, 1);
  EXPECT_NE(detail.find("shoulder"), std::string::npos) << detail;
  EXPECT_NE(detail.find("bus watchdog tripped"), std::string::npos) << detail;
  EXPECT_EQ(bus.servo(0).value("bus_watchdog"), 5);
  cycles(200, {0.5, 0.3, 0.0});
  EXPECT_NEAR(bus.truePositions()[0], 0.5, 0.01);
  EXPECT_NEAR(bus.truePositions()[1], 0.3, 0.01);
  EXPECT_EQ(errors, 1);
  // An orderly torque off disarms it: it lives in RAM until a power cycle.
  EXPECT_TRUE(bus.driver().setTorque(false).ok());
  EXPECT_EQ(bus.servo(0).value("bus_watchdog"), 0);
  // A watchdog under three control cycles is refused where the protocol is known.
  ArmConfig slow = arm;
  slow.control_rate = 20.0;  // 50 ms cycles: 100 ms is two of them
  EXPECT_THROW(EmulatedArmBus(slow, o), std::invalid_argument);
  EXPECT_NO_THROW(EmulatedArmBus(slow, EmulatedArmBusOptions{}));  // 1.0: no watchdog to mind
}

// The last word's bytes (torqueOffPackets) switch torque off on every servo, on 1.0 and on a
// bus mixing 2.0 MX-28s with the 1.0 AX-12A; sent twice, as the last word sends them, they
// get through even behind half a packet the dying process left on the line.
TEST(DynamixelServoBus, TorqueOffPacketsReleaseEveryServo) {
  const ArmConfig arm;
  for (const Protocol mx : {Protocol::V1, Protocol::V2}) {
    for (const bool cut : {false, true}) {
      EmulatedArmBusOptions o;
      o.mx28_protocol = mx;
      EmulatedArmBus bus(arm, o);
      for (int j = 0; j < 3; ++j) ASSERT_EQ(bus.servo(j).value("torque_enable"), 1);
      InMemoryTransport link(bus.emulator());
      std::vector<std::uint8_t> bytes;
      if (cut) {
        // The first half of a goal SYNC_WRITE, as a crash mid-write leaves it.
        const std::vector<std::uint8_t> ids{1, 2, 3}, goals(6, 0x10);
        const std::vector<std::uint8_t> goal = p1::syncWrite(30, 2, ids, goals);
        bytes.assign(goal.begin(), goal.begin() + static_cast<std::ptrdiff_t>(goal.size() / 2));
      }
      const std::vector<std::uint8_t> word = bus.driver().torqueOffPackets();
      ASSERT_FALSE(word.empty());
      bytes.insert(bytes.end(), word.begin(), word.end());
      bytes.insert(bytes.end(), word.begin(), word.end());
      ASSERT_TRUE(link.write(bytes));
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(bus.servo(j).value("torque_enable"), 0) << "joint " << j << (mx == Protocol::V2 ? ", 2.0" : ", 1.0")
                                                          << (cut ? ", behind half a packet" : "");
    }
  }
}

TEST(DynamixelServoBus, GoalsAndPositionsMapThroughOffsetAndDirection) {
  ArmConfig arm;
  arm.elbow.direction = -1;
  arm.elbow.zero_offset_deg = 200.0;
  EmulatedArmBus bus(arm);
  const JointAngles goal{degToRad(30.0), degToRad(-45.0), degToRad(20.0)};
  ASSERT_TRUE(bus.writeGoals(goal).ok());
  EXPECT_EQ(bus.servo(0).value("goal_position"), std::lround((180.0 + 30.0) / (360.0 / 4096.0)));
  EXPECT_EQ(bus.servo(1).value("goal_position"), std::lround((200.0 + 45.0) / (360.0 / 4096.0)));
  EXPECT_EQ(bus.servo(2).value("goal_position"), std::lround((150.0 + 20.0) / (300.0 / 1024.0)));
  for (int k = 0; k < 400; ++k) {
    bus.setTime(k * 5e-3);
    bus.step(5e-3);
  }
  JointAngles q;
  ASSERT_TRUE(bus.readPositions(q).ok());
  for (int j = 0; j < 3; ++j) {
    const double tick = bus.driver().model(j).data().radPerTick();
    EXPECT_NEAR(q[j], goal[j], 0.5 * tick + 1e-12) << j;
    EXPECT_NEAR(bus.truePositions()[j], goal[j], 1.0 * tick) << j;
  }
  // Goals beyond a limit stop at the last tick inside it.
  ASSERT_TRUE(bus.writeGoals({degToRad(170.0), 0.0, degToRad(-170.0)}).ok());
  EXPECT_EQ(bus.servo(0).value("goal_position"), bus.driver().tickLimits(0).second);
  EXPECT_EQ(bus.servo(2).value("goal_position"), 0);
}

/// Runs the same goal sequence on both buses and compares.
void compareWithDirectBus(bool goals_wait_for_bus, double tolerance) {
  const ArmConfig arm;
  EmulatedArmBusOptions o;
  o.goals_wait_for_bus = goals_wait_for_bus;
  EmulatedArmBus emulated(arm, o);
  DirectBus direct(arm);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  const double dt = 1.0 / arm.control_rate;
  JointAngles goal{};
  for (int k = 0; k < 600; ++k) {
    const double t = k * dt;
    emulated.setTime(t);
    direct.t = t;
    JointAngles a;
    ASSERT_TRUE(emulated.readPositions(a).ok());
    const JointAngles b = direct.read();
    if (k % 40 == 0) goal = {angle(rng), angle(rng), angle(rng)};
    ASSERT_TRUE(emulated.writeGoals(goal).ok());
    direct.write(goal);
    emulated.step(dt);
    direct.step(dt);
    for (int j = 0; j < 3; ++j) {
      if (tolerance == 0.0) {
        ASSERT_EQ(a[j], b[j]) << "cycle " << k << " joint " << j;
        ASSERT_EQ(emulated.truePositions()[j], direct.truth()[j]) << "cycle " << k << " joint " << j;
      } else {
        ASSERT_NEAR(emulated.truePositions()[j], direct.truth()[j], tolerance) << "cycle " << k << " joint " << j;
      }
    }
  }
}

TEST(EmulatedArmBus, IsExactlyTheDirectBusWhenGoalsActAtTheSetTime) { compareWithDirectBus(false, 0.0); }

TEST(EmulatedArmBus, GoalsWaitingForTheBusLagByUnderAMillisecond) {
  // Goals act 0.65 ms later (the cycle's bus time), and gk::ServoMotion applies them
  // at its next 0.25 ms sub-step: trajectories shifted by at most 0.9 ms differ by at
  // most the top speed (no-load, 6.2 rad/s for the AX-12A) times that.
  compareWithDirectBus(true, 6.2 * (0.65e-3 + 0.25e-3));
}

/// Bus time of one control cycle (positions read, goals written) by the emulator's
/// byte-time accounting.
double cycleBusTime(const ArmConfig& arm, Protocol mx) {
  EmulatedArmBusOptions o;
  o.mx28_protocol = mx;
  EmulatedArmBus bus(arm, o);
  bus.setTime(1.0);
  JointAngles q;
  EXPECT_TRUE(bus.readPositions(q).ok());
  EXPECT_TRUE(bus.writeGoals({0.1, 0.2, 0.3}).ok());
  return bus.busClock() - 1.0;
}

TEST(EmulatedArmBus, ControlCycleBusTimeAt1Mbps) {
  // By hand, at 1 Mbps (10 us a byte) with Return Delay Time 0:
  //  - the report's arm, MX-28, MX-28, AX-12A on 1.0. SYNC_WRITE of three 2-byte goals:
  //    FF FF FE LEN 83 addr len + 3 x (id lo hi) + CHK = 17 bytes. The AX-12A has no
  //    BULK_READ, so three READs: 8 bytes out, 8 back each = 48. 65 bytes = 650 us.
  //  - MX-28s on 2.0, AX-12A on 1.0: 2.0 SYNC_WRITE of two 4-byte goals 24 bytes, 1.0
  //    SYNC_WRITE of one 11, 2.0 SYNC_READ 16 + two 15-byte statuses, one 1.0 READ 16.
  //    97 bytes = 970 us.
  //  - three MX-28 on 1.0: SYNC_WRITE 17, BULK_READ 6 + 3 x 3 + 1 = 16, three 8-byte
  //    statuses 24. 57 bytes = 570 us.
  //  - three MX-28 on 2.0: SYNC_WRITE 8 + 4 + 3 x 5 + 2 = 29, SYNC_READ 8 + 4 + 3 + 2 =
  //    17, three 15-byte statuses 45. 91 bytes = 910 us.
  // All inside the 1.5 ms the issue asks for. Real buses add the servos' processing
  // time between packets and the USB adapter's latency, which this does not count.
  ArmConfig arm;
  const double report_arm = cycleBusTime(arm, Protocol::V1);
  const double mixed = cycleBusTime(arm, Protocol::V2);
  arm.wrist.model = ServoModelId::MX28;
  arm.wrist.zero_offset_deg = 180.0;
  const double mx1 = cycleBusTime(arm, Protocol::V1);
  const double mx2 = cycleBusTime(arm, Protocol::V2);
  std::printf("control cycle bus time at 1 Mbps, return delay 0:\n"
              "  MX-28 x2 + AX-12A, all 1.0   %.0f us\n"
              "  MX-28 (2.0) x2 + AX-12A (1.0) %.0f us\n"
              "  MX-28 x3 on 1.0 (BULK_READ)  %.0f us\n"
              "  MX-28 x3 on 2.0 (SYNC_READ)  %.0f us\n",
              report_arm * 1e6, mixed * 1e6, mx1 * 1e6, mx2 * 1e6);
  EXPECT_NEAR(report_arm, 650e-6, 1e-9);
  EXPECT_NEAR(mixed, 970e-6, 1e-9);
  EXPECT_NEAR(mx1, 570e-6, 1e-9);
  EXPECT_NEAR(mx2, 910e-6, 1e-9);
  for (double t : {report_arm, mixed, mx1, mx2}) EXPECT_LE(t, 1.5e-3);
}

TEST(DynamixelServoBus, BringUpFailuresNameTheJoint) {
  const ArmConfig arm;
  {
    EmulatedBus emu(1'000'000);
    emu.add(ModelKind::MX28, 1, arm.shoulder).setValue("baud_rate", 1);
    emu.add(ModelKind::MX28, 2, arm.elbow).setValue("baud_rate", 1);
    InMemoryTransport link(emu);
    DynamixelServoBus bus(link, arm);
    const BusResult r = bus.connect();
    EXPECT_EQ(r.status, BusStatus::NoReply);
    EXPECT_NE(r.detail.find("wrist (id 3, AX-12A)"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("servo scan"), std::string::npos) << r.detail;
  }
  {
    EmulatedBus emu(1'000'000);
    emu.add(ModelKind::MX28, 1, arm.shoulder).setValue("baud_rate", 1);
    emu.add(ModelKind::AX12A, 2, arm.wrist).setValue("baud_rate", 1);  // an AX where the elbow's MX should be
    emu.add(ModelKind::AX12A, 3, arm.wrist).setValue("baud_rate", 1);
    InMemoryTransport link(emu);
    DynamixelServoBus bus(link, arm);
    const BusResult r = bus.connect();
    EXPECT_EQ(r.status, BusStatus::ServoError);
    EXPECT_NE(r.detail.find("elbow"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("model number 12 (AX-12A)"), std::string::npos) << r.detail;
  }
  {
    EmulatedBus emu(1'000'000);
    EmulatedServo& shoulder = emu.add(ModelKind::MX28, 1);  // unmounted: free over 0 .. 360 deg
    shoulder.setValue("baud_rate", 1);
    shoulder.reset(0.0);  // servo angle 0 = joint angle -180 deg
    emu.add(ModelKind::MX28, 2, arm.elbow).setValue("baud_rate", 1);
    emu.add(ModelKind::AX12A, 3, arm.wrist).setValue("baud_rate", 1);
    InMemoryTransport link(emu);
    DynamixelServoBus bus(link, arm);
    const BusResult r = bus.connect();
    EXPECT_EQ(r.status, BusStatus::ServoError);
    EXPECT_NE(r.detail.find("outside its limits"), std::string::npos) << r.detail;
    EXPECT_EQ(shoulder.value("torque_enable"), 0);
  }
}

TEST(DynamixelServoBus, RejectsConfigurationsItCannotRun) {
  ArmConfig arm;
  arm.elbow.id = arm.shoulder.id;
  EXPECT_THROW(EmulatedArmBus{arm}, std::invalid_argument);
  arm = ArmConfig{};
  arm.wrist.zero_offset_deg = 100.0;  // -150 deg would be below tick 0
  EXPECT_THROW(EmulatedArmBus{arm}, std::invalid_argument);
}

TEST(DynamixelServoBus, CycleErrorsStopWithAClearMessage) {
  for (Protocol p : {Protocol::V1, Protocol::V2}) {
    const ArmConfig arm;
    EmulatedArmBusOptions o;
    o.mx28_protocol = p;
    EmulatedArmBus bus(arm, o);
    JointAngles q;
    ASSERT_TRUE(bus.readPositions(q).ok());

    bus.servo(1).setHardwareFault(HardwareFault::Overload);
    BusResult r = bus.readPositions(q);
    EXPECT_EQ(r.status, BusStatus::ServoError);
    EXPECT_NE(r.detail.find("elbow"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("overload"), std::string::npos) << r.detail;
    bus.servo(1).clearFaults();

    bus.servo(2).setHardwareFault(HardwareFault::Overheating);
    r = bus.readPositions(q);
    EXPECT_NE(r.detail.find("wrist"), std::string::npos) << r.detail;
    EXPECT_NE(r.detail.find("overheating"), std::string::npos) << r.detail;
    bus.servo(2).clearFaults();

    bus.servo(0).setHardwareFault(HardwareFault::InputVoltage);
    r = bus.readPositions(q);
    EXPECT_NE(r.detail.find("input_voltage"), std::string::npos) << r.detail;
    bus.servo(0).clearFaults();

    bus.servo(0).injectReplyFault(ReplyFault::NoReply);
    r = bus.readPositions(q);
    EXPECT_EQ(r.status, BusStatus::NoReply) << r.detail;
    EXPECT_NE(r.detail.find("shoulder"), std::string::npos) << r.detail;

    bus.servo(2).injectReplyFault(ReplyFault::BadChecksum);
    EXPECT_EQ(bus.readPositions(q).status, BusStatus::CorruptReply);
    bus.servo(2).injectReplyFault(ReplyFault::DropByte);
    EXPECT_EQ(bus.readPositions(q).status, BusStatus::CorruptReply);
    EXPECT_TRUE(bus.readPositions(q).ok());
  }
}

TEST(DynamixelServoBus, ArmControllerRunsOnTheEmulatedBus) {
  const ArmConfig arm;
  EmulatedArmBus bus(arm);
  ArmController controller(arm, bus);
  const Pose2 target{Vec2(0.15, 0.05), 0.0};
  const double dt = 1.0 / arm.control_rate;
  ArmStatus st;
  for (int k = 0; k < 400; ++k) {
    bus.setTime(k * dt);
    st = controller.cycle(target);
    ASSERT_NE(st.code, ArmStatusCode::BusError) << st.bus.detail;
    bus.step(dt);
  }
  const ArmPose pose = forwardKinematics(ArmGeometry::from(arm), bus.truePositions());
  EXPECT_NEAR(pose.p_BPaddle.x(), 0.15, 2e-3);
  EXPECT_NEAR(pose.p_BPaddle.y(), 0.05, 2e-3);

  // An overloaded servo stops the controller with the servo's own words.
  bus.servo(0).setHardwareFault(HardwareFault::Overload);
  st = controller.cycle(target);
  EXPECT_EQ(st.code, ArmStatusCode::BusError);
  EXPECT_NE(st.bus.detail.find("shoulder (id 1, MX-28)"), std::string::npos) << st.bus.detail;
  EXPECT_NE(st.bus.detail.find("overload"), std::string::npos) << st.bus.detail;
}

}  // namespace
}  // namespace gk::dxl
