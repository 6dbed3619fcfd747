#include "gk/sim/camera_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gk {
namespace {

// Distance along the unit ray o + t d to the first hit of a sphere, or +inf.
double raySphere(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const Vec3 m = o - c;
  const double b = m.dot(d);
  const double k = m.squaredNorm() - r * r;
  const double disc = b * b - k;
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

// Distance along the unit ray to the first hit of a box standing on the ground, or +inf (slab method).
double rayGroundBox(const Vec3& o, const Vec3& d, const GroundBox& box) {
  const double c = std::cos(box.heading);
  const double s = std::sin(box.heading);
  const Vec2 rel = o.head<2>() - box.center;
  const Vec3 lo(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), o.z());
  const Vec3 ld(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  const Vec3 bmin(-box.half_extents.x(), -box.half_extents.y(), box.z_min);
  const Vec3 bmax(box.half_extents.x(), box.half_extents.y(), box.height);
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-15) {
      if (lo[i] < bmin[i] || lo[i] > bmax[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (bmin[i] - lo[i]) / ld[i];
    double tb = (bmax[i] - lo[i]) / ld[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

// Equal-area sample points of the unit disk (Vogel's golden-angle spiral).
constexpr int kSilhouetteSamples = 32;
const std::array<Vec2, kSilhouetteSamples>& diskSamples() {
  static const std::array<Vec2, kSilhouetteSamples> samples = [] {
    std::array<Vec2, kSilhouetteSamples> a{};
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kSilhouetteSamples; ++k) {
      const double r = std::sqrt((k + 0.5) / kSilhouetteSamples);
      a[static_cast<std::size_t>(k)] = Vec2(r * std::cos(k * golden), r * std::sin(k * golden));
    }
    return a;
  }();
  return samples;
}

bool onFelt(BallFate f) { return f == BallFate::Rolling || f == BallFate::Stopped; }

} // namespace

DetectionCamera::DetectionCamera(const CameraConfig& camera, const VisionConfig& vision,
                                 const CameraModelConfig& model, Rng rng, const CameraConfig* true_camera)
    : camera_(camera), true_camera_(true_camera ? *true_camera : camera), vision_(vision), model_(model),
      X_WC_(camera.X_WC()), X_WC_true_(true_camera_.X_WC()), X_CW_true_(X_WC_true_.inverse()),
      X_color_W_true_(true_camera_.X_W_color().inverse()), blur_time_(model.blur_exposure), rng_(rng) {}

DetectionCamera::DetectionCamera(const CameraConfig& camera, const VisionConfig& vision, const SimConfig& sim, Rng rng,
                                 const CameraConfig* true_camera)
    : DetectionCamera(camera, vision, sim.camera_model, rng, true_camera) {
  // The offset smears a moving ball's colour mask against its depth points as a longer
  // exposure does (docs/physics.md); the blur misses are off where blur_exposure is 0.
  if (model_.blur_exposure > 0.0) {
    color_offset_ = colourTimeOffset(sim);
    color_readout_ = sim.render.color_readout;
    blur_time_ = model_.blur_exposure + model_.blur_offset_weight * std::abs(color_offset_);
  }
}

double colourTimeOffset(const SimConfig& sim) {
  const RenderConfig& cfg = sim.render;
  double offset = cfg.color_time_offset;
  if (cfg.color_time_offset_spread > 0.0) {
    Rng sync_rng = Rng::stream(static_cast<std::uint64_t>(sim.seed), 0x434F4C4F52535943ull);
    offset += cfg.color_time_offset_spread * sync_rng.uniform(-1.0, 1.0);
  }
  return offset;
}

double DetectionCamera::visibleFraction(const Scene& scene, std::size_t index) const {
  const std::vector<BallState>& balls = *scene.balls;
  const double R = scene.ball_radius;
  const Vec3 c_W(balls[index].p.x(), balls[index].p.y(), R);
  const Vec3 c_C = X_CW_true_ * c_W;
  if (c_C.z() < true_camera_.min_range || c_C.z() > true_camera_.max_range) return 0.0;
  if (!true_camera_.color.inImage(true_camera_.color.project(X_color_W_true_ * c_W))) return 0.0;
  const Vec3 o_W = X_WC_true_.translation();
  const Vec3 view = (c_W - o_W).normalized();
  // The silhouette disk: perpendicular to the line of sight through the centre.
  const Vec3 e1 = view.cross(Vec3::UnitZ()).normalized();
  const Vec3 e2 = view.cross(e1);
  int seen = 0;
  for (const Vec2& s : diskSamples()) {
    const Vec3 target = c_W + R * (s.x() * e1 + s.y() * e2);
    const Vec3 d = (target - o_W).normalized();
    const double t_target = (target - o_W).norm();
    bool blocked = false;
    for (std::size_t j = 0; j < balls.size() && !blocked; ++j) {
      if (j == index || !onFelt(balls[j].fate)) continue;
      blocked = raySphere(o_W, d, Vec3(balls[j].p.x(), balls[j].p.y(), R), R) < t_target;
    }
    for (std::size_t k = 0; k < scene.arm.size() && !blocked; ++k)
      blocked = rayGroundBox(o_W, d, scene.arm[k]) < t_target;
    if (!blocked) ++seen;
  }
  return static_cast<double>(seen) / kSilhouetteSamples;
}

DetectionFrame DetectionCamera::capture(const Scene& scene, double t_exposure, std::int64_t frame_number) {
  DetectionFrame frame;
  frame.camera = camera_.name;
  frame.frame_number = frame_number;
  frame.t_exposure = t_exposure;
  const std::vector<BallState>& balls = *scene.balls;
  const double R = scene.ball_radius;
  std::map<int, bool> in_view;       // by ball id: whether this frame missed it
  std::map<int, bool> blur_in_view;  // the same, for blur misses
  for (std::size_t i = 0; i < balls.size(); ++i) {
    if (!onFelt(balls[i].fate)) continue;
    const Vec3 c_W(balls[i].p.x(), balls[i].p.y(), R);
    if (!vision_.volume.contains(c_W)) continue;
    const double visible = visibleFraction(scene, i);
    if (visible <= 0.0 || 1.0 - visible > model_.occlusion_fraction) continue;
    // Draw the miss after the visibility test so that hidden balls consume no random numbers.
    const Vec3 c_C = X_CW_true_ * c_W;
    // Depth pixels the visible part of the ball covers.
    const double r_px = camera_.depth.fx * R / c_C.z();
    const double depth_pixels = kPi * r_px * r_px * visible;
    // A hard reach (ideal), or a soft one: the rendered detector's blob and sphere fit fail
    // more often as the ball's pixels get fewer (holes, edge pixels, morphology), drawn below.
    const double pixels_width = model_.min_depth_pixels_width;
    if (pixels_width <= 0.0 && depth_pixels < model_.min_depth_pixels) continue;
    // Misses as a two-state Markov chain whose long-run rate is miss_probability and whose
    // lag-1 correlation is miss_correlation: after a miss, the next frame misses with
    // m + rho (1 - m), after a detection with m (1 - rho). rho = 0: independent misses.
    // A ball's first frame in view (or its first after a gap) misses with m: the chain
    // starts in its stationary state, not in "detected".
    const double m = model_.miss_probability;
    const double rho = model_.miss_correlation;
    const auto last = missed_.find(balls[i].id);
    const double p_miss = last == missed_.end() ? m : last->second ? m + rho * (1.0 - m) : m * (1.0 - rho);
    bool missed = rng_.bernoulli(p_miss);
    in_view.emplace(balls[i].id, missed);
    // Exposure blur: a ball smeared over more pixels is missed more often (logistic in the
    // blur's length in depth pixels), in bursts of its own chain. Off: no draw at all.
    if (blur_time_ > 0.0 && model_.miss_blur_half_px > 0.0) {
      // The colour row's instant against depth's is the rolling shutter's (centred on the
      // frame, top rows first) plus the run's offset; blur_exposure was fitted with the
      // rolling shutter alone, so the offset adds what it changes of that lag: a ball low in
      // the image (near) lags more when colour is late, one high in it (far) when early.
      double blur_time = blur_time_;
      if (color_readout_ > 0.0 && color_offset_ != 0.0) {
        const double v = true_camera_.color.project(X_color_W_true_ * c_W).y();
        const double row = color_readout_ * (v / (true_camera_.color.height - 1.0) - 0.5);
        blur_time = std::max(0.0, model_.blur_exposure +
                                      model_.blur_offset_weight * (std::abs(color_offset_ + row) - std::abs(row)));
      }
      const double blur_px = balls[i].v.norm() * blur_time * camera_.depth.fx / c_C.z();
      const double mb = 1.0 / (1.0 + std::exp(-(blur_px - model_.miss_blur_half_px) / model_.miss_blur_width_px));
      const double rb = model_.miss_blur_correlation;
      const auto last_blur = blur_missed_.find(balls[i].id);
      const double p_blur =
          last_blur == blur_missed_.end() ? mb : last_blur->second ? mb + rb * (1.0 - mb) : mb * (1.0 - rb);
      const bool blur_missed = rng_.bernoulli(p_blur);
      blur_in_view.emplace(balls[i].id, blur_missed);
      missed = missed || blur_missed;
    }
    if (pixels_width > 0.0) {
      // A moving ball's colour is smeared over its track: of the pixels its depth covers, those
      // its colour keeps are fewer, as 2R / (2R + speed * reach_blur_time) [fitted].
      const double kept = 2.0 * R / (2.0 * R + balls[i].v.norm() * model_.reach_blur_time);
      const double p_seen = 1.0 / (1.0 + std::exp(-(depth_pixels * kept - model_.min_depth_pixels) / pixels_width));
      missed = !rng_.bernoulli(p_seen) || missed;
    }
    if (missed) continue;
    const Vec3 ray = c_C.normalized();
    const Vec3 across1 = ray.cross(Vec3::UnitY()).normalized();
    const Vec3 across2 = ray.cross(across1);
    // Per-pixel depth RMS (Intel's, with the range-dependent subpixel where configured) over
    // the pixels the ball's fit averages: N, or fewer where the noise is correlated.
    const double pixel_rms = depthRms(camera_, c_C.z(), model_.depth_subpixel_slope, model_.depth_subpixel_knee);
    const double l = model_.depth_noise_correlation_px;
    const double n_eff = l > 0.0 ? 1.0 + depth_pixels / (4.0 * kPi * l * l) : depth_pixels;
    const double sigma_range = model_.depth_noise_scale * pixel_rms / std::sqrt(n_eff);
    const double sigma_lateral = model_.lateral_noise_px * c_C.z() / camera_.color.fx;
    // The draws in the order GCC evaluated them when they were one expression (last axis
    // first), so that the ideal preset's figures are unchanged.
    double e2 = rng_.normal(0.0, sigma_lateral);
    double e1 = rng_.normal(0.0, sigma_lateral);
    const double n_range = rng_.normal();
    const double e_range = sigma_range * n_range;
    if (model_.lateral_depth_fraction > 0.0) {
      const double s = model_.lateral_depth_fraction * depthRms(camera_, c_C.z()) * std::abs(n_range);
      e1 += s * rng_.normal();
      e2 += s * rng_.normal();
    }
    // The detector's fit fails where the depth noise moved it far: a miss, not a bad centre.
    if (model_.range_reject > 0.0 && std::abs(e_range) > model_.range_reject) continue;
    // The fit's own lean towards the camera, on the centres it keeps.
    const Vec3 noisy_C = c_C + ray * (e_range - model_.range_bias * sigma_range) + across1 * e1 + across2 * e2;
    Detection d{balls[i].color, X_WC_ * noisy_C, visible};
    // The covariance the real detector would attach: its belief (vision.detector), not the
    // noise drawn here (the simulated truth, sim.camera_model), and at the centre it found,
    // not the true one. By default the two models agree.
    const Mat3 R_WC = X_WC_.linear();
    d.cov_W = R_WC *
              detectionCovariance_C(camera_, noisy_C, depth_pixels, vision_.detector) *
              R_WC.transpose();
    frame.balls.push_back(d);
  }
  missed_ = std::move(in_view);  // a ball out of view forgets its last frame
  blur_missed_ = std::move(blur_in_view);
  return frame;
}

} // namespace gk
