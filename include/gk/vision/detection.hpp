#pragma once
/// What the vision system sends the planner: ball centres per camera frame.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gk/common/geometry.hpp"
#include "gk/common/schema.hpp"

namespace gk {

/// The golf ball colours the report segments (section II.A.1).
enum class BallColor : std::uint8_t { Green, Blue, Orange };

inline constexpr Choice<BallColor> kBallColorChoices[] = {
    {"green", BallColor::Green}, {"blue", BallColor::Blue}, {"orange", BallColor::Orange}};

std::string_view toString(BallColor c);
/// Parses "green", "blue" or "orange"; nullopt otherwise.
std::optional<BallColor> parseBallColor(std::string_view s);

/// One detected ball.
struct Detection {
  BallColor color = BallColor::Green;
  Vec3 p_W{0.0, 0.0, 0.0}; ///< Ball centre, metres, world frame.
  double quality = 1.0;    ///< 0..1, the detector's confidence (inlier ratio of the sphere fit).
  /// m^2, frame W: covariance of p_W from the D435 noise model (range noise along the line
  /// of sight, which grows with range; pixel noise across it). All zero when unknown.
  Mat3 cov_W = Mat3::Zero();
};

/// All balls detected in one camera frame.
struct DetectionFrame {
  std::string camera;            ///< Name of the camera (configuration key camera.name).
  std::int64_t frame_number = 0; ///< Frame counter of that camera.
  double t_exposure = 0.0;       ///< Seconds, mid-exposure, on the clock the planner runs on.
  std::vector<Detection> balls;
};

} // namespace gk
