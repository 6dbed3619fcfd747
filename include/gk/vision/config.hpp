#pragma once
/// Camera and detector configuration (report section II.A).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "gk/common/geometry.hpp"
#include "gk/common/schema.hpp"
#include "gk/vision/calibration.hpp"

namespace gk {

/// The world-frame volume in which balls are looked for (report II.A.1, step 4):
/// the felt area, up to a height. Metres, frame W.
struct VolumeMask {
  double x_min = 0.0;
  double x_max = 3.0;
  double y_min = -1.0;
  double y_max = 1.0;
  double z_min = -0.05;
  double z_max = 0.10;

  bool contains(const Vec3& p_W) const {
    return p_W.x() >= x_min && p_W.x() <= x_max && p_W.y() >= y_min && p_W.y() <= y_max &&
           p_W.z() >= z_min && p_W.z() <= z_max;
  }

  template <class V>
  void visit(V& v) {
    const Range r{-10.0, 10.0};
    v.value("x_min", x_min, r, "m, world frame");
    v.value("x_max", x_max, r, "m, world frame");
    v.value("y_min", y_min, r, "m, world frame");
    v.value("y_max", y_max, r, "m, world frame");
    v.value("z_min", z_min, r, "m, world frame");
    v.value("z_max", z_max, r, "m, world frame");
  }
};

/// A pinhole camera's intrinsics (pixels), as librealsense's rs2_intrinsics without distortion.
struct Intrinsics {
  int width = 640;   ///< Pixels.
  int height = 480;  ///< Pixels.
  double fx = 613.20; ///< Pixels, focal length along x.
  double fy = 613.42; ///< Pixels, focal length along y.
  double cx = 319.94; ///< Pixels, principal point.
  double cy = 239.18; ///< Pixels, principal point.

  /// Pixel coordinates (u right, v down) of a point in this camera's optical frame, metres.
  Vec2 project(const Vec3& p_C) const { return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy}; }
  bool inImage(const Vec2& uv) const { return uv.x() >= 0.0 && uv.x() < width && uv.y() >= 0.0 && uv.y() < height; }
  /// Horizontal field of view, radians.
  double hfov() const { return 2.0 * std::atan(0.5 * width / fx); }

  template <class V>
  void visit(V& v) {
    v.value("width", width, Range{16, 8192}, "pixels");
    v.value("height", height, Range{16, 8192}, "pixels");
    v.value("fx", fx, Range{1.0, 100000.0}, "pixels, focal length along x");
    v.value("fy", fy, Range{1.0, 100000.0}, "pixels, focal length along y");
    v.value("cx", cx, Range{-100000.0, 100000.0}, "pixels, principal point x");
    v.value("cy", cy, Range{-100000.0, 100000.0}, "pixels, principal point y");
  }
};

/// One RealSense D435 and where it is mounted. Defaults: the report's Fig. 10 pose,
/// the intrinsics of a real D435 at 640x480 (shared/data/realsense, in
/// shared/reference.md; note that 640x480 colour crops the sensor's 69.4 degree
/// width to about 55 degrees) and Intel's depth error model.
struct CameraConfig {
  std::string name = "front";
  double rate = 60.0;                                ///< Frames per second.
  std::array<double, 3> position{-0.33, 0.0, 0.35};  ///< Metres, optical centre in frame W.
  double roll_deg = 0.0;                             ///< Degrees about the optical axis.
  double pitch_deg = 18.0;                           ///< Degrees, positive looks down.
  double yaw_deg = 0.0;                              ///< Degrees, positive looks left.
  Intrinsics color{640, 480, 613.20, 613.42, 319.94, 239.18};
  Intrinsics depth{640, 480, 390.43, 390.43, 331.39, 242.19};
  double min_range = 0.155;                          ///< Metres, D435 MinZ at 640x480.
  double max_range = 4.0;                            ///< Metres, farthest depth used.
  double baseline = 0.050;                           ///< Metres, stereo baseline.
  double subpixel = 0.08;                            ///< Pixels, subpixel disparity RMS (Intel tuning guide).
  double latency = 0.040;                            ///< Seconds from mid-exposure to delivery.
  /// Metres, depth-to-colour translation (rs2_extrinsics, rotation taken as identity):
  /// p_color = p_depth + t. Default: the real D435 of shared/data/realsense (its rotation,
  /// about 0.95 degrees, is not modelled yet).
  std::array<double, 3> depth_to_color{0.01431, 0.00060, 0.00061};

