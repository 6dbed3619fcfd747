#pragma once
/// Simulator configuration. Physical parameters come from real hardware; the
/// source of each default is in docs/physics.md.
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gk/common/schema.hpp"

namespace gk {

/// Golf balls (shared/reference.md) and their contacts.
struct BallConfig {
  double radius = 0.02135;            ///< Metres (42.67 mm diameter).
  double mass = 0.0459;               ///< Kilograms.
  double rolling_decel_min = 0.25;    ///< m/s^2, lower end of the per-shot rolling deceleration.
  double rolling_decel_max = 0.45;    ///< m/s^2, upper end.
  /// m/s^2, friction deceleration while the ball slides on the felt (mu * g), e.g. after
  /// it bounces off the paddle still spinning forward. RoboCup: ER-Force 2.79, TIGERs 3.6.
  double sliding_decel = 3.0;
  double restitution_ball = 0.85;     ///< Coefficient of restitution, ball on ball.
  double restitution_arm = 0.6;       ///< Coefficient of restitution, ball on paddle, links and base.
  double friction = 0.1;              ///< Coulomb friction coefficient at contacts.
  /// Degrees: the felt's tilt, drawn per shot uniform in 0..this, its downhill heading
  /// uniform. A rolling ball accelerates downhill at 5/7 g sin(tilt) (a sliding one at
  /// g sin(tilt)), so its path curves. 0 = flat (docs/physics.md).
  double felt_tilt_max_deg = 0.0;
  /// m/s: a seam across the pitch (a line x = const, drawn per shot in seam_x_min..max)
  /// gives a ball crossing it a sideways (y) velocity change drawn per shot uniform in
  /// -this..this, the same for every crossing. 0 = no seam.
  double seam_kick_max = 0.0;
  double seam_x_min = 0.5;  ///< Metres, frame W: nearest place of the seam.
  double seam_x_max = 2.0;  ///< Metres, frame W: farthest place of the seam.

  template <class V>
  void visit(V& v) {
    v.value("radius", radius, Range{0.005, 0.2}, "m, ball radius");
    v.value("mass", mass, Range{0.001, 5.0}, "kg, ball mass");
    v.value("rolling_decel_min", rolling_decel_min, Range{0.0, 20.0}, "m/s^2, rolling deceleration, lower end");
    v.value("rolling_decel_max", rolling_decel_max, Range{0.0, 20.0}, "m/s^2, rolling deceleration, upper end");
    v.value("sliding_decel", sliding_decel, Range{0.0, 50.0}, "m/s^2, friction deceleration while sliding");
    v.value("restitution_ball", restitution_ball, Range{0.0, 1.0}, "restitution, ball on ball");
    v.value("restitution_arm", restitution_arm, Range{0.0, 1.0}, "restitution, ball on arm and base");
    v.value("friction", friction, Range{0.0, 2.0}, "friction coefficient at contacts");
    v.value("felt_tilt_max_deg", felt_tilt_max_deg, Range{0.0, 5.0},
            "deg, felt tilt per shot uniform 0..this, downhill heading uniform (curved paths); 0 = flat");
    v.value("seam_kick_max", seam_kick_max, Range{0.0, 1.0},
            "m/s, sideways velocity change where a ball crosses the seam, per shot uniform -this..this; 0 = no seam");
    v.value("seam_x_min", seam_x_min, Range{0.0, 20.0}, "m, world x of the seam across the pitch, lower end");
    v.value("seam_x_max", seam_x_max, Range{0.0, 20.0}, "m, world x of the seam across the pitch, upper end");
  }
};

/// How balls are rolled at the goalkeeper.
struct ShotConfig {
  double release_distance_min = 1.2;  ///< Metres from the arm base.
  double release_distance_max = 2.5;  ///< Metres from the arm base.
  double speed_min = 1.0;             ///< m/s, initial speed, uniform.
  double speed_max = 4.0;             ///< m/s.
  double goal_half_width = 0.175;     ///< Metres: the goal mouth is x = 0, |y| <= this.
  /// Balls thrown in one shot, drawn per shot uniform in min..max (each a different
  /// colour, so at most the number of sim.colors, and up to 3): several people throwing.
  int balls_per_shot_min = 1;
  int balls_per_shot_max = 1;
  /// Relative weights of 1, 2 and 3 balls among balls_per_shot_min..max (equal: uniform).
  /// E.g. [2, 1, 1] with 1..2 throws two balls in a third of the shots.
  std::array<double, 3> balls_per_shot_weights{1.0, 1.0, 1.0};
  /// Seconds: the first ball leaves at the shot's start, each other one uniform in
  /// 0..this after it (an audience throwing together spreads over about a second).
  double release_spread = 0.3;
  double max_duration = 10.0;         ///< Seconds after which a shot ends, balls still rolling or not.
  /// Slip at release, per ball uniform in min..max: the ball leaves the hand with the
  /// velocity v0 and the spin velocity (1 - slip) v0, so it slides (sim.ball.sliding_decel)
  /// until it rolls at (1 - 2 slip / 7) v0. 0 = released rolling, 1 = no spin at all.
  double release_slip_min = 0.0;
  double release_slip_max = 0.0;
  /// Seconds after release during which the thrower's hand still covers the ball (a box
  /// around it and the forearm behind, moving with it), per ball uniform in min..max: no
  /// camera sees it then. 0 = seen from its first frame.
  double hand_time_min = 0.0;
  double hand_time_max = 0.0;
  /// Balls left lying still on the felt when the shot starts, uniform in min..max: not
  /// thrown, not scored, they roll only when something hits them.
  int lying_balls_min = 0;
  int lying_balls_max = 0;
  double lying_distance_min = 0.4;  ///< Metres from the arm base: nearest a lying ball lies.
  double lying_distance_max = 2.5;  ///< Metres from the arm base: farthest a lying ball lies.

