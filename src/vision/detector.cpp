#include "gk/vision/detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "object_stage.hpp"
#include "pixel_map.hpp"
#include "pixel_stage.hpp"

namespace gk {
namespace {

std::string size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void checkIntrinsics(const Intrinsics& in, const char* which) {
  if (in.width < 1 || in.height < 1 || in.width > 8192 || in.height > 8192)
    throw std::invalid_argument(std::string(which) + " intrinsics: image size " + size(in.width, in.height) +
                                " is not within 1..8192");
  if (!(std::isfinite(in.fx) && in.fx > 0.0 && std::isfinite(in.fy) && in.fy > 0.0 && std::isfinite(in.cx) &&
        std::isfinite(in.cy)))
    throw std::invalid_argument(std::string(which) + " intrinsics: focal lengths must be positive, all finite");
}

void checkKernel(int k, const char* key) {
  if (k < 1 || k > 31 || k % 2 == 0)
    throw std::invalid_argument(std::string("detector.") + key + " = " + std::to_string(k) +
                                ": a kernel size must be odd, 1..31");
}

void checkRange(const HsvRange& r, const char* key) {
  const bool ok = r.h_min >= 0 && r.h_min <= 180 && r.h_max >= 0 && r.h_max <= 180 && r.s_min >= 0 &&
                  r.s_max <= 255 && r.v_min >= 0 && r.v_max <= 255 && r.s_min <= r.s_max && r.v_min <= r.v_max;
  if (!ok)
    throw std::invalid_argument(std::string("detector.") + key +
                                ": HSV range is empty or outside H 0..180, S and V 0..255");
}

void checkPositive(double x, const char* key, bool allow_zero) {
  if (!std::isfinite(x) || x < 0.0 || (!allow_zero && x == 0.0))
    throw std::invalid_argument(std::string("detector.") + key + " must be finite and " +
                                (allow_zero ? "non-negative" : "positive"));
}

void validate(const CameraConfig& camera, const VisionConfig& vision) {
  checkIntrinsics(camera.color, "colour");
  checkIntrinsics(camera.depth, "depth");
  const DetectorConfig& d = vision.detector;
  checkRange(d.green, "green");
  checkRange(d.blue, "blue");
  checkRange(d.orange, "orange");
  checkKernel(d.dilate_1, "dilate_1");
  checkKernel(d.erode_1, "erode_1");
  checkKernel(d.erode_2, "erode_2");
  checkKernel(d.dilate_2, "dilate_2");
  checkKernel(d.erode_3, "erode_3");
  if (d.min_blob_pixels < 1) throw std::invalid_argument("detector.min_blob_pixels must be at least 1");
  if (d.min_points < 3) throw std::invalid_argument("detector.min_points must be at least 3 (a sphere sample)");
  if (d.ransac_iterations < 1) throw std::invalid_argument("detector.ransac_iterations must be at least 1");
  if (d.ransac_seed < 0) throw std::invalid_argument("detector.ransac_seed must not be negative");
  checkPositive(d.ball_radius, "ball_radius", false);
  checkPositive(d.ransac_threshold, "ransac_threshold", false);
  checkPositive(d.ransac_threshold_rms, "ransac_threshold_rms", true);
  checkPositive(d.merge_distance, "merge_distance", true);
  checkPositive(d.prune_distance, "prune_distance", true);
  checkPositive(d.min_coverage, "min_coverage", true);
  if (d.depth_refit_iterations < 0) throw std::invalid_argument("detector.depth_refit_iterations must not be negative");
  checkPositive(d.depth_refit_band, "depth_refit_band", false);
  checkPositive(d.smear_variance_scale, "smear_variance_scale", true);
  if (!std::isfinite(d.felt_height)) throw std::invalid_argument("detector.felt_height must be finite");
  if (!(d.min_color_fill >= 0.0 && d.min_color_fill <= 1.0))
    throw std::invalid_argument("detector.min_color_fill must be within 0..1");
  if (!(d.min_inlier_ratio >= 0.0 && d.min_inlier_ratio <= 1.0))
    throw std::invalid_argument("detector.min_inlier_ratio must be within 0..1");
}

} // namespace

struct BallDetector::Impl {
  CameraConfig camera;
  VisionConfig vision;
  detail::PixelMap map;
  detail::PixelParams params;
  detail::FastPixelStage fast;
  detail::ObjectStage objects;
  detail::BlobList blobs;

