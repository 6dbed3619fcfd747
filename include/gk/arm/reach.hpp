#pragma once
/// How long the arm takes to put its paddle somewhere: the servo model's own motion,
/// timed once per joint and looked up, so a planner can rank hundreds of candidate
/// intercept points per frame against what the servos can really do.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/arm/controller.hpp"
#include "gk/arm/kinematics.hpp"
#include "gk/arm/servo.hpp"

namespace gk {

/// A paddle target the arm can take, and when it gets there.
struct Reach {
  JointAngles q_goal{}; ///< Radians, the goals the controller would write.
  int way = 0;          ///< 1 or 2, as ArmController chooses.
  double time = 0.0;    ///< Seconds from the goals being written to every joint settled within tolerance.
};

class ReachModel {
public:
  /// Times each joint with gk::ServoMotion (its datasheet speed, acceleration, P band and
  /// command delay) from rest over every travel up to its joint range, in steps of
  /// `table_step` radians; a joint has arrived when it stays within `tolerance` radians
  /// of its goal. Throws std::invalid_argument for a non-positive tolerance or step.
  ReachModel(const ArmConfig& arm, double tolerance, double table_step = degToRad(0.5));
  /// The same for servos that are not their datasheet (the simulator's true plant: the
  /// oracle plans with it). Throws std::invalid_argument as ServoMotion::setPlantError does.
  ReachModel(const ArmConfig& arm, double tolerance, const std::array<ServoPlantError, 3>& plant,
             double table_step = degToRad(0.5));

  /// Seconds for joint j (0 shoulder, 1 elbow, 2 wrist) to travel |dq| radians from rest
  /// and settle, command delay included (linear between table entries).
  double jointTime(int j, double dq) const;
  /// Seconds until all three joints have moved from `from` to `to` (they move at once).
  /// With `velocity` (rad/s), a joint turning away from its goal first brakes at its
  /// max_acceleration and then has that much further to go; one already turning towards
  /// it is timed from rest (no credit taken).
  double moveTime(const JointAngles& from, const JointAngles& to, const JointAngles* velocity = nullptr) const;
  /// The controller's answer to `paddle` from `from` (solvePaddleTarget) and its time;
  /// nullopt when the controller would refuse it.
  std::optional<Reach> reach(const JointAngles& from, const Pose2& paddle, const JointAngles* velocity = nullptr) const;

  /// This model retimed for servos that are `plant` against their datasheet (what
  /// ServoLearner has learnt): each joint's times scaled by the plant's over this model's
  /// at travels of 2 to 300 degrees (linear between), braking at the plant's
  /// acceleration; the gear play stays this model's. The servo's motion with speed scale m
  /// and acceleration scale c m^2 is its motion at speed scale 1 and acceleration c run
  /// 1/m times slower, so only c is simulated, once per 0.5 % bin of c and joint; the
  /// result is kept (shared by this model and the models retimed from it, thread-safe),
  /// so retiming to a plant seen before costs microseconds, a new one ~0.1 ms a joint. Throws std::invalid_argument as ServoMotion::setPlantError does.
  ReachModel retimed(const std::array<ServoPlantError, 3>& plant) const;
  /// The plant error it is timed for (the datasheet's: all scales 1).
  const std::array<ServoPlantError, 3>& plant() const { return plant_; }

  const ArmConfig& arm() const { return arm_; }
  double tolerance() const { return tolerance_; }

private:
  static constexpr std::size_t kKnots = 16;
  /// Radians of travel at which retimed() compares the plants.
  static std::array<double, kKnots> knotTravels();

  ArmConfig arm_;                   ///< As configured, accelerations under plant_.
  std::array<JointConfig, 3> configured_; ///< The joints as configured (datasheet).
  std::array<ServoPlantError, 3> plant_{};
  std::array<std::array<double, kKnots>, 3> knots_{}; ///< Seconds, simulated times at knotTravels() under plant_.
  double tolerance_;
  double step_;
  std::array<std::vector<double>, 3> table_; ///< Seconds, entry k for a travel of k * step_.
  struct KnotCache;
  /// Simulated knot times at speed scale 1 by joint and acceleration bin (see retimed()).
  std::shared_ptr<KnotCache> knot_cache_;
};

} // namespace gk
