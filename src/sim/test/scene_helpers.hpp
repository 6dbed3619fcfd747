#pragma once
// Shared by the rendered-camera tests: balls and scenes written inline.
#include <utility>
#include <vector>

#include "gk/config/config.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/rgbd_camera.hpp"

namespace gk::test {

inline BallState ballAt(BallColor c, double x, double y) {
  BallState b;
  b.color = c;
  b.p = Vec2(x, y);
  return b;
}

inline Scene sceneOf(const std::vector<BallState>& balls, std::vector<GroundBox> arm = {}) {
  Scene s;
  s.balls = &balls;
  s.arm = std::move(arm);
  s.ball_radius = SimConfig{}.ball.radius;
  return s;
}

// One frame of `scene` rendered at t = 0, frame 0, from a fresh renderer and Rng(seed).
inline RgbdFrame renderOnce(const CameraConfig& cam, const SimConfig& sim, const Scene& scene, std::uint64_t seed = 1) {
  D435Renderer r(cam, sim);
  Rng rng(seed);
  RgbdFrame f;
  r.render(scene, 0.0, 0, rng, f);
  return f;
}

// Everything random switched off: the true scene, rounded to 1 mm and 1 DN.
inline SimConfig quietSim() {
  SimConfig s;
  s.render.color_noise = 0.0;
  s.render.depth_noise_scale = 0.0;
  s.render.hole_probability = 0.0;
  s.render.hole_cluster_rate = 0.0;
  s.render.edge_invalid_probability = 0.0;
  s.render.edge_flying_probability = 0.0;
  s.render.stereo_occlusion = false;
  s.render.disparity_step = 0.0;  // not random, but it moves depths off the true ones by up to half a step
  return s;
}

/// The simulator of the realistic preset (gk/sim/presets.hpp): the rendered D435 fitted to
/// Intel's recording, with exposure blur and the rolling shutter.
inline SimConfig realisticSim() { return loadConfigFromString("", "realisticSim", {"sim.preset=realistic"}).sim; }

/// The rendered D435's depth as it was before issue 15 (the ideal preset's, SimConfig{}) (Intel's constant-subpixel noise on z,
/// independent per pixel, no disparity steps, 0.5 % lone holes, a 1-pixel far-side edge band
/// at probability 0.5): for tests about something other than the camera's realism, whose
/// bounds were set on that camera.
inline void legacyDepth(SimConfig& sim) {
  RenderConfig& r = sim.render;
  r.depth_noise_in_disparity = false;
  r.depth_subpixel_slope = 0.0;
  r.depth_noise_correlation_px = 0.0;
  r.disparity_step = 0.0;
  r.hole_probability = 0.005;
  r.hole_cluster_rate = 0.0;
  r.edge_width = 1;
  r.edge_near_side = false;
  r.edge_invalid_probability = 0.5;
  r.edge_flying_probability = 0.0;
}

inline SimConfig legacyDepthSim() {
  SimConfig s;
  legacyDepth(s);
  return s;
}

} // namespace gk::test
