#include "gk/vision/calibration.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <fmt/format.h>

#include "gk/vision/config.hpp"

namespace gk {
namespace {

Eigen::VectorXd scalar(double x) {
  Eigen::VectorXd v(1);
  v(0) = x;
  return v;
}

/// Camera-to-world rotation of a camera with these angles (radians): the convention of
/// CameraConfig, so a calibration written back into the configuration means the same.
Mat3 rotationOf(double roll, double pitch, double yaw) {
  CameraConfig c;
  c.roll_deg = radToDeg(roll);
  c.pitch_deg = radToDeg(pitch);
  c.yaw_deg = radToDeg(yaw);
  return c.R_WC();
}

std::string colourName(BallColor c) { return std::string(toString(c)); }

} // namespace

Vec3 CalibrationConfig::truth(BallColor c) const {
  const std::array<double, 3>& a = c == BallColor::Green ? green : (c == BallColor::Orange ? orange : blue);
  return {a[0], a[1], a[2]};
}

std::vector<std::size_t> largestCluster(std::span<const Eigen::VectorXd> points, double radius, int iterations) {
  struct Cluster {
    Eigen::VectorXd centre;
    std::vector<std::size_t> members;
    std::size_t born = 0;  ///< Formation order, for ties.
  };
  std::vector<Cluster> clusters;
  std::size_t born = 0;
  for (int it = 0; it < std::max(1, iterations); ++it) {
    for (Cluster& c : clusters) c.members.clear();
    // Sort every point into the nearest cluster whose centre is within the gate, or a new one.
    for (std::size_t i = 0; i < points.size(); ++i) {
      Cluster* best = nullptr;
      double best_d = radius;
      for (Cluster& c : clusters) {
        const double d = (points[i] - c.centre).norm();
        if (d < best_d) {
          best_d = d;
          best = &c;
        }
      }
      if (best) {
        best->members.push_back(i);
      } else {
        clusters.push_back(Cluster{points[i], {i}, born++});
      }
    }
    std::erase_if(clusters, [](const Cluster& c) { return c.members.empty(); });
    // Larger first; a cluster too close to a larger one is pruned.
    std::stable_sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) {
      if (a.members.size() != b.members.size()) return a.members.size() > b.members.size();
      return a.born < b.born;
    });
    std::vector<Cluster> kept;
    for (Cluster& c : clusters) {
      const bool near_larger = std::any_of(kept.begin(), kept.end(), [&](const Cluster& k) {
        return (k.centre - c.centre).norm() < radius;
      });
      if (!near_larger) kept.push_back(std::move(c));
    }
    clusters = std::move(kept);
    for (Cluster& c : clusters) {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(c.centre.size());
      for (const std::size_t i : c.members) sum += points[i];
      c.centre = sum / static_cast<double>(c.members.size());
    }
  }
  if (clusters.empty()) return {};
  return clusters.front().members;
}

ClusterMean clusterMean(std::span<const Eigen::VectorXd> points, double radius, int iterations) {
  ClusterMean out;
  out.total = points.size();
  const std::vector<std::size_t> members = largestCluster(points, radius, iterations);
  out.kept = members.size();
  if (members.empty()) return out;
  out.mean = Eigen::VectorXd::Zero(points[members.front()].size());
  for (const std::size_t i : members) out.mean += points[i];
  out.mean /= static_cast<double>(members.size());
  return out;
}

