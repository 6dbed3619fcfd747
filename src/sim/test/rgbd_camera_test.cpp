#include "gk/sim/depth_stats.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gk {
namespace {

using test::quietSim;
using test::renderOnce;
using test::ballAt;
using test::sceneOf;

// Analytic depth (metres along the optical axis) where the ray of depth pixel (u, v) meets
// the ground, or NaN above the horizon; `hit` is the world point.
double groundDepth(const CameraConfig& cam, int u, int v, Vec3* hit = nullptr) {
  const Iso3 X = cam.X_WC();
  const Vec3 d_C((u - cam.depth.cx) / cam.depth.fx, (v - cam.depth.cy) / cam.depth.fy, 1.0);
  const Vec3 d_W = X.linear() * d_C;
  if (d_W.z() >= 0.0) return std::nan("");
  const double z = -X.translation().z() / d_W.z();
  if (hit != nullptr) *hit = X.translation() + z * d_W;
  return z;
}

// OpenCV's 8-bit BGR to HSV (H 0..180, S and V 0..255), written out from its documentation.
void toHsv(const std::uint8_t* bgr, int& h, int& s, int& v) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double mx = std::max({b, g, r});
  const double mn = std::min({b, g, r});
  v = static_cast<int>(mx);
  s = mx > 0.0 ? static_cast<int>(std::lround(255.0 * (mx - mn) / mx)) : 0;
  double hd = 0.0;
  if (mx > mn) {
    if (mx == r) hd = 60.0 * (g - b) / (mx - mn);
    else if (mx == g) hd = 120.0 + 60.0 * (b - r) / (mx - mn);
    else hd = 240.0 + 60.0 * (r - g) / (mx - mn);
    if (hd < 0.0) hd += 360.0;
  }
  h = static_cast<int>(std::lround(hd / 2.0)) % 180;
}

struct Blob {
  int pixels = 0;
  double u = 0.0, v = 0.0;  // centroid, pixels
};

// Pixels where two depth images differ.
Blob depthDiff(const DepthImage& a, const DepthImage& b) {
  Blob blob;
  for (int v = 0; v < a.height; ++v)
    for (int u = 0; u < a.width; ++u)
      if (a.at(u, v) != b.at(u, v)) {
        ++blob.pixels;
        blob.u += u;
        blob.v += v;
      }
  if (blob.pixels > 0) {
    blob.u /= blob.pixels;
    blob.v /= blob.pixels;
  }
  return blob;
}

std::vector<std::uint8_t> colorMask(const ColorImage& a, const ColorImage& b) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(a.width * a.height), 0);
  for (int v = 0; v < a.height; ++v)
    for (int u = 0; u < a.width; ++u)
      if (!std::equal(a.at(u, v), a.at(u, v) + 3, b.at(u, v))) m[static_cast<std::size_t>(v * a.width + u)] = 1;
  return m;
}

Blob blobOf(const std::vector<std::uint8_t>& mask, int width) {
  Blob blob;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      ++blob.pixels;
      blob.u += static_cast<double>(static_cast<int>(i) % width);
      blob.v += static_cast<double>(static_cast<int>(i) / width);
    }
  if (blob.pixels > 0) {
    blob.u /= blob.pixels;
    blob.v /= blob.pixels;
  }
  return blob;
}

// Checks that a ball at (x, y) appears, in both images, centred where the pinhole model
// projects its centre and with the apparent radius f R / Z.
void expectBallWherePinholePutsIt(const CameraConfig& cam, double x, double y) {
  const SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const std::vector<BallState> one{ballAt(BallColor::Green, x, y)};
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  const RgbdFrame with = renderOnce(cam, sim, sceneOf(one));
  const double R = sim.ball.radius;
  const Vec3 c_W(x, y, R);

  const Vec3 c_D = cam.X_WC().inverse() * c_W;
  const Vec2 uv_D = cam.depth.project(c_D);
  const Blob d = depthDiff(with.depth, empty.depth);
  EXPECT_NEAR(d.u, uv_D.x(), 0.5);
  EXPECT_NEAR(d.v, uv_D.y(), 0.5);
  EXPECT_NEAR(std::sqrt(d.pixels / kPi), cam.depth.fx * R / c_D.z(), 0.06 * cam.depth.fx * R / c_D.z());

  const Vec3 c_C = cam.X_W_color().inverse() * c_W;
  const Vec2 uv_C = cam.color.project(c_C);
  const Blob c = blobOf(colorMask(with.color, empty.color), with.color.width);
  EXPECT_NEAR(c.u, uv_C.x(), 0.5);
  EXPECT_NEAR(c.v, uv_C.y(), 0.5);
  EXPECT_NEAR(std::sqrt(c.pixels / kPi), cam.color.fx * R / c_C.z(), 0.06 * cam.color.fx * R / c_C.z());
}

// A camera looking level at a tall felt wall `distance` metres in front of its optical
// centre, so that every central pixel sees a fronto-parallel surface at that depth.
void wallScene(double distance, CameraConfig& cam, SimConfig& sim) {
  cam.pitch_deg = 0.0;
  sim.render.walls = true;
  sim.render.wall_height = 2.0;
  sim.render.felt_x_max = cam.position[0] + distance;
}

// Standard deviation (mm) and mean (mm) of the non-zero depth of the central 200 x 100
// pixels (at 2 m they span 0.1 to 0.6 m of height: all wall).
void centralStats(const DepthImage& d, double& mean, double& sd, int& count) {
  double s = 0.0, s2 = 0.0;
  count = 0;
  for (int v = d.height / 2 - 50; v < d.height / 2 + 50; ++v)
    for (int u = d.width / 2 - 100; u < d.width / 2 + 100; ++u) {
      const double z = d.at(u, v);
      if (z == 0.0) continue;
      s += z;
      s2 += z * z;
      ++count;
    }
  mean = s / count;
  sd = std::sqrt(s2 / count - mean * mean);
}

