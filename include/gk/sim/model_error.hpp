#pragma once
/// The simulated robot as it truly is, against what the planner and the detector are told
/// (sim.model_error): drawn once per match from sim.seed, so every shot of a match meets
/// the same robot, whatever --jobs.
#include <array>
#include <vector>

#include "gk/arm/servo.hpp"
#include "gk/config/config.hpp"

namespace gk {

struct TruePlant {
  /// Each joint's true servo against its datasheet: shoulder, elbow, wrist.
  std::array<ServoPlantError, 3> servos{};
  /// The cameras where they truly are: camera, then extra_cameras, in the configuration's order.
  std::vector<CameraConfig> cameras;
};

/// The match's true plant under `config` (the identity when sim.model_error is all defaults).
TruePlant drawTruePlant(const Config& config);

} // namespace gk
