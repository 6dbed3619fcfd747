#include "gk/planner/ball_model.hpp"

#include <cmath>
#include <limits>

namespace gk {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRest = 1e-9;  // m/s: slower than this is at rest
} // namespace

Vec2 RollingBall::direction() const {
  const double s = speed();
  return s > kRest ? Vec2(v0 / s) : Vec2(1.0, 0.0);
}

double RollingBall::stopAfter() const {
  const double s = speed();
  if (s <= kRest) return 0.0;
  return decel > 0.0 ? s / decel : kInf;
}

double RollingBall::stopDistance() const {
  const double s = speed();
  if (s <= kRest) return 0.0;
  return decel > 0.0 ? s * s / (2.0 * decel) : kInf;
}

double RollingBall::distanceAt(double t) const {
  const double s = speed();
  const double dt = std::min(t - t0, stopAfter());
  return s * dt - 0.5 * decel * dt * dt;
}

Vec2 RollingBall::position(double t) const { return p0 + direction() * distanceAt(t); }

Vec2 RollingBall::velocity(double t) const {
  const double dt = std::min(t - t0, stopAfter());
  return direction() * (speed() - decel * dt);
}

std::optional<double> RollingBall::timeAtDistance(double s) const {
  if (s <= 0.0) return t0;
  const double v = speed();
  if (v <= kRest || s > stopDistance()) return std::nullopt;
  if (decel <= 0.0) return t0 + s / v;
  // s = v t - a t^2 / 2, the earlier root; written to keep precision when a t << v.
  const double disc = std::max(0.0, v * v - 2.0 * decel * s);
  return t0 + 2.0 * s / (v + std::sqrt(disc));
}

std::optional<double> RollingBall::goalLineY() const {
  const Vec2 u = direction();
  if (speed() <= kRest || !(u.x() < 0.0)) return std::nullopt;
  return p0.y() + u.y() * (-p0.x() / u.x());
}

std::optional<double> RollingBall::timeAtX(double x_line) const {
  const Vec2 u = direction();
  if (speed() <= kRest) return std::nullopt;
  const double dx = x_line - p0.x();
  if (dx == 0.0) return t0;
  if (dx * u.x() <= 0.0) return std::nullopt;
  return timeAtDistance(dx / u.x());
}

} // namespace gk