// Per-pixel noise on a wall `distance` metres ahead: σ and mean of the central pixels over
// four frames, against `expected_mm` and `mean_mm`, within 3 % and 0.5 mm.
void expectNoise(const SimConfig& base, double distance, double expected_mm, double mean_mm) {
  CameraConfig cam;
  SimConfig sim = base;
  wallScene(distance, cam, sim);
  sim.render.hole_probability = 0.0;
  sim.render.hole_cluster_rate = 0.0;
  // Independent pixels: this checks the per-pixel σ (DepthNoiseIsSpatiallyCorrelated the rest),
  // and the mean of correlated noise over the patch would wander by more than 0.5 mm.
  sim.render.depth_noise_correlation_px = 0.0;
  const std::vector<BallState> none;
  D435Renderer r(cam, sim);
  Rng rng(3);
  RgbdFrame f;
  double sum_var = 0.0, sum_mean = 0.0;
  const int frames = 4;
  for (int i = 0; i < frames; ++i) {
    r.render(sceneOf(none), 0.0, i, rng, f);
    double mean = 0.0, sd = 0.0;
    int count = 0;
    centralStats(f.depth, mean, sd, count);
    ASSERT_GT(count, 19500);
    sum_var += sd * sd;
    sum_mean += mean;
  }
  EXPECT_NEAR(std::sqrt(sum_var / frames), expected_mm, 0.03 * expected_mm);
  EXPECT_NEAR(sum_mean / frames, mean_mm, 0.5);
}

// Pixels^2: the variance of the frame's disparity noise at depth z with `inc` pixels of
// incidence term: camera.subpixel + inc on one field, the range-grown part on its own
// (in quadrature) or, without depth_range_correlation_px, on the same (in amplitude).
double frameDisparityVariance(const CameraConfig& cam, const RenderConfig& r, double z, double inc) {
  const double fine = cam.subpixel + inc;
  const double grown = r.depth_subpixel_slope * std::max(0.0, z - r.depth_subpixel_knee);
  return r.depth_range_correlation_px > 0.0 ? fine * fine + grown * grown : (fine + grown) * (fine + grown);
}

// Pixels: the fixed pattern's RMS at depth z (its ramp from depth_static_fade_start to _end).
double staticSubpixel(const RenderConfig& r, double z) {
  if (r.depth_static_fade_end <= r.depth_static_fade_start) return r.depth_static_subpixel;
  const double t = std::clamp((z - r.depth_static_fade_start) / (r.depth_static_fade_end - r.depth_static_fade_start), 0.0, 1.0);
  return r.depth_static_subpixel + t * (r.depth_static_far_subpixel - r.depth_static_subpixel);
}

// The realistic preset's model: the frame's disparity noise (frameDisparityVariance; the
// wall is fronto-parallel: the incidence term adds below 0.1 %), the fixed pattern's at this
// range, disparity steps (variance step^2 / 12) and rounding to 1 mm (1/12 mm^2);
// fB / (d + e) is biased by z σ_d^2 / d^2.
void expectNoiseMatchesModel(double distance) {
  SimConfig sim = test::realisticSim();
  // One independent field (expectNoise's): a correlated one's mean over the patch wanders.
  sim.render.depth_noise_correlation_px = 0.0;
  sim.render.depth_range_correlation_px = 0.0;
  const CameraConfig cam;
  const RenderConfig& r = sim.render;
  const double fB = cam.depth.fx * cam.baseline;
  const double sf = staticSubpixel(r, distance);
  const double var_d = frameDisparityVariance(cam, r, distance, 0.0) + sf * sf +
                       r.disparity_step * r.disparity_step / 12.0;  // px^2
  const double mm_per_px = 1000.0 * distance * distance / fB;
  const double d = fB / distance;
  expectNoise(sim, distance, std::sqrt(mm_per_px * mm_per_px * var_d + 1.0 / 12.0),
              1000.0 * distance * (1.0 + var_d / (d * d)));
}

// A ball on the felt appears in both images where the pinhole model projects it, with radius f R / Z.
TEST(D435Renderer, BallAppearsWherePinholePutsIt) {
  const CameraConfig cam;
  expectBallWherePinholePutsIt(cam, 1.0, 0.1);
  expectBallWherePinholePutsIt(cam, 2.2, -0.3);
}

// The flat felt's depth at a pixel is the analytic ray-plane depth, rounded to 1 mm.
TEST(D435Renderer, FeltDepthIsRayPlaneDepth) {
  const CameraConfig cam;
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, quietSim(), sceneOf(none));
  ASSERT_EQ(f.depth.width, 640);
  ASSERT_EQ(f.depth.height, 480);
  EXPECT_DOUBLE_EQ(f.depth_scale, 0.001);
  int checked = 0;
  for (int v = 0; v < 480; v += 7)
    for (int u = 0; u < 640; u += 7) {
      Vec3 hit;
      const double z = groundDepth(cam, u, v, &hit);
      if (std::isnan(z) || hit.x() < 0.0 || hit.x() > 3.0 || std::abs(hit.y()) > 1.0 || z > cam.max_range) continue;
      ASSERT_NEAR(f.depth.at(u, v), 1000.0 * z, 0.5 + 1e-3) << "pixel " << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 1500);
}

// Depth is rounded to the nearest millimetre, not truncated: the rounding error is within
// half a unit, unbiased, and rounds up as often as down.
TEST(D435Renderer, DepthIsQuantisedToMillimetres) {
  CameraConfig cam;
  cam.roll_deg = 10.0;  // so that depth varies along a row too: every pixel a different depth
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, quietSim(), sceneOf(none));
  double sum_err = 0.0;
  int n = 0, up = 0;
  for (int v = 300; v < 480; ++v)
    for (int u = 100; u < 540; ++u) {
      const double z = groundDepth(cam, u, v);
      if (std::isnan(z) || f.depth.at(u, v) == 0) continue;
      const double err = f.depth.at(u, v) - 1000.0 * z;
      ASSERT_LE(std::abs(err), 0.5 + 1e-3);
      sum_err += err;
      up += err > 0.0 ? 1 : 0;
      ++n;
    }
  ASSERT_GT(n, 10000);
  EXPECT_NEAR(sum_err / n, 0.0, 0.02);
  EXPECT_NEAR(static_cast<double>(up) / n, 0.5, 0.05);
}

// Depth noise on a fronto-parallel wall at 1 m matches the fitted model (6.6 mm at 640x480).
TEST(D435Renderer, DepthNoiseMatchesModelAt1m) { expectNoiseMatchesModel(1.0); }

// Depth noise at 2 m matches the fitted model (33 mm): Z squared times a subpixel growing with Z.
TEST(D435Renderer, DepthNoiseMatchesModelAt2m) { expectNoiseMatchesModel(2.0); }

// With the pre-issue-15 settings the noise is Intel's RMS model on z (16 mm at 2 m), unbiased.
TEST(D435Renderer, LegacyDepthNoiseIsIntelModel) {
  const SimConfig sim = test::legacyDepthSim();
  const CameraConfig cam;
  const double rms_mm = 1000.0 * depthRms(cam, 2.0);
  expectNoise(sim, 2.0, std::sqrt(rms_mm * rms_mm + 1.0 / 12.0), 2000.0);
}

