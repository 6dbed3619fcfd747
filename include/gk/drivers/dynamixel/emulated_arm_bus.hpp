#pragma once
/// The arm's servos emulated byte for byte: a DynamixelServoBus talking, through an
/// in-memory link on bus time, to emulated servos that move with gk::ServoMotion. A
/// drop-in for gk::SimServoBus (same reset / setTime / step / truePositions), so that
/// every simulated match runs the real driver's packets.
#include <memory>

#include "gk/arm/config.hpp"
#include "gk/arm/servo.hpp"
#include "gk/drivers/dynamixel/emulator.hpp"
#include "gk/drivers/dynamixel/memory_transport.hpp"
#include "gk/drivers/dynamixel/servo_bus.hpp"

namespace gk::dxl {

struct EmulatedArmBusOptions {
  int baud = 1'000'000;                   ///< bits/s of the emulated line.
  Protocol mx28_protocol = Protocol::V1;  ///< Firmware of the emulated MX-28s.
  int return_delay_register = 0;          ///< What bring-up writes (units of 2 us).
  /// Goals act from when their SYNC_WRITE finishes arriving (the set time plus the
  /// cycle's bus time so far) rather than at the set time. Off, the motion is exactly
  /// gk::SimServoBus's.
  bool goals_wait_for_bus = true;
};

class EmulatedArmBus final : public SimulatedServoBus {
public:
  /// Builds the servos at the configured ids and models, at rest at joint angle 0,
  /// and brings them up through the driver (DynamixelServoBus::connect). Throws
  /// std::invalid_argument for a configuration the driver rejects, std::runtime_error
  /// if bring-up fails (a bug: the emulator has no faults yet).
  explicit EmulatedArmBus(const ArmConfig& arm, EmulatedArmBusOptions options = {});

  /// Puts every joint at rest at q (radians).
  void reset(const JointAngles& q) override;
  /// The simulation's clock, seconds; the bus clock restarts from it.
  void setTime(double t) override;
  /// Advances every servo by dt seconds from the time set.
  void step(double dt) override;

  BusResult writeGoals(const JointAngles& q_goal) override;
  BusResult readPositions(JointAngles& q_present) override;

  /// The true joint angles (radians), for the physics.
  JointAngles truePositions() const override;
  void setPlantError(const std::array<ServoPlantError, 3>& errors) override;

  /// Seconds of bus clock: the set time plus the bus time used since.
  double busClock() const { return link_.now(); }
  EmulatedBus& emulator() { return bus_; }
  EmulatedServo& servo(int joint) { return *servos_[static_cast<std::size_t>(joint)]; }
  DynamixelServoBus& driver() { return driver_; }

private:
  EmulatedArmBusOptions options_;
  EmulatedBus bus_;
  InMemoryTransport link_;
  std::array<EmulatedServo*, 3> servos_{};
  DynamixelServoBus driver_;
  double t_ = 0.0;
};

}  // namespace gk::dxl
