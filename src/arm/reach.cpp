#include "gk/arm/reach.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "gk/arm/servo.hpp"

namespace gk {
namespace {

/// Seconds the joint takes to go from rest at `start` to within `tolerance` of `goal`
/// for good: the last time it was outside the band, found by running the servo model
/// until it rests inside it.
double simulateMove(const JointConfig& joint, const ServoPlantError& plant, double start, double goal, double tolerance) {
  ServoMotion m(servoModelData(joint.model), joint);
  m.setPlantError(plant);
  m.reset(start);
  m.command(0.0, goal);
  // The goal as the servo holds it: clamped to the limits and to a whole tick.
  constexpr double kDt = 0.5e-3;
  constexpr double kMaxTime = 5.0;
  double t = 0.0;
  double last_outside = 0.0;
  int resting = 0;
  while (t < kMaxTime) {
    m.step(t, kDt);
    t += kDt;
    const double err = std::abs(m.position() - goal);
    if (err > tolerance) {
      last_outside = t;
      resting = 0;
    } else if (std::abs(m.velocity()) < 0.05) {
      // 20 ms at rest inside the band: the P controller will not take it out again.
      if (++resting >= 40) break;
    }
  }
  return last_outside;
}

} // namespace

struct ReachModel::KnotCache {
  std::mutex mutex;
  std::array<std::map<long, std::array<double, ReachModel::kKnots>>, 3> by_joint;
};

ReachModel::ReachModel(const ArmConfig& arm, double tolerance, double table_step)
    : ReachModel(arm, tolerance, std::array<ServoPlantError, 3>{}, table_step) {}

ReachModel::ReachModel(const ArmConfig& arm, double tolerance, const std::array<ServoPlantError, 3>& plant,
                       double table_step)
    : arm_(arm), configured_{arm.shoulder, arm.elbow, arm.wrist}, plant_(plant), tolerance_(tolerance),
      step_(table_step), knot_cache_(std::make_shared<KnotCache>()) {
  if (!(tolerance > 0.0) || !(table_step > 0.0))
    throw std::invalid_argument("ReachModel: tolerance (" + std::to_string(tolerance) + " rad) and table step (" +
                                std::to_string(table_step) + " rad) must be positive");
  // Timed on the configured joints under the plant error; moveTime()'s braking is at the
  // true acceleration too.
  const std::array<const JointConfig*, 3> joints{&arm.shoulder, &arm.elbow, &arm.wrist};
  arm_.shoulder.max_acceleration *= plant[0].acceleration_scale;
  arm_.elbow.max_acceleration *= plant[1].acceleration_scale;
  arm_.wrist.max_acceleration *= plant[2].acceleration_scale;
  for (std::size_t j = 0; j < 3; ++j) {
    const JointConfig& jc = *joints[j];
    const double lo = degToRad(jc.min_deg);
    const double range = degToRad(jc.max_deg - jc.min_deg);
    const auto n = static_cast<std::size_t>(std::ceil(range / step_)) + 1;
    table_[j].resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double dq = std::min(range, static_cast<double>(k) * step_);
      // From the lower limit upwards: the motion is symmetric and this keeps every travel in range.
      table_[j][k] = simulateMove(jc, plant[j], lo, lo + dq, tolerance_);
    }
    // Settling into the band can be a little faster for a longer move (it arrives with more
    // speed); a planner needs times that never fall as the travel grows.
    for (std::size_t k = 1; k < n; ++k) table_[j][k] = std::max(table_[j][k], table_[j][k - 1]);
    const std::array<double, kKnots> travels = knotTravels();
    for (std::size_t k = 0; k < kKnots; ++k)
      knots_[j][k] = simulateMove(jc, plant[j], lo, lo + std::min(range, travels[k]), tolerance_);
  }
}

std::array<double, ReachModel::kKnots> ReachModel::knotTravels() {
  return {degToRad(1.0),  degToRad(2.0),  degToRad(3.5),  degToRad(5.0),   degToRad(7.5),   degToRad(10.0),
          degToRad(15.0), degToRad(20.0), degToRad(30.0), degToRad(40.0),  degToRad(60.0),  degToRad(80.0),
          degToRad(120.0), degToRad(160.0), degToRad(230.0), degToRad(300.0)};
}