// An empty scene's noiseless depth (rendered with `quiet`) and two consecutive frames of it
// from one renderer with `sim` and Rng(seed).
struct EmptyFrames {
  RgbdFrame truth, f, g;
};
EmptyFrames emptyFrames(const CameraConfig& cam, const SimConfig& sim, const SimConfig& quiet, std::uint64_t seed) {
  const std::vector<BallState> none;
  EmptyFrames out;
  out.truth = renderOnce(cam, quiet, sceneOf(none));
  D435Renderer r(cam, sim);
  Rng rng(seed);
  r.render(sceneOf(none), 0.0, 0, rng, out.f);
  r.render(sceneOf(none), 1.0 / cam.rate, 1, rng, out.g);
  return out;
}

// RMS in pixels of the disparity error fB (1 / z - 1 / z_true) over the central 200 x 100
// pixels of `f` (z_true from `truth`, a noiseless render), and of its difference from `g`'s
// / sqrt 2; `expected` gets the RMS that `subpixel(u, v)` predicts there.
template <typename Subpixel>
void disparityErrors(const CameraConfig& cam, const RgbdFrame& truth, const RgbdFrame& f, const RgbdFrame& g,
                     Subpixel subpixel, double& rms, double& rms_temporal, double& expected, double& correlation) {
  const double fB = cam.depth.fx * cam.baseline;
  double s2 = 0.0, d2 = 0.0, e2 = 0.0, fg = 0.0, gg = 0.0;
  int n = 0;
  for (int v = 190; v < 290; ++v)
    for (int u = 220; u < 420; ++u) {
      const double zt = 1e-3 * truth.depth.at(u, v), z1 = 1e-3 * f.depth.at(u, v), z2 = 1e-3 * g.depth.at(u, v);
      if (zt <= 0.0 || z1 <= 0.0 || z2 <= 0.0) continue;
      const double a = fB * (1.0 / z1 - 1.0 / zt), b = fB * (1.0 / z2 - 1.0 / zt);
      s2 += a * a;
      gg += b * b;
      fg += a * b;
      d2 += 0.5 * (a - b) * (a - b);
      const double sp = subpixel(u, v);
      e2 += sp * sp;
      ++n;
    }
  ASSERT_GT(n, 15000);
  rms = std::sqrt(s2 / n);
  rms_temporal = std::sqrt(d2 / n);
  expected = std::sqrt(e2 / n);
  correlation = fg / std::sqrt(s2 * gg);
}

// The fixed pattern is the same in every frame and adds to the frame's own noise: on a wall
// at 0.8 m, with the same draws, the difference of two frames is the same with and without
// it, one frame's error grows by the pattern's variance, and the two frames' errors
// correlate as its share of that variance (not at all without it).
TEST(D435Renderer, FixedPatternIsTheSameEveryFrame) {
  double rms[2], rms_t[2], corr[2];
  const double fixed = 0.1;
  for (int k = 0; k < 2; ++k) {
    CameraConfig cam;
    SimConfig sim = test::realisticSim();
    wallScene(0.8, cam, sim);
    sim.render.hole_probability = 0.0;
    sim.render.hole_cluster_rate = 0.0;
    sim.render.depth_noise_correlation_px = 0.0;  // independent frame noise: many samples
    sim.render.depth_static_subpixel = k == 0 ? fixed : 0.0;
    SimConfig quiet = quietSim();
    wallScene(0.8, cam, quiet);
    const EmptyFrames w = emptyFrames(cam, sim, quiet, 5);
    double expected = 0.0;
    disparityErrors(cam, w.truth, w.f, w.g, [](int, int) { return 0.0; }, rms[k], rms_t[k], expected, corr[k]);
  }
  EXPECT_NEAR(rms_t[0], rms_t[1], 0.02 * rms_t[1]);
  EXPECT_NEAR(rms[0] * rms[0] - rms[1] * rms[1], fixed * fixed, 0.05 * fixed * fixed);
  EXPECT_NEAR(corr[0], fixed * fixed / (rms[0] * rms[0]), 0.03);
  EXPECT_NEAR(corr[1], 0.0, 0.03);
}

// The fixed pattern fades with range as configured: with no frame noise, two frames of a
// wall differ by nothing, and the disparity error is the pattern alone, of RMS
// depth_static_subpixel up to fade_start, depth_static_far_subpixel beyond fade_end, and in
// between on the line (1.6 m: halfway); also when it only appears beyond the ramp (0 near).
TEST(D435Renderer, FixedPatternFadesWithRange) {
  for (const double near_px : {0.1, 0.0})
  for (const double z : {1.2, 1.6, 2.2}) {
    CameraConfig cam;
    SimConfig sim = test::realisticSim();
    wallScene(z, cam, sim);
    RenderConfig& r = sim.render;
    r.hole_probability = 0.0;
    r.hole_cluster_rate = 0.0;
    r.disparity_step = 0.0;
    r.depth_noise_scale = 0.0;  // no frame noise: what is left is the fixed pattern
    r.depth_static_subpixel = near_px;
    r.depth_static_fade_start = 1.4;
    r.depth_static_fade_end = 1.8;
    r.depth_static_far_subpixel = 0.04;
    SimConfig quiet = quietSim();
    wallScene(z, cam, quiet);
    const EmptyFrames w = emptyFrames(cam, sim, quiet, 7);
    double rms = 0.0, rms_t = 0.0, expected = 0.0, corr = 0.0;
    disparityErrors(cam, w.truth, w.f, w.g, [](int, int) { return 0.0; }, rms, rms_t, expected, corr);
    const double want = z < 1.4 ? near_px : (z > 1.8 ? 0.04 : 0.5 * (near_px + 0.04));
    // The 1 mm rounding adds fB / z^2 * 1 mm / sqrt(12) in quadrature (0.0023 px at 1.6 m)
    // where the pattern moves the depth; without it the frame is the noiseless truth.
    const double rounding = 1e-3 * cam.depth.fx * cam.baseline / (z * z) / std::sqrt(12.0);
    EXPECT_NEAR(rms, want > 0.0 ? std::hypot(want, rounding) : 0.0, std::max(0.08 * want, 0.002))
        << near_px << " px, " << z << " m";
    EXPECT_LT(rms_t, 2.0 * rounding) << z << " m: the pattern is the same in both frames";
  }
}