std::optional<PlaneC> fitPlaneRansac(std::span<const Vec3> points, int iterations, double threshold,
                                     double min_inlier_ratio, Rng& rng, std::size_t* inliers) {
  if (inliers) *inliers = 0;
  const std::size_t n = points.size();
  if (n < 3) return std::nullopt;
  const auto count = [&](const PlaneC& p) {
    std::size_t k = 0;
    for (const Vec3& q : points) k += std::abs(p.n.dot(q) + p.d) <= threshold ? 1U : 0U;
    return k;
  };
  std::optional<PlaneC> best;
  std::size_t best_count = 0;
  const auto pick = [&] { return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n))); };
  for (int it = 0; it < iterations; ++it) {
    const std::size_t a = pick();
    const std::size_t b = pick();
    const std::size_t c = pick();
    if (a == b || b == c || a == c) continue;
    const Vec3 normal = (points[b] - points[a]).cross(points[c] - points[a]);
    if (normal.norm() < 1e-12) continue;
    PlaneC p{normal.normalized(), 0.0};
    p.d = -p.n.dot(points[a]);
    const std::size_t k = count(p);
    if (k > best_count) {
      best_count = k;
      best = p;
    }
  }
  if (!best || static_cast<double>(best_count) < min_inlier_ratio * static_cast<double>(n)) return std::nullopt;
  // Least squares on the inliers: through their centroid, normal along the least spread.
  Vec3 centroid = Vec3::Zero();
  std::size_t k = 0;
  for (const Vec3& q : points)
    if (std::abs(best->n.dot(q) + best->d) <= threshold) {
      centroid += q;
      ++k;
    }
  centroid /= static_cast<double>(k);
  Mat3 scatter = Mat3::Zero();
  for (const Vec3& q : points)
    if (std::abs(best->n.dot(q) + best->d) <= threshold) scatter += (q - centroid) * (q - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  PlaneC refined{eig.eigenvectors().col(0).normalized(), 0.0};
  if (refined.n.dot(best->n) < 0.0) refined.n = -refined.n;
  refined.d = -refined.n.dot(centroid);
  if (inliers) *inliers = count(refined);
  return refined;
}