  template <class V>
  void visit(V& v) {
    v.value("release_distance_min", release_distance_min, Range{0.1, 20.0}, "m from the arm base");
    v.value("release_distance_max", release_distance_max, Range{0.1, 20.0}, "m from the arm base");
    v.value("speed_min", speed_min, Range{0.01, 20.0}, "m/s, initial speed, lower end");
    v.value("speed_max", speed_max, Range{0.01, 20.0}, "m/s, initial speed, upper end");
    v.value("goal_half_width", goal_half_width, Range{0.01, 5.0}, "m, half width of the goal mouth");
    v.value("balls_per_shot_min", balls_per_shot_min, Range{1, 3}, "balls thrown in one shot, lower end");
    v.value("balls_per_shot_max", balls_per_shot_max, Range{1, 3}, "balls thrown in one shot, upper end");
    v.value("balls_per_shot_weights", balls_per_shot_weights, Range{0.0, 1000.0},
            "relative weights of 1, 2 and 3 balls within min..max (equal = uniform)");
    v.value("release_spread", release_spread, Range{0.0, 5.0}, "s, spread of release times in one shot");
    v.value("max_duration", max_duration, Range{0.5, 120.0}, "s, a shot ends after this");
    v.value("release_slip_min", release_slip_min, Range{0.0, 2.0},
            "slip at release, lower end: spin velocity (1 - slip) v0; 0 = rolling, 1 = no spin");
    v.value("release_slip_max", release_slip_max, Range{0.0, 2.0}, "slip at release, upper end");
    v.value("hand_time_min", hand_time_min, Range{0.0, 1.0}, "s after release the hand hides the ball, lower end");
    v.value("hand_time_max", hand_time_max, Range{0.0, 1.0}, "s after release the hand hides the ball, upper end");
    v.value("lying_balls_min", lying_balls_min, Range{0, 10}, "balls lying still on the felt at a shot's start, lower end");
    v.value("lying_balls_max", lying_balls_max, Range{0, 10}, "balls lying still on the felt at a shot's start, upper end");
    v.value("lying_distance_min", lying_distance_min, Range{0.1, 20.0}, "m from the arm base, nearest lying ball");
    v.value("lying_distance_max", lying_distance_max, Range{0.1, 20.0}, "m from the arm base, farthest lying ball");
  }
};

/// The detection-level camera model: what the real detector delivers, without rendering.
struct CameraModelConfig {
  double miss_probability = 0.02;  ///< Probability that a visible ball is not detected in a frame.
  /// Lag-1 correlation of a ball's misses from frame to frame: 0 independent, towards 1 in
  /// ever longer bursts (blur, a shadow, a hand), the long-run rate staying miss_probability.
  double miss_correlation = 0.0;
  /// Range noise of a centre = this * depthRms(z) / sqrt(N), N the depth pixels on the ball:
  /// a sphere fit averages its pixels. 1 would be independent pixels; 5 is what the real
  /// detector achieves on rendered D435 frames (`goalkeeper bench vision`: 0.4, 2.5, 10 and
  /// 15 mm RMS at 0.75, 1.25, 1.75, 2.25 m; docs/physics.md) [realistic: 1.1, with the
  /// range-dependent subpixel and correlated pixels below].
  double depth_noise_scale = 5.0;
  double lateral_noise_px = 0.5;   ///< Pixels of centre noise across the image (colour focal length) [realistic: 0].
  double occlusion_fraction = 0.5; ///< A ball more than this fraction hidden is not reported.
  /// Depth pixels a ball must cover to be detected (the detector's morphology and sphere
  /// fit need them): with 25 the reach is about 2.9 m, between the rendered detector's
  /// last detection (2.5 m) and its first miss (3.1 m).
  double min_depth_pixels = 25.0;
  /// Depth pixels: 0 = min_depth_pixels is a hard reach (ideal); else a ball covering N depth
  /// pixels is found with probability 1 / (1 + exp(-(N - min_depth_pixels) / this)) each frame,
  /// the rendered detector's recall falling off beyond 2 m as a ball's pixels get few (holes,
  /// edge pixels, the blob's morphology) [realistic: fitted, docs/physics.md].
  double min_depth_pixels_width = 0.0;
  /// Seconds: with the soft reach, a ball moving at speed v counts as N * 2R / (2R + v * this)
  /// pixels (its colour smeared along its track keeps fewer of its depth pixels in the blob)
  /// [realistic: fitted, docs/physics.md]. 0 = speed does not shorten the reach.
  double reach_blur_time = 0.0;
  /// The keys from here on default to off (the ideal camera above); the realistic and hard
  /// presets set the values fitted to the rendered D435 + detector, in brackets
  /// (`goalkeeper bench detection-model`, docs/physics.md).
  /// Pixels of disparity RMS gained per metre of range beyond depth_subpixel_knee, on top of
  /// camera.subpixel, in the range noise's per-pixel depth RMS: the rendered D435's
  /// (sim.render.depth_subpixel_slope) [realistic: 0.049]. 0 = Intel's constant subpixel.
  double depth_subpixel_slope = 0.0;
  double depth_subpixel_knee = 0.5;  ///< Metres: the subpixel is camera.subpixel up to here [0.5].
  /// Pixels: the depth noise's correlation length (sim.render.depth_noise_correlation_px). The
  /// N pixels on a ball then average to N_eff = 1 + N / (4 pi l^2) independent ones, not N
  /// [realistic: 3.8, the renderer's]. 0 = independent pixels (N_eff = N).
  double depth_noise_correlation_px = 0.0;
  /// Metres: a centre whose range error drawn exceeds this is a miss (the sphere fit fails its
  /// inlier test where the depth noise over the ball is large) [realistic: 0.045]. 0 = off.
  double range_reject = 0.0;
  /// Range σs (this detection's) by which the centre is drawn nearer the camera: the rendered
  /// detector's known-radius fit to a noisy cap sits 0.3-0.6 σ in front of the ball at 1-2.5 m
  /// (bench detection-model) [realistic: 0.35]. 0 = unbiased.
  double range_bias = 0.0;
  /// Lateral centre noise that scales with the depth noise: this times Intel's per-pixel depth
  /// RMS (depthRms) times |the range error's standard normal draw|, per axis across the line of
  /// sight (a frame whose depth noise over the ball is large moves the fit every way)
  /// [realistic: 0.75]. 0 = off.
  double lateral_depth_fraction = 0.0;
  /// Seconds of exposure over which a moving ball smears: blur = speed * this * depth fx / z
  /// pixels [realistic: 0.00645, the depth exposure, sim.render.depth_exposure]. 0 = no blur misses.
  double blur_exposure = 0.0;
  /// Pixels of blur at which half the balls are missed (logistic in blur pixels) [realistic:
  /// 26]. 0 = off.
  double miss_blur_half_px = 0.0;
  double miss_blur_width_px = 3.0;  ///< Pixels, the logistic's scale [realistic: 4].
  /// Lag-1 correlation of blur misses (a chain of their own, like miss_correlation's) [realistic: 0.4].
  double miss_blur_correlation = 0.0;
  /// The fraction of the colour-depth offset's lengthening of the blur time (blur_exposure's
  /// |offset + row| - |row|) that still costs the detector recall: 1 = all of it (the
  /// report's detector, which takes the depth under the colour mask); the blur-aware
  /// detector (vision.detector.ignore_points_behind, the depth refit) recovers most of it
  /// [realistic: fitted, docs/physics.md].
  double blur_offset_weight = 1.0;