// The range-grown part of the noise has its own field: on a wall at 2 m with independent
// frame noise (camera.subpixel) and the slope's part blurred by depth_range_correlation_px,
// the two frames' difference correlates at lag 1 and 8 as that part's share of the variance
// times its Gaussian's exp(-L^2 / (4 σ_b^2)); with the key at 0 the slope rides on the
// independent field, and nothing correlates.
TEST(D435Renderer, RangeGrownNoiseHasItsOwnField) {
  for (const double sb : {4.5, 0.0}) {
    CameraConfig cam;
    SimConfig sim = test::realisticSim();
    wallScene(2.0, cam, sim);
    RenderConfig& r = sim.render;
    r.hole_probability = 0.0;
    r.hole_cluster_rate = 0.0;
    r.disparity_step = 0.0;
    r.depth_noise_correlation_px = 0.0;
    r.depth_static_subpixel = 0.0;
    r.depth_range_correlation_px = sb;
    D435Renderer renderer(cam, sim);
    Rng rng(13);
    const std::vector<BallState> none;
    DepthStatsOptions o;
    o.bin_edges = {1.9, 2.1};
    // Four pairs of frames: a 4.5-px field has only ~100 independent samples a frame, and the
    // two fields' shares of one pair's variance wander by ~0.05.
    constexpr int kPairs = 4;
    double lag1 = 0.0, lag8 = 0.0;
    for (int k = 0; k < kPairs; ++k) {
      RgbdFrame a, b;
      renderer.render(sceneOf(none), 0.0, 2 * k, rng, a);
      renderer.render(sceneOf(none), 0.0, 2 * k + 1, rng, b);
      const DepthBinStats s = computeDepthStats({&a.depth, &b.depth}, cam.depth, a.depth_scale, o).bins[0];
      ASSERT_GT(s.blocks, 100) << sb;
      lag1 += s.lag1_temporal / kPairs;
      lag8 += s.lag8_temporal / kPairs;
    }
    const double s0 = r.depth_noise_scale * cam.subpixel;
    const double grown = r.depth_noise_scale * r.depth_subpixel_slope * (2.0 - r.depth_subpixel_knee);
    const double share = sb > 0.0 ? grown * grown / (s0 * s0 + grown * grown) : 0.0;
    const auto rho = [&](double lag) { return sb > 0.0 ? std::exp(-lag * lag / (4.0 * sb * sb)) : 0.0; };
    EXPECT_NEAR(lag1, share * rho(1.0), 0.04) << sb;
    EXPECT_NEAR(lag8, share * rho(8.0), 0.04) << sb;
  }
}

// An oblique surface is noisier: a wall yawed by 60 degrees adds depth_subpixel_incidence
// times sec(θ) - 1 at each pixel, θ between its normal and the pixel's ray (the normal found
// from the true depth), and not beyond depth_incidence_max_deg.
TEST(D435Renderer, ObliqueSurfacesAreNoisier) {
  for (const double yaw : {60.0, 0.0}) {
    for (const double max_deg : {75.0, 50.0}) {
      CameraConfig cam;
      SimConfig sim = test::realisticSim();
      wallScene(0.8, cam, sim);
      cam.yaw_deg = yaw;
      // The wall is 0.8 m ahead along x; yawed, the optical axis meets it at 0.8 / cos(yaw).
      sim.render.felt_y_min = -20.0;
      sim.render.felt_y_max = 20.0;
      sim.render.hole_probability = 0.0;
      sim.render.hole_cluster_rate = 0.0;
      sim.render.depth_noise_correlation_px = 0.0;  // independent pixels: many samples
      sim.render.depth_range_correlation_px = 0.0;
      sim.render.depth_static_subpixel = 0.0;
      sim.render.depth_subpixel_incidence = 0.05;  // larger than the preset's, so that it shows
      sim.render.depth_incidence_max_deg = max_deg;
      SimConfig quiet = quietSim();
      quiet.render.walls = sim.render.walls;
      quiet.render.wall_height = sim.render.wall_height;
      quiet.render.felt_x_max = sim.render.felt_x_max;
      quiet.render.felt_y_min = sim.render.felt_y_min;
      quiet.render.felt_y_max = sim.render.felt_y_max;
      const EmptyFrames w = emptyFrames(cam, sim, quiet, 6);
      const RgbdFrame& truth = w.truth;
      const double fB = cam.depth.fx * cam.baseline;
      const RenderConfig& rc = sim.render;
      const double cap = 1.0 / std::cos(max_deg * kPi / 180.0) - 1.0;
      // The wall's normal is world x; a pixel's ray in the world frame is the camera's
      // rotation of (x, y, 1). The true depth gives the range term and the 1 mm rounding.
      const Mat3 R_WC = cam.X_WC().rotation();
      const auto subpixel = [&](int u, int v) {
        const Vec3 ray_W = R_WC * Vec3((u - cam.depth.cx) / cam.depth.fx, (v - cam.depth.cy) / cam.depth.fy, 1.0);
        const double sec = ray_W.norm() / std::abs(ray_W.x());
        const double z = 1e-3 * truth.depth.at(u, v);
        const double var = frameDisparityVariance(cam, rc, z, rc.depth_subpixel_incidence * std::min(sec - 1.0, cap));
        return std::sqrt(var + rc.disparity_step * rc.disparity_step / 12.0 +
                         std::pow(1e-3 * fB / (z * z), 2) / 12.0);
      };
      double rms = 0.0, rms_t = 0.0, expected = 0.0, corr = 0.0;
      disparityErrors(cam, truth, w.f, w.g, subpixel, rms, rms_t, expected, corr);
      EXPECT_NEAR(rms_t, expected, 0.04 * expected) << "yaw " << yaw << ", cap " << max_deg;
    }
  }
}

// The noise is correlated between neighbours as a Gaussian blur of σ_b pixels makes it
// (lag-1 exp(-1 / (4 σ_b^2)) = 0.976 for 3.2 px), and independent with correlation 0.
TEST(D435Renderer, DepthNoiseIsSpatiallyCorrelated) {
  for (const double sb : {3.2, 0.0}) {
    CameraConfig cam;
    SimConfig sim = test::realisticSim();
    wallScene(1.5, cam, sim);
    sim.render.depth_noise_correlation_px = sb;
    sim.render.depth_range_correlation_px = 0.0;  // all on the one field (RangeGrownNoiseHasItsOwnField the other)
    D435Renderer r(cam, sim);
    Rng rng(11);
    RgbdFrame a, b;
    const std::vector<BallState> none;
    r.render(sceneOf(none), 0.0, 0, rng, a);
    r.render(sceneOf(none), 0.0, 1, rng, b);
    DepthStatsOptions o;
    o.bin_edges = {1.4, 1.6};
    const DepthBinStats s = computeDepthStats({&a.depth, &b.depth}, cam.depth, a.depth_scale, o).bins[0];
    ASSERT_GT(s.blocks, 100) << sb;
    EXPECT_NEAR(s.lag1_temporal, sb > 0.0 ? std::exp(-1.0 / (4.0 * sb * sb)) : 0.0, 0.015) << sb;
    // The ball-sized patch's mean keeps most of the σ when correlated, 1/sqrt(N) of it when not.
    const double ratio = s.sigma_patch / s.sigma_temporal;
    if (sb > 0.0) EXPECT_GT(ratio, 0.6);
    else EXPECT_NEAR(ratio, 1.0 / std::sqrt(static_cast<double>(s.patch_pixels)), 0.03);
  }
}