  /// Rotation from the camera frame C (the depth imager: x right, y down, z forward) to world.
  Mat3 R_WC() const;
  /// Pose of the depth imager (the point cloud's frame) in the world; the position keys give its optical centre.
  Iso3 X_WC() const;
  /// p_color = X_color_depth() * p_depth.
  Iso3 X_color_depth() const;
  /// Pose of the colour imager in the world.
  Iso3 X_W_color() const { return X_WC() * X_color_depth().inverse(); }

  template <class V>
  void visit(V& v) {
    v.value("name", name, "label used in logs and messages");
    v.value("rate", rate, Range{1.0, 300.0}, "frames per second");
    v.value("position", position, Range{-10.0, 10.0}, "m, optical centre in world frame [x, y, z]");
    v.value("roll_deg", roll_deg, Range{-180.0, 180.0}, "degrees about the optical axis");
    v.value("pitch_deg", pitch_deg, Range{-90.0, 90.0}, "degrees, positive looks down");
    v.value("yaw_deg", yaw_deg, Range{-180.0, 180.0}, "degrees, positive looks left");
    v.section("color", color, "colour stream intrinsics (a real D435 at 640x480)");
    v.section("depth", depth, "depth stream intrinsics (a real D435 at 640x480)");
    v.value("min_range", min_range, Range{0.0, 10.0}, "m, nearest valid depth");
    v.value("max_range", max_range, Range{0.1, 20.0}, "m, farthest depth used");
    v.value("baseline", baseline, Range{0.001, 1.0}, "m, stereo baseline");
    v.value("subpixel", subpixel, Range{0.0, 1.0}, "pixels, subpixel disparity RMS");
    v.value("latency", latency, Range{0.0, 1.0}, "s, mid-exposure to delivery to the planner");
    v.value("depth_to_color", depth_to_color, Range{-0.5, 0.5}, "m, depth-to-colour translation [x, y, z]");
  }
};

/// Intel's depth RMS model (shared/reference.md): metres of RMS error at range z (metres).
inline double depthRms(const CameraConfig& c, double z) {
  return z * z * c.subpixel / (c.depth.fx * c.baseline);
}

/// Metres: the per-pixel depth RMS at range z (metres) of a camera whose subpixel grows
/// with range: camera.subpixel up to `knee` metres, then `slope` pixels of disparity RMS
/// more per metre (the real D435's, fitted by `bench camera-model`). slope 0 is depthRms.
inline double depthRms(const CameraConfig& c, double z, double slope, double knee) {
  double rms = depthRms(c, z);
  if (slope > 0.0) rms *= 1.0 + slope * std::max(0.0, z - knee) / c.subpixel;
  return rms;
}

/// A colour's segmentation thresholds, in OpenCV's 8-bit HSV (H 0..180, i.e. degrees / 2;
/// S and V 0..255). h_min > h_max wraps through red (e.g. 170..10).
struct HsvRange {
  int h_min = 0;
  int h_max = 180;
  int s_min = 0;
  int s_max = 255;
  int v_min = 0;
  int v_max = 255;

  bool contains(int h, int s, int v) const {
    const bool hue = h_min <= h_max ? (h >= h_min && h <= h_max) : (h >= h_min || h <= h_max);
    return hue && s >= s_min && s <= s_max && v >= v_min && v <= v_max;
  }

  template <class V>
  void visit(V& v) {
    v.value("h_min", h_min, Range{0, 180}, "OpenCV hue 0..180 (degrees / 2)");
    v.value("h_max", h_max, Range{0, 180}, "OpenCV hue 0..180; below h_min wraps through red");
    v.value("s_min", s_min, Range{0, 255}, "saturation 0..255");
    v.value("s_max", s_max, Range{0, 255}, "saturation 0..255");
    v.value("v_min", v_min, Range{0, 255}, "value 0..255");
    v.value("v_max", v_max, Range{0, 255}, "value 0..255");
  }
};

enum class CenterMethod {
  SphereFit, ///< Fit a sphere of the known radius: the true centre.
  Centroid,  ///< The report's centroid of the visible surface (about R/2 nearer the camera).
};

inline constexpr Choice<CenterMethod> kCenterMethodChoices[] = {{"sphere_fit", CenterMethod::SphereFit},
                                                                {"centroid", CenterMethod::Centroid}};

