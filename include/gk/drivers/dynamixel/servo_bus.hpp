#pragma once
/// The arm's three servos on a Dynamixel bus, behind gk::ServoBus: joint angles to
/// ticks and back with each joint's zero offset and direction, one SYNC_WRITE of all
/// goals per protocol per cycle, and position reads (BULK_READ when every 1.0 servo is
/// an MX, SYNC_READ on 2.0, otherwise one READ per servo).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/arm/servo.hpp"
#include "gk/drivers/dynamixel/client.hpp"
#include "gk/drivers/dynamixel/control_table.hpp"

namespace gk::dxl {

struct DynamixelBusOptions {
  /// The protocol of the MX-28s' firmware; the AX-12A only speaks 1.0. Mixing both on
  /// one bus works (each servo ignores the other protocol) at one extra packet per cycle.
  Protocol mx28_protocol = Protocol::V1;
  /// Return Delay Time written at bring-up, units of 2 us: 0 for the fastest loop.
  int return_delay_register = 0;
  /// readPositions calls between checks of the 2.0 servos' Bus Watchdog (arm.bus_watchdog_ms:
  /// a control loop silent for longer trips it, and the servos then ignore goals until it
  /// is re-armed).
  int watchdog_check_cycles = 25;
  ClientOptions client;
};

class DynamixelServoBus final : public ServoBus {
public:
  /// Throws std::invalid_argument on a configuration the bus cannot run: two joints
  /// sharing an id, or joint limits outside the servo's range.
  DynamixelServoBus(Transport& link, const ArmConfig& arm, DynamixelBusOptions options = {});

  /// Bring-up: finds each joint's servo (PING) and checks its model number against
  /// the configuration, switches torque off, writes Return Delay Time, the angle
  /// limits of the joint limits, no speed limit, the P gain (MX) or compliance slope
  /// (AX) of proportional_band_deg, checks the joint is inside its limits, and switches
  /// torque on. Stops at the first failure with a message naming the joint.
  BusResult connect();
  /// Torque on or off on every joint, each write acknowledged.
  BusResult setTorque(bool on);
  /// Torque off on every joint as bytes to send as they are: one SYNC_WRITE of Torque Enable
  /// = 0 per protocol on the bus (servos never answer a SYNC_WRITE). The arm's last word
  /// (gk/drivers/dynamixel/last_word.hpp), encoded before it is needed.
  std::vector<std::uint8_t> torqueOffPackets() const;

  BusResult writeGoals(const JointAngles& q_goal) override;
  /// Also, every watchdog_check_cycles calls, reads the 2.0 servos' Bus Watchdog: one that
  /// tripped is re-armed and reported as a ServoError naming the joint.
  BusResult readPositions(JointAngles& q_present) override;
  /// Arms the 2.0 servos' Bus Watchdog (0 first: that clears an earlier trip). Part of
  /// connect(); a no-op without 2.0 servos or with bus_watchdog 0.
  BusResult armWatchdog();

  /// The goal tick for joint i (0 shoulder, 1 elbow, 2 wrist) at joint angle q
  /// (radians): the nearest tick not beyond a joint limit, as gk::ServoMotion quantises.
  std::int32_t goalTicks(int joint, double q) const;
  /// Joint angle (radians) of a position in ticks.
  double jointAngle(int joint, std::int64_t ticks) const;
  /// The lowest and highest tick inside joint i's limits (the angle limit registers).
  std::pair<std::int32_t, std::int32_t> tickLimits(int joint) const;
  const ModelInfo& model(int joint) const { return *joints_[static_cast<std::size_t>(joint)].model; }
  Client& client(Protocol p) { return p == Protocol::V1 ? client1_ : client2_; }

private:
  struct Joint {
    const char* name;
    JointConfig config;
    const ModelInfo* model;
    std::int32_t lo_tick;
    std::int32_t hi_tick;
  };
  /// The joints speaking one protocol.
  struct Group {
    Protocol protocol;
    std::vector<int> joints;
    bool bulk_read;  ///< 1.0 with only MX servos (at least two): BULK_READ.
  };

  std::string who(int joint) const;
  BusResult fail(int joint, const Reply& r, const std::string& doing);
  BusResult configure(int joint);
  /// The joint's servo speaks 2.0 with a Bus Watchdog (firmware 38 and later).
  bool watched(int joint);
  /// Bus Watchdog 0 on every armed joint; failures ignored (it is part of letting go).
  void disarmWatchdog();
  Client& clientOf(int joint) { return client(joints_[static_cast<std::size_t>(joint)].model->protocol); }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }

  DynamixelBusOptions options_;
  Client client1_;
  Client client2_;
  std::array<Joint, 3> joints_;
  std::vector<Group> groups_;
  std::vector<std::uint8_t> ids_;   ///< Scratch for one SYNC_WRITE, kept to spare the cycle allocations.
  int reads_since_check_ = 0;
  std::array<bool, 3> watchdog_{};  ///< The joint's servo has a Bus Watchdog, armed by armWatchdog().
  double bus_watchdog_ = 0.0;  ///< Seconds (arm.bus_watchdog_ms); 0: off.
  std::vector<std::uint8_t> data_;
};

}  // namespace gk::dxl