CalibrationResult solveCalibration(const CalibrationMeasurements& m, const std::map<BallColor, Vec3>& truth,
                                   const CalibrationConfig& config, std::size_t min_samples) {
  CalibrationResult r;
  // Ground planes: oriented so the camera is on the positive side, n is then "up" in C.
  std::vector<Eigen::VectorXd> heights;
  std::vector<Eigen::VectorXd> rolls;
  std::vector<Eigen::VectorXd> pitches;
  for (std::size_t i = 0; i < m.planes.size(); ++i) {
    const PlaneC& p = m.planes[i];
    const double norm = p.n.norm();
    if (!p.n.allFinite() || !std::isfinite(p.d) || !(norm > 1e-9))
      throw CalibrationError(fmt::format("plane {}: normal ({}, {}, {}) and d = {} is not a plane", i + 1, p.n.x(),
                                         p.n.y(), p.n.z(), p.d));
    Vec3 up = p.n / norm;
    double h = p.d / norm;
    if (h < 0.0) {
      up = -up;
      h = -h;
    }
    heights.push_back(scalar(h));
    // CameraConfig's convention: up in C is (-cos p sin r, -cos p cos r, -sin p).
    pitches.push_back(scalar(-std::asin(std::clamp(up.z(), -1.0, 1.0))));
    rolls.push_back(scalar(std::atan2(-up.x(), -up.y())));
  }
  if (m.planes.empty()) throw CalibrationError("no ground plane was measured: is the felt in view of the depth stream?");
  if (m.planes.size() < min_samples)
    throw CalibrationError(fmt::format("{} ground planes measured, need at least {}", m.planes.size(), min_samples));
  const double angle_gate = degToRad(config.cluster_angle_deg);
  const ClusterMean h = clusterMean(heights, config.cluster_height, config.cluster_iterations);
  const ClusterMean pitch = clusterMean(pitches, angle_gate, config.cluster_iterations);
  const ClusterMean roll = clusterMean(rolls, angle_gate, config.cluster_iterations);
  r.plane_height = h.mean(0);
  r.pitch = pitch.mean(0);
  r.roll = roll.mean(0);
  r.planes_kept = std::min({h.kept, pitch.kept, roll.kept});
  r.planes_total = m.planes.size();

  // Ball centres, each colour's outliers rejected.
  for (const auto& [colour, samples] : m.balls) {
    if (samples.empty()) continue;
    if (!truth.contains(colour))
      throw CalibrationError("the " + colourName(colour) + " ball was measured but has no true position");
    if (samples.size() < min_samples)
      throw CalibrationError(fmt::format("{} detections of the {} ball, need at least {}", samples.size(),
                                         colourName(colour), min_samples));
    std::vector<Eigen::VectorXd> pts;
    for (const Vec3& s : samples) {
      if (!s.allFinite()) throw CalibrationError("a " + colourName(colour) + " ball centre is not finite");
      pts.emplace_back(s);
    }
    const ClusterMean c = clusterMean(pts, config.cluster_ball, config.cluster_iterations);
    r.measured_C[colour] = c.mean;
    r.balls_kept[colour] = {c.kept, c.total};
  }
  if (r.measured_C.size() < 2)
    throw CalibrationError(fmt::format("{} ball colour(s) measured, need two to fix the yaw (the report uses three)",
                                       r.measured_C.size()));

  // Balls that overlap as the camera sees them: the nearer hides the farther, and what is
  // left of it pulls its centre sideways.
  for (auto a = r.measured_C.begin(); a != r.measured_C.end(); ++a) {
    for (auto b = std::next(a); b != r.measured_C.end(); ++b) {
      const double angle = std::acos(std::clamp(a->second.normalized().dot(b->second.normalized()), -1.0, 1.0));
      const double near = std::min(a->second.norm(), b->second.norm());
      const double overlap = 2.0 * std::atan(0.0427 / std::max(near, 1e-3));
      if (angle < overlap)
        throw CalibrationError(fmt::format(
            "the {} and {} balls are in a line with the camera ({:.1f} deg apart as it sees them): one hides the "
            "other; place them across its view",
            colourName(a->first), colourName(b->first), radToDeg(angle)));
      const double apart = (truth.at(a->first) - truth.at(b->first)).head<2>().norm();
      if (apart < 0.1)
        throw CalibrationError(fmt::format("the {} and {} balls are {:.3f} m apart: at least 0.1 m is needed for the yaw",
                                           colourName(a->first), colourName(b->first), apart));
    }
  }

  // Each ball weighs by how well the camera measures it: Intel's depth RMS grows with the
  // square of the range, so the weight falls with its fourth power (a ball at 2 m counts
  // 1/16 of one at 1 m, whose centre is also the less biased by the sphere fit).
  std::map<BallColor, double> weight;
  double total = 0.0;
  for (const auto& [colour, c] : r.measured_C) {
    const double z2 = std::max(c.squaredNorm(), 1e-6);
    weight[colour] = 1.0 / (z2 * z2);
    total += weight[colour];
  }
  // Level the measured layout, then turn it about z onto the true one (weighted 2-D
  // Procrustes; for two balls exactly the report's angle between their vectors).
  const Mat3 R_tilt = rotationOf(r.roll, r.pitch, 0.0);
  Vec2 q_mean = Vec2::Zero();
  Vec2 t_mean = Vec2::Zero();
  for (const auto& [colour, c] : r.measured_C) {
    q_mean += weight[colour] * (R_tilt * c).head<2>();
    t_mean += weight[colour] * truth.at(colour).head<2>();
  }
  q_mean /= total;
  t_mean /= total;
  double cross = 0.0;
  double dot = 0.0;
  for (const auto& [colour, c] : r.measured_C) {
    const Vec2 q = (R_tilt * c).head<2>() - q_mean;
    const Vec2 t = truth.at(colour).head<2>() - t_mean;
    cross += weight[colour] * (q.x() * t.y() - q.y() * t.x());
    dot += weight[colour] * q.dot(t);
  }
  r.yaw = std::atan2(cross, dot);
  r.R_WC = rotationOf(r.roll, r.pitch, r.yaw);
  Vec3 offset = Vec3::Zero();
  for (const auto& [colour, c] : r.measured_C) offset += weight[colour] * (truth.at(colour) - r.R_WC * c);
  r.p_WC = offset / total;
  for (const auto& [colour, c] : r.measured_C) {
    r.transformed_W[colour] = r.R_WC * c + r.p_WC;
    r.residual_W[colour] = r.transformed_W[colour] - truth.at(colour);
  }
  // Whatever the input, never a NaN pose: a caller would write it out as a calibration.
  if (!r.R_WC.allFinite() || !r.p_WC.allFinite() || !std::isfinite(r.plane_height) || !std::isfinite(r.roll) ||
      !std::isfinite(r.pitch) || !std::isfinite(r.yaw))
    throw CalibrationError(fmt::format("the solution is not finite (position {}, {}, {} m; roll {}, pitch {}, yaw {} "
                                       "rad): the measurements do not fix the camera",
                                       r.p_WC.x(), r.p_WC.y(), r.p_WC.z(), r.roll, r.pitch, r.yaw));
  return r;
}

} // namespace gk

#include "gk/vision/detector.hpp"
#include "gk/vision/rgbd.hpp"

namespace gk {

struct CalibrationCollector::Impl {
  CameraConfig nominal;
  CalibrationConfig config;
  Iso3 X_WC;
  BallDetector detector;
  Rng rng;
  CalibrationMeasurements m;
  std::vector<Vec3> ground;

