#pragma once
/// A golf ball rolling on the felt: straight, slowing at a constant rolling deceleration
/// until it stops (RoboTeam Twente's model; ER-Force and TIGERs add a sliding phase
/// after a kick, which a rolled ball does not have). Frame W, SI units.
#include <optional>

#include "gk/common/geometry.hpp"

namespace gk {

struct RollingBall {
  double t0 = 0.0;         ///< Seconds: the time p0 and v0 hold.
  Vec2 p0{0.0, 0.0};       ///< Metres, centre in the ground plane.
  Vec2 v0{0.0, 0.0};       ///< m/s.
  double decel = 0.0;      ///< m/s^2, >= 0, against the velocity.

  double speed() const { return v0.norm(); }
  /// Unit direction of travel (+x for a ball at rest).
  Vec2 direction() const;
  /// Seconds after t0 at which it stops (+inf with no deceleration, 0 at rest).
  double stopAfter() const;
  /// Metres it travels before it stops (+inf with no deceleration).
  double stopDistance() const;
  /// Metres travelled by time t (seconds, absolute; before t0 the motion runs backwards).
  double distanceAt(double t) const;
  Vec2 position(double t) const;
  Vec2 velocity(double t) const;
  /// Absolute time at which it has travelled s metres (s >= 0); nullopt if it stops first.
  std::optional<double> timeAtDistance(double s) const;
  /// Where its straight line crosses the goal line x = 0 (metres), whether or not it gets
  /// there before stopping; nullopt unless it moves towards the line.
  std::optional<double> goalLineY() const;
  /// Absolute time it reaches x = x_line (metres), nullopt if it stops first or moves away.
  std::optional<double> timeAtX(double x_line) const;
};

} // namespace gk