/// Every parameter of the report's detector (II.A.1).
struct DetectorConfig {
  HsvRange green{35, 85, 90, 255, 60, 255};
  HsvRange blue{95, 130, 110, 255, 50, 255};
  HsvRange orange{5, 22, 120, 255, 90, 255};
  int dilate_1 = 3;  ///< Pixels, square kernel: fills the gaps between mapped depth points.
  int erode_1 = 3;   ///< Pixels.
  int erode_2 = 5;   ///< Pixels: removes noise specks.
  int dilate_2 = 7;  ///< Pixels.
  int erode_3 = 3;   ///< Pixels.
  int min_blob_pixels = 12;         ///< Colour pixels a blob needs after morphology.
  int min_points = 12;              ///< Depth points a prototype needs for the sphere fit.
  double ball_radius = 0.02135;     ///< Metres, the known ball radius.
  double merge_distance = 0.02135;  ///< Metres: prototypes whose centroids are closer merge (a ball radius).
  double prune_distance = 0.0427;   ///< Metres: a smaller prototype this close to a larger one is dropped.
  int ransac_iterations = 64;
  double ransac_threshold = 0.006;  ///< Metres of radial residual for an inlier (at least).
  /// The inlier band is at least this many times Intel's depth RMS at the prototype's range
  /// (depthRms): 2 x 16 mm at 2 m, where a fixed 6 mm would reject most of a ball's points.
  double ransac_threshold_rms = 2.0;
  double min_inlier_ratio = 0.6;    ///< A prototype with fewer inliers is a false positive.
  /// A ball seen whole spreads its points over a disc: their RMS distance from their mean,
  /// across the line of sight, is r / sqrt(2). A prototype spread less than this fraction
  /// of that is a patch of felt or noise too small to be a ball, however well a sphere of
  /// the known radius fits it (a flat patch a centimetre wide fits within 1 mm).
  double min_coverage = 0.5;
  /// A ball's blob is its colour throughout; a blob that the morphology grew out of
  /// scattered pixels (colour noise) is not: at most 0.65 in random colour noise, 0.99 on balls.
  double min_color_fill = 0.8;
  CenterMethod center = CenterMethod::SphereFit;
  /// The covariance each detection carries (detectionCovariance_C): range noise this many
  /// times depthRms / sqrt(points), what the sphere fit achieves on rendered D435 frames
  /// (`goalkeeper bench vision`), and lateral_noise_px pixels across the line of sight.
  double range_noise_scale = 5.0;
  double lateral_noise_px = 0.5;   ///< Colour pixels, centre noise across the line of sight.
  /// Pixels: the correlation length of the camera's depth noise. A ball's N depth points
  /// average as 1 + N / (4 pi l^2) independent ones, not N: on the real D435 neighbouring
  /// pixels correlate at 0.85-0.95, and a ball-sized patch's mean is barely better than one
  /// pixel (docs/physics.md). 0 = independent pixels (the range sigma falls as 1 / sqrt(N)).
  double range_noise_correlation_px = 0.0;
  /// Pixels of disparity RMS per metre beyond range_noise_subpixel_knee, on top of
  /// camera.subpixel, in the per-pixel depth RMS the covariance starts from (the real D435's
  /// grows with range). 0 = camera.subpixel at every range.
  double range_noise_subpixel_slope = 0.0;
  double range_noise_subpixel_knee = 0.5;  ///< Metres: the subpixel is camera.subpixel up to here.
  /// Metres: the sphere fit fails its inlier test where the depth noise moved the ball's
  /// points this far as a whole, so the centres it does report have the variance of a normal
  /// truncated at +-this (at 2.25 m on the D435 the fit's 42 mm sigma leaves 24 mm). 0 = no
  /// truncation.
  double range_noise_reject = 0.0;
  /// The fit's centre also moves across the line of sight with the depth noise: this
  /// fraction of the per-pixel depth RMS (depthRms), per axis, on top of lateral_noise_px.
  double lateral_depth_fraction = 0.0;
  int ransac_seed = 1;              ///< RANSAC samples are seeded per frame from this and the frame number.
  /// A ball blurred by the exposure smears its colour over the felt around its path, whose
  /// depth points are no part of it: with this, a prototype that fails the inlier ratio or
  /// the coverage is fitted and tested again on only the points not behind the fitted
  /// centre (by more than the inlier band) nor below felt_height, so that the felt seen
  /// through the smear no longer fails the fit. false = every point (the report's).
  bool ignore_points_behind = false;
  /// Refits of the centre on the ball's own depth, not its colour's: every valid depth pixel
  /// within depth_refit_band of the fitted sphere's surface (and outline), above
  /// felt_height, whatever its colour pixel shows. The depth footprint of a ball moving
  /// through the exposure is centred on its mid-exposure place; the colour mask, exposed at
  /// another instant (rolling shutter, colour-depth offset), is not. 0 = none.
  int depth_refit_iterations = 0;
  double depth_refit_band = 0.01;    ///< Metres from the sphere's surface a depth point may be.
  double felt_height = 0.005;  ///< Metres, world height below which a point is the felt (blur keys).
  /// Metres of camera depth beyond which the centre is not refitted: there the depth noise
  /// moves the footprint more than the blur does.
  double depth_refit_max_range = 1.5;
  /// Metres, world height: a fitted centre below this is no ball on the felt (one at rest
  /// has its centre a radius up), but a sphere found in the felt under a colour smear, and
  /// is dropped. The default, -10 m, drops none.
  double min_center_height = -10.0;
  /// The covariance reported widens along the smear: the lateral spread of the prototype's
  /// points along their principal axis, beyond a still ball's r^2 / 4, times this is added
  /// there (m^2; a smear of length L adds L^2 / 12). 0 = none.
  double smear_variance_scale = 0.0;