  template <class V>
  void visit(V& v) {
    v.value("miss_probability", miss_probability, Range{0.0, 1.0}, "probability a visible ball is missed");
    v.value("miss_correlation", miss_correlation, Range{0.0, 0.99}, "lag-1 correlation of a ball's misses (bursts)");
    v.value("depth_noise_scale", depth_noise_scale, Range{0.0, 100.0},
            "range noise = this * depth RMS / sqrt(depth pixels on the ball)");
    v.value("min_depth_pixels", min_depth_pixels, Range{0.0, 100000.0}, "depth pixels a ball must cover to be detected");
    v.value("min_depth_pixels_width", min_depth_pixels_width, Range{0.0, 1000.0},
            "depth pixels, scale of a soft reach (logistic about min_depth_pixels); 0 = hard reach");
    v.value("reach_blur_time", reach_blur_time, Range{0.0, 0.1},
            "s, the soft reach counts N * 2R / (2R + speed * this) pixels; 0 = off");
    v.value("lateral_noise_px", lateral_noise_px, Range{0.0, 100.0}, "pixels, centre noise across the image");
    v.value("occlusion_fraction", occlusion_fraction, Range{0.0, 1.0}, "hidden fraction above which a ball is not seen");
    v.value("depth_subpixel_slope", depth_subpixel_slope, Range{0.0, 1.0},
            "px of disparity RMS per m beyond depth_subpixel_knee in the range noise; 0 = camera.subpixel");
    v.value("depth_subpixel_knee", depth_subpixel_knee, Range{0.0, 20.0}, "m, range up to which the subpixel is camera.subpixel");
    v.value("depth_noise_correlation_px", depth_noise_correlation_px, Range{0.0, 20.0},
            "px, depth noise correlation: a ball's N pixels average as 1 + N / (4 pi l^2); 0 = independent");
    v.value("range_reject", range_reject, Range{0.0, 1.0}, "m, a centre with a larger range error is missed; 0 = off");
    v.value("range_bias", range_bias, Range{-5.0, 5.0}, "range sigmas by which the centre is drawn nearer the camera; 0 = unbiased");
    v.value("lateral_depth_fraction", lateral_depth_fraction, Range{0.0, 10.0},
            "lateral noise = this * depth RMS * |range draw| per axis, on top of lateral_noise_px; 0 = off");
    v.value("blur_exposure", blur_exposure, Range{0.0, 0.1}, "s, exposure for blur = speed * this * fx / z px; 0 = off");
    v.value("miss_blur_half_px", miss_blur_half_px, Range{0.0, 1000.0},
            "px of blur at which half the balls are missed (logistic); 0 = off");
    v.value("miss_blur_width_px", miss_blur_width_px, Range{0.01, 1000.0}, "px, scale of the blur-miss logistic");
    v.value("miss_blur_correlation", miss_blur_correlation, Range{0.0, 0.99}, "lag-1 correlation of blur misses");
    v.value("blur_offset_weight", blur_offset_weight, Range{0.0, 1.0},
            "fraction of the colour-depth offset's lengthening of the blur time that costs recall");
  }
};

/// The rendered D435 (D435Renderer): what the scene looks like to colour and depth.
/// Colours are 8-bit BGR as the colour stream delivers them. Felt area, colours and noise
/// follow the report (II.A, III.A) and shared/reference.md; [E] marks a modelling choice,
/// not a measurement.
struct RenderConfig {
  /// Metres, frame W: the asphalt felt rectangle on the ground (depth sees it, report II.A).
  /// Default: the detector's volume mask (VisionConfig::volume), which the report sized to the felt.
  double felt_x_min = 0.0;
  double felt_x_max = 3.0;
  double felt_y_min = -1.0;
  double felt_y_max = 1.0;
  /// Vertical felt walls at the felt's far edge and both sides (report III.A: set up against
  /// the sun). Off by default: the report's lab runs had none.
  bool walls = false;
  double wall_height = 0.5;  ///< Metres above the ground [E]; the report gives no height.
  /// BGR 0..255. Asphalt felt: near-black, V about 35 [E], below every detector V minimum
  /// (report II.A.1: "consistent dark black colour which does not result in false positives").
  std::array<double, 3> felt_bgr{33.0, 35.0, 36.0};
  /// BGR: the lab floor tiles around the felt, light and unsaturated [E]; depth 0 there (report II.A).
  std::array<double, 3> floor_bgr{185.0, 190.0, 196.0};
  /// BGR: whatever a ray that hits nothing sees (the lab's walls) [E]; depth 0.
  std::array<double, 3> background_bgr{120.0, 122.0, 125.0};
  /// BGR: the arm's printed-plastic links, paddle and base, light grey [E].
  std::array<double, 3> arm_bgr{205.0, 208.0, 210.0};
  /// BGR albedo of the balls, fully lit. Chosen inside the detector's HSV defaults
  /// (DetectorConfig) with margin, lit or shaded: green H 62 S 217, blue H 110 S 232,
  /// orange H 13 S 235 (OpenCV 8-bit HSV).
  std::array<double, 3> green_bgr{40.0, 200.0, 30.0};
  std::array<double, 3> blue_bgr{220.0, 90.0, 20.0};
  std::array<double, 3> orange_bgr{20.0, 120.0, 255.0};
  /// Frame W, towards the light (need not be unit): overhead lab lights, a little behind
  /// and left of the camera [E].
  std::array<double, 3> light_direction{-0.3, 0.2, 1.0};
  /// Fraction of the albedo a surface facing away from the light keeps [E]: 0.45 keeps the
  /// darkest ball pixel at V >= 90 (green), 99 (blue), 115 (orange), above the detector's
  /// minima of 60, 50 and 90 with room for noise.
  double ambient = 0.45;
  /// DN (0..255), Gaussian colour sensor noise per channel [E]: a few DN is typical of an
  /// 8-bit sensor in indoor light.
  double color_noise = 2.0;
  /// Multiplies the per-pixel depth noise model below (Intel's Z^2 * subpixel / (f * B),
  /// reference.md, with the range-dependent subpixel).
  double depth_noise_scale = 1.0;
  /// The keys from here to motion_samples default to the ideal renderer (independent
  /// per-pixel noise, instantaneous exposure); the realistic and hard presets set the values
  /// fitted to Intel's recording, given in brackets [realistic: ...] (gk/sim/presets.hpp).
  /// Add the noise to the disparity fB/z (what a stereo matcher errs in) rather than to z.
  /// false: z + Intel's RMS * normal [realistic: true].
  bool depth_noise_in_disparity = false;
  /// Pixels of disparity RMS gained per metre of range beyond depth_subpixel_knee, on top
  /// of camera.subpixel (0.08): fitted with depth_subpixel_incidence to the real D435
  /// recording's temporal σ at 0.5-2.4 m (`goalkeeper bench camera-model`, docs/physics.md)
  /// [D]. With depth_range_correlation_px it is drawn on its own field, so it adds to the
  /// rest in quadrature, not in amplitude. 0 = Intel's constant subpixel [realistic: 0.11].
  double depth_subpixel_slope = 0.0;
  /// Metres: the subpixel is camera.subpixel up to here [realistic: 1.0, D].
  double depth_subpixel_knee = 0.5;
  /// Pixels of disparity RMS gained per unit of sec θ - 1, θ the angle between a surface's
  /// normal and the line of sight: an oblique surface spreads the disparity over the
  /// matcher's window. Needs depth_noise_in_disparity. 0 = none [realistic: 0.0225, fitted
  /// with the slope and knee to the recording's temporal σ at incidences of 38-72°, D].
  double depth_subpixel_incidence = 0.0;
  /// Degrees: the incidence beyond which the term above stops growing: the recording has no
  /// surface beyond 72° to fit it to (a ball's limb and the far felt reach 90°).
  double depth_incidence_max_deg = 72.0;
  /// Pixels: the depth noise is white noise blurred by a Gaussian of this σ (spatially
  /// correlated, as the real D435's: the autocorrelation of two frames' difference is
  /// 0.90-0.98 at a lag of 1 px and 0.31-0.35 at 8 px at 0.5-1.45 m, which a blur of
  /// 3.8 px gives) [D]. 0 = independent per-pixel noise [realistic: 3.8].
  double depth_noise_correlation_px = 0.0;
  /// Pixels: the part of the disparity noise that grows with range (depth_subpixel_slope's)
  /// is white noise blurred by a Gaussian of this σ, drawn apart from the rest: in Intel's
  /// recording the frame-to-frame error's ball-patch and 16-px-block means grow with range
  /// (0.05-0.07 px at 0.5-0.75 m, 0.1 px at 1.75-2.4 m) while what a block's plane leaves
  /// stays at 0.05-0.09 px, and the autocorrelation of the two frames' difference at 8 px
  /// rises from 0.31-0.35 to 0.52 on the painted wall at 1.76 m [D: 4.5 px, fitted with
  /// the slope]. Needs depth_noise_in_disparity. 0 = the same field as the rest
  /// (depth_noise_correlation_px) [realistic: 4.5].
  double depth_range_correlation_px = 0.0;
  /// Pixels of disparity RMS of a fixed-pattern error: the part of a D4's stereo error that
  /// a static scene shows the same in every frame (the projector's dots and the matcher's
  /// bias sit still in the image). In Intel's recording 67-79 % of the plane residual at
  /// 0.5-1.45 m is common to its two frames, about 0.1 px of disparity; 15-30 % on the
  /// painted wall at 1.75-1.9 m [D]. Fixed per camera and seed, in image coordinates, so a
  /// moving ball meets a different part of it each frame. Needs depth_noise_in_disparity.
  /// 0 = none [realistic: 0.1, D].
  double depth_static_subpixel = 0.0;
  /// Pixels: the fixed pattern is white noise blurred by a Gaussian of this σ (the
  /// recording's common residual has a lag-1, 2, 4 autocorrelation of 0.89, 0.63, 0.1-0.16:
  /// a Gaussian autocorrelation of σ 2.05 px, i.e. a blur of 1.45 px) [D].
  double depth_static_correlation_px = 1.45;
  /// Metres: from depth_static_fade_start to depth_static_fade_end the fixed pattern's RMS
  /// goes linearly from depth_static_subpixel to depth_static_far_subpixel, and stays there
  /// beyond. In the recording 67-77 % of the plane residual is common to both frames at
  /// 0.5-1.45 m (0.09-0.11 px; a white wall, a whiteboard and a bag), 32-41 % at 1.75-2.4 m
  /// (0.04-0.065 px; the painted wall): the projector's fixed dots fade on a far plain
  /// surface, as its light does (1/z^2). The one recording cannot tell range from surface;
  /// the renderer takes it as range [D, docs/physics.md]. end <= start: no ramp
  /// [realistic: 1.45, 1.75, 0.045].
  double depth_static_fade_start = 0.0;
  double depth_static_fade_end = 0.0;
  double depth_static_far_subpixel = 0.0;  ///< Pixels of disparity RMS beyond depth_static_fade_end.
  /// Pixels: disparity is reported in steps of this (the D4's 1/32 px subpixel) [D]; 0 = off
  /// [realistic: 1/32].
  double disparity_step = 0.0;
  /// Probability that a depth pixel is a lone random hole (0) [E, 0.5 %; realistic: 0.18 %,
  /// the real recording's smooth surfaces have 0.33 % holes, 53 % of them outside clusters
  /// of >= 20 px, D].
  double hole_probability = 0.005;
  /// Clusters of holes per million depth pixels [D]: the recording's 0.157 % of smooth pixels
  /// in clusters of >= 20 px over their mean size of 57 px is 27.5; 36.6 is what gives those
  /// figures through the same estimator (it misses clusters on the blocks it rejects, in the
  /// recording as in the renderer). 0 = none [realistic: 36.6].
  double hole_cluster_rate = 0.0;
  /// Pixels: a cluster is a disc of hole_cluster_min_pixels plus an exponential with mean
  /// (hole_cluster_mean_pixels - min) [D: mean 57 px in the recording; min the cluster threshold].
  double hole_cluster_min_pixels = 20.0;
  double hole_cluster_mean_pixels = 57.0;
  /// Metres: neighbouring true depths differing by more than this are a depth edge [E].
  double edge_threshold = 0.05;
  /// Pixels on each side of a depth edge (the far side only unless edge_near_side) that may
  /// be invalid or flying (stereo matching fails where its window straddles the edge).
  int edge_width = 1;
  /// [realistic: 2]
  bool edge_near_side = false;  ///< The band is on the near side too [D; realistic: true]; false: far side only.
  /// Probability that each of those pixels is 0 (on the near side see
  /// edge_near_invalid_probability) [E, 0.5; realistic: 0.55, fitted with it to the
  /// recording's step pixels, 62 % invalid, D].
  double edge_invalid_probability = 0.5;
  /// Probability that each of those pixels is flying: its depth moved towards the other
  /// side's by a uniform 25-75 % of the step (the recording's crossing pixels with depth are
  /// mostly in the step's middle half) [D: fitted to its 24 % intermediate]. 0 = none
  /// [realistic: 0.45].
  double edge_flying_probability = 0.0;
  /// Probability that a band pixel on the near side is 0 (its flying probability then at
  /// most 1 minus this): a near object's rim fails the stereo match more often than the
  /// background beside it. The recording's step pixels with depth are background-like more
  /// often than foreground-like (7.9 % and 5.4 % of them), which a rim invalid at 0.85 and
  /// a far side at 0.55 give through the same estimator [D: fitted to those]. Negative
  /// (-1) = as edge_invalid_probability [realistic: 0.85].
  double edge_near_invalid_probability = -1.0;
  /// Seconds: the depth imagers' global-shutter exposure, centred on the frame's t_exposure;
  /// a moving ball is rendered at motion_samples instants across it [D: 6.45 ms in the real
  /// recording's metadata]. A depth pixel shows the ball if the ball covers it for at least
  /// half of them, at their mean depth [E: what a stereo match of the smear settles on].
  double depth_exposure = 0.00645;
  /// Seconds: the colour camera's exposure per row [D: 16.6 ms, auto exposure, in the
  /// recording's metadata]; a pixel's colour is the average over the instants.
  double color_exposure = 0.0166;
  /// Seconds from the top row's exposure to the bottom row's (the OV2740's rolling shutter),
  /// centred on t_exposure [E: at 60 fps the read-out spans most of the 16.7 ms frame]. 0 = global
  /// [realistic: 0.015].
  double color_readout = 0.0;
  /// Instants per exposure at which moving balls are rendered [E: 8 keeps a 4 m/s ball's
  /// 66 mm colour smear in steps of 8 mm]. 1 = no motion blur [realistic: 8].
  int motion_samples = 1;
  /// Depth is 0 where the right imager (one baseline to the right) cannot see what the left
  /// one does: the shadow left of near objects and the band at the image's left edge, as
  /// a D400's depth, referenced to its left imager, shows.
  bool stereo_occlusion = true;
  /// Sunlit patches on the felt where depth is 0 and colour brighter (report III.A). 0 = off.
  /// Their centres are uniform on the felt, drawn from sim.seed when the renderer is built.
  int sun_patches = 0;
  double sun_radius = 0.25;     ///< Metres, radius of each patch on the felt [E].
  double sun_brightness = 3.0;  ///< Colour gain of sunlit felt [E] (V 35 becomes about 105).
  /// The keys from here to unpaired_probability are the colour image's realism (issue 15):
  /// each defaults to off, the ideal renderer; the realistic and hard presets set them
  /// (gk/sim/presets.hpp; sources in docs/physics.md).
  /// Blinn-Phong highlight on the balls: specular * 255 * max(0, n.h)^shininess DN added to
  /// every channel, h the unit half vector between light_direction and the direction to the
  /// camera, so that its centre saturates towards white and leaves the HSV ranges [E: a
  /// glossy cover (n = 1.5, 4 % Fresnel reflection) under a ceiling panel peaks at ~1.7x the
  /// diffuse white, the dimples break it up; realistic 1.0]. 0 = no highlight.
  double specular = 0.0;
  /// Blinn-Phong exponent of the highlight: half its peak at 8.7 degrees between n and h for
  /// 60 [E: a ceiling panel's ~10 degrees, widened by the dimples; realistic 60].
  double shininess = 60.0;
  /// Ground pixels (felt and floor) whose ray towards the light hits a ball are lit by the
  /// ambient light alone: ambient / (ambient + (1 - ambient) * light_z) of their colour
  /// [geometry]. Sunlit felt keeps the sun. false = no shadows [realistic: true].
  bool ball_shadows = false;
  /// BGR of the throwers' hands and forearms (BoxSurface::Skin). Default: the arm's grey, as
  /// before there were skin boxes [realistic: the ColorChecker's light-skin patch, D].
  std::array<double, 3> skin_bgr{205.0, 208.0, 210.0};
  /// BGR of the felt walls (walls: true). Default: the default felt_bgr (a configuration
  /// that changes felt_bgr and wants walls of the same felt sets this too).
  std::array<double, 3> wall_bgr{33.0, 35.0, 36.0};
  /// Objects near a ball's hue standing on the felt, inside the detector's volume mask: boxes
  /// at the felt's far and side edges where the colour camera sees them, placed from sim.seed
  /// when the renderer is built (bags, boxes, a jacket at the edge of a stand) [E]. They do not
  /// collide. 0 = none [realistic: 2].
  int distractors = 0;
  /// Metres: each distractor's length (along the edge), width and height [E: a bag or a box;
  /// below the volume mask's 0.10 m top so that all of it is inside].
  std::array<double, 3> distractor_size{0.2, 0.1, 0.08};
  /// BGR of the distractors, lit [D: the yellow wall of Intel's recording, the median of its
  /// 16-pixel blocks: OpenCV HSV 18/98/156, inside the orange hue range, 22 counts of
  /// saturation below the orange minimum; docs/physics.md].
  std::array<double, 3> distractor_bgr{96.0, 131.0, 156.0};
  /// Fraction: the colour image's overall gain (auto exposure's error) is drawn once per run
  /// (from sim.seed) uniform in 1 +- this. 0 = exact [realistic: 0.1].
  double gain_spread = 0.0;
  /// Fraction: the blue and red channels' gains relative to green (auto white balance's
  /// error) are drawn once per run uniform in 1 +- this each. 0 = exact [realistic: 0.05].
  double white_balance_spread = 0.0;
  /// Fraction: standard deviation of the overall gain's slow drift frame to frame (auto
  /// exposure hunting), a first-order random walk with time constant drift_time around the
  /// run's gain. 0 = none [realistic: 0.02].
  double gain_drift = 0.0;
  /// Fraction: likewise for the blue and red gains, each its own walk (auto white balance
  /// hunting). 0 = none [realistic: 0.01].
  double white_balance_drift = 0.0;
  /// Seconds: the drifts' time constant (their correlation falls by 1/e over it) [E: auto
  /// exposure and white balance settle over about a second; realistic 2].
  double drift_time = 2.0;
  /// Seconds: the colour image's mid-exposure time minus the depth image's, the same for
  /// every frame (the D435's colour and depth sensors are not synchronised; the SDK pairs
  /// frames by timestamp). 0 = simultaneous [hard: 0.0083, half a frame at 60 fps].
  double color_time_offset = 0.0;
  /// Seconds: a per-run offset on top, uniform in +-this, drawn from sim.seed (the phase
  /// between two free-running 60 fps sensors paired to the nearest frame: up to half a frame)
  /// [E; realistic: 0.0083]. 0 = none.
  double color_time_offset_spread = 0.0;
  /// Per frame: probability that the colour image is the previous colour frame's, exposed
  /// 1 / camera.rate earlier than the pairing offset says (the syncer paired a late or lost
  /// colour frame's predecessor). 0 = always paired [realistic: 0.005].
  double unpaired_probability = 0.0;