// Disparity comes in 1/32 px steps: every depth is fB / (k / 32) for an integer k, rounded to 1 mm.
TEST(D435Renderer, DisparityIsQuantisedIn32ndsOfAPixel) {
  CameraConfig cam;
  cam.roll_deg = 10.0;  // every pixel a different depth
  SimConfig sim = quietSim();
  sim.render.disparity_step = 1.0 / 32.0;
  sim.render.depth_noise_in_disparity = true;  // the steps are of disparity (the realistic preset sets both)
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, sim, sceneOf(none));
  const double fB = cam.depth.fx * cam.baseline;
  int n = 0, moved = 0;
  for (int v = 240; v < 480; v += 3)
    for (int u = 0; u < 640; u += 3) {
      const double z_mm = f.depth.at(u, v);
      if (z_mm == 0.0) continue;
      const double k = std::round(32.0 * fB / (z_mm / 1000.0));
      ASSERT_NEAR(z_mm, 1000.0 * fB * 32.0 / k, 0.5 + 1e-3) << u << "," << v;
      const double z_true = groundDepth(cam, u, v);
      moved += std::abs(z_mm - 1000.0 * z_true) > 1.0 ? 1 : 0;
      ++n;
    }
  ASSERT_GT(n, 5000);
  EXPECT_GT(moved, 100);  // far away a step is several millimetres
}

// Hole clusters come at the configured rate and mean size.
TEST(D435Renderer, HoleClustersAtConfiguredRateAndSize) {
  CameraConfig cam;
  SimConfig sim = quietSim();
  wallScene(1.5, cam, sim);
  sim.render.hole_cluster_rate = 100.0;  // per million pixels: ~31 a frame
  D435Renderer r(cam, sim);
  Rng rng(12);
  const std::vector<BallState> none;
  double fraction = 0.0, mean_size = 0.0, clustered = 0.0;
  const int frames = 6;
  for (int i = 0; i < frames; ++i) {
    RgbdFrame f;
    r.render(sceneOf(none), 0.0, i, rng, f);
    DepthStatsOptions o;  // count holes everywhere on the wall, not only on blocks that are mostly valid
    o.min_valid = 0.2;
    o.hole_margin_blocks = 0;
    const DepthStats s = computeDepthStats({&f.depth}, cam.depth, f.depth_scale, o);
    fraction += s.hole_fraction / frames;
    mean_size += s.hole_cluster_mean_pixels / frames;
    clustered += s.hole_cluster_fraction / frames;
  }
  const RenderConfig& rc = sim.render;
  EXPECT_NEAR(mean_size, rc.hole_cluster_mean_pixels, 0.15 * rc.hole_cluster_mean_pixels);
  EXPECT_NEAR(fraction, rc.hole_cluster_rate * 1e-6 * rc.hole_cluster_mean_pixels,
              0.2 * rc.hole_cluster_rate * 1e-6 * rc.hole_cluster_mean_pixels);
  EXPECT_GT(clustered, 0.95);  // overlapping discs aside, every hole is in a cluster of >= 20
}

// Flying pixels: with edge_near_side the band lies on both sides of a ball's silhouette,
// and only there do depths change; each takes a depth between the ball's and the felt's.
TEST(D435Renderer, FlyingPixelsOnBothSidesOfAnEdge) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> one{ballAt(BallColor::Blue, 1.0, 0.0)};
  const std::vector<BallState> none;
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  const RgbdFrame clean = renderOnce(cam, sim, sceneOf(one));
  sim.render.edge_width = 2;
  sim.render.edge_near_side = true;
  sim.render.edge_invalid_probability = 0.0;
  sim.render.edge_flying_probability = 1.0;
  const RgbdFrame fly = renderOnce(cam, sim, sceneOf(one));
  const auto isBall = [&](int u, int v) { return clean.depth.at(u, v) != empty.depth.at(u, v); };
  const auto nearEdge = [&](int u, int v) {
    for (int k = -2; k <= 2; ++k)
      if (isBall(u + k, v) != isBall(u, v) || isBall(u, v + k) != isBall(u, v)) return true;
    return false;
  };
  int on_ball = 0, off_ball = 0;
  for (int v = 3; v + 3 < 480; ++v)
    for (int u = 3; u + 3 < 640; ++u) {
      if (fly.depth.at(u, v) == clean.depth.at(u, v)) continue;
      EXPECT_TRUE(nearEdge(u, v)) << u << "," << v;
      (isBall(u, v) ? on_ball : off_ball) += 1;
      EXPECT_GT(fly.depth.at(u, v), 1000);  // between the ball (~1.1 m away) and the felt behind it (< 1.7 m)
      EXPECT_LT(fly.depth.at(u, v), 1700);
    }
  EXPECT_GT(on_ball, 10);
  EXPECT_GT(off_ball, 10);
}

// Random holes appear at the configured rate among pixels that would have depth.
TEST(D435Renderer, HolesAtConfiguredRate) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const RgbdFrame clean = renderOnce(cam, sim, sceneOf(none));
  sim.render.hole_probability = 0.02;
  const RgbdFrame holey = renderOnce(cam, sim, sceneOf(none));
  int valid = 0, holes = 0;
  for (std::size_t i = 0; i < clean.depth.z.size(); ++i) {
    if (clean.depth.z[i] == 0) continue;
    ++valid;
    if (holey.depth.z[i] == 0) ++holes;
  }
  ASSERT_GT(valid, 100000);
  EXPECT_NEAR(static_cast<double>(holes) / valid, 0.02, 0.002);
}