  template <class V>
  void visit(V& v) {
    v.section("green", green, "HSV range of green balls");
    v.section("blue", blue, "HSV range of blue balls");
    v.section("orange", orange, "HSV range of orange balls");
    v.value("dilate_1", dilate_1, Range{1, 31}, "pixels, first dilation kernel (odd)");
    v.value("erode_1", erode_1, Range{1, 31}, "pixels, first erosion kernel (odd)");
    v.value("erode_2", erode_2, Range{1, 31}, "pixels, second erosion kernel (odd)");
    v.value("dilate_2", dilate_2, Range{1, 31}, "pixels, second dilation kernel (odd)");
    v.value("erode_3", erode_3, Range{1, 31}, "pixels, last erosion kernel (odd)");
    v.value("min_blob_pixels", min_blob_pixels, Range{1, 100000}, "colour pixels a blob needs");
    v.value("min_points", min_points, Range{4, 100000}, "depth points a prototype needs");
    v.value("ball_radius", ball_radius, Range{0.005, 0.2}, "m, known ball radius");
    v.value("merge_distance", merge_distance, Range{0.0, 1.0}, "m, prototypes closer than this merge");
    v.value("prune_distance", prune_distance, Range{0.0, 1.0}, "m, smaller prototypes this near a larger one are dropped");
    v.value("ransac_iterations", ransac_iterations, Range{1, 10000}, "RANSAC sphere hypotheses per prototype");
    v.value("ransac_threshold", ransac_threshold, Range{0.0001, 0.1}, "m, inlier distance from the sphere");
    v.value("ransac_threshold_rms", ransac_threshold_rms, Range{0.0, 10.0},
            "inlier distance in multiples of the depth RMS at the ball's range, if larger");
    v.value("min_inlier_ratio", min_inlier_ratio, Range{0.0, 1.0}, "inlier fraction a ball needs");
    v.value("min_coverage", min_coverage, Range{0.0, 2.0},
            "lateral RMS spread of a ball's points, as a fraction of a whole ball's r / sqrt(2)");
    v.value("min_color_fill", min_color_fill, Range{0.0, 1.0}, "fraction of a ball's blob pixels in its HSV range");
    v.choice("center", center, std::span{kCenterMethodChoices}, "sphere_fit (true centre) or centroid (the report's)");
    v.value("range_noise_scale", range_noise_scale, Range{0.0, 100.0},
            "covariance reported: range sigma = this * depth RMS / sqrt(points)");
    v.value("lateral_noise_px", lateral_noise_px, Range{0.0, 100.0}, "covariance reported: pixels across the line of sight");
    v.value("range_noise_correlation_px", range_noise_correlation_px, Range{0.0, 100.0},
            "covariance reported: pixels, correlation length of the depth noise (points average as 1 + N / (4 pi l^2)); 0 = independent");
    v.value("range_noise_subpixel_slope", range_noise_subpixel_slope, Range{0.0, 1.0},
            "covariance reported: px of disparity RMS per m beyond range_noise_subpixel_knee, on top of camera.subpixel");
    v.value("range_noise_subpixel_knee", range_noise_subpixel_knee, Range{0.0, 10.0},
            "covariance reported: m, range up to which the subpixel is camera.subpixel");
    v.value("range_noise_reject", range_noise_reject, Range{0.0, 1.0},
            "covariance reported: m, range error beyond which the fit fails (the variance is the normal's truncated there); 0 = none");
    v.value("lateral_depth_fraction", lateral_depth_fraction, Range{0.0, 10.0},
            "covariance reported: across the line of sight, this * depth RMS per axis on top of lateral_noise_px");
    v.value("ransac_seed", ransac_seed, Range{0, 2147483647}, "seed of RANSAC sampling");
    v.value("ignore_points_behind", ignore_points_behind,
            "inlier ratio and coverage over the points not behind the fitted centre (a blurred ball's smear over the felt)");
    v.value("depth_refit_iterations", depth_refit_iterations, Range{0, 10},
            "refits of the centre on the ball's own depth pixels around the fit, whatever their colour; 0 = none");
    v.value("depth_refit_band", depth_refit_band, Range{0.001, 0.1}, "m, from the sphere's surface, of the refit's depth points");
    v.value("felt_height", felt_height, Range{-1.0, 1.0},
            "m, world height below which ignore_points_behind and the refit take a point for the felt");
    v.value("depth_refit_max_range", depth_refit_max_range, Range{0.0, 20.0}, "m, camera depth beyond which the refit is not made");
    v.value("min_center_height", min_center_height, Range{-10.0, 10.0}, "m, world height below which a fitted centre is dropped");
    v.value("smear_variance_scale", smear_variance_scale, Range{0.0, 10.0},
            "covariance reported: this * the points' lateral variance beyond a still ball's r^2 / 4, along their principal axis");
  }
};

