#pragma once
/// The simulated robot as it truly is, against what the planner and the detector are told
/// (sim.model_error): drawn once per match from sim.seed, so every shot of a match meets
/// the same robot, whatever --jobs.
#include <array>
#include <vector>

#include "gk/config/config.hpp"

namespace gk {

struct TruePlant {
  std::array<double, 3> speed_scale{1.0, 1.0, 1.0};        ///< Each joint's true no-load speed over the datasheet's.
  std::array<double, 3> acceleration_scale{1.0, 1.0, 1.0}; ///< Each joint's true acceleration over the configured.
  /// The cameras where they truly are: camera, then extra_cameras, in the configuration's order.
  std::vector<CameraConfig> cameras;
};

/// The match's true plant under `config` (the identity when sim.model_error is all defaults).
TruePlant drawTruePlant(const Config& config);

} // namespace gk