// The lab floor outside the felt has no depth and the floor's colour; the felt has depth and its dark colour.
TEST(D435Renderer, FloorOutsideFeltHasNoDepth) {
  const CameraConfig cam;
  const SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, sim, sceneOf(none));
  const auto pixelOf = [](const Intrinsics& K, const Iso3& X_IW, const Vec3& p_W) {
    const Vec2 uv = K.project(X_IW * p_W);
    return std::pair<int, int>(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  };
  const Iso3 X_DW = cam.X_WC().inverse();
  const Iso3 X_CW = cam.X_W_color().inverse();
  const auto [fu, fv] = pixelOf(cam.depth, X_DW, Vec3(2.5, 1.2, 0.0));
  EXPECT_EQ(f.depth.at(fu, fv), 0);
  const auto [tu, tv] = pixelOf(cam.depth, X_DW, Vec3(2.5, 0.8, 0.0));
  EXPECT_NEAR(f.depth.at(tu, tv), 1000.0 * groundDepth(cam, tu, tv), 0.5 + 1e-3);
  const auto [cu, cv] = pixelOf(cam.color, X_CW, Vec3(2.5, 1.2, 0.0));
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f.color.at(cu, cv)[k], sim.render.floor_bgr[k]);
  const auto [gu, gv] = pixelOf(cam.color, X_CW, Vec3(2.5, 0.8, 0.0));
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f.color.at(gu, gv)[k], sim.render.felt_bgr[k]);
  // The floor just in front of the felt, seen by the bottom rows of the wider depth image.
  Vec3 hit;
  ASSERT_FALSE(std::isnan(groundDepth(cam, 320, 479, &hit)));
  ASSERT_LT(hit.x(), 0.0);
  EXPECT_EQ(f.depth.at(320, 479), 0);
}

// Nothing nearer than min_range or farther than max_range has depth.
TEST(D435Renderer, DepthOutsideRangeIsZero) {
  CameraConfig cam;
  cam.min_range = 0.8;
  cam.max_range = 1.5;
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, quietSim(), sceneOf(none));
  int near = 0, far = 0, inside = 0;
  for (int v = 0; v < 480; v += 3)
    for (int u = 200; u < 440; u += 3) {
      const double z = groundDepth(cam, u, v);
      if (std::isnan(z) || std::abs(z - 0.8) < 0.01 || std::abs(z - 1.5) < 0.01) continue;
      if (z < 0.8 || z > 1.5) {
        EXPECT_EQ(f.depth.at(u, v), 0);
        (z < 0.8 ? near : far) += 1;
      } else if (z > 0.8) {
        EXPECT_GT(f.depth.at(u, v), 0);
        ++inside;
      }
    }
  EXPECT_GT(near, 100);
  EXPECT_GT(far, 100);
  EXPECT_GT(inside, 100);
}

// Edge pixels on the far side of a ball's silhouette are invalidated; the ball's own pixels keep their depth.
TEST(D435Renderer, EdgePixelsAroundBallInvalidated) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const std::vector<BallState> one{ballAt(BallColor::Blue, 1.0, 0.0)};
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  const RgbdFrame clean = renderOnce(cam, sim, sceneOf(one));
  // The far-side band alone, one pixel wide (edge_near_side and flying pixels have their own test).
  sim.render.edge_width = 1;
  sim.render.edge_near_side = false;
  sim.render.edge_invalid_probability = 1.0;
  const RgbdFrame edged = renderOnce(cam, sim, sceneOf(one));
  const DepthImage& e = edged.depth;
  const auto isBall = [&](int u, int v) { return clean.depth.at(u, v) != empty.depth.at(u, v); };
  int dropped = 0;
  for (int v = 1; v + 1 < e.height; ++v)
    for (int u = 1; u + 1 < e.width; ++u) {
      if (e.at(u, v) != 0 || clean.depth.at(u, v) == 0) continue;
      ++dropped;
      EXPECT_FALSE(isBall(u, v)) << u << "," << v;
      EXPECT_TRUE(isBall(u - 1, v) || isBall(u + 1, v) || isBall(u, v - 1) || isBall(u, v + 1)) << u << "," << v;
    }
  EXPECT_GT(dropped, 10);
}

// The right imager's shadow: depth 0 just left of a near ball, none on its right.
TEST(D435Renderer, StereoShadowLeftOfBall) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> one{ballAt(BallColor::Orange, 0.4, 0.0)};
  const RgbdFrame lit = renderOnce(cam, sim, sceneOf(one));
  sim.render.stereo_occlusion = true;
  const RgbdFrame shadowed = renderOnce(cam, sim, sceneOf(one));
  const double uc = cam.depth.project(cam.X_WC().inverse() * Vec3(0.4, 0.0, sim.ball.radius)).x();
  int left = 0, right = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 100; u < 640; ++u)  // beyond the band at the left edge
      if (shadowed.depth.at(u, v) == 0 && lit.depth.at(u, v) != 0) (u < uc ? left : right) += 1;
  EXPECT_GT(left, 10);
  EXPECT_EQ(right, 0);
  // The band at the left edge: about f B / Z pixels that the right imager does not see.
  EXPECT_EQ(shadowed.depth.at(5, 400), 0);
  EXPECT_NE(lit.depth.at(5, 400), 0);
}

// Sunlit patches on the felt make depth holes where the colour is brighter.
TEST(D435Renderer, SunPatchMakesHoles) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const RgbdFrame shade = renderOnce(cam, sim, sceneOf(none));
  sim.render.sun_patches = 3;
  sim.render.sun_radius = 0.3;
  const RgbdFrame sun = renderOnce(cam, sim, sceneOf(none));
  int holes = 0;
  for (std::size_t i = 0; i < shade.depth.z.size(); ++i)
    if (shade.depth.z[i] != 0 && sun.depth.z[i] == 0) ++holes;
  EXPECT_GT(holes, 500);
  int bright = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      if (sun.color.at(u, v)[1] >= 2 * sim.render.felt_bgr[1] && shade.color.at(u, v)[1] == sim.render.felt_bgr[1])
        ++bright;
  EXPECT_GT(bright, 500);
}

// Colour noise has the configured sigma (plus 1/12 DN^2 of rounding) and no bias.
TEST(D435Renderer, ColorNoiseSigmaAsConfigured) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const RgbdFrame clean = renderOnce(cam, sim, sceneOf(none));
  sim.render.color_noise = 3.0;
  const RgbdFrame noisy = renderOnce(cam, sim, sceneOf(none));
  double s = 0.0, s2 = 0.0;
  const double n = static_cast<double>(clean.color.bgr.size());
  for (std::size_t i = 0; i < clean.color.bgr.size(); ++i) {
    const double d = static_cast<double>(noisy.color.bgr[i]) - static_cast<double>(clean.color.bgr[i]);
    s += d;
    s2 += d * d;
  }
  EXPECT_NEAR(s / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(s2 / n), std::sqrt(9.0 + 1.0 / 12.0), 0.02 * 3.0);
}