  template <class V>
  void visit(V& v) {
    const Range xy{-20.0, 20.0};
    const Range bgr{0.0, 255.0};
    v.value("felt_x_min", felt_x_min, xy, "m, world frame, felt rectangle (depth sees it)");
    v.value("felt_x_max", felt_x_max, xy, "m, world frame, felt rectangle");
    v.value("felt_y_min", felt_y_min, xy, "m, world frame, felt rectangle");
    v.value("felt_y_max", felt_y_max, xy, "m, world frame, felt rectangle");
    v.value("walls", walls, "vertical felt walls at the felt's far edge and sides");
    v.value("wall_height", wall_height, Range{0.0, 5.0}, "m, height of the felt walls");
    v.value("felt_bgr", felt_bgr, bgr, "BGR 0..255, asphalt felt");
    v.value("floor_bgr", floor_bgr, bgr, "BGR 0..255, lab floor around the felt (no depth)");
    v.value("background_bgr", background_bgr, bgr, "BGR 0..255, where a ray hits nothing (no depth)");
    v.value("arm_bgr", arm_bgr, bgr, "BGR 0..255, printed-plastic arm and base");
    v.value("green_bgr", green_bgr, bgr, "BGR 0..255, green ball albedo");
    v.value("blue_bgr", blue_bgr, bgr, "BGR 0..255, blue ball albedo");
    v.value("orange_bgr", orange_bgr, bgr, "BGR 0..255, orange ball albedo");
    v.value("light_direction", light_direction, Range{-10.0, 10.0}, "world frame, towards the light [x, y, z]");
    v.value("ambient", ambient, Range{0.0, 1.0}, "fraction of albedo on surfaces facing away from the light");
    v.value("color_noise", color_noise, Range{0.0, 50.0}, "DN, colour sensor noise sigma per channel");
    v.value("depth_noise_scale", depth_noise_scale, Range{0.0, 100.0}, "scale of the D435 depth noise model");
    v.value("depth_noise_in_disparity", depth_noise_in_disparity, "noise on the disparity (true) or on z (false)");
    v.value("depth_subpixel_slope", depth_subpixel_slope, Range{0.0, 1.0},
            "px of disparity RMS per m of range beyond depth_subpixel_knee, on top of camera.subpixel");
    v.value("depth_subpixel_knee", depth_subpixel_knee, Range{0.0, 20.0}, "m, range up to which the subpixel is camera.subpixel");
    v.value("depth_subpixel_incidence", depth_subpixel_incidence, Range{0.0, 1.0},
            "px of disparity RMS per unit of sec(incidence) - 1, on top of the subpixel; 0 = none");
    v.value("depth_incidence_max_deg", depth_incidence_max_deg, Range{0.0, 89.0},
            "deg, incidence beyond which depth_subpixel_incidence stops growing");
    v.value("depth_noise_correlation_px", depth_noise_correlation_px, Range{0.0, 20.0},
            "px, Gaussian correlation of the depth noise; 0 = independent pixels");
    v.value("depth_static_subpixel", depth_static_subpixel, Range{0.0, 1.0},
            "px of disparity RMS of the fixed-pattern depth error, the same every frame; 0 = none");
    v.value("depth_static_correlation_px", depth_static_correlation_px, Range{0.1, 20.0},
            "px, Gaussian blur of the fixed-pattern depth error");
    v.value("depth_range_correlation_px", depth_range_correlation_px, Range{0.0, 20.0},
            "px, Gaussian blur of the range-grown depth noise; 0 = the same field as the rest");
    v.value("depth_static_fade_start", depth_static_fade_start, Range{0.0, 20.0},
            "m, range from which the fixed pattern's RMS ramps to depth_static_far_subpixel");
    v.value("depth_static_fade_end", depth_static_fade_end, Range{0.0, 20.0},
            "m, range at which it reaches it; <= fade_start: no ramp");
    v.value("depth_static_far_subpixel", depth_static_far_subpixel, Range{0.0, 1.0},
            "px of disparity RMS of the fixed pattern beyond depth_static_fade_end");
    v.value("disparity_step", disparity_step, Range{0.0, 1.0}, "px, disparity quantisation step; 0 = none");
    v.value("hole_probability", hole_probability, Range{0.0, 1.0}, "probability of a lone random depth hole per pixel");
    v.value("hole_cluster_rate", hole_cluster_rate, Range{0.0, 10000.0}, "clusters of depth holes per million pixels");
    v.value("hole_cluster_min_pixels", hole_cluster_min_pixels, Range{1.0, 10000.0}, "px, smallest hole cluster");
    v.value("hole_cluster_mean_pixels", hole_cluster_mean_pixels, Range{1.0, 10000.0}, "px, mean hole cluster area");
    v.value("edge_threshold", edge_threshold, Range{0.0, 10.0}, "m, depth step that makes a depth edge");
    v.value("edge_width", edge_width, Range{0, 16}, "pixels, band beside a depth edge that may be invalid or flying");
    v.value("edge_near_side", edge_near_side, "the edge band is on the near side too (else the far side only)");
    v.value("edge_invalid_probability", edge_invalid_probability, Range{0.0, 1.0},
            "probability an edge-band pixel is 0");
    v.value("edge_flying_probability", edge_flying_probability, Range{0.0, 1.0},
            "probability an edge-band pixel takes a depth between the two sides");
    v.value("edge_near_invalid_probability", edge_near_invalid_probability, Range{-1.0, 1.0},
            "probability a near-side edge-band pixel is 0; negative = as edge_invalid_probability");
    v.value("depth_exposure", depth_exposure, Range{0.0, 0.1}, "s, depth global-shutter exposure (motion blur)");
    v.value("color_exposure", color_exposure, Range{0.0, 0.1}, "s, colour exposure per row (motion blur)");
    v.value("color_readout", color_readout, Range{0.0, 0.1}, "s, colour rolling shutter, top row to bottom row; 0 = global");
    v.value("motion_samples", motion_samples, Range{1, 64}, "instants per exposure for moving balls; 1 = no blur");
    v.value("stereo_occlusion", stereo_occlusion, "depth 0 where the right imager cannot see (shadows, left band)");
    v.value("sun_patches", sun_patches, Range{0, 100}, "sunlit felt patches (depth holes); 0 = off");
    v.value("sun_radius", sun_radius, Range{0.0, 5.0}, "m, radius of a sunlit patch");
    v.value("sun_brightness", sun_brightness, Range{1.0, 10.0}, "colour gain of sunlit felt");
    v.value("specular", specular, Range{0.0, 10.0},
            "ball highlight: specular * 255 * (n.h)^shininess DN on every channel; 0 = none");
    v.value("shininess", shininess, Range{1.0, 10000.0}, "Blinn-Phong exponent of the ball highlight");
    v.value("ball_shadows", ball_shadows, "balls shadow the felt and floor from the light (ambient only there)");
    v.value("skin_bgr", skin_bgr, bgr, "BGR 0..255, throwers' hands and forearms");
    v.value("wall_bgr", wall_bgr, bgr, "BGR 0..255, the felt walls");
    v.value("distractors", distractors, Range{0, 50},
            "objects near a ball's hue at the felt's edges, inside the volume mask; 0 = none");
    v.value("distractor_size", distractor_size, Range{0.01, 1.0}, "m, each distractor's length, width and height");
    v.value("distractor_bgr", distractor_bgr, bgr, "BGR 0..255, the distractors' colour");
    v.value("gain_spread", gain_spread, Range{0.0, 0.9}, "fraction, per-run colour gain uniform in 1 +- this");
    v.value("white_balance_spread", white_balance_spread, Range{0.0, 0.9},
            "fraction, per-run blue and red gains (relative to green) uniform in 1 +- this");
    v.value("gain_drift", gain_drift, Range{0.0, 0.5}, "fraction, std dev of the colour gain's frame-to-frame drift");
    v.value("white_balance_drift", white_balance_drift, Range{0.0, 0.5},
            "fraction, std dev of the blue and red gains' frame-to-frame drift");
    v.value("drift_time", drift_time, Range{0.01, 1000.0}, "s, time constant of the gain and white-balance drift");
    v.value("color_time_offset", color_time_offset, Range{-0.1, 0.1}, "s, colour mid-exposure minus depth mid-exposure");
    v.value("color_time_offset_spread", color_time_offset_spread, Range{0.0, 0.1},
            "s, per-run colour-depth offset on top, uniform in +- this");
    v.value("unpaired_probability", unpaired_probability, Range{0.0, 1.0},
            "per frame, probability the colour image is the previous colour frame");
  }
};

/// The camera pipeline's timing between an exposure and the planner, for both sensors
/// (FramePipeline, gk/sim/timing.hpp). The mean latency is camera.latency. Defaults: none
/// of it (every frame exactly camera.latency late, with its true timestamp); sim.preset
/// sets the measured values (docs/physics.md).
struct TimingConfig {
  /// Seconds, standard deviation of a frame's latency around camera.latency (lognormal:
  /// never negative, a tail of late frames). 0 = every frame exactly camera.latency late.
  double latency_jitter = 0.0;
  double stall_probability = 0.0; ///< Per frame: probability that the pipeline stalls (USB, driver, host).
  double stall_duration = 0.1;    ///< Seconds, mean of a stall's (exponential) length; it holds every frame behind it.
  double drop_probability = 0.0;  ///< Per frame: probability that a burst of lost frames starts.
  double drop_burst_frames = 1.0; ///< Frames, mean length of a burst of lost frames (geometric); 1 = single frames.
  double timestamp_bias = 0.0;    ///< Seconds added to every frame's reported mid-exposure time, unknown to the planner.
  double timestamp_jitter = 0.0;  ///< Seconds, standard deviation of each frame's timestamp error.

