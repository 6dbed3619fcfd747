#include "gk/drivers/dynamixel/emulated_arm_bus.hpp"

#include <stdexcept>

namespace gk::dxl {
namespace {

DynamixelBusOptions driverOptions(const EmulatedArmBusOptions& o) {
  DynamixelBusOptions d;
  d.mx28_protocol = o.mx28_protocol;
  d.return_delay_register = o.return_delay_register;
  return d;
}

}  // namespace

EmulatedArmBus::EmulatedArmBus(const ArmConfig& arm, EmulatedArmBusOptions options)
    : options_(options), bus_(options.baud), link_(bus_), driver_(link_, arm, driverOptions(options)) {
  const JointConfig* joints[3] = {&arm.shoulder, &arm.elbow, &arm.wrist};
  for (std::size_t i = 0; i < 3; ++i) {
    const JointConfig& j = *joints[i];
    EmulatedServo& s = bus_.add(modelKindFor(j.model, options.mx28_protocol), static_cast<std::uint8_t>(j.id), j);
    // Out of the box the servos listen at their model's default baud; the emulated
    // arm is already set to the line's, as a bench set-up with `servo set-baud` leaves it.
    const std::optional<int> reg = baudRegisterFor(s.model(), options.baud);
    if (!reg) {
      throw std::invalid_argument("EmulatedArmBus: the " + std::string(s.model().name) + " cannot run at " +
                                  std::to_string(options.baud) + " bps");
    }
    s.setValue("baud_rate", *reg);
    servos_[i] = &s;
  }
  const BusResult up = driver_.connect();
  if (!up.ok()) throw std::runtime_error("EmulatedArmBus: bring-up failed: " + up.detail);
  setTime(0.0);
}

void EmulatedArmBus::reset(const JointAngles& q) {
  for (int i = 0; i < 3; ++i) servos_[static_cast<std::size_t>(i)]->reset(q[i]);
}

void EmulatedArmBus::setTime(double t) {
  t_ = t;
  link_.setClock(t);
  if (options_.goals_wait_for_bus) bus_.setCommandTime(std::nullopt);
  else bus_.setCommandTime(t);
}

void EmulatedArmBus::step(double dt) { bus_.step(t_, dt); }

BusResult EmulatedArmBus::writeGoals(const JointAngles& q_goal) { return driver_.writeGoals(q_goal); }

BusResult EmulatedArmBus::readPositions(JointAngles& q_present) { return driver_.readPositions(q_present); }

void EmulatedArmBus::setPlantError(const std::array<ServoPlantError, 3>& errors) {
  for (std::size_t i = 0; i < 3; ++i) servos_[i]->setPlantError(errors[i]);
}

JointAngles EmulatedArmBus::truePositions() const {
  return {servos_[0]->motion().position(), servos_[1]->motion().position(), servos_[2]->motion().position()};
}

}  // namespace gk::dxl
