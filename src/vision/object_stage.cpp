#include "object_stage.hpp"

#include <algorithm>
#include <cmath>

namespace gk::detail {

ObjectStage::ObjectStage(const CameraConfig& camera, const DetectorConfig& config, const PixelMap& map)
    : camera_(camera), config_(config), map_(&map), X_CW_(camera.X_WC().inverse()) {}

void ObjectStage::updateCentroid(Proto& p) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& q : p.points_W) sum += q;
  p.centroid_W = sum / static_cast<double>(p.points_W.size());
}

double ObjectStage::coverage(const Proto& p, const Vec3& viewpoint) const {
  const Vec3 u = (p.centroid_W - viewpoint).normalized();
  double sum = 0.0;
  for (const Vec3& q : p.points_W) {
    const Vec3 d = q - p.centroid_W;
    sum += (d - d.dot(u) * u).squaredNorm();
  }
  const double rms = std::sqrt(sum / static_cast<double>(p.points_W.size()));
  return rms / (config_.ball_radius / std::sqrt(2.0));
}

void ObjectStage::run(const BlobList& blobs, double depth_scale, std::int64_t frame_number,
                      std::vector<Detection>& out, DetectorTrace* trace) {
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
    const RansacSphere best = ransacSphere(a.points_W, r, threshold, config_.ransac_iterations, viewpoint, rng, scratch_);
    const double ratio = static_cast<double>(best.inliers) / static_cast<double>(a.points_W.size());
    const double fill = static_cast<double>(a.colored) / static_cast<double>(a.pixels);
    if (!best.found || !(ratio >= config_.min_inlier_ratio) || !(coverage(a, viewpoint) >= config_.min_coverage) ||
        !(fill >= config_.min_color_fill)) {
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
      for (const Vec3& p : a.points_W) {
        const double d2 = (p - best.center).squaredNorm();
        if (d2 >= lo * lo && d2 <= hi * hi) inliers_.push_back(p);
      }
      Vec3 c;
      double rms = 0.0;
      d.p_W = fitSphereKnownRadius(inliers_, r, best.center, c, rms) ? c : best.center;
    }
    const Vec3 p_C = X_CW_ * d.p_W;
    const Mat3 R_WC = X_CW_.linear().transpose();
    d.cov_W = R_WC *
              detectionCovariance_C(camera_, p_C, static_cast<double>(a.points_W.size()), config_) *
              R_WC.transpose();
    out.push_back(d);
  }
}

} // namespace gk::detail
