#pragma once
/// The report's extrinsic calibration (II.A.2, Fig. 10) in right-handed frames: ground
/// planes fitted to the depth cloud give the camera's height, roll and pitch; three balls
/// at known places give its yaw and position. Pure: measurements in, a pose out.
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "gk/common/geometry.hpp"
#include "gk/common/rng.hpp"
#include "gk/common/schema.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

/// Settings of the calibration (vision.calibration).
struct CalibrationConfig {
  int plane_samples = 150;   ///< Ground-plane fits to collect (the report: 100-250).
  int ball_samples = 150;    ///< Detections of each ball to collect.
  /// Metres, frame W: the true centres of the balls laid out for the calibration. The
  /// report's layout: green and orange 0.758 m out, 0.437 m apart; blue 1.9 m straight out.
  std::array<double, 3> green{0.758, -0.218, 0.02135};
  std::array<double, 3> orange{0.758, 0.218, 0.02135};
  std::array<double, 3> blue{1.9, 0.0, 0.02135};
  /// Metres, frame W under the configured (uncalibrated) pose: depth points below this
  /// height are ground candidates for the plane fit (the report's height mask).
  double ground_mask_height = 0.06;
  /// Metres: ground candidates farther than this from the camera are left out. Depth noise
  /// grows with the square of the range; the far felt would tilt the plane by more than
  /// the near felt can correct (0.1 degree of pitch moves a ball 2 m out by 3.5 mm).
  double plane_max_range = 1.5;
  int plane_ransac_iterations = 200;
  double plane_ransac_threshold = 0.01;  ///< Metres from the plane for an inlier.
  double plane_min_inlier_ratio = 0.5;   ///< A fit with fewer inliers is no ground plane.
  int plane_max_points = 4000;           ///< Ground candidates sampled per frame for the fit.
  /// The report's outlier rejection: a sample farther than this from every cluster centre
  /// starts a cluster; the largest cluster after `cluster_iterations` is averaged.
  double cluster_height = 0.01;          ///< Metres, for the height.
  double cluster_angle_deg = 1.0;        ///< Degrees, for roll and pitch.
  double cluster_ball = 0.02;            ///< Metres, for a ball centre.
  int cluster_iterations = 10;
  int seed = 1;                          ///< RANSAC samples are drawn from this.

  template <class V>
  void visit(V& v) {
    v.value("plane_samples", plane_samples, Range{1, 100000}, "ground-plane fits to collect");
    v.value("ball_samples", ball_samples, Range{1, 100000}, "detections of each ball to collect");
    v.value("green", green, Range{-20.0, 20.0}, "m, world frame, true centre of the green ball [x, y, z]");
    v.value("orange", orange, Range{-20.0, 20.0}, "m, world frame, true centre of the orange ball [x, y, z]");
    v.value("blue", blue, Range{-20.0, 20.0}, "m, world frame, true centre of the blue ball [x, y, z]");
    v.value("ground_mask_height", ground_mask_height, Range{0.0, 1.0}, "m, depth points below this are ground candidates");
    v.value("plane_max_range", plane_max_range, Range{0.1, 20.0}, "m, ground candidates farther than this are left out");
    v.value("plane_ransac_iterations", plane_ransac_iterations, Range{1, 100000}, "RANSAC iterations of the plane fit");
    v.value("plane_ransac_threshold", plane_ransac_threshold, Range{1e-4, 1.0}, "m, inlier distance from the plane");
    v.value("plane_min_inlier_ratio", plane_min_inlier_ratio, Range{0.0, 1.0}, "inlier share a ground plane needs");
    v.value("plane_max_points", plane_max_points, Range{3, 10000000}, "ground candidates sampled per frame");
    v.value("cluster_height", cluster_height, Range{1e-5, 1.0}, "m, cluster radius for heights");
    v.value("cluster_angle_deg", cluster_angle_deg, Range{1e-3, 90.0}, "degrees, cluster radius for roll and pitch");
    v.value("cluster_ball", cluster_ball, Range{1e-4, 1.0}, "m, cluster radius for ball centres");
    v.value("cluster_iterations", cluster_iterations, Range{1, 1000}, "iterations of the cluster outlier rejection");
    v.value("seed", seed, Range{0, 2147483647}, "seed of the plane fit's RANSAC");
  }

  /// The true centre of a ball colour, metres, frame W.
  Vec3 truth(BallColor c) const;
};

/// A calibration that cannot be solved, with the reason (too few samples, no plane, ...).
class CalibrationError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A plane n . p + d = 0 in the camera frame (n unit; either sign on input).
struct PlaneC {
  Vec3 n{0.0, 0.0, 1.0};
  double d = 0.0;
};

/// What a calibration run collected, in the camera frame C (metres).
struct CalibrationMeasurements {
  std::vector<PlaneC> planes;
  std::map<BallColor, std::vector<Vec3>> balls;
};