  static VisionConfig opened(VisionConfig v) {
    // A camera pitched a few degrees off its configured pose sees a ball 2 m out some
    // 10 cm above or below where it would be: heights do not mask balls here.
    v.volume.z_min = -1.0;
    v.volume.z_max = 1.0;
    return v;
  }

  Impl(const CameraConfig& cam, const VisionConfig& vision)
      : nominal(cam), config(vision.calibration), X_WC(cam.X_WC()), detector(cam, opened(vision)),
        rng(static_cast<std::uint64_t>(vision.calibration.seed)) {}
};

CalibrationCollector::CalibrationCollector(const CameraConfig& nominal, const VisionConfig& vision)
    : impl_(std::make_unique<Impl>(nominal, vision)) {}
CalibrationCollector::~CalibrationCollector() = default;
CalibrationCollector::CalibrationCollector(CalibrationCollector&&) noexcept = default;
CalibrationCollector& CalibrationCollector::operator=(CalibrationCollector&&) noexcept = default;

bool CalibrationCollector::add(const RgbdFrame& frame, std::string* error) {
  Impl& s = *impl_;
  std::string why;
  const DetectionFrame det = s.detector.detect(frame, nullptr, &why);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  const Iso3 X_CW = s.X_WC.inverse();
  for (const Detection& d : det.balls) {
    std::vector<Vec3>& v = s.m.balls[d.color];
    if (v.size() < static_cast<std::size_t>(s.config.ball_samples)) v.push_back(X_CW * d.p_W);
  }
  if (s.m.planes.size() >= static_cast<std::size_t>(s.config.plane_samples)) return true;
  // Ground candidates: depth points the configured pose puts near the ground.
  s.ground.clear();
  const Intrinsics& k = frame.depth_intrinsics;
  for (int v = 0; v < frame.depth.height; ++v) {
    for (int u = 0; u < frame.depth.width; ++u) {
      const std::uint16_t raw = frame.depth.at(u, v);
      if (raw == 0) continue;
      const double z = raw * frame.depth_scale;
      if (z > s.config.plane_max_range) continue;
      const Vec3 p_C((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
      if ((s.X_WC * p_C).z() < s.config.ground_mask_height) s.ground.push_back(p_C);
    }
  }
  // A random subset keeps the fit's cost bounded; RANSAC needs no more.
  const auto max_points = static_cast<std::size_t>(s.config.plane_max_points);
  for (std::size_t i = 0; i < std::min(max_points, s.ground.size()); ++i) {
    const auto j = i + std::min(s.ground.size() - i - 1,
                                static_cast<std::size_t>(s.rng.uniform() * static_cast<double>(s.ground.size() - i)));
    std::swap(s.ground[i], s.ground[j]);
  }
  if (s.ground.size() > max_points) s.ground.resize(max_points);
  const std::optional<PlaneC> plane = fitPlaneRansac(s.ground, s.config.plane_ransac_iterations,
                                                     s.config.plane_ransac_threshold, s.config.plane_min_inlier_ratio,
                                                     s.rng);
  if (plane) s.m.planes.push_back(*plane);
  return true;
}

bool CalibrationCollector::done() const {
  const Impl& s = *impl_;
  if (s.m.planes.size() < static_cast<std::size_t>(s.config.plane_samples)) return false;
  for (const BallColor c : {BallColor::Green, BallColor::Orange, BallColor::Blue}) {
    const auto it = s.m.balls.find(c);
    if (it == s.m.balls.end() || it->second.size() < static_cast<std::size_t>(s.config.ball_samples)) return false;
  }
  return true;
}

std::string CalibrationCollector::progress() const {
  const Impl& s = *impl_;
  std::string out = fmt::format("planes {}/{}", s.m.planes.size(), s.config.plane_samples);
  for (const BallColor c : {BallColor::Green, BallColor::Orange, BallColor::Blue}) {
    const auto it = s.m.balls.find(c);
    out += fmt::format(", {} {}/{}", toString(c), it == s.m.balls.end() ? 0 : it->second.size(), s.config.ball_samples);
  }
  return out;
}

const CalibrationMeasurements& CalibrationCollector::measurements() const { return impl_->m; }

void applyCalibration(CameraConfig& camera, const CalibrationResult& r) {
  camera.position = {r.p_WC.x(), r.p_WC.y(), r.p_WC.z()};
  camera.roll_deg = radToDeg(r.roll);
  camera.pitch_deg = radToDeg(r.pitch);
  camera.yaw_deg = radToDeg(r.yaw);
}

} // namespace gk