/// m^2, camera frame C: the covariance of a ball centre at p_C (metres) fitted to
/// `depth_pixels` depth pixels, as the detector `d` believes it: along the line of sight,
/// d.range_noise_scale times the per-pixel depth RMS over the square root of the pixels'
/// independent count (N, or fewer where the noise is correlated); across it,
/// d.lateral_noise_px colour pixels and d.lateral_depth_fraction of the depth RMS; the
/// depth terms as what is left of them where the fit fails beyond d.range_noise_reject. The
/// model both the detector and the simulated camera report.
inline Mat3 detectionCovariance_C(const CameraConfig& c, const Vec3& p_C, double depth_pixels,
                                  const DetectorConfig& d) {
  const Vec3 ray = p_C.normalized();
  const double z = p_C.z();
  const double n = std::max(1.0, depth_pixels);
  const double l = d.range_noise_correlation_px;
  const double n_eff = l > 0.0 ? 1.0 + n / (4.0 * kPi * l * l) : n;
  const double pixel_rms = depthRms(c, z, d.range_noise_subpixel_slope, d.range_noise_subpixel_knee);
  double sigma_range = d.range_noise_scale * pixel_rms / std::sqrt(n_eff);
  // The depth noise's draw also moves the centre across the line of sight: in proportion to
  // it, so that a fit failed for its range error takes its lateral error with it.
  double sigma_depth = d.lateral_depth_fraction * depthRms(c, z);
  if (d.range_noise_reject > 0.0 && sigma_range > 0.0) {
    // Variance of N(0, s^2) truncated to [-c, c]: s^2 (1 - 2 a phi(a) / (2 Phi(a) - 1)), a = c / s.
    const double a = d.range_noise_reject / sigma_range;
    const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * kPi);
    const double mass = std::erf(a / std::sqrt(2.0));
    const double kept = std::sqrt(std::max(0.0, 1.0 - 2.0 * a * phi / mass));
    sigma_range *= kept;
    sigma_depth *= kept;
  }
  const double sigma_px = d.lateral_noise_px * z / c.color.fx;
  const double var_lateral = sigma_px * sigma_px + sigma_depth * sigma_depth;
  return sigma_range * sigma_range * ray * ray.transpose() + var_lateral * (Mat3::Identity() - ray * ray.transpose());
}

struct VisionConfig {
  VolumeMask volume;
  DetectorConfig detector;
  CalibrationConfig calibration;

  template <class V>
  void visit(V& v) {
    v.section("volume", volume, "world-frame volume mask: only balls inside it are reported");
    v.section("detector", detector, "the report's ball detector");
    v.section("calibration", calibration, "extrinsic calibration: ground planes and three balls at known places");
  }
};

} // namespace gk
