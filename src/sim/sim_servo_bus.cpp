#include "gk/sim/sim_servo_bus.hpp"

namespace gk {

SimServoBus::SimServoBus(const ArmConfig& arm)
    : servos_{ServoMotion(servoModelData(arm.shoulder.model), arm.shoulder),
              ServoMotion(servoModelData(arm.elbow.model), arm.elbow),
              ServoMotion(servoModelData(arm.wrist.model), arm.wrist)} {}

void SimServoBus::reset(const JointAngles& q) {
  for (int i = 0; i < 3; ++i) servos_[static_cast<std::size_t>(i)].reset(q[i]);
}

void SimServoBus::step(double dt) {
  for (ServoMotion& s : servos_) s.step(t_, dt);
}

BusResult SimServoBus::writeGoals(const JointAngles& q_goal) {
  for (int i = 0; i < 3; ++i) servos_[static_cast<std::size_t>(i)].command(t_, q_goal[i]);
  return {};
}

BusResult SimServoBus::readPositions(JointAngles& q_present) {
  for (int i = 0; i < 3; ++i) q_present[i] = servos_[static_cast<std::size_t>(i)].presentPosition();
  return {};
}

void SimServoBus::setPlantError(const std::array<ServoPlantError, 3>& errors) {
  for (std::size_t i = 0; i < 3; ++i) servos_[i].setPlantError(errors[i]);
}

JointAngles SimServoBus::truePositions() const {
  return {servos_[0].position(), servos_[1].position(), servos_[2].position()};
}

} // namespace gk
