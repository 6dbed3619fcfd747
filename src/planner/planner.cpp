#include "gk/planner/planner.hpp"

#include <stdexcept>

#include "gk/planner/kalman_planner.hpp"
#include "gk/planner/seed_planner.hpp"

namespace gk {

namespace {

/// Tracks balls (so its state can be inspected) but never asks the arm to move.
class NonePlanner final : public Planner {
public:
  explicit NonePlanner(const PlannerConfig& config) : tracker_(config.tracker) {}
  Plan update(const DetectionFrame& frame, double /*now*/) override {
    tracker_.update(frame);
    return {};
  }
  void reset() override { tracker_.reset(); }
  std::vector<TrackSummary> tracks() const override { return seedTracks(tracker_); }

private:
  Tracker tracker_;
};

} // namespace

std::shared_ptr<const ReachModel> makeReachModel(const PlannerConfig& config, const ArmConfig& arm) {
  return std::make_shared<const ReachModel>(arm, degToRad(config.intercept.reach_tolerance_deg));
}

std::unique_ptr<Planner> makePlanner(const PlannerConfig& config, const ArmConfig& arm,
                                     std::shared_ptr<const ReachModel> reach) {
  const auto reachModel = [&] { return reach ? reach : makeReachModel(config, arm); };
  switch (config.kind) {
  case PlannerKind::Kalman:
    return std::make_unique<KalmanPlanner>(config, arm, reachModel());
  case PlannerKind::Oracle:
    return std::make_unique<OraclePlanner>(config, arm, reachModel());
  case PlannerKind::Seed:
    return std::make_unique<SeedPlanner>(config);
  case PlannerKind::None:
    return std::make_unique<NonePlanner>(config);
  }
  throw std::invalid_argument("planner: unknown kind");
}

} // namespace gk
