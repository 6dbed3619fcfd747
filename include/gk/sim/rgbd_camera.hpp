#pragma once
/// The simulated RealSense D435: renders colour and depth of the simulated scene, and a
/// SimCamera that runs the real ball detector on what it renders.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "gk/common/rng.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/config.hpp"
#include "gk/vision/config.hpp"
#include "gk/vision/detector.hpp"
#include "gk/vision/rgbd.hpp"

namespace gk {

/// Ray-casts the scene (felt, floor, optional walls, balls, arm parts) into a D435 frame
/// with the D435's noise. Deterministic given the Rng. Reuses `out`'s buffers.
class D435Renderer {
public:
  D435Renderer(const CameraConfig& camera, const SimConfig& sim);
  ~D435Renderer();
  D435Renderer(D435Renderer&&) noexcept;
  D435Renderer& operator=(D435Renderer&&) noexcept;

  void render(const Scene& scene, double t_exposure, std::int64_t frame_number, Rng& rng, RgbdFrame& out);
  /// Seconds from the last frame's t_exposure to its colour image's mid-exposure (the colour-depth
  /// offset, one frame period earlier for an unpaired frame), rolling shutter aside.
  double lastColorShift() const;
  /// The last frame's colour channel gains, B, G, R (1 without gain or white-balance error).
  std::array<double, 3> lastColorGains() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The simulated D435 as a FrameSource, like a recording or a live camera: each next()
/// renders the scene the callback gives for the next exposure time (rate from the camera
/// configuration, first exposure at t0). For tools that take any frame source.
class SimFrameSource final : public FrameSource {
public:
  /// `scene_at(t)` returns the scene at time t (seconds); its ball vector must outlive the call.
  SimFrameSource(const CameraConfig& camera, const SimConfig& sim, std::function<Scene(double)> scene_at,
                 Rng rng, double t0 = 0.0, std::int64_t max_frames = -1);
  FrameStatus next(RgbdFrame& frame, std::string& message) override;

private:
  CameraConfig camera_;
  D435Renderer renderer_;
  std::function<Scene(double)> scene_at_;
  Rng rng_;
  double t0_;
  std::int64_t max_frames_;
  std::int64_t frame_number_ = 0;
};

/// Renders each frame and runs BallDetector on it: the whole vision pipeline in the loop.
class RgbdCamera final : public SimCamera {
public:
  /// `camera` is the configured (calibrated) camera the detector works with; `true_camera`,
  /// where given, is where it truly is (sim.model_error), the pose the scene is rendered from.
  RgbdCamera(const CameraConfig& camera, const VisionConfig& vision, const SimConfig& sim, Rng rng,
             const CameraConfig* true_camera = nullptr);

  const CameraConfig& config() const override { return camera_; }
  DetectionFrame capture(const Scene& scene, double t_exposure, std::int64_t frame_number) override;
  const RgbdFrame& lastFrame() const { return frame_; }

private:
  CameraConfig camera_;
  D435Renderer renderer_;
  BallDetector detector_;
  Rng rng_;
  RgbdFrame frame_;
};

} // namespace gk