  Impl(const CameraConfig& c, const VisionConfig& v)
      : camera(c), vision(v), map(camera), params(vision), fast(map, params), objects(camera, vision.detector, map) {}

  /// False (and why, in `error`) if the frame cannot be processed with this configuration.
  bool usable(const RgbdFrame& f, std::string* error) const {
    std::string why;
    if (f.color.width != camera.color.width || f.color.height != camera.color.height)
      why = "colour image is " + size(f.color.width, f.color.height) + " but the configured colour intrinsics are " +
            size(camera.color.width, camera.color.height);
    else if (f.depth.width != camera.depth.width || f.depth.height != camera.depth.height)
      why = "depth image is " + size(f.depth.width, f.depth.height) + " but the configured depth intrinsics are " +
            size(camera.depth.width, camera.depth.height);
    else if (f.color.bgr.size() != static_cast<std::size_t>(f.color.width) * static_cast<std::size_t>(f.color.height) * 3u)
      why = "colour buffer holds " + std::to_string(f.color.bgr.size()) + " bytes, not 3 per pixel of " +
            size(f.color.width, f.color.height);
    else if (f.depth.z.size() != static_cast<std::size_t>(f.depth.width) * static_cast<std::size_t>(f.depth.height))
      why = "depth buffer holds " + std::to_string(f.depth.z.size()) + " values, not one per pixel of " +
            size(f.depth.width, f.depth.height);
    else if (!(std::isfinite(f.depth_scale) && f.depth_scale > 0.0))
      why = "depth_scale " + std::to_string(f.depth_scale) + " is not a positive number";
    else if (!map.finite())
      why = "the configured pose, depth-to-colour extrinsics or depth range is not finite";
    if (why.empty()) return true;
    if (error) *error = "camera '" + camera.name + "': " + why;
    return false;
  }

  template <class PixelStage>
  DetectionFrame detect(const RgbdFrame& frame, DetectorTrace* trace, std::string* error, PixelStage&& pixels) {
    DetectionFrame out;
    out.camera = camera.name;
    out.frame_number = frame.frame_number;
    out.t_exposure = frame.t_exposure;
    if (error) error->clear();
    if (trace) *trace = DetectorTrace{};
    if (!usable(frame, error)) return out;
    detail::PixelCounts counts;
    pixels(frame, counts);
    objects.run(blobs, frame.depth_scale, frame.frame_number, out.balls, trace, &frame.depth);
    if (trace) {
      trace->points_in_volume = counts.points_in_volume;
      trace->colored_points = counts.colored_points;
    }
    return out;
  }
};

BallDetector::BallDetector(const CameraConfig& camera, const VisionConfig& vision) {
  validate(camera, vision);
  impl_ = std::make_unique<Impl>(camera, vision);
}

BallDetector::~BallDetector() = default;
BallDetector::BallDetector(BallDetector&&) noexcept = default;
BallDetector& BallDetector::operator=(BallDetector&&) noexcept = default;

DetectionFrame BallDetector::detect(const RgbdFrame& frame, DetectorTrace* trace, std::string* error) {
  return impl_->detect(frame, trace, error,
                       [&](const RgbdFrame& f, detail::PixelCounts& c) { impl_->fast.run(f, impl_->blobs, c); });
}

DetectionFrame BallDetector::detectPlain(const RgbdFrame& frame, DetectorTrace* trace, std::string* error) {
  return impl_->detect(frame, trace, error, [&](const RgbdFrame& f, detail::PixelCounts& c) {
    detail::plainPixelStage(f, impl_->map, impl_->params, impl_->blobs, c);
  });
}

} // namespace gk
