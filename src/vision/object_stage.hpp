#pragma once
/// The detector past the pixels: blobs into BallPrototypes, merging and pruning (end of
/// step 6), RANSAC (step 7) and detections (step 8). The fast and plain paths both end
/// here, so once their blobs are equal so is everything after.
#include <cstdint>
#include <vector>

#include "gk/vision/config.hpp"
#include "gk/vision/detection.hpp"
#include "gk/vision/detector.hpp"
#include "pixel_map.hpp"
#include "sphere_fit.hpp"

namespace gk::detail {

/// The blobs of step 6 that have at least min_blob_pixels pixels and one point, in the
/// order the detector meets them: by colour, then by raster order of each blob's first
/// pixel. Each holds the keys of its points in raster order of their colour pixels.
struct BlobList {
  struct Blob {
    BallColor color = BallColor::Green;
    int pixels = 0;         ///< Colour pixels of the blob after morphology.
    int colored = 0;        ///< Of those, pixels whose own colour is in the blob colour's HSV range.
    std::size_t begin = 0;  ///< Its keys are keys[begin, end).
    std::size_t end = 0;
    bool operator==(const Blob&) const = default;
  };
  std::vector<Blob> blobs;
  std::vector<PointKey> keys;

  void clear() {
    blobs.clear();
    keys.clear();
  }
  bool operator==(const BlobList&) const = default;
};

class ObjectStage {
public:
  /// `map` must outlive the stage.
  ObjectStage(const CameraConfig& camera, const DetectorConfig& config, const PixelMap& map);

  /// Appends the frame's detections to `out`; fills the trace's prototypes and RANSAC count.
  void run(const BlobList& blobs, double depth_scale, std::int64_t frame_number, std::vector<Detection>& out,
           DetectorTrace* trace, const DepthImage* depth = nullptr);

private:
  struct Proto {
    BallColor color = BallColor::Green;
    std::vector<Vec3> points_W;
    Vec3 centroid_W{0.0, 0.0, 0.0};
    int pixels = 0;
    int colored = 0;
    bool alive = true;
    bool dominated = false;  ///< A larger prototype of its colour is within prune_distance.
  };
  static void updateCentroid(Proto& p);
  /// RMS spread of `points` about their centroid across the line of sight from
  /// `viewpoint`, over a whole ball's r / sqrt(2).
  double coverage(const std::vector<Vec3>& points, const Vec3& viewpoint) const;

  CameraConfig camera_;
  DetectorConfig config_;
  const PixelMap* map_;
  Iso3 X_CW_;
  std::vector<Proto> pool_;  ///< Reused: its vectors keep their capacity between frames.
  std::size_t count_ = 0;
  /// The ball's own depth points around centre c_W (world, metres): every valid depth pixel
  /// within `margin` across the line of sight of the sphere's outline and within `band` of
  /// its surface, above `floor` metres of world height. Into window_.
  void depthWindow(const DepthImage& depth, double depth_scale, const Vec3& c_W, double margin, double band,
                   double floor);
  RansacScratch scratch_;
  std::vector<Vec3> window_;
  std::vector<Vec3> front_;
  std::vector<Vec3> inliers_;
};

} // namespace gk::detail