ReachModel ReachModel::retimed(const std::array<ServoPlantError, 3>& plant) const {
  ReachModel out = *this;
  out.plant_ = plant;
  for (std::size_t j = 0; j < 3; ++j) out.plant_[j].backlash = plant_[j].backlash;
  const std::array<double, kKnots> travels = knotTravels();
  for (std::size_t j = 0; j < 3; ++j) {
    // A joint whose plant is unchanged keeps its times.
    if (plant[j].speed_scale == plant_[j].speed_scale && plant[j].acceleration_scale == plant_[j].acceleration_scale)
      continue;
    const JointConfig& jc = configured_[j];
    const double lo = degToRad(jc.min_deg);
    const double range = degToRad(jc.max_deg - jc.min_deg);
    std::array<double, kKnots> ratio{};
    ServoPlantError pj = plant[j];
    pj.backlash = plant_[j].backlash;  // play is not retimed: the learnt plant has none of its own
    // Validates the scales as the servo model does (throws for bad ones).
    ServoMotion(servoModelData(jc.model), jc).setPlantError(pj);
    // q'' = a (u(q) - q' / w): speed scale m with acceleration scale c m^2 is the motion at
    // (1, c) run 1/m times slower after the command delay. c is binned by 0.5 % (log).
    const double m = pj.speed_scale;
    const long bin = std::lround(std::log(pj.acceleration_scale / (m * m)) / std::log(1.005));
    std::array<double, kKnots> unit{};
    {
      const std::lock_guard<std::mutex> lock(knot_cache_->mutex);
      auto& cache = knot_cache_->by_joint[j];
      auto it = cache.find(bin);
      if (it == cache.end()) {
        ServoPlantError pc = pj;
        pc.speed_scale = 1.0;
        pc.acceleration_scale = std::pow(1.005, static_cast<double>(bin));
        for (std::size_t k = 0; k < kKnots; ++k)
          unit[k] = simulateMove(jc, pc, lo, lo + std::min(range, travels[k]), tolerance_);
        cache.emplace(bin, unit);
      } else {
        unit = it->second;
      }
    }
    const double delay = jc.command_delay;
    for (std::size_t k = 0; k < kKnots; ++k) {
      out.knots_[j][k] = unit[k] > delay ? delay + (unit[k] - delay) / m : unit[k];
      ratio[k] = knots_[j][k] > 0.0 ? out.knots_[j][k] / knots_[j][k] : 1.0;
    }
    // The ratio at each table entry's travel, linear between knots, constant beyond them.
    std::vector<double>& tab = out.table_[j];
    std::size_t kn = 0;
    for (std::size_t k = 0; k < tab.size(); ++k) {
      const double dq = static_cast<double>(k) * step_;
      while (kn + 1 < kKnots && travels[kn + 1] < dq) ++kn;
      double r = ratio[kn];
      if (dq > travels[kn] && kn + 1 < kKnots) {
        const double f = (dq - travels[kn]) / (travels[kn + 1] - travels[kn]);
        r = ratio[kn] + f * (ratio[kn + 1] - ratio[kn]);
      }
      tab[k] = table_[j][k] * r;
      if (k > 0) tab[k] = std::max(tab[k], tab[k - 1]);
    }
  }
  out.arm_.shoulder.max_acceleration = configured_[0].max_acceleration * plant[0].acceleration_scale;
  out.arm_.elbow.max_acceleration = configured_[1].max_acceleration * plant[1].acceleration_scale;
  out.arm_.wrist.max_acceleration = configured_[2].max_acceleration * plant[2].acceleration_scale;
  return out;
}

double ReachModel::jointTime(int j, double dq) const {
  const std::vector<double>& tab = table_[static_cast<std::size_t>(std::clamp(j, 0, 2))];
  const double x = std::abs(dq) / step_;
  if (!std::isfinite(x)) return tab.back();
  const auto k = static_cast<std::size_t>(x);
  if (k + 1 >= tab.size()) return tab.back();
  const double f = x - static_cast<double>(k);
  return tab[k] + f * (tab[k + 1] - tab[k]);
}

double ReachModel::moveTime(const JointAngles& from, const JointAngles& to, const JointAngles* velocity) const {
  const std::array<const JointConfig*, 3> joints{&arm_.shoulder, &arm_.elbow, &arm_.wrist};
  double t = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double dq = to[j] - from[j];
    double tj = jointTime(j, dq);
    if (velocity && std::isfinite((*velocity)[j]) && (*velocity)[j] * dq < 0.0) {
      const double w = std::abs((*velocity)[j]);
      const double a = joints[static_cast<std::size_t>(j)]->max_acceleration;
      tj = w / a + jointTime(j, std::abs(dq) + w * w / (2.0 * a));
    }
    t = std::max(t, tj);
  }
  return t;
}

std::optional<Reach> ReachModel::reach(const JointAngles& from, const Pose2& paddle, const JointAngles* velocity) const {
  const TargetSolution s = solvePaddleTarget(arm_, from, paddle);
  if (s.code != ArmStatusCode::Moving) return std::nullopt;
  return Reach{s.q, s.way, moveTime(from, s.q, velocity)};
}

} // namespace gk