// Every lit and shaded pixel of each ball, with colour noise, is inside the detector's
// default HSV range of its colour, and no pixel of anything else (felt, sunlit felt, walls,
// floor, arm, background) is inside any.
TEST(D435Renderer, BallPixelsWithinDetectorHsv) {
  const CameraConfig cam;
  const DetectorConfig det;
  const HsvRange ranges[3] = {det.green, det.blue, det.orange};
  const std::vector<GroundBox> arm{{{0.15, 0.3}, 0.5, {0.1, 0.02}, 0.09, 0.02},
                                   {{0.0, 0.0}, 0.0, {0.025, 0.018}, 0.09, 0.0}};
  for (BallColor color : {BallColor::Green, BallColor::Blue, BallColor::Orange}) {
    const std::vector<BallState> none;
    const std::vector<BallState> balls{ballAt(color, 0.5, 0.2), ballAt(color, 1.5, -0.3), ballAt(color, 2.6, 0.1)};
    SimConfig sim = quietSim();
    sim.render.walls = true;
    sim.render.sun_patches = 4;
    const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none, arm));
    const RgbdFrame clean = renderOnce(cam, sim, sceneOf(balls, arm));
    sim.render.color_noise = SimConfig{}.render.color_noise;
    const RgbdFrame noisy = renderOnce(cam, sim, sceneOf(balls, arm), 11);
    const std::vector<std::uint8_t> mask = colorMask(clean.color, empty.color);
    const HsvRange& own = ranges[static_cast<int>(color)];
    int ball_pixels = 0, v_min = 255, v_max = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        int h = 0, s = 0, val = 0;
        toHsv(noisy.color.at(u, v), h, s, val);
        if (mask[static_cast<std::size_t>(v * 640 + u)]) {
          ++ball_pixels;
          v_min = std::min(v_min, val);
          v_max = std::max(v_max, val);
          ASSERT_TRUE(own.contains(h, s, val))
              << "ball pixel " << u << "," << v << " HSV " << h << " " << s << " " << val;
        } else {
          for (const HsvRange& r : ranges)
            ASSERT_FALSE(r.contains(h, s, val))
                << "scene pixel " << u << "," << v << " HSV " << h << " " << s << " " << val;
        }
      }
    EXPECT_GT(ball_pixels, 300);
    EXPECT_GT(v_max - v_min, 50) << "shading should vary V over the ball";
  }
}

// An arm box between the camera and a ball hides it in colour and depth.
TEST(D435Renderer, ArmBoxOccludesBallBehindIt) {
  const CameraConfig cam;
  const SimConfig sim = quietSim();
  const std::vector<BallState> one{ballAt(BallColor::Green, 1.0, 0.0)};
  const std::vector<GroundBox> wall{{{0.6, 0.0}, 0.0, {0.02, 0.15}, 0.2, 0.0}};
  const RgbdFrame open = renderOnce(cam, sim, sceneOf(one));
  const RgbdFrame hidden = renderOnce(cam, sim, sceneOf(one, wall));
  const Vec3 c_W(1.0, 0.0, sim.ball.radius);
  const Vec2 uv_C = cam.color.project(cam.X_W_color().inverse() * c_W);
  const int cu = static_cast<int>(std::lround(uv_C.x())), cv = static_cast<int>(std::lround(uv_C.y()));
  int h = 0, s = 0, v = 0;
  toHsv(open.color.at(cu, cv), h, s, v);
  EXPECT_TRUE(DetectorConfig{}.green.contains(h, s, v));
  toHsv(hidden.color.at(cu, cv), h, s, v);
  EXPECT_FALSE(DetectorConfig{}.green.contains(h, s, v));
  EXPECT_LT(s, 40);  // grey plastic
  const Vec3 c_D = cam.X_WC().inverse() * c_W;
  const Vec2 uv_D = cam.depth.project(c_D);
  const int du = static_cast<int>(std::lround(uv_D.x())), dv = static_cast<int>(std::lround(uv_D.y()));
  EXPECT_NEAR(open.depth.at(du, dv), 1000.0 * (c_D.z() - sim.ball.radius), 5.0);
  // The box's front face is at x = 0.58, 0.91 m ahead of the camera, seen 18 degrees down.
  EXPECT_LT(hidden.depth.at(du, dv), 1000.0);
  EXPECT_GT(hidden.depth.at(du, dv), 0);
}

// The D435's preferred 848x480 depth mode renders at its own size and intrinsics.
TEST(D435Renderer, Depth848x480Works) {
  CameraConfig cam;
  cam.depth = Intrinsics{848, 480, 424.0, 424.0, 424.0, 240.0};  // f = 0.5 * 848 / tan(45 deg) ~ 424 (reference.md)
  cam.min_range = 0.168;
  const std::vector<BallState> none;
  const RgbdFrame f = renderOnce(cam, quietSim(), sceneOf(none));
  ASSERT_EQ(f.depth.width, 848);
  ASSERT_EQ(f.depth.height, 480);
  ASSERT_EQ(f.depth.z.size(), 848u * 480u);
  EXPECT_EQ(f.depth_intrinsics.width, 848);
  EXPECT_EQ(f.color.width, 640);
  int checked = 0;
  for (int v = 250; v < 480; v += 11)
    for (int u = 0; u < 848; u += 11) {
      Vec3 hit;
      const double z = groundDepth(cam, u, v, &hit);
      if (std::isnan(z) || hit.x() < 0.0 || hit.x() > 3.0 || std::abs(hit.y()) > 1.0) continue;
      ASSERT_NEAR(f.depth.at(u, v), 1000.0 * z, 0.5 + 1e-3);
      ++checked;
    }
  EXPECT_GT(checked, 300);
  expectBallWherePinholePutsIt(cam, 1.2, 0.4);
}

// The same inputs and seed give the same frame bytes; another seed gives other noise.
TEST(D435Renderer, DeterministicGivenRng) {
  const CameraConfig cam;
  SimConfig sim = test::realisticSim();
  sim.render.sun_patches = 2;
  sim.render.walls = true;
  const std::vector<BallState> balls{ballAt(BallColor::Green, 0.8, 0.1), ballAt(BallColor::Orange, 1.9, -0.2)};
  const std::vector<GroundBox> arm{{{0.1, 0.0}, 0.3, {0.08, 0.02}, 0.09, 0.02}};
  const RgbdFrame a = renderOnce(cam, sim, sceneOf(balls, arm), 42);
  const RgbdFrame b = renderOnce(cam, sim, sceneOf(balls, arm), 42);
  const RgbdFrame c = renderOnce(cam, sim, sceneOf(balls, arm), 43);
  EXPECT_EQ(a.color.bgr, b.color.bgr);
  EXPECT_EQ(a.depth.z, b.depth.z);
  EXPECT_NE(a.color.bgr, c.color.bgr);
  EXPECT_NE(a.depth.z, c.depth.z);
}