  template <class V>
  void visit(V& v) {
    v.value("latency_jitter", latency_jitter, Range{0.0, 1.0}, "s, std dev of a frame's latency around camera.latency");
    v.value("stall_probability", stall_probability, Range{0.0, 1.0}, "per frame, probability the pipeline stalls");
    v.value("stall_duration", stall_duration, Range{0.0, 5.0}, "s, mean length of a stall");
    v.value("drop_probability", drop_probability, Range{0.0, 1.0}, "per frame, probability a burst of lost frames starts");
    v.value("drop_burst_frames", drop_burst_frames, Range{1.0, 1000.0}, "frames, mean length of a burst of lost frames");
    v.value("timestamp_bias", timestamp_bias, Range{-1.0, 1.0}, "s, error of every frame's timestamp (planner unaware)");
    v.value("timestamp_jitter", timestamp_jitter, Range{0.0, 1.0}, "s, std dev of a frame's timestamp error");
  }
};

/// The simulated robot is not the planner's model of it: drawn once per match (from
/// sim.seed), each joint's servo is faster or slower than the datasheet the planner's reach
/// model assumes, the supply sags, and the camera is not quite where its calibration puts
/// it. Defaults: none (the plant is the model).
struct ModelErrorConfig {
  /// Fraction: each joint's no-load speed is drawn uniform in 1 +- this times the datasheet's.
  double servo_speed = 0.0;
  /// Fraction: each joint's acceleration (arm.*.max_acceleration) likewise.
  double servo_acceleration = 0.0;
  /// Volts at the servos. The datasheets' figures are at 12 V; at 11.1 V the MX-28 makes
  /// 50 rpm and 2.3 N m instead of 55 and 2.5 (-9 %, -8 %, reference.md), taken linear in volts.
  double supply_voltage = 12.0;
  /// Degrees, each servo's total gear play (the same for every joint): the MX-28's
  /// e-manual gives 20 arcmin = 0.33 deg (reference.md); the AX-12A's is not published.
  double backlash_deg = 0.0;
  double camera_position = 0.0;  ///< Metres, std dev per axis of the true camera position about the configured one.
  double camera_angle_deg = 0.0; ///< Degrees, std dev of the true roll, pitch and yaw about the configured ones.

