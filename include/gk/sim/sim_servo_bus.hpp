#pragma once
/// The arm's three servos simulated in joint space, behind the same ServoBus
/// interface as the Dynamixel driver.
#include <array>

#include "gk/arm/servo.hpp"

namespace gk {

class SimServoBus final : public SimulatedServoBus {
public:
  explicit SimServoBus(const ArmConfig& arm);

  /// Puts every joint at rest at q (radians).
  void reset(const JointAngles& q) override;
  /// The simulation's clock, seconds: goals written now act after each joint's command delay.
  void setTime(double t) override { t_ = t; }
  /// Advances every servo by dt seconds from the current time.
  void step(double dt) override;

  BusResult writeGoals(const JointAngles& q_goal) override;
  BusResult readPositions(JointAngles& q_present) override;

  /// The true joint angles (radians), for the physics.
  JointAngles truePositions() const override;
  void setPlantError(const std::array<ServoPlantError, 3>& errors) override;

private:
  std::array<ServoMotion, 3> servos_;
  double t_ = 0.0;
};

} // namespace gk
