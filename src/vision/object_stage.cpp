#include "object_stage.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace gk::detail {

ObjectStage::ObjectStage(const CameraConfig& camera, const DetectorConfig& config, const PixelMap& map)
    : camera_(camera), config_(config), map_(&map), X_CW_(camera.X_WC().inverse()) {}

void ObjectStage::updateCentroid(Proto& p) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& q : p.points_W) sum += q;
  p.centroid_W = sum / static_cast<double>(p.points_W.size());
}

double ObjectStage::coverage(const std::vector<Vec3>& points, const Vec3& viewpoint) const {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : points) centroid += q;
  centroid /= static_cast<double>(points.size());
  const Vec3 u = (centroid - viewpoint).normalized();
  double sum = 0.0;
  for (const Vec3& q : points) {
    const Vec3 d = q - centroid;
    sum += (d - d.dot(u) * u).squaredNorm();
  }
  const double rms = std::sqrt(sum / static_cast<double>(points.size()));
  return rms / (config_.ball_radius / std::sqrt(2.0));
}

void ObjectStage::depthWindow(const DepthImage& depth, double depth_scale, const Vec3& c_W, double margin,
                              double band, double floor) {
  window_.clear();
  const Vec3 c_C = X_CW_ * c_W;
  if (!(c_C.z() > 0.0) || depth.width != map_->depthWidth() || depth.height != map_->depthHeight()) return;
  const double r = config_.ball_radius;
  const Intrinsics& K = camera_.depth;
  const double uc = K.fx * c_C.x() / c_C.z() + K.cx, vc = K.fy * c_C.y() / c_C.z() + K.cy;
  const double reach = (r + margin) / c_C.z();
  const int u0 = std::max(0, static_cast<int>(std::floor(uc - reach * K.fx)));
  const int u1 = std::min(depth.width - 1, static_cast<int>(std::ceil(uc + reach * K.fx)));
  const int v0 = std::max(0, static_cast<int>(std::floor(vc - reach * K.fy)));
  const int v1 = std::min(depth.height - 1, static_cast<int>(std::ceil(vc + reach * K.fy)));
  const double lo = std::max(0.0, r - band), hi = r + band;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const std::uint16_t z = depth.z[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                                      static_cast<std::size_t>(u)];
      if (z == 0) continue;
      const double z_m = static_cast<double>(z) * depth_scale;
      if (!(z_m >= map_->minRange() && z_m <= map_->maxRange())) continue;
      const Vec3 q = map_->toWorld(map_->deproject(u, v, z_m));
      if (q.z() < floor) continue;
      const double d2 = (q - c_W).squaredNorm();
      if (d2 >= lo * lo && d2 <= hi * hi) window_.push_back(q);
    }
  }
}