// Frames carry their metadata, and a second render reuses the frame's buffers.
TEST(D435Renderer, FillsMetadataAndReusesBuffers) {
  CameraConfig cam;
  cam.name = "side";
  D435Renderer r(cam, SimConfig{});
  const std::vector<BallState> none;
  Rng rng(1);
  RgbdFrame f;
  r.render(sceneOf(none), 1.25, 7, rng, f);
  EXPECT_EQ(f.camera, "side");
  EXPECT_EQ(f.frame_number, 7);
  EXPECT_DOUBLE_EQ(f.t_exposure, 1.25);
  EXPECT_EQ(f.color_intrinsics.fx, cam.color.fx);
  EXPECT_EQ(f.depth_intrinsics.fx, cam.depth.fx);
  EXPECT_TRUE(f.X_color_depth.isApprox(cam.X_color_depth()));
  const std::uint8_t* color = f.color.bgr.data();
  const std::uint16_t* depth = f.depth.z.data();
  r.render(sceneOf(none), 1.3, 8, rng, f);
  EXPECT_EQ(f.color.bgr.data(), color);
  EXPECT_EQ(f.depth.z.data(), depth);
}

} // namespace
} // namespace gk

namespace gk {
namespace {

// Colour pixels that differ from the empty scene's, per row: first and last column, -1 if none.
struct RowSpan {
  int u0 = -1, u1 = -1;
};
std::vector<RowSpan> colorSpans(const RgbdFrame& with, const RgbdFrame& empty) {
  std::vector<RowSpan> spans(static_cast<std::size_t>(with.color.height));
  for (int v = 0; v < with.color.height; ++v)
    for (int u = 0; u < with.color.width; ++u) {
      const std::uint8_t* a = with.color.at(u, v);
      const std::uint8_t* b = empty.color.at(u, v);
      if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 3) continue;
      RowSpan& s = spans[static_cast<std::size_t>(v)];
      if (s.u0 < 0) s.u0 = u;
      s.u1 = u;
    }
  return spans;
}

// Pixels per second a ball at p_W moving at v_W crosses in imager (K, X_WI).
double pixelSpeed(const Intrinsics& K, const Iso3& X_WI, const Vec3& p_W, const Vec3& v_W) {
  const Iso3 X_IW = X_WI.inverse();
  const double dt = 1e-3;
  return (K.project(X_IW * (p_W + dt * v_W)) - K.project(X_IW * p_W)).norm() / dt;
}

// A ball crossing the view at 4 m/s is smeared in colour over the exposure (its widest row
// longer by the distance it moves in color_exposure), while its depth silhouette (covered
// for half the depth exposure or more) keeps its size, centred where it is at mid-exposure.
TEST(D435Renderer, MovingBallIsSmearedOverTheExposure) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  sim.render.color_readout = 0.0;  // the blur alone
  std::vector<BallState> still{ballAt(BallColor::Green, 1.0, 0.0)};
  std::vector<BallState> moving = still;
  moving[0].v = Vec2(0.0, 4.0);
  const std::vector<BallState> none;
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  const RgbdFrame a = renderOnce(cam, sim, sceneOf(still));
  const RgbdFrame b = renderOnce(cam, sim, sceneOf(moving));
  const auto widest = [](const std::vector<RowSpan>& spans) {
    int w = 0;
    for (const RowSpan& s : spans) w = std::max(w, s.u0 < 0 ? 0 : s.u1 - s.u0 + 1);
    return w;
  };
  const Vec3 c_W(1.0, 0.0, sim.ball.radius);
  const double smear_px = pixelSpeed(cam.color, cam.X_W_color(), c_W, Vec3(0.0, 4.0, 0.0)) * sim.render.color_exposure;
  ASSERT_GT(smear_px, 20.0);
  // The first and last instants are half a sample in from the exposure's ends.
  const double sampled = smear_px * (1.0 - 1.0 / sim.render.motion_samples);
  EXPECT_NEAR(widest(colorSpans(b, empty)) - widest(colorSpans(a, empty)), sampled, 3.0);

  const Blob da = depthDiff(a.depth, empty.depth);
  const Blob db = depthDiff(b.depth, empty.depth);
  EXPECT_NEAR(db.pixels, da.pixels, 0.15 * da.pixels);
  EXPECT_NEAR(db.u, da.u, 0.5);
  EXPECT_NEAR(db.v, da.v, 0.5);
}

// The colour camera's rolling shutter: rows lower in the image are exposed later, so a ball
// crossing the view leans, its rows' centres moving by pixel speed * color_readout / (H - 1)
// per row.
TEST(D435Renderer, RollingShutterSkewsAMovingBall) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  sim.render.motion_samples = 1;  // the skew alone
  sim.render.color_readout = 0.015;
  std::vector<BallState> moving{ballAt(BallColor::Orange, 0.8, 0.0)};
  moving[0].v = Vec2(0.0, 4.0);  // towards +y_W: leftwards in the image
  const std::vector<BallState> none;
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  const RgbdFrame b = renderOnce(cam, sim, sceneOf(moving));
  const std::vector<RowSpan> spans = colorSpans(b, empty);
  // Least-squares slope of the rows' centres against the row.
  double n = 0, sv = 0, su = 0, svv = 0, svu = 0;
  for (int v = 0; v < b.color.height; ++v) {
    const RowSpan& s = spans[static_cast<std::size_t>(v)];
    if (s.u0 < 0 || s.u1 - s.u0 < 10) continue;  // the ball's ends are a few pixels wide and lean less
    const double uc = 0.5 * (s.u0 + s.u1);
    n += 1;
    sv += v;
    su += uc;
    svv += static_cast<double>(v) * v;
    svu += v * uc;
  }
  ASSERT_GT(n, 12);
  const double slope = (n * svu - sv * su) / (n * svv - sv * sv);
  const Vec3 c_W(0.8, 0.0, sim.ball.radius);
  const double expected = -pixelSpeed(cam.color, cam.X_W_color(), c_W, Vec3(0.0, 4.0, 0.0)) *
                          sim.render.color_readout / (cam.color.height - 1);
  EXPECT_NEAR(slope, expected, 0.2 * std::abs(expected));
}

} // namespace
} // namespace gk