  template <class V>
  void visit(V& v) {
    v.value("servo_speed", servo_speed, Range{0.0, 0.9}, "fraction, spread of each servo's true no-load speed");
    v.value("servo_acceleration", servo_acceleration, Range{0.0, 0.9}, "fraction, spread of each servo's true acceleration");
    v.value("supply_voltage", supply_voltage, Range{7.0, 14.8}, "V at the servos (datasheets at 12 V)");
    v.value("backlash_deg", backlash_deg, Range{0.0, 5.0}, "degrees, each servo's total gear play");
    v.value("camera_position", camera_position, Range{0.0, 0.5}, "m, std dev of the true camera position per axis");
    v.value("camera_angle_deg", camera_angle_deg, Range{0.0, 20.0}, "degrees, std dev of the true camera angles");
  }
};

/// What the planner is fed in simulation.
enum class SensorKind {
  Detections, ///< The detection-level camera model: fast, no images.
  Rgbd,       ///< Rendered D435 frames through the real ball detector.
};

inline constexpr Choice<SensorKind> kSensorKindChoices[] = {{"detections", SensorKind::Detections},
                                                            {"rgbd", SensorKind::Rgbd}};

/// What the oracle planner is told of a thrown ball, and from when.
enum class OracleSight {
  Release,    ///< Its true state from its release: the physical limit of any keeper.
  FirstSight, ///< Its true state from the delivery of the first frame exposed after the thrower's
              ///< hand left it: the limit of a keeper that knows all its camera could show it.
};

inline constexpr Choice<OracleSight> kOracleSightChoices[] = {{"release", OracleSight::Release},
                                                              {"first_sight", OracleSight::FirstSight}};

/// How the simulated arm's servos are reached.
enum class ServoBusKind {
  Emulated, ///< The Dynamixel driver's packets into emulated servos, on bus time: what runs on hardware.
  Direct,   ///< The servo model called directly: no packets (for comparing, or the fastest runs).
};

inline constexpr Choice<ServoBusKind> kServoBusKindChoices[] = {{"emulated", ServoBusKind::Emulated},
                                                                {"direct", ServoBusKind::Direct}};

/// A whole world at once (sim.preset): a layer of settings beneath the configuration
/// file and --set, which override any of them. docs/physics.md gives every number's source.
enum class SimPreset {
  Ideal,     ///< Every key at its built-in default: the world of the project's first figures.
  Realistic, ///< What the real D435, servos and throwers measure (docs/physics.md).
  Hard,      ///< A demanding user's test: fast and close shots, long latency, blind releases, model error.
};

inline constexpr Choice<SimPreset> kSimPresetChoices[] = {
    {"ideal", SimPreset::Ideal}, {"realistic", SimPreset::Realistic}, {"hard", SimPreset::Hard}};

/// The settings a preset stands for: gk/sim/presets.hpp.

struct SimConfig {
  /// Applied beneath the file and --set (see SimPreset); `config show` prints the result.
  SimPreset preset = SimPreset::Ideal;
  SensorKind sensor = SensorKind::Detections;  ///< Overridden by `goalkeeper sim --sensor`.
  ServoBusKind servo_bus = ServoBusKind::Emulated;
  int seed = 1;                     ///< Seed of every random draw; overridden by --seed.
  double physics_dt = 0.001;        ///< Seconds per physics step.
  int velocity_iterations = 8;      ///< Box2D solver iterations.
  int position_iterations = 3;      ///< Box2D solver iterations.
  double base_half_length = 0.025;  ///< Metres, half the shoulder servo footprint along x (0: no base collider).
  double base_half_width = 0.018;   ///< Metres, half the shoulder servo footprint along y.
  bool continuous_collision = true; ///< Box2D continuous collision; off only to show what it prevents.
  std::vector<std::string> colors{"orange", "green", "blue"};  ///< Ball colours, in release order.
  BallConfig ball;
  ShotConfig shots;
  CameraModelConfig camera_model;
  RenderConfig render;
  TimingConfig timing;
  ModelErrorConfig model_error;
  /// Moves the arm makes between the ready pose and points across the goal mouth before the
  /// match, watched by the kalman planner's servo learning (planner.reach_learning): every
  /// shot starts from what a robot that had made them knows of its servos, as the robot's
  /// planner, which runs from shot to shot, does. 0: every shot starts from the datasheet.
  int arm_warmup_moves = 8;
  /// planner.kind oracle: told each thrown ball's truth from its release, or only from the
  /// first frame that could show it, delivered with the camera's latency (frame phase, lost
  /// frames and all): the second separates what the camera costs from what the planner does.
  OracleSight oracle_sight = OracleSight::Release;

