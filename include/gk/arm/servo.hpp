#pragma once
/// Dynamixel servos as the arm sees them: model data, a physical motion model, and
/// the bus interface that the simulator and (later) the Dynamixel driver implement.
#include <array>
#include <deque>
#include <string>
#include <string_view>
#include <utility>

#include "gk/arm/config.hpp"
#include "gk/arm/kinematics.hpp"

namespace gk {

/// Datasheet figures of a servo model (ROBOTIS e-manual; shared/reference.md).
struct ServoModelData {
  std::string_view name;        ///< "AX-12A", "MX-28".
  int model_number;             ///< Control table Model Number (AX-12A 12, MX-28 29).
  int ticks;                    ///< Position steps over the range (1024, 4096).
  double range_rad;             ///< Radians covered by ticks (300 deg, 360 deg).
  double no_load_speed;         ///< Radians per second at 12 V.
  double stall_torque;          ///< Newton metres at 12 V.

  double radPerTick() const { return range_rad / ticks; }
};

const ServoModelData& servoModelData(ServoModelId id);

/// The position ticks a joint's limits span: direction * q + zero_offset_deg over
/// min_deg .. max_deg, in ticks, rounded inwards (a limit within 1e-9 tick of a tick keeps
/// it), as the servo's angle limit registers must hold them. Not clamped to the servo's
/// 0 .. ticks - 1; first > second when no tick lies between the limits.
std::pair<double, double> limitTicks(const ServoModelData& model, const JointConfig& joint);

/// How a real servo differs from its datasheet (the simulator's model error, sim.model_error).
struct ServoPlantError {
  double speed_scale = 1.0;         ///< True no-load speed over the datasheet's (> 0).
  double acceleration_scale = 1.0;  ///< True acceleration over the configured max_acceleration (> 0).
  /// Radians, the gear train's total play between motor and output shaft (>= 0). The
  /// position sensor and the link are on the output side, so after a reversal the motor
  /// turns through the play before the link moves.
  double backlash = 0.0;
};

/// One servo in position mode, in joint coordinates: a DC motor on its
/// torque-speed line (acceleration a_max * (u - w / w_noload)) driven by the
/// servo's saturating proportional controller u = clamp(error / band, -1, 1),
/// goals quantised to the position resolution and applied after the command delay, with
/// an optional backlash between motor and output shaft (ServoPlantError).
/// Deterministic; time is passed in, never read.
class ServoMotion {
public:
  /// Throws std::invalid_argument for min_deg > max_deg, a direction other than +-1, or a
  /// non-positive acceleration or band. Starts at rest at joint angle 0 (clamped to the limits).
  ServoMotion(const ServoModelData& model, const JointConfig& joint);

  /// Puts the joint at rest at q (radians, clamped to the limits), forgetting pending goals.
  void reset(double q);
  /// Goal joint angle (radians) written at time t (seconds); it acts from t + command_delay.
  /// Goals beyond the joint limits are clamped to them, as the servo's angle limits do,
  /// then rounded to the nearest position tick that is not beyond a limit. Non-finite goals are dropped.
  void command(double t, double q_goal);
  /// Advances the motion from t to t + dt (seconds) in sub-steps of at most 0.25 ms. Goals due
  /// by t act first; goals falling due inside the step act from the next sub-step boundary.
  /// The joint stops dead (speed zeroed) at its limits.
  void step(double t, double dt);

  double position() const { return out_; }        ///< Radians, true joint (output shaft, link) angle.
  double velocity() const { return w_; }          ///< Radians per second, the motor side's.
  /// Radians per second, the output shaft's (what the servo's sensor reports): the motor's
  /// without backlash; with it, zero while the motor crosses the play.
  double outputVelocity() const { return backlash_ > 0.0 ? out_w_ : w_; }
  double presentPosition() const;                 ///< Radians, as the servo reports it (quantised).
  double activeGoal() const { return goal_; }     ///< Radians, the goal the motor is driving to.

  /// A servo that is not its datasheet (the simulator's model error, sim.model_error), from
  /// the next step on; replaces any earlier error. Throws std::invalid_argument for a
  /// non-positive or non-finite scale or a negative or non-finite backlash, naming the joint.
  void setPlantError(const ServoPlantError& error);

private:
  /// Goal joint angle (radians) as the Goal Position register can hold it.
  double quantise(double q) const;

  /// Moves the output shaft as far as the motor at q_ drags it through the play.
  void dragOutput();

  ServoModelData datasheet_;  ///< As constructed; model_ is it under the plant error.
  JointConfig configured_;
  ServoModelData model_;
  JointConfig joint_;
  double backlash_ = 0.0;     ///< Radians, total play.
  double q_ = 0.0;            ///< Radians, the motor side (before the play).
  double out_ = 0.0;          ///< Radians, the output shaft: within backlash_ / 2 of q_.
  double out_w_ = 0.0;        ///< Radians per second, the output's over the last sub-step.
  double w_ = 0.0;
  double goal_ = 0.0;
  std::deque<std::pair<double, double>> pending_; ///< (time it acts, goal radians).
};

enum class BusStatus {
  Ok,
  NoReply,      ///< A servo did not answer in time.
  CorruptReply, ///< A reply failed its checksum or was malformed.
  ServoError,   ///< A servo reported an error (overload, overheating, voltage, ...).
};

struct BusResult {
  BusStatus status = BusStatus::Ok;
  std::string detail; ///< Which servo and what, for the log; empty when Ok.

  bool ok() const { return status == BusStatus::Ok; }
};

/// The three servos of the arm, in joint angles. Implementations never throw.
class ServoBus {
public:
  virtual ~ServoBus() = default;
  /// Sends goal joint angles (radians) to all joints at once (one SYNC_WRITE on hardware).
  virtual BusResult writeGoals(const JointAngles& q_goal) = 0;
  /// Reads the present joint angles (radians).
  virtual BusResult readPositions(JointAngles& q_present) = 0;
};

/// A ServoBus whose servos are simulated: the simulator sets the clock, advances them
/// and reads their true angles for the physics.
class SimulatedServoBus : public ServoBus {
public:
  /// Puts every joint at rest at q (radians).
  virtual void reset(const JointAngles& q) = 0;
  /// The simulation's clock, seconds: goals written now act after each joint's command delay.
  virtual void setTime(double t) = 0;
  /// Advances every servo by dt seconds from the time set.
  virtual void step(double dt) = 0;
  /// The true joint angles (radians).
  virtual JointAngles truePositions() const = 0;
  /// Joint i's servo is not its datasheet but errors[i] (ServoMotion::setPlantError).
  virtual void setPlantError(const std::array<ServoPlantError, 3>& errors) = 0;
};

} // namespace gk