/// The report's cluster-based outlier rejection on points of any dimension: clusters with
/// a fixed centre and an L2 gate `radius`; a point outside every cluster starts a new one;
/// empty clusters are removed, clusters closer than `radius` to a larger one pruned,
/// centres recomputed and points re-sorted, `iterations` times. Returns the indices of the
/// largest cluster's members (ties: the earlier-formed cluster). Empty input, empty output.
std::vector<std::size_t> largestCluster(std::span<const Eigen::VectorXd> points, double radius, int iterations);

/// The mean of the largest cluster (largestCluster), and how many points it kept.
struct ClusterMean {
  Eigen::VectorXd mean;
  std::size_t kept = 0;
  std::size_t total = 0;
};
ClusterMean clusterMean(std::span<const Eigen::VectorXd> points, double radius, int iterations);

/// The calibrated pose and what went into it.
struct CalibrationResult {
  Mat3 R_WC = Mat3::Identity();     ///< Camera (depth imager) to world rotation, det +1.
  Vec3 p_WC{0.0, 0.0, 0.0};         ///< Metres: the camera's optical centre in W.
  double plane_height = 0.0;        ///< Metres: the camera above the fitted ground plane.
  double roll = 0.0;                ///< Radians, CameraConfig convention (about the optical axis).
  double pitch = 0.0;               ///< Radians, positive looks down.
  double yaw = 0.0;                 ///< Radians, positive looks left.
  std::map<BallColor, Vec3> measured_C;     ///< Metres: each ball's filtered centre, frame C.
  std::map<BallColor, Vec3> transformed_W;  ///< Metres: those centres through the result.
  std::map<BallColor, Vec3> residual_W;     ///< Metres: transformed minus truth.
  std::size_t planes_kept = 0;
  std::size_t planes_total = 0;
  std::map<BallColor, std::pair<std::size_t, std::size_t>> balls_kept; ///< (kept, total) per colour.
};

/// Puts `camera` where a calibration found it: position, roll, pitch and yaw (the
/// configuration's pose convention); its imagers and everything else stay.
struct CameraConfig;  // gk/vision/config.hpp, which includes this header for CalibrationConfig
void applyCalibration(CameraConfig& camera, const CalibrationResult& r);

/// Solves the calibration (report II.A.2, right-handed): planes clustered by height, roll
/// and pitch; ball centres clustered per colour; tilt from the plane normal; yaw by
/// aligning the measured ball layout (levelled) with the true one (the vector between two
/// balls, or all of them in the least-squares sense); translation the mean offset between
/// true and measured balls. Balls weigh by 1 / range^4 (Intel's depth variance) in both. `truth` gives the world centre of each colour used. Throws
/// CalibrationError naming what is missing or degenerate: no plane, fewer than
/// `min_samples` of a quantity, a measured colour without a true position, fewer than two
/// balls, balls too close together, or balls in a line with the camera (one hides another).
CalibrationResult solveCalibration(const CalibrationMeasurements& m, const std::map<BallColor, Vec3>& truth,
                                   const CalibrationConfig& config, std::size_t min_samples = 3);

/// The plane n . p + d = 0 (n unit, camera frame) fitted by RANSAC to `points`: three-point
/// hypotheses, inliers within `threshold` metres, refined by least squares on the inliers.
/// nullopt when the best hypothesis keeps less than `min_inlier_ratio` of the points or
/// there are fewer than three. `inliers` (optional) receives the inlier count.
std::optional<PlaneC> fitPlaneRansac(std::span<const Vec3> points, int iterations, double threshold,
                                     double min_inlier_ratio, Rng& rng, std::size_t* inliers = nullptr);

class BallDetector;
struct RgbdFrame;
struct CameraConfig;
struct VisionConfig;

/// Collects calibration measurements from RGB-D frames (report II.A.2): each frame's ground
/// plane (RANSAC on the depth points that the configured, uncalibrated pose puts below
/// ground_mask_height) and its ball centres (the detector, with the volume mask's height
/// limits opened so that a camera tilted more than configured still finds them), both in
/// the camera frame. Pure: frames in, measurements out.
class CalibrationCollector {
public:
  /// `nominal`: the camera's configured pose, used only to mask and to detect.
  CalibrationCollector(const CameraConfig& nominal, const VisionConfig& vision);
  ~CalibrationCollector();
  CalibrationCollector(CalibrationCollector&&) noexcept;
  CalibrationCollector& operator=(CalibrationCollector&&) noexcept;

  /// Folds in one frame; returns false (with the detector's reason in `error`) on a frame
  /// that does not match the configured camera.
  bool add(const RgbdFrame& frame, std::string* error = nullptr);
  /// Enough of every quantity: plane_samples planes and ball_samples of each ball colour.
  bool done() const;
  /// E.g. "planes 40/150, green 38/150, orange 40/150, blue 12/150".
  std::string progress() const;
  const CalibrationMeasurements& measurements() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace gk
