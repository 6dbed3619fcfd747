#pragma once
/// Simulated cameras. SimCamera is the boundary between the simulated world and the
/// planner's input: this detection-level model implements it now; the rendered D435
/// with the real detector implements it too.
#include <cstdint>
#include <map>
#include <vector>

#include "gk/common/rng.hpp"
#include "gk/sim/config.hpp"
#include "gk/sim/world.hpp"
#include "gk/vision/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

/// The world as a camera sees it at one instant.
struct Scene {
  const std::vector<BallState>* balls = nullptr; ///< Balls in play (fate Rolling or Stopped are on the felt).
  std::vector<GroundBox> arm;                    ///< Arm links, paddle and base, and throwers' hands (World::sceneBoxes).
  double ball_radius = 0.02135;                  ///< Metres.
};

class SimCamera {
public:
  virtual ~SimCamera() = default;
  virtual const CameraConfig& config() const = 0;
  /// The detections of the frame exposed (mid-exposure) at t_exposure, seconds.
  virtual DetectionFrame capture(const Scene& scene, double t_exposure, std::int64_t frame_number) = 0;
};

/// Seconds: the run's colour mid-exposure minus depth mid-exposure, sim.render.color_time_offset
/// plus sim.render.color_time_offset_spread * U(-1, 1) from its own stream of sim.seed (no
/// draw where the spread is 0). The rendered D435 and the detection model both take it from
/// here, so that both sensors meet the same camera in a run.
double colourTimeOffset(const SimConfig& sim);

/// Reports each ball centre the real detector would find: inside the colour image,
/// within the depth range and the volume mask, not hidden behind another ball or the
/// arm, with D435 range noise (Intel's RMS model), lateral pixel noise and misses, random
/// or in bursts (camera_model.miss_correlation).
class DetectionCamera final : public SimCamera {
public:
  /// `camera` is the configured (calibrated) camera, the pose detections are reported in;
  /// `true_camera`, where given, is where it truly is (sim.model_error), the pose the scene
  /// is seen from. Without it the two are the same.
  DetectionCamera(const CameraConfig& camera, const VisionConfig& vision, const CameraModelConfig& model, Rng rng,
                  const CameraConfig* true_camera = nullptr);
  /// The same with the run's colour-depth offset followed: `sim`'s camera model, and its
  /// sim.render.color_time_offset (+ the per-run spread drawn from sim.seed, the renderer's
  /// draw: colourTimeOffset) lengthening the blur time, as the rendered detector's colour mask
  /// is smeared against its depth points by it. Every simulated match uses this one.
  DetectionCamera(const CameraConfig& camera, const VisionConfig& vision, const SimConfig& sim, Rng rng,
                  const CameraConfig* true_camera = nullptr);

  const CameraConfig& config() const override { return camera_; }
  DetectionFrame capture(const Scene& scene, double t_exposure, std::int64_t frame_number) override;

  /// Fraction (0..1) of ball `index`'s silhouette that the camera sees: 0 outside the
  /// colour image or depth range, less where another ball or the arm is in front.
  double visibleFraction(const Scene& scene, std::size_t index) const;

private:
  CameraConfig camera_;      ///< As configured: detections are reported in its pose.
  CameraConfig true_camera_; ///< As it is: the scene is seen from its pose.
  VisionConfig vision_;
  CameraModelConfig model_;
  Iso3 X_WC_;                ///< The configured pose.
  Iso3 X_WC_true_;
  Iso3 X_CW_true_;
  Iso3 X_color_W_true_;
  /// Seconds: the blur time, camera_model.blur_exposure plus |the run's colour-depth offset|.
  double blur_time_ = 0.0;
  double color_offset_ = 0.0;   ///< Seconds, the run's colour minus depth mid-exposure.
  double color_readout_ = 0.0;  ///< Seconds, the colour rolling shutter's readout (sim.render.color_readout).
  Rng rng_;
  std::map<int, bool> missed_;       ///< By ball id: whether the last frame missed it (bursts of misses).
  std::map<int, bool> blur_missed_;  ///< By ball id: whether blur made the last frame miss it.
};

} // namespace gk