  template <class V>
  void visit(V& v) {
    v.choice("preset", preset, std::span{kSimPresetChoices},
             "ideal, realistic or hard: a world's settings beneath this file and --set (docs/physics.md)");
    v.choice("sensor", sensor, std::span{kSensorKindChoices}, "detections (camera model) or rgbd (rendered frames + detector)");
    v.choice("servo_bus", servo_bus, std::span{kServoBusKindChoices},
             "emulated (driver packets into emulated servos) or direct (servo model, no packets)");
    v.value("seed", seed, Range{0, 2147483647}, "seed of every random draw");
    v.value("physics_dt", physics_dt, Range{1e-5, 0.01}, "s per physics step");
    v.value("velocity_iterations", velocity_iterations, Range{1, 100}, "Box2D velocity iterations");
    v.value("position_iterations", position_iterations, Range{1, 100}, "Box2D position iterations");
    v.value("base_half_length", base_half_length, Range{0.0, 0.5}, "m, shoulder servo footprint half length");
    v.value("base_half_width", base_half_width, Range{0.0, 0.5}, "m, shoulder servo footprint half width");
    v.value("continuous_collision", continuous_collision, "Box2D continuous collision (keep true)");
    v.value("colors", colors, "ball colours in release order: green, blue, orange");
    v.section("ball", ball, "golf balls");
    v.section("shots", shots, "how balls are rolled");
    v.section("camera_model", camera_model, "detection-level camera model");
    v.section("render", render, "rendered D435: scene colours, lighting and depth artefacts");
    v.section("timing", timing, "camera pipeline timing: latency jitter, stalls, lost frames, timestamp errors");
    v.section("model_error", model_error, "the simulated robot against the planner's model: servos, supply, camera pose");
    v.value("arm_warmup_moves", arm_warmup_moves, Range{0, 1000},
            "arm moves before the match for the kalman planner's servo learning (0: each shot starts from the datasheet)");
    v.choice("oracle_sight", oracle_sight, std::span{kOracleSightChoices},
             "what the oracle planner knows of a thrown ball: release (its truth from release) or first_sight "
             "(from the first frame that could show it, with the camera's latency)");
  }
};

} // namespace gk