void ObjectStage::run(const BlobList& blobs, double depth_scale, std::int64_t frame_number,
                      std::vector<Detection>& out, DetectorTrace* trace, const DepthImage* depth) {
  // Each blob with points becomes a prototype.
  count_ = 0;
  for (const BlobList::Blob& b : blobs.blobs) {
    if (b.end <= b.begin) continue;
    if (count_ == pool_.size()) pool_.emplace_back();
    Proto& p = pool_[count_++];
    p.color = b.color;
    p.pixels = b.pixels;
    p.colored = b.colored;
    p.alive = true;
    p.points_W.clear();
    for (std::size_t k = b.begin; k < b.end; ++k) p.points_W.push_back(map_->worldPoint(blobs.keys[k], depth_scale));
    updateCentroid(p);
  }

  // Merge prototypes of one colour whose centroids are closer than merge_distance (metres,
  // world frame), the later into the earlier, until no pair is that close.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < count_; ++i) {
      Proto& a = pool_[i];
      if (!a.alive) continue;
      for (std::size_t j = i + 1; j < count_; ++j) {
        Proto& b = pool_[j];
        if (!b.alive || b.color != a.color) continue;
        if (!((a.centroid_W - b.centroid_W).norm() < config_.merge_distance)) continue;
        a.points_W.insert(a.points_W.end(), b.points_W.begin(), b.points_W.end());
        a.pixels += b.pixels;
        a.colored += b.colored;
        b.alive = false;
        updateCentroid(a);
        merged = true;
      }
    }
  }

  // Prune: a prototype with fewer points than another of its colour closer than
  // prune_distance is a fragment of that ball (all decided before any is dropped), and
  // one with fewer than min_points cannot support the sphere fit.
  for (std::size_t i = 0; i < count_; ++i) {
    Proto& a = pool_[i];
    a.dominated = false;
    if (!a.alive) continue;
    for (std::size_t j = 0; j < count_ && !a.dominated; ++j) {
      const Proto& b = pool_[j];
      if (j == i || !b.alive || b.color != a.color) continue;
      a.dominated = b.points_W.size() > a.points_W.size() &&
                    (a.centroid_W - b.centroid_W).norm() < config_.prune_distance;
    }
  }
  for (std::size_t i = 0; i < count_; ++i) {
    Proto& a = pool_[i];
    if (a.dominated || a.points_W.size() < static_cast<std::size_t>(config_.min_points)) a.alive = false;
  }

  if (trace) {
    trace->prototypes.clear();
    trace->rejected_by_ransac = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      const Proto& a = pool_[i];
      if (a.alive) trace->prototypes.push_back({a.color, a.points_W, a.centroid_W, a.pixels, a.colored});
    }
  }

  // RANSAC per surviving prototype, each with its own generator so that one prototype's
  // draws never shift another's: seeded by ransac_seed, the frame number and its index.
  const std::uint64_t frame_seed =
      Rng::stream(static_cast<std::uint64_t>(config_.ransac_seed), static_cast<std::uint64_t>(frame_number)).next();
  const Vec3 viewpoint = map_->X_WC().translation();
  const double r = config_.ball_radius;
  std::uint64_t index = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    Proto& a = pool_[i];
    if (!a.alive) continue;
    Rng rng = Rng::stream(frame_seed, index++);
    // The inlier band grows with Intel's depth noise at the prototype's range, so that
    // a far ball's noisy surface still counts as a sphere.
    const double z = (X_CW_ * a.centroid_W).z();
    const double threshold = std::max(config_.ransac_threshold, config_.ransac_threshold_rms * depthRms(camera_, z));
    RansacSphere best = ransacSphere(a.points_W, r, threshold, config_.ransac_iterations, viewpoint, rng, scratch_);
    double ratio = static_cast<double>(best.inliers) / static_cast<double>(a.points_W.size());
    const double fill = static_cast<double>(a.colored) / static_cast<double>(a.pixels);
    const std::vector<Vec3>* kept = &a.points_W;
    bool ball = best.found && ratio >= config_.min_inlier_ratio && coverage(a.points_W, viewpoint) >= config_.min_coverage;
    if (!ball && best.found && config_.ignore_points_behind) {
      // The points that can be the ball: none behind its centre (the felt a blurred ball's
      // colour smears over is, by a ball radius at least) and none on the felt.
      const Vec3 u = (best.center - viewpoint).normalized();
      const double limit = (best.center - viewpoint).dot(u) + threshold;
      front_.clear();
      for (const Vec3& q : a.points_W)
        if ((q - viewpoint).dot(u) <= limit && q.z() >= config_.felt_height) front_.push_back(q);
      // Nor the felt around it (the colour, exposed at another instant, may lie on the felt
      // in front of the ball): the sphere is sought again on what is left.
      if (front_.size() >= static_cast<std::size_t>(config_.min_points)) {
        const RansacSphere again = ransacSphere(front_, r, threshold, config_.ransac_iterations, viewpoint, rng, scratch_);
        if (again.found) best = again;
        ratio = static_cast<double>(best.inliers) / static_cast<double>(front_.size());
        ball = ratio >= config_.min_inlier_ratio && coverage(front_, viewpoint) >= config_.min_coverage;
        kept = &front_;
      }
    }
    if (!ball || !(fill >= config_.min_color_fill)) {
      if (trace) ++trace->rejected_by_ransac;
      continue;
    }
    Detection d;
    d.color = a.color;
    d.quality = ratio;
    if (config_.center == CenterMethod::Centroid) {
      d.p_W = a.centroid_W;
    } else {
      // Refine on the winner's inliers; keep the winner if Gauss-Newton fails.
      inliers_.clear();
      const double lo = std::max(0.0, r - threshold), hi = r + threshold;
      for (const Vec3& p : *kept) {
        const double d2 = (p - best.center).squaredNorm();
        if (d2 >= lo * lo && d2 <= hi * hi) inliers_.push_back(p);
      }
      Vec3 c;
      double rms = 0.0;
      d.p_W = fitSphereKnownRadius(inliers_, r, best.center, c, rms) ? c : best.center;
      // On the ball's own depth around it: the footprint of a ball moving through the
      // exposure, centred on its mid-exposure place whatever the colour shows.
      const bool near = (X_CW_ * d.p_W).z() <= config_.depth_refit_max_range;
      for (int it = 0; depth != nullptr && near && it < config_.depth_refit_iterations; ++it) {
        depthWindow(*depth, depth_scale, d.p_W, config_.depth_refit_band, std::max(threshold, config_.depth_refit_band),
                    config_.felt_height);
        if (window_.size() < static_cast<std::size_t>(config_.min_points)) break;
        if (!fitSphereKnownRadius(window_, r, d.p_W, c, rms)) break;
        d.p_W = c;
      }
    }
    if (!(d.p_W.z() >= config_.min_center_height)) {
      if (trace) ++trace->rejected_by_ransac;
      continue;
    }
    const Vec3 p_C = X_CW_ * d.p_W;
    const Mat3 R_WC = X_CW_.linear().transpose();
    d.cov_W = R_WC *
              detectionCovariance_C(camera_, p_C, static_cast<double>(a.points_W.size()), config_) *
              R_WC.transpose();
    if (config_.smear_variance_scale > 0.0) {
      // Along the smear the centre is less certain: the points' lateral spread beyond a
      // still ball's r^2 / 4 along their principal axis, scaled, added there.
      const std::vector<Vec3>& pts = *kept;
      if (pts.size() >= 3) {
        Vec3 mean = Vec3::Zero();
        for (const Vec3& q : pts) mean += q;
        mean /= static_cast<double>(pts.size());
        const Vec3 u = (d.p_W - viewpoint).normalized();
        const Mat3 P = Mat3::Identity() - u * u.transpose();
        Mat3 S = Mat3::Zero();
        for (const Vec3& q : pts) {
          const Vec3 e = P * (q - mean);
          S += e * e.transpose();
        }
        S /= static_cast<double>(pts.size());
        const Eigen::SelfAdjointEigenSolver<Mat3> eig(S);
        const double excess = eig.eigenvalues()(2) - 0.25 * r * r;
        if (excess > 0.0) {
          const Vec3 axis = eig.eigenvectors().col(2);
          d.cov_W += config_.smear_variance_scale * excess * axis * axis.transpose();
        }
      }
    }
    out.push_back(d);
  }
}

} // namespace gk::detail
