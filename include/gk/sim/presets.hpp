#pragma once
/// The worlds of sim.preset. Every number's source is in docs/physics.md ("Presets").
/// Header-only: the config loader applies them, and gk::config does not link gk::sim.
#include <span>
#include <string_view>
#include <vector>

#include "gk/sim/config.hpp"

namespace gk {

namespace preset_detail {

// The rendered D435 fitted to Intel's recording (docs/physics.md, bench camera-model), in
// both the realistic and the hard world.
inline constexpr std::string_view kMeasuredRenderer[] = {
    "sim.render.depth_noise_in_disparity=true",
    "sim.render.depth_subpixel_slope=0.11",
    "sim.render.depth_subpixel_knee=1.0",
    "sim.render.depth_subpixel_incidence=0.0225",
    "sim.render.depth_static_subpixel=0.1",
    "sim.render.depth_static_fade_start=1.45",
    "sim.render.depth_static_fade_end=1.75",
    "sim.render.depth_static_far_subpixel=0.045",
    "sim.render.depth_noise_correlation_px=3.8",
    "sim.render.depth_range_correlation_px=4.5",
    "sim.render.disparity_step=0.03125",
    "sim.render.hole_probability=0.0018",
    "sim.render.hole_cluster_rate=36.6",
    "sim.render.edge_width=2",
    "sim.render.edge_near_side=true",
    "sim.render.edge_invalid_probability=0.55",
    "sim.render.edge_near_invalid_probability=0.85",
    "sim.render.edge_flying_probability=0.45",
    "sim.render.color_readout=0.015",
    "sim.render.motion_samples=8",
};

// The colour image's realism (issue 15): highlights, shadows, the camera's gain and white
// balance, skin, objects near a ball's hue, and colour frames not exposed with their depth.
inline constexpr std::string_view kRealisticColour[] = {
    "sim.render.specular=1.0",
    "sim.render.shininess=60",
    "sim.render.ball_shadows=true",
    "sim.render.skin_bgr=[130, 150, 194]",
    "sim.render.distractors=2",
    "sim.render.gain_spread=0.1",
    "sim.render.white_balance_spread=0.05",
    "sim.render.gain_drift=0.02",
    "sim.render.white_balance_drift=0.01",
    "sim.render.drift_time=2.0",
    // Drawn per run from sim.seed; the detection model draws the same (colourTimeOffset).
    "sim.render.color_time_offset_spread=0.0083",
    "sim.render.unpaired_probability=0.005",
};

// Harder: a brighter, wider highlight, darker skin nearer the orange range, more distractors,
// twice the gain and white-balance errors, the worst colour-depth phase, more unpaired frames.
inline constexpr std::string_view kHardColour[] = {
    "sim.render.specular=2.0",
    "sim.render.shininess=30",
    "sim.render.ball_shadows=true",
    "sim.render.skin_bgr=[68, 82, 115]",
    "sim.render.distractors=4",
    "sim.render.gain_spread=0.2",
    "sim.render.white_balance_spread=0.1",
    "sim.render.gain_drift=0.04",
    "sim.render.white_balance_drift=0.02",
    "sim.render.drift_time=1.0",
    // The offset smears a moving ball's colour against its depth as blur does: the detection
    // model's blur time is blur_exposure (the depth exposure) plus it (docs/physics.md).
    "sim.render.color_time_offset=0.0083",
    "sim.render.unpaired_probability=0.02",
};

// The detection-level camera fitted to that renderer run through the real detector
// (`goalkeeper bench detection-model`, docs/physics.md), so that --sensor detections is as
// hard as --sensor rgbd: in both worlds, as the renderer is.
inline constexpr std::string_view kMeasuredDetections[] = {
    "sim.camera_model.miss_probability=0.0",
    "sim.camera_model.miss_correlation=0.0",
    "sim.camera_model.depth_noise_scale=1.1",
    "sim.camera_model.depth_subpixel_slope=0.049",
    "sim.camera_model.depth_noise_correlation_px=3.8",
    "sim.camera_model.range_reject=0.045",
    "sim.camera_model.range_bias=0.35",
    // The reach: recall at rest 1.5-3.2 m (bench detection-model, 300 sequences a 0.1-0.2 m bin).
    "sim.camera_model.min_depth_pixels=42",
    "sim.camera_model.min_depth_pixels_width=3",
    // Recall of the 2-6 m/s balls at 2-2.5 m, where blur misses (in pixels) are few: 0.8 ms
    // (refitted to the blur-aware detector, issue 16 item 1).
    "sim.camera_model.reach_blur_time=0.0008",
    "sim.camera_model.lateral_noise_px=0.0",
    "sim.camera_model.lateral_depth_fraction=0.75",
    "sim.camera_model.blur_exposure=0.00645",
    // The blur-aware detector (kMeasuredDetector) loses a blurred ball only beyond ~34 px of
    // smear (0.5 m at 6 m/s is 30 px); the report's lost half of them at 26.
    "sim.camera_model.miss_blur_half_px=34",
    "sim.camera_model.miss_blur_width_px=5",
    // Of the colour-depth offset's lengthening of the blur time, the blur-aware detector
    // still loses to 0.4 (hard's 8.3 ms offset: recall of 4-6 m/s balls within 1 m).
    "sim.camera_model.blur_offset_weight=0.4",
    "sim.camera_model.miss_blur_correlation=0.4",
};

// What the detector believes of its own centres (vision.detector's reported covariance) on
// the measured camera: the noise the detection model above draws, fitted to the rendered
// detector's errors (correlated pixels, a subpixel growing with range, the centre moving
// across the line of sight with the depth noise), so that its NIS is near 1 at rest.
inline constexpr std::string_view kMeasuredDetector[] = {
    "vision.detector.range_noise_scale=1.4",
    "vision.detector.range_noise_correlation_px=3.2",
    "vision.detector.range_noise_subpixel_slope=0.049",
    "vision.detector.range_noise_subpixel_knee=0.5",
    "vision.detector.range_noise_reject=0.045",
    "vision.detector.lateral_noise_px=0.0",
    "vision.detector.lateral_depth_fraction=0.9",
    // Balls blurred by the exposure (issue 16 item 1): the felt seen through the colour
    // smear is not held against the fit, the centre is refitted on the ball's own depth
    // (centred at mid-exposure), spheres in the felt are dropped and the covariance widens
    // along the smear (bench detection-model, docs/physics.md).
    "vision.detector.ignore_points_behind=true",
    "vision.detector.depth_refit_iterations=2",
    "vision.detector.min_center_height=0.0",
    "vision.detector.smear_variance_scale=0.15",
};
/// `world`'s own settings, then the measured renderer's, the detection model fitted to it
/// and the detector's belief of it, then `colour`'s.
inline std::vector<std::string_view> withMeasuredRenderer(std::span<const std::string_view> world,
                                                          std::span<const std::string_view> colour) {
  std::vector<std::string_view> all(world.begin(), world.end());
  all.insert(all.end(), std::begin(kMeasuredRenderer), std::end(kMeasuredRenderer));
  all.insert(all.end(), std::begin(kMeasuredDetections), std::end(kMeasuredDetections));
  all.insert(all.end(), std::begin(kMeasuredDetector), std::end(kMeasuredDetector));
  all.insert(all.end(), colour.begin(), colour.end());
  return all;
}

// Measured: the D435's exposure-to-host latency, its bursts and stalls, the servos and
// calibration as a real robot has them, and a person's throw (hand, slide, a felt that is
// not flat, a ball left lying).
inline constexpr std::string_view kRealistic[] = {
    "camera.latency=0.085",
    "planner.filter.camera_latency=0.085",  // the same delay, for timestamps: arrival
    "sim.timing.latency_jitter=0.008",
    "sim.timing.stall_probability=0.001",
    "sim.timing.stall_duration=0.1",
    "sim.timing.drop_probability=0.005",
    "sim.timing.drop_burst_frames=2",
    "sim.timing.timestamp_jitter=0.0005",
    "sim.model_error.servo_speed=0.1",
    "sim.model_error.servo_acceleration=0.1",
    "sim.model_error.supply_voltage=11.1",
    "sim.model_error.backlash_deg=0.33",
    "sim.model_error.camera_position=0.01",
    "sim.model_error.camera_angle_deg=0.5",
    "sim.shots.release_slip_min=0.0",
    "sim.shots.release_slip_max=0.5",
    "sim.shots.hand_time_min=0.05",
    "sim.shots.hand_time_max=0.2",
    "sim.ball.felt_tilt_max_deg=0.25",
    "sim.ball.seam_kick_max=0.02",
    "sim.shots.lying_balls_max=1",
};

// The test a demanding user would set: 1-6 m/s from 0.8-2.5 m, 100 ms with jitter and
// stalls, long bursts of lost frames, the colour stream's timestamp offset,
// +-20 % servos, a hidden and sliding release, two balls in a third of the shots.
inline constexpr std::string_view kHard[] = {
    "sim.shots.speed_min=1.0",
    "sim.shots.speed_max=6.0",
    "sim.shots.release_distance_min=0.8",
    "sim.shots.release_distance_max=2.5",
    "camera.latency=0.1",
    "planner.filter.camera_latency=0.1",
    "sim.timing.latency_jitter=0.02",
    "sim.timing.stall_probability=0.005",
    "sim.timing.stall_duration=0.15",
    "sim.timing.drop_probability=0.01",
    "sim.timing.drop_burst_frames=3",
    "sim.timing.timestamp_bias=0.008",
    "sim.timing.timestamp_jitter=0.001",
    "sim.model_error.servo_speed=0.2",
    "sim.model_error.servo_acceleration=0.2",
    "sim.model_error.supply_voltage=11.1",
    "sim.model_error.backlash_deg=0.5",
    "sim.model_error.camera_position=0.02",
    "sim.model_error.camera_angle_deg=1.0",
    "sim.shots.release_slip_min=0.0",
    "sim.shots.release_slip_max=1.0",
    "sim.shots.hand_time_min=0.05",
    "sim.shots.hand_time_max=0.2",
    "sim.ball.felt_tilt_max_deg=0.5",
    "sim.ball.seam_kick_max=0.05",
    "sim.shots.balls_per_shot_max=2",
    "sim.shots.balls_per_shot_weights=[2, 1, 1]",
    "sim.shots.release_spread=1.0",
    "sim.shots.lying_balls_max=2",
};

} // namespace preset_detail

/// The settings (key=value, as --set takes them) `preset` stands for, applied beneath the
/// configuration file and --set (the config loader); docs/physics.md gives their sources.
inline std::span<const std::string_view> presetSettings(SimPreset preset) {
  using namespace preset_detail;
  static const std::vector<std::string_view> realistic = withMeasuredRenderer(kRealistic, kRealisticColour);
  static const std::vector<std::string_view> hard = withMeasuredRenderer(kHard, kHardColour);
  switch (preset) {
  case SimPreset::Ideal: return {};
  case SimPreset::Realistic: return realistic;
  case SimPreset::Hard: return hard;
  }
  return {};
}

} // namespace gk
