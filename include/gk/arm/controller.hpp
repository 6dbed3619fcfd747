#pragma once
/// The arm controller (report II.D, II.E): paddle targets in, servo goals out.
#include <optional>
#include <string>

#include "gk/arm/config.hpp"
#include "gk/arm/kinematics.hpp"
#include "gk/arm/servo.hpp"

namespace gk {

enum class ArmStatusCode {
  Idle,        ///< No target this cycle; goals unchanged.
  Moving,      ///< Goals written for the current target.
  Unreachable, ///< The target is out of reach; goals unchanged.
  JointLimit,  ///< Both elbow configurations violate a joint limit; goals unchanged.
  KeepOut,     ///< Every candidate pose, or the path to it, enters a keep-out zone; goals unchanged.
  BusError,    ///< The servo bus failed; see ArmStatus::bus.
};

struct ArmStatus {
  ArmStatusCode code = ArmStatusCode::Idle;
  JointAngles q_present{}; ///< Radians, last positions read.
  JointAngles q_goal{};    ///< Radians, goals in force.
  int way = 0;             ///< 1 or 2: elbow configuration of the last accepted target (0 before any).
  BusResult bus;
  std::string detail;      ///< For KeepOut: which part entered which zone; empty otherwise.
};

/// A part of the arm found in a keep-out zone (KeepOutConfig).
struct KeepOutViolation {
  std::string what; ///< E.g. "forearm 0.041 m from the shoulder axis (keep-out radius 0.053 m)".
};

/// Checks one pose against the keep-out zones: the forearm, the wrist, the paddle mount
/// and the paddle face (as segments, exactly, not sampled) against the base circle, and
/// the elbow, the wrist and the paddle face's ends against the line x_B = x_min (the
/// links are straight, so their ends bound them). nullopt when the pose is clear.
std::optional<KeepOutViolation> keepOutViolation(const ArmConfig& config, const JointAngles& q);

/// Checks the straight joint-space path from `from` to `to` (radians) at
/// config.keepout.path_samples poses, `to` the last. A path that starts inside a zone
/// may leave it (so an arm switched on in a bad pose can get out) but not enter one again.
std::optional<KeepOutViolation> keepOutPathViolation(const ArmConfig& config, const JointAngles& from,
                                                     const JointAngles& to);

/// How the controller would answer a paddle target: the goals it would write, or why not.
struct TargetSolution {
  ArmStatusCode code = ArmStatusCode::Unreachable; ///< Moving (q and way valid), Unreachable, JointLimit or KeepOut.
  JointAngles q{};    ///< Radians, goal joint angles.
  int way = 0;        ///< 1 or 2.
  std::string detail; ///< For KeepOut: which part entered which zone.
};

/// The controller's target logic without the bus: inverse kinematics, the Way choice
/// against `present` (radians), the joint limits and the keep-out zones on the pose and
/// on the path there, falling back to the other Way. The planner's reach model calls it
/// so that it times exactly the motion the controller will command.
TargetSolution solvePaddleTarget(const ArmConfig& config, const JointAngles& present, const Pose2& paddle_target);

/// arm.home in radians: where the arm parks on shutdown and when plans stop.
JointAngles homeAngles(const ArmConfig& arm);

class ArmController {
public:
  /// Throws std::invalid_argument on an inconsistent configuration (e.g. min > max limit).
  ArmController(const ArmConfig& config, ServoBus& bus);

  /// One control cycle: reads positions, solves the inverse kinematics for the
  /// target (paddle face centre and facing, frame B) if there is one, chooses the
  /// Way, checks the keep-out zones on its pose and on the path there (falling back to
  /// the other Way if that one is clear and within the limits), writes the goals. Never
  /// throws; an unreachable or forbidden target is reported, not clamped.
  ArmStatus cycle(const std::optional<Pose2>& paddle_target);

  /// One cycle to joint-space goals (radians), e.g. the home pose: reads positions,
  /// checks the joint limits (JointLimit) and the keep-out zones on the goals and on the
  /// path from the present angles (KeepOut), writes them. Never throws.
  ArmStatus moveJoints(const JointAngles& goal);

  /// The joint angles of the configured ready pose (the Way chosen from all-zero angles,
  /// the other if that one is in a keep-out); nullopt if it is unreachable, beyond the
  /// joint limits or in a keep-out zone.
  std::optional<JointAngles> readyAngles() const;

  const ArmStatus& status() const { return status_; }

private:
  /// Reads the present positions into status_; false (BusError set) on failure.
  bool readPresent();
  /// Writes goal; Moving, or BusError with q_goal kept.
  ArmStatus write(const JointAngles& goal, int way);

  ArmConfig config_;
  ArmGeometry geometry_;
  JointLimits limits_;
  ServoBus& bus_;
  ArmStatus status_;
};

} // namespace gk
