#include "gk/sim/rgbd_camera.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace gk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What a pixel's ray hit first.
enum Material : std::uint8_t {
  kNone = 0,  // nothing: the lab beyond the floor; no depth
  kFelt,      // the felt on the ground
  kFeltSun,   // sunlit felt: brighter, no depth (report III.A)
  kFloor,     // the lab floor outside the felt: no depth (report II.A)
  kWall,      // a vertical felt wall
  kArm,       // arm links, paddle, base
  kSkin,      // throwers' hands and forearms
  kDistractor,// objects near a ball's hue at the felt's edges
  kBall,      // kBall + BallColor index (green, blue, orange)
};

bool onFelt(BallFate f) { return f == BallFate::Rolling || f == BallFate::Stopped; }

// Inverse of the standard normal CDF, 0 < p < 1: Acklam's rational approximation
// (relative error 1.15e-9), good enough for a table of quantiles.
double normalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  const double p_low = 0.02425;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - p_low) return -normalQuantile(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// 2^16 equiprobable standard-normal quantiles, rescaled to unit variance (tails cut at
// 4.3 sigma). A pixel's noise is one entry picked by 16 random bits, four per 64-bit word:
// far cheaper than Rng::normal()'s logarithm and square root, which 1.2 million draws a
// frame (depth, and colour's three channels) could not afford.
constexpr int kNormalBits = 16;
constexpr std::size_t kNormalTable = std::size_t{1} << kNormalBits;

std::vector<float> makeNormalTable() {
  std::vector<double> q(kNormalTable);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < kNormalTable; ++i) {
    q[i] = normalQuantile((static_cast<double>(i) + 0.5) / static_cast<double>(kNormalTable));
    sum_sq += q[i] * q[i];
  }
  const double scale = 1.0 / std::sqrt(sum_sq / static_cast<double>(kNormalTable));
  std::vector<float> t(kNormalTable);
  for (std::size_t i = 0; i < kNormalTable; ++i) t[i] = static_cast<float>(q[i] * scale);
  return t;
}

// Fills x[0..n) with entries of `table` picked by 16 random bits each, four per word.
void drawTable(float* x, std::size_t n, const float* table, Rng& bits) {
  constexpr std::uint64_t kMask = kNormalTable - 1;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::uint64_t r = bits.next();
    x[i] = table[r & kMask];
    x[i + 1] = table[(r >> 16) & kMask];
    x[i + 2] = table[(r >> 32) & kMask];
    x[i + 3] = table[(r >> 48) & kMask];
  }
  if (i < n) {
    std::uint64_t r = bits.next();
    for (; i < n; ++i, r >>= 16) x[i] = table[r & kMask];
  }
}

Vec3 toVec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// An image rectangle of pixel indices, inclusive; empty when u0 > u1 or v0 > v1.
struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
};

// Bounds in imager `K` of the convex hull of `corners_I` (points in the imager's optical
// frame, metres): exact for points in front of the camera (the projection of a convex
// set is the hull of its corners' projections); the whole image if any is behind.
template <std::size_t N>
PixelRect projectedBounds(const std::array<Vec3, N>& corners_I, const Intrinsics& K) {
  constexpr double kNear = 1e-3;  // metres
  bool any_front = false;
  bool any_behind = false;
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  for (const Vec3& p : corners_I) {
    if (p.z() <= kNear) {
      any_behind = true;
      continue;
    }
    any_front = true;
    const Vec2 uv = K.project(p);
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y());
    vmax = std::max(vmax, uv.y());
  }
  PixelRect r;
  if (!any_front) return r;  // wholly behind the camera
  if (any_behind) return {0, K.width - 1, 0, K.height - 1};
  // Pixel (u, v) samples image coordinates (u, v) (librealsense's convention); one pixel of margin.
  const auto lo = [](double x, int n) {
    return static_cast<int>(std::clamp(std::floor(x) - 1.0, -1.0, static_cast<double>(n)));
  };
  const auto hi = [](double x, int n) {
    return static_cast<int>(std::clamp(std::ceil(x) + 1.0, -1.0, static_cast<double>(n)));
  };
  r.u0 = std::max(lo(umin, K.width), 0);
  r.u1 = std::min(hi(umax, K.width), K.width - 1);
  r.v0 = std::max(lo(vmin, K.height), 0);
  r.v1 = std::min(hi(vmax, K.height), K.height - 1);
  return r;
}

} // namespace

struct D435Renderer::Impl {
  // One imager (depth or colour): its pose and per-pixel ray directions. The ray of pixel
  // (u, v) is col_term[u] + row_term[v] in frame W, scaled so that its optical-axis
  // component is 1: the ray parameter t of a hit is then directly the depth z (metres).
  struct Imager {
    Intrinsics K;
    Vec3 o_W;
    Iso3 X_IW;  // world to imager
    std::vector<Vec3> col_term;  // ((u - cx) / fx) * R_WI.col(0)
    std::vector<Vec3> row_term;  // ((v - cy) / fy) * R_WI.col(1) + R_WI.col(2)
    std::vector<float> col_x, col_y, col_z;  // col_term's components, for the ground loop
  };

  // A vertical felt wall: the plane p[axis] = value, for other-axis in [lo, hi] and z in [0, height].
  struct Wall {
    int axis;
    double value, lo, hi;
  };

  struct BallObj {
    Vec3 c_W;
    Vec3 v_W;  // m/s
    std::uint8_t material;
    PixelRect rect[2];
    PixelRect shadow;  // colour pixels its shadow on the ground may cover
  };

  struct BoxObj {
    double cos_h, sin_h;
    Vec2 center;
    Vec2 velocity;    // m/s, frame W: the colour image draws it at center + velocity * row time
    Vec3 bmin, bmax;  // box frame: x along the heading, z up
    Vec3 bmin_color, bmax_color;  // the same, swept over the colour exposure where it moves
    PixelRect rect[2];
    std::uint8_t material;
  };

  CameraConfig camera;
  RenderConfig cfg;
  Imager imagers[2];  // 0 depth, 1 colour
  std::vector<Wall> walls;
  std::vector<Vec2> sun_centers;  // metres, frame W, on the felt
  std::vector<BoxObj> distractor_boxes;  // the run's distractors, bounds in both imagers
  Vec3 light_W;
  std::array<std::array<float, 3>, 16> base_bgr{};  // per material
  std::array<std::array<float, 3>, 16> frame_bgr{};  // per material, times the frame's channel gains
  // Colour realism: the highlight, the shadows' shade, the run's gains and colour-time offset,
  // the gains' drift (per renderer, so per shot), the frame's colour time and gains.
  bool specular_on = false;
  float spec_dn = 0.0f;        // DN at the highlight's centre
  double spec_min_cos = 1.0;   // n.h below which the highlight is under 0.01 DN: not computed
  float shadow_shade = 1.0f;   // ground colour factor in a ball's shadow
  bool shadows_on = false;
  std::array<double, 3> run_gain{1.0, 1.0, 1.0};  // B, G, R
  double color_offset = 0.0;   // seconds, colour minus depth mid-exposure, this run
  bool drift_on = false;
  bool drift_started = false;
  double drift_t = 0.0;        // seconds, the last frame's time
  std::array<double, 3> drift{0.0, 0.0, 0.0};  // overall, blue, red: fractions
  double color_shift = 0.0;    // seconds, this frame's colour instant minus t_exposure
  std::array<double, 3> channel_gain{1.0, 1.0, 1.0};  // this frame's B, G, R gains
  std::vector<float> normal_table;       // unit variance
  std::vector<float> color_noise_table;  // DN: color_noise * normal
  double depth_k = 0.0;  // metres of RMS per metre^2 of depth (Intel's model times the scale)
  double fB = 0.0;       // pixels * metres: disparity = fB / z

  // Per-frame state, kept to avoid allocating.
  double ballRadius = 0.02135;  // metres, the scene's
  std::vector<BallObj> balls;
  std::vector<BoxObj> boxes;
  std::vector<float> depth_t;            // metres, true depth; +inf for no hit
  std::vector<std::uint8_t> depth_mat;   // Material
  std::vector<std::uint16_t> depth_id;   // surface id
  std::vector<std::uint8_t> depth_drop;  // 1: invalid (occlusion or edge)
  std::vector<float> row_t;
  std::vector<std::uint8_t> row_mat;
  std::vector<std::uint16_t> row_id;
  std::vector<float> row_shade;
  std::vector<std::size_t> edge_pixels;  // marked as near a depth edge, in marking order
  std::vector<float> depth_noise;  // standard normal draws, one per depth pixel
  std::vector<float> edge_other;   // per edge_pixels entry: the true depth across the edge
  std::vector<std::uint8_t> edge_near;  // per edge_pixels entry: 1 if marked as the edge's near side
  // Spatially correlated unit-variance noise, kTile x kTile, periodic: each frame reads a
  // window at a random offset and sign (empty: independent per-pixel noise).
  static constexpr int kTileBits = 10;
  static constexpr int kTile = 1 << kTileBits;
  std::vector<float> noise_tile;
  // The same for the part of the noise that grows with range (depth_range_correlation_px;
  // empty: that part rides on depth_noise), and its frame's window.
  std::vector<float> range_tile;
  std::vector<float> range_noise;
  // The fixed-pattern depth error, one unit-variance value per depth pixel (empty: none).
  std::vector<float> static_noise;
  // sec θ - 1 of each depth pixel's surface (incidence(); zeros unless depth_subpixel_incidence).
  std::vector<float> depth_sec;
  std::vector<float> inv_depth;  // incidence()'s scratch: 1 / true depth, 0 where nothing is hit
  std::vector<float> row_bgr;      // one colour row before noise, DN
  std::vector<float> row_alpha;    // colour: the front surface's coverage over the exposure (1 unless a moving ball)
  std::vector<std::uint8_t> row_bg_mat;  // and what a partly covering ball lets through
  std::vector<float> row_bg_shade;
  std::vector<float> row_spec;     // colour: the highlight's DN (specular_on only)
  std::vector<int> row_partial;    // the colour row's pixels a moving ball covered for part of the exposure
  std::vector<float> row_noise;    // its noise, DN

  Impl(const CameraConfig& cam, const SimConfig& sim) : camera(cam), cfg(sim.render) {
    if (!(cfg.felt_x_min < cfg.felt_x_max) || !(cfg.felt_y_min < cfg.felt_y_max))
      throw std::invalid_argument("sim.render: felt rectangle is empty (felt_x_min must be below felt_x_max, "
                                  "felt_y_min below felt_y_max)");
    light_W = toVec3(cfg.light_direction);
    if (light_W.norm() < 1e-9) throw std::invalid_argument("sim.render.light_direction must not be zero");
    light_W.normalize();
    setupImager(imagers[0], camera.depth, camera.X_WC());
    setupImager(imagers[1], camera.color, camera.X_W_color());

    if (cfg.walls && cfg.wall_height > 0.0) {
      walls.push_back({0, cfg.felt_x_max, cfg.felt_y_min, cfg.felt_y_max});
      walls.push_back({1, cfg.felt_y_min, cfg.felt_x_min, cfg.felt_x_max});
      walls.push_back({1, cfg.felt_y_max, cfg.felt_x_min, cfg.felt_x_max});
    }
    // The sun stays put for the whole run: its patches come from the run's seed, not the frame's Rng.
    Rng sun_rng = Rng::stream(static_cast<std::uint64_t>(sim.seed), 0x53554E5041544348ull);
    for (int i = 0; i < cfg.sun_patches; ++i) {
      const double x = sun_rng.uniform(cfg.felt_x_min, cfg.felt_x_max);
      const double y = sun_rng.uniform(cfg.felt_y_min, cfg.felt_y_max);
      sun_centers.emplace_back(x, y);
    }

    const auto set = [&](std::uint8_t m, const std::array<double, 3>& c, double gain) {
      for (std::size_t k = 0; k < 3; ++k) base_bgr[m][k] = static_cast<float>(c[k] * gain);
    };
    set(kNone, cfg.background_bgr, 1.0);
    set(kFelt, cfg.felt_bgr, 1.0);
    set(kFeltSun, cfg.felt_bgr, cfg.sun_brightness);
    set(kFloor, cfg.floor_bgr, 1.0);
    set(kWall, cfg.wall_bgr, 1.0);
    set(kArm, cfg.arm_bgr, 1.0);
    set(kSkin, cfg.skin_bgr, 1.0);
    set(kDistractor, cfg.distractor_bgr, 1.0);
    set(static_cast<std::uint8_t>(kBall + static_cast<int>(BallColor::Green)), cfg.green_bgr, 1.0);
    set(static_cast<std::uint8_t>(kBall + static_cast<int>(BallColor::Blue)), cfg.blue_bgr, 1.0);
    set(static_cast<std::uint8_t>(kBall + static_cast<int>(BallColor::Orange)), cfg.orange_bgr, 1.0);

    normal_table = makeNormalTable();
    color_noise_table.resize(kNormalTable);
    for (std::size_t i = 0; i < kNormalTable; ++i)
      color_noise_table[i] = static_cast<float>(cfg.color_noise) * normal_table[i];
    depth_k = cfg.depth_noise_scale * depthRms(camera, 1.0);
    if (cfg.hole_cluster_mean_pixels < cfg.hole_cluster_min_pixels)
      throw std::invalid_argument("sim.render.hole_cluster_mean_pixels must be at least hole_cluster_min_pixels");
    if (cfg.depth_noise_correlation_px > 0.0)
      noise_tile = correlatedTile(static_cast<std::uint64_t>(sim.seed), 0x44455054484E4F49ull,  // "DEPTHNOI"
                                  cfg.depth_noise_correlation_px);
    if (cfg.depth_range_correlation_px > 0.0) {
      if (!cfg.depth_noise_in_disparity)
        throw std::invalid_argument("sim.render.depth_range_correlation_px needs sim.render.depth_noise_in_disparity");
      range_tile = correlatedTile(static_cast<std::uint64_t>(sim.seed), 0x52414E47454E4F49ull,  // "RANGENOI"
                                  cfg.depth_range_correlation_px);
    }
    fB = camera.depth.fx * camera.baseline;

    const std::size_t n = static_cast<std::size_t>(camera.depth.width) * static_cast<std::size_t>(camera.depth.height);
    depth_t.resize(n);
    depth_mat.resize(n);
    depth_id.resize(n);
    depth_drop.resize(n);
    depth_noise.resize(n);
    if (!range_tile.empty()) range_noise.resize(n);
    depth_sec.assign(n, 0.0f);
    if (cfg.depth_subpixel_incidence > 0.0) inv_depth.resize(n);
    if (cfg.depth_subpixel_incidence > 0.0 && !cfg.depth_noise_in_disparity)
      throw std::invalid_argument("sim.render.depth_subpixel_incidence needs sim.render.depth_noise_in_disparity");
    // The pattern exists if it has an amplitude anywhere: near, or beyond a ramp.
    const bool static_ramp = cfg.depth_static_fade_end > cfg.depth_static_fade_start;
    if (cfg.depth_static_subpixel > 0.0 || (static_ramp && cfg.depth_static_far_subpixel > 0.0)) {
      if (!cfg.depth_noise_in_disparity)
        throw std::invalid_argument(
            "sim.render.depth_static_subpixel / depth_static_far_subpixel need sim.render.depth_noise_in_disparity");
      // One camera's pattern: from the run's seed and the camera's name, so that cameras differ.
      std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
      for (const char ch : camera.name) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ull;
      const std::vector<float> tile =
          correlatedTile(static_cast<std::uint64_t>(sim.seed) ^ h, 0x5354415449434E4Full,  // "STATICNO"
                         cfg.depth_static_correlation_px);
      static_noise.resize(n);
      const std::size_t W = static_cast<std::size_t>(camera.depth.width), T = kTile, mask = T - 1;
      for (std::size_t i = 0; i < n; ++i) static_noise[i] = tile[((i / W) & mask) * T + ((i % W) & mask)];
    }
    const std::size_t w = static_cast<std::size_t>(std::max(camera.depth.width, camera.color.width));
    row_t.resize(w);
    row_mat.resize(w);
    row_id.resize(w);
    row_shade.resize(w);
    row_bgr.resize(3u * w);
    row_alpha.resize(w);
    row_bg_mat.resize(w);
    row_bg_shade.resize(w);
    row_noise.resize(3u * w);
    row_spec.assign(w, 0.0f);
    frame_bgr = base_bgr;

    specular_on = cfg.specular > 0.0;
    spec_dn = static_cast<float>(cfg.specular * 255.0);
    if (specular_on) spec_min_cos = std::pow(0.01 / (cfg.specular * 255.0), 1.0 / cfg.shininess);
    // The ground's colour is its colour lit (shade 1): in a shadow it keeps the ambient's share.
    shadows_on = cfg.ball_shadows && light_W.z() > 1e-3;
    shadow_shade = static_cast<float>(cfg.ambient / (cfg.ambient + (1.0 - cfg.ambient) * light_W.z()));
    // Per run, from the seed (every shot of a match meets the same camera settings and light).
    const std::uint64_t seed = static_cast<std::uint64_t>(sim.seed);
    if (cfg.gain_spread > 0.0 || cfg.white_balance_spread > 0.0) {
      Rng light_rng = Rng::stream(seed, 0x4C49474854474149ull);
      const double g = 1.0 + cfg.gain_spread * light_rng.uniform(-1.0, 1.0);
      const double wb_b = 1.0 + cfg.white_balance_spread * light_rng.uniform(-1.0, 1.0);
      const double wb_r = 1.0 + cfg.white_balance_spread * light_rng.uniform(-1.0, 1.0);
      run_gain = {g * wb_b, g, g * wb_r};
    }
    drift_on = cfg.gain_drift > 0.0 || cfg.white_balance_drift > 0.0;
    color_offset = colourTimeOffset(sim);
    makeDistractors(seed);
  }

  // Distractor boxes along the felt's far edge (x_max) and sides (y_min, y_max), each edge
  // as likely as its length, inset from it by 2 cm, along it; placed again until its centre
  // projects into the colour image (what the camera does not see cannot distract it).
  void makeDistractors(std::uint64_t seed) {
    if (cfg.distractors <= 0) return;
    Rng rng = Rng::stream(seed, 0x4449535452414354ull);
    const double len = cfg.distractor_size[0], wid = cfg.distractor_size[1], hgt = cfg.distractor_size[2];
    const double fx = cfg.felt_x_max - cfg.felt_x_min, fy = cfg.felt_y_max - cfg.felt_y_min;
    const double inset = 0.5 * wid + 0.02;
    for (int i = 0; i < cfg.distractors; ++i) {
      GroundBox g;
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double s = rng.uniform(0.0, fy + 2.0 * fx);
        if (s < fy) {
          g.center = Vec2(cfg.felt_x_max - inset, cfg.felt_y_min + s);
          g.heading = 0.5 * 3.14159265358979323846;
        } else {
          const bool left = s < fy + fx;
          const double x = cfg.felt_x_min + (left ? s - fy : s - fy - fx);
          g.center = Vec2(x, left ? cfg.felt_y_max - inset : cfg.felt_y_min + inset);
          g.heading = 0.0;
        }
        const Vec3 p_I = imagers[1].X_IW * Vec3(g.center.x(), g.center.y(), 0.5 * hgt);
        if (p_I.z() > 0.0 && imagers[1].K.inImage(imagers[1].K.project(p_I))) break;
      }
      g.half_extents = Vec2(0.5 * len, 0.5 * wid);
      g.height = hgt;
      distractor_boxes.push_back(makeBox(g, kDistractor));
    }
  }

  // White noise (from the seed and stream) blurred by a Gaussian of `sb` pixels, periodic so
  // that windows may wrap, rescaled to unit variance. A frame costs a copy of a window; a
  // 1024 x 1024 tile has room for ~3000 independent 20-pixel patches per axis pair.
  std::vector<float> correlatedTile(std::uint64_t seed, std::uint64_t stream, double sb) const {
    const int rad = static_cast<int>(std::ceil(4.0 * sb));
    std::vector<float> kern(static_cast<std::size_t>(2 * rad + 1));
    for (int k = -rad; k <= rad; ++k)
      kern[static_cast<std::size_t>(k + rad)] = static_cast<float>(std::exp(-0.5 * k * k / (sb * sb)));
    const std::size_t T = kTile;
    const std::size_t n = T * T;
    std::vector<float> white(n), tmp(n);
    Rng rng = Rng::stream(seed, stream);
    for (std::size_t i = 0; i < n; i += 4) {  // n is a multiple of 4
      const std::uint64_t r = rng.next();
      for (std::size_t j = 0; j < 4; ++j) white[i + j] = normal_table[(r >> (16 * j)) & (kNormalTable - 1)];
    }
    const std::size_t mask = T - 1;
    for (std::size_t v = 0; v < T; ++v)
      for (std::size_t u = 0; u < T; ++u) {
        float acc = 0.0f;
        for (int k = -rad; k <= rad; ++k)
          acc += kern[static_cast<std::size_t>(k + rad)] * white[v * T + ((u + T + static_cast<std::size_t>(k + static_cast<int>(T))) & mask)];
        tmp[v * T + u] = acc;
      }
    std::vector<float> tile(n, 0.0f);
    for (int k = -rad; k <= rad; ++k) {
      const float w = kern[static_cast<std::size_t>(k + rad)];
      for (std::size_t v = 0; v < T; ++v) {
        const float* src = tmp.data() + ((v + T + static_cast<std::size_t>(k + static_cast<int>(T))) & mask) * T;
        float* dst = tile.data() + v * T;
        for (std::size_t u = 0; u < T; ++u) dst[u] += w * src[u];
      }
    }
    double sum_sq = 0.0;
    for (const float x : tile) sum_sq += static_cast<double>(x) * static_cast<double>(x);
    const float scale = static_cast<float>(1.0 / std::sqrt(sum_sq / static_cast<double>(n)));
    for (float& x : tile) x *= scale;
    return tile;
  }

  // A frame's noise from a tile: a window at a random offset, random sign.
  void tileNoise(Rng& bits, const std::vector<float>& tile, std::vector<float>& noise) {
    const std::uint64_t r = bits.next();
    const std::size_t T = kTile, mask = T - 1;
    const std::size_t ox = r & mask, oy = (r >> kTileBits) & mask;
    const float sign = ((r >> (2 * kTileBits)) & 1u) ? -1.0f : 1.0f;
    const std::size_t W = static_cast<std::size_t>(camera.depth.width), H = static_cast<std::size_t>(camera.depth.height);
    for (std::size_t v = 0; v < H; ++v) {
      const float* row = tile.data() + ((v + oy) & mask) * T;
      float* dst = noise.data() + v * W;
      // Two contiguous runs (the window may wrap), so that the copy vectorises.
      std::size_t u = 0;
      while (u < W) {
        const std::size_t start = (u + ox) & mask;
        const std::size_t len = std::min(W - u, T - start);
        const float* __restrict src = row + start;
        float* __restrict out = dst + u;
        for (std::size_t k = 0; k < len; ++k) out[k] = sign * src[k];
        u += len;
      }
    }
  }

  static void setupImager(Imager& im, const Intrinsics& K, const Iso3& X_WI) {
    if (K.width <= 0 || K.height <= 0) throw std::invalid_argument("D435Renderer: image size must be positive");
    im.K = K;
    im.o_W = X_WI.translation();
    im.X_IW = X_WI.inverse();
    const Mat3 R = X_WI.linear();
    im.col_term.resize(static_cast<std::size_t>(K.width));
    im.row_term.resize(static_cast<std::size_t>(K.height));
    for (int u = 0; u < K.width; ++u) im.col_term[static_cast<std::size_t>(u)] = ((u - K.cx) / K.fx) * R.col(0);
    for (const Vec3& c : im.col_term) {
      im.col_x.push_back(static_cast<float>(c.x()));
      im.col_y.push_back(static_cast<float>(c.y()));
      im.col_z.push_back(static_cast<float>(c.z()));
    }
    for (int v = 0; v < K.height; ++v)
      im.row_term[static_cast<std::size_t>(v)] = ((v - K.cy) / K.fy) * R.col(1) + R.col(2);
  }

  float lambert(const Vec3& n_W) const {
    return static_cast<float>(cfg.ambient + (1.0 - cfg.ambient) * std::max(0.0, n_W.dot(light_W)));
  }

  // The highlight's DN at unit normal n_W, seen along the unit ray direction d_unit.
  float specularAt(const Vec3& n_W, const Vec3& d_unit) const {
    const Vec3 h = (light_W - d_unit).normalized();
    const double c = n_W.dot(h);
    return c > spec_min_cos ? spec_dn * static_cast<float>(std::pow(c, cfg.shininess)) : 0.0f;
  }

  // Seconds from t_exposure to the earliest / latest instant imager `which` renders a moving
  // ball at (half the exposure, and for colour half the rolling shutter's read-out and the
  // frame's colour-depth offset).
  double maxOffset(int which) const {
    const double shift = which == 1 ? std::abs(color_shift) : 0.0;
    if (cfg.motion_samples <= 1 && (which == 0 || cfg.color_readout == 0.0) && shift == 0.0) return 0.0;
    const double e = cfg.motion_samples > 1 ? 0.5 * (which == 0 ? cfg.depth_exposure : cfg.color_exposure) : 0.0;
    return e + (which == 1 ? 0.5 * cfg.color_readout + shift : 0.0);
  }

  // A box with its bounds in both imagers.
  BoxObj makeBox(const GroundBox& g, std::uint8_t material) const {
    BoxObj o;
    o.cos_h = std::cos(g.heading);
    o.sin_h = std::sin(g.heading);
    o.center = g.center;
    o.velocity = g.velocity;
    o.bmin = Vec3(-g.half_extents.x(), -g.half_extents.y(), g.z_min);
    o.bmax = Vec3(g.half_extents.x(), g.half_extents.y(), g.height);
    o.material = material;
    std::array<Vec3, 8> corners_W;
    for (std::size_t k = 0; k < 8; ++k) {
      const double lx = (k & 1u) ? o.bmax.x() : o.bmin.x();
      const double ly = (k & 2u) ? o.bmax.y() : o.bmin.y();
      const double lz = (k & 4u) ? o.bmax.z() : o.bmin.z();
      corners_W[k] = Vec3(o.center.x() + o.cos_h * lx - o.sin_h * ly, o.center.y() + o.sin_h * lx + o.cos_h * ly, lz);
    }
    for (int i = 0; i < 2; ++i) {
      std::array<Vec3, 8> corners_I;
      for (std::size_t k = 0; k < 8; ++k) corners_I[k] = imagers[i].X_IW * corners_W[k];
      o.rect[i] = projectedBounds(corners_I, imagers[i].K);
    }
    // A moving box is where it is at each colour row's instant (rowTime), swept over the row's
    // exposure as the balls are: a hand hides the ball it goes with at every instant the
    // colour image sees it. Its colour bounds span its place at the earliest and latest instants.
    o.bmin_color = o.bmin;
    o.bmax_color = o.bmax;
    const double reach = maxOffset(1);
    if (g.velocity.squaredNorm() > 0.0 && reach > 0.0) {
      const double half = cfg.motion_samples > 1 ? 0.5 * cfg.color_exposure : 0.0;
      const Vec2 lv(std::abs(o.cos_h * g.velocity.x() + o.sin_h * g.velocity.y()),
                    std::abs(-o.sin_h * g.velocity.x() + o.cos_h * g.velocity.y()));
      o.bmin_color -= Vec3(lv.x() * half, lv.y() * half, 0.0);
      o.bmax_color += Vec3(lv.x() * half, lv.y() * half, 0.0);
      const double s = std::max(0.0, reach - half);  // the row instants' farthest from t_exposure
      const Vec3 shift(g.velocity.x() * s, g.velocity.y() * s, 0.0);
      std::array<Vec3, 16> corners_I;
      for (std::size_t k = 0; k < 16; ++k) {
        const double lx = (k & 1u) ? o.bmax_color.x() : o.bmin_color.x();
        const double ly = (k & 2u) ? o.bmax_color.y() : o.bmin_color.y();
        const double lz = (k & 4u) ? o.bmax_color.z() : o.bmin_color.z();
        const Vec3 c_W(o.center.x() + o.cos_h * lx - o.sin_h * ly, o.center.y() + o.sin_h * lx + o.cos_h * ly, lz);
        corners_I[k] = imagers[1].X_IW * (c_W + ((k & 8u) ? shift : Vec3(-shift)));
      }
      o.rect[1] = projectedBounds(corners_I, imagers[1].K);
    }
    return o;
  }

  // Seconds from t_exposure to the instant colour row v is exposed at (its mid-exposure):
  // the rolling shutter's place of the row, and the frame's colour-depth offset.
  double rowTime(int v) const {
    const int H = imagers[1].K.height;
    const double readout = H > 1 ? cfg.color_readout * (static_cast<double>(v) / (H - 1) - 0.5) : 0.0;
    return readout + color_shift;
  }

  // Per frame, before prepare(): the colour instant (paired or the previous colour frame) and
  // the channel gains (the run's, times the drift's first-order random walk at time t).
  void beginFrame(double t, Rng& rng) {
    color_shift = color_offset;
    if (cfg.unpaired_probability > 0.0 && rng.uniform() < cfg.unpaired_probability) color_shift -= 1.0 / camera.rate;
    std::array<double, 3> g = run_gain;
    if (drift_on) {
      const double sd[3] = {cfg.gain_drift, cfg.white_balance_drift, cfg.white_balance_drift};
      // The stationary distribution at the renderer's first frame (or after time went back).
      const bool restart = !drift_started || !(t > drift_t);
      const double a = restart ? 0.0 : std::exp(-(t - drift_t) / cfg.drift_time);
      const double b = std::sqrt(1.0 - a * a);
      for (std::size_t k = 0; k < 3; ++k) drift[k] = a * drift[k] + b * sd[k] * rng.normal();
      drift_started = true;
      drift_t = t;
      const double overall = std::max(0.0, 1.0 + drift[0]);
      g[0] *= overall * std::max(0.0, 1.0 + drift[1]);
      g[1] *= overall;
      g[2] *= overall * std::max(0.0, 1.0 + drift[2]);
    }
    if (g != channel_gain) {
      channel_gain = g;
      for (std::size_t m = 0; m < base_bgr.size(); ++m)
        for (std::size_t k = 0; k < 3; ++k)
          frame_bgr[m][k] = static_cast<float>(static_cast<double>(base_bgr[m][k]) * channel_gain[k]);
    }
  }

  // Per frame: the scene's balls and boxes with their pixel bounds in both imagers.
  void prepare(const Scene& scene) {
    balls.clear();
    boxes.clear();
    const double R = scene.ball_radius;
    if (scene.balls != nullptr) {
      for (const BallState& b : *scene.balls) {
        if (!onFelt(b.fate)) continue;
        BallObj o;
        o.c_W = Vec3(b.p.x(), b.p.y(), R);
        o.v_W = Vec3(b.v.x(), b.v.y(), 0.0);
        o.material = static_cast<std::uint8_t>(kBall + static_cast<int>(b.color));
        for (int i = 0; i < 2; ++i) {
          // Its cube at the earliest and latest instants the imager renders it at.
          const Vec3 reach_W = o.v_W * maxOffset(i);
          std::array<Vec3, 16> corners;
          for (std::size_t k = 0; k < 16; ++k)
            corners[k] = imagers[i].X_IW * (o.c_W + ((k & 8u) ? reach_W : Vec3(-reach_W))) +
                         imagers[i].X_IW.linear() * Vec3((k & 1u) ? R : -R, (k & 2u) ? R : -R, (k & 4u) ? R : -R);
          o.rect[i] = projectedBounds(corners, imagers[i].K);
        }
        if (shadows_on) {
          // The shadow of the ball's cube (swept over the colour instants) cast along the light onto z = 0.
          const Vec3 reach_W = o.v_W * maxOffset(1);
          std::array<Vec3, 16> corners;
          for (std::size_t k = 0; k < 16; ++k) {
            const Vec3 p = o.c_W + ((k & 8u) ? reach_W : Vec3(-reach_W)) +
                           Vec3((k & 1u) ? R : -R, (k & 2u) ? R : -R, (k & 4u) ? R : -R);
            corners[k] = imagers[1].X_IW * (p - (p.z() / light_W.z()) * light_W);
          }
          o.shadow = projectedBounds(corners, imagers[1].K);
        }
        balls.push_back(o);
      }
    }
    for (const GroundBox& g : scene.arm) boxes.push_back(makeBox(g, g.surface == BoxSurface::Skin ? kSkin : kArm));
    boxes.insert(boxes.end(), distractor_boxes.begin(), distractor_boxes.end());
  }

  bool inSun(double x, double y) const {
    const double r2 = cfg.sun_radius * cfg.sun_radius;
    for (const Vec2& c : sun_centers) {
      const double dx = x - c.x();
      const double dy = y - c.y();
      if (dx * dx + dy * dy < r2) return true;
    }
    return false;
  }

  // Surface ids: which surface a pixel sees, so that depth edges are found only between
  // different surfaces (a smooth felt seen at a grazing angle steps by more than
  // edge_threshold from row to row, and is no edge).
  static constexpr std::uint16_t kGroundId = 1;  // felt and floor: one plane
  static constexpr std::uint16_t kWallId = 2;    // + wall index (3 walls)
  static constexpr std::uint16_t kObjectId = 5;  // + ball index, then + box index

  // Casts row v of imager `which`: depth t (metres; +inf: no hit), material, surface id and,
  // for balls and the arm, the Lambertian shading factor.
  static constexpr int kMaxSamples = 64;

  // A moving ball in one row: the sphere at `samples` instants tau_row + exposure * ((k + 0.5)
  // / samples - 0.5) from t_exposure. Depth: the pixel shows the ball if it covers it at half
  // of them or more, at their mean depth. Colour: the ball at its coverage over what is behind.
  [[gnu::noinline]] void castMovingBall(const BallObj& b, std::uint16_t ball_id, const Vec3& o, const Vec3& row, const PixelRect& r,
                      int samples, double exposure, double tau_row, bool depth, float* t_out, std::uint8_t* mat_out,
                      std::uint16_t* id_out, float* shade_out, float* alpha_out, std::uint8_t* bg_mat_out,
                      float* bg_shade_out, std::vector<int>* partial, float* spec_out) const {
    const double R = ballRadius;
    std::array<Vec3, kMaxSamples> m;
    std::array<double, kMaxSamples> k2;
    for (int k = 0; k < samples; ++k) {
      const double tau = tau_row + exposure * ((k + 0.5) / samples - 0.5);
      m[static_cast<std::size_t>(k)] = o - (b.c_W + tau * b.v_W);
      k2[static_cast<std::size_t>(k)] = m[static_cast<std::size_t>(k)].squaredNorm() - R * R;
    }
    const Imager& im = imagers[depth ? 0 : 1];
    for (int u = r.u0; u <= r.u1; ++u) {
      const Vec3 d = im.col_term[static_cast<std::size_t>(u)] + row;
      const double a = d.squaredNorm();
      const double behind = static_cast<double>(t_out[u]);
      int hits = 0;
      double t_sum = 0.0, t_near = kInf, shade_sum = 0.0, spec_sum = 0.0;
      const Vec3 d_unit = spec_out != nullptr ? Vec3(d / std::sqrt(a)) : Vec3::Zero();
      for (std::size_t k = 0; k < static_cast<std::size_t>(samples); ++k) {
        const double bb = m[k].dot(d);
        const double disc = bb * bb - a * k2[k];
        if (disc < 0.0) continue;
        const double t = (-bb - std::sqrt(disc)) / a;
        if (t <= 0.0 || t >= behind) continue;
        ++hits;
        t_sum += t;
        t_near = std::min(t_near, t);
        shade_sum += static_cast<double>(lambert((m[k] + t * d) / R));
        if (spec_out != nullptr) spec_sum += static_cast<double>(specularAt((m[k] + t * d) / R, d_unit));
      }
      if (hits == 0 || (depth && 2 * hits < samples)) continue;
      if (alpha_out != nullptr) {
        alpha_out[u] = static_cast<float>(hits) / static_cast<float>(samples);
        bg_mat_out[u] = mat_out[u];
        bg_shade_out[u] = shade_out[u];
        if (hits < samples) partial->push_back(u);
      }
      t_out[u] = static_cast<float>(depth ? t_sum / hits : t_near);
      mat_out[u] = b.material;
      id_out[u] = ball_id;
      shade_out[u] = static_cast<float>(shade_sum / hits);
      if (spec_out != nullptr) spec_out[u] = static_cast<float>(spec_sum / hits);
    }
  }

  // One row of imager `which`. With alpha_out (colour), a moving ball's pixel records its
  // coverage over the exposure and what it lets through in alpha_out, bg_mat_out, bg_shade_out.
  // Those pixels are listed in `partial` (alpha_out is only meaningful there: a surface drawn
  // over one later sets it back to 1).
  void castRow(int which, int v, float* t_out, std::uint8_t* mat_out, std::uint16_t* id_out, float* shade_out,
               float* alpha_out = nullptr, std::uint8_t* bg_mat_out = nullptr, float* bg_shade_out = nullptr,
               std::vector<int>* partial = nullptr, float* spec_out = nullptr) const {
    if (partial != nullptr) partial->clear();
    const Imager& im = imagers[which];
    const Vec3& o = im.o_W;
    const Vec3& row = im.row_term[static_cast<std::size_t>(v)];
    const int W = im.K.width;
    // Ground plane z = 0, in float and structure-of-arrays so that the compiler can
    // vectorise it: this loop and its one division per pixel are most of a frame's geometry.
    {
      const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
      const float rx = static_cast<float>(row.x()), ry = static_cast<float>(row.y()), rz = static_cast<float>(row.z());
      const float x0 = static_cast<float>(cfg.felt_x_min), x1 = static_cast<float>(cfg.felt_x_max);
      const float y0 = static_cast<float>(cfg.felt_y_min), y1 = static_cast<float>(cfg.felt_y_max);
      const float* cx = im.col_x.data();
      const float* cy = im.col_y.data();
      const float* cz = im.col_z.data();
      constexpr float kInfF = std::numeric_limits<float>::infinity();
      float* __restrict t_row = t_out;
      std::uint8_t* __restrict m_row = mat_out;
      // Branch-free and one output type per loop, so that both vectorise (SSE2: 4 pixels at a time).
      for (int u = 0; u < W; ++u) {
        const float dz = cz[u] + rz;
        const float t = -oz / dz;
        const float x = ox + t * (cx[u] + rx);
        const float y = oy + t * (cy[u] + ry);
        const int ground = (dz < 0.0f) & (t > 0.0f);  // below the horizon, camera above the felt
        const int felt = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1);
        t_row[u] = ground ? t : kInfF;
        // kFloor on the ground, kFelt (one less) on the felt, kNone (0) off the ground.
        static_assert(kNone == 0);
        m_row[u] = static_cast<std::uint8_t>(ground * (kFloor - felt * (kFloor - kFelt)));
      }
      for (int u = 0; u < W; ++u) {
        id_out[u] = t_row[u] < kInfF ? kGroundId : std::uint16_t{0};
        shade_out[u] = 1.0f;
      }

    }
    // Sunlit felt.
    if (!sun_centers.empty()) {
      for (int u = 0; u < W; ++u) {
        if (mat_out[u] != kFelt) continue;
        const Vec3 d = im.col_term[static_cast<std::size_t>(u)] + row;
        const double t = static_cast<double>(t_out[u]);
        if (inSun(o.x() + t * d.x(), o.y() + t * d.y())) mat_out[u] = kFeltSun;
      }
    }
    // Felt walls: three more plane intersections per pixel when configured.
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
      const Wall& w = walls[wi];
      const int a = w.axis;
      for (int u = 0; u < W; ++u) {
        const Vec3 d = im.col_term[static_cast<std::size_t>(u)] + row;
        const double dn = d[a];
        if (dn == 0.0) continue;
        const double tw = (w.value - o[a]) / dn;
        if (tw <= 0.0 || tw >= static_cast<double>(t_out[u])) continue;
        const double along = o[1 - a] + tw * d[1 - a];
        const double z = o.z() + tw * d.z();
        if (along >= w.lo && along <= w.hi && z >= 0.0 && z <= cfg.wall_height) {
          t_out[u] = static_cast<float>(tw);
          mat_out[u] = kWall;
          id_out[u] = static_cast<std::uint16_t>(kWallId + wi);
        }
      }
    }
    // Balls, within their projected bounds only.
    const double R = ballRadius;
    std::uint16_t object_id = kObjectId;
    const int samples = std::clamp(cfg.motion_samples, 1, kMaxSamples);
    const double exposure = samples > 1 ? (which == 0 ? cfg.depth_exposure : cfg.color_exposure) : 0.0;
    const double tau_row = which == 1 ? rowTime(v) : 0.0;
    for (const BallObj& b : balls) {
      const std::uint16_t ball_id = object_id++;
      const PixelRect& r = b.rect[which];
      if (v < r.v0 || v > r.v1) continue;
      if (b.v_W.squaredNorm() > 0.0 && (exposure > 0.0 || tau_row != 0.0)) {
        castMovingBall(b, ball_id, o, row, r, samples, exposure, tau_row, which == 0, t_out, mat_out, id_out, shade_out,
                       alpha_out, bg_mat_out, bg_shade_out, partial, spec_out);
        continue;
      }
      const Vec3 m = o - b.c_W;
      const double k = m.squaredNorm() - R * R;
      for (int u = r.u0; u <= r.u1; ++u) {
        const Vec3 d = im.col_term[static_cast<std::size_t>(u)] + row;
        const double a = d.squaredNorm();
        const double bb = m.dot(d);
        const double disc = bb * bb - a * k;
        if (disc < 0.0) continue;
        const double t = (-bb - std::sqrt(disc)) / a;
        if (t <= 0.0 || t >= static_cast<double>(t_out[u])) continue;
        t_out[u] = static_cast<float>(t);
        mat_out[u] = b.material;
        id_out[u] = ball_id;
        shade_out[u] = lambert((m + t * d) / R);
        if (alpha_out != nullptr) alpha_out[u] = 1.0f;
        if (spec_out != nullptr) spec_out[u] = specularAt((m + t * d) / R, d / std::sqrt(a));
      }
    }
    // Arm boxes (slab method in the box's frame), within their projected bounds.
    for (const BoxObj& bx : boxes) {
      const std::uint16_t box_id = object_id++;
      const PixelRect& r = bx.rect[which];
      if (v < r.v0 || v > r.v1) continue;
      // A moving box (a hand) is drawn in colour where it is at this row's instant, as the balls are.
      const Vec2 rel = o.head<2>() - (which == 1 ? Vec2(bx.center + tau_row * bx.velocity) : bx.center);
      const Vec3 lo(bx.cos_h * rel.x() + bx.sin_h * rel.y(), -bx.sin_h * rel.x() + bx.cos_h * rel.y(), o.z());
      const Vec3& bmin = which == 1 ? bx.bmin_color : bx.bmin;
      const Vec3& bmax = which == 1 ? bx.bmax_color : bx.bmax;
      for (int u = r.u0; u <= r.u1; ++u) {
        const Vec3 d = im.col_term[static_cast<std::size_t>(u)] + row;
        const Vec3 ld(bx.cos_h * d.x() + bx.sin_h * d.y(), -bx.sin_h * d.x() + bx.cos_h * d.y(), d.z());
        double t0 = 0.0;
        double t1 = kInf;
        int axis = -1;
        double sign = 0.0;
        bool miss = false;
        for (int i = 0; i < 3 && !miss; ++i) {
          if (std::abs(ld[i]) < 1e-15) {
            miss = lo[i] < bmin[i] || lo[i] > bmax[i];
            continue;
          }
          double ta = (bmin[i] - lo[i]) / ld[i];
          double tb = (bmax[i] - lo[i]) / ld[i];
          if (ta > tb) std::swap(ta, tb);
          if (ta > t0) {
            t0 = ta;
            axis = i;
            sign = ld[i] > 0.0 ? -1.0 : 1.0;  // the entered face looks back along the ray
          }
          t1 = std::min(t1, tb);
          miss = t0 > t1;
        }
        if (miss || axis < 0 || t0 >= static_cast<double>(t_out[u])) continue;
        Vec3 n_local = Vec3::Zero();
        n_local[axis] = sign;
        const Vec3 n_W(bx.cos_h * n_local.x() - bx.sin_h * n_local.y(), bx.sin_h * n_local.x() + bx.cos_h * n_local.y(),
                       n_local.z());
        t_out[u] = static_cast<float>(t0);
        mat_out[u] = bx.material;
        id_out[u] = box_id;
        shade_out[u] = lambert(n_W);
        if (alpha_out != nullptr) alpha_out[u] = 1.0f;
        if (spec_out != nullptr) spec_out[u] = 0.0f;
      }
    }
  }

  // depth_sec: sec θ - 1 of each pixel's surface, θ the angle between its normal and the line
  // of sight, capped at depth_incidence_max_deg. The normal comes from the true depth itself
  // (a plane in inverse depth, 1/z = a x + b y + c, has normal (a, b, c) and n . (x, y, 1) =
  // 1/z), its gradient from the neighbour whose inverse depth is closer, so that it serves
  // felt, walls, boxes and balls alike and does not reach across an edge. Branch-free floats
  // over the interior, so that it vectorises; the image's border pixels take 0.
  void incidence() {
    const int W = camera.depth.width, H = camera.depth.height;
    const std::size_t uW = static_cast<std::size_t>(W);
    const float fx = static_cast<float>(camera.depth.fx), fy = static_cast<float>(camera.depth.fy);
    const float cx = static_cast<float>(camera.depth.cx), cy = static_cast<float>(camera.depth.cy);
    const float sec_max = static_cast<float>(1.0 / std::cos(cfg.depth_incidence_max_deg * std::numbers::pi / 180.0));
    constexpr float kBig = 1e30f;  // true depths beyond this are no hit (inf)
    const std::size_t n = depth_t.size();
    float* __restrict w = inv_depth.data();
    const float* __restrict t = depth_t.data();
    for (std::size_t i = 0; i < n; ++i) {
      const float ti = t[i];
      const float safe = ti < kBig ? ti : 1.0f;  // no hit (inf): 0 below, by selection
      const float inv = 1.0f / safe;             // unconditional: a conditional one would not vectorise
      w[i] = ti < kBig ? inv : 0.0f;
    }
    // Every interior pixel is written below; the one-pixel border keeps the zeros it was
    // constructed with (no incidence term there).
    float* __restrict out = depth_sec.data();
    for (int v = 1; v + 1 < H; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * uW;
      const float y = (static_cast<float>(v) - cy) / fy;
      const float y2 = y * y + 1.0f;
      const float* __restrict wc = w + row;
      const float* __restrict wu = wc - uW;
      const float* __restrict wd = wc + uW;
      float* __restrict o = out + row;
      for (int u = 1; u + 1 < W; ++u) {
        // Of each pair of neighbours the one whose inverse depth is closer: across an edge
        // (or into nothing, 1/z = 0) the step is far larger than along a surface. Float
        // selections only, so that the loop vectorises.
        const float c0 = wc[u];
        const float gr = wc[u + 1] - c0, gl = c0 - wc[u - 1], gd = wd[u] - c0, gup = c0 - wu[u];
        const float gx = std::fabs(gl) < std::fabs(gr) ? gl : gr;
        const float gy = std::fabs(gup) < std::fabs(gd) ? gup : gd;
        const float x = (static_cast<float>(u) - cx) / fx;
        const float a = gx * fx, b = gy * fy;
        const float wi = c0 > 0.0f ? c0 : 1.0f;
        const float c = wi - a * x - b * y;
        const float sec = std::sqrt((a * a + b * b + c * c) * (x * x + y2)) / wi;
        const float excess = (sec < sec_max ? sec : sec_max) - 1.0f;
        o[u] = c0 > 0.0f ? excess : 0.0f;
      }
    }
  }

  void renderDepth(Rng& rng, Rng& bits, DepthImage& out) {
    const int W = camera.depth.width;
    const int H = camera.depth.height;
    const std::size_t uW = static_cast<std::size_t>(W);
    for (int v = 0; v < H; ++v) {
      const std::size_t off = static_cast<std::size_t>(v) * uW;
      castRow(0, v, depth_t.data() + off, depth_mat.data() + off, depth_id.data() + off, row_shade.data());
    }
    std::fill(depth_drop.begin(), depth_drop.end(), std::uint8_t{0});
    if (cfg.depth_subpixel_incidence > 0.0) incidence();

    // Right-imager occlusion. The left (reference) pixel u of depth z is at u - fB/z in
    // the right image; it is hidden there when a pixel to its right lands at or left of
    // that (something nearer in between), or when it falls off the right image's left edge.
    if (cfg.stereo_occlusion) {
      float* u_right = row_t.data();  // scratch
      const float fb = static_cast<float>(fB);
      for (int v = 0; v < H; ++v) {
        const float* t = depth_t.data() + static_cast<std::size_t>(v) * uW;
        std::uint8_t* drop = depth_drop.data() + static_cast<std::size_t>(v) * uW;
        // Nothing hit (t = inf) lands at u itself: infinitely far, it hides nothing.
        for (int u = 0; u < W; ++u) u_right[u] = static_cast<float>(u) - fb / t[u];
        float min_right = std::numeric_limits<float>::infinity();
        for (int u = W - 1; u >= 0; --u) {
          const float r = u_right[u];
          drop[u] = static_cast<std::uint8_t>((r < 0.0f) | (min_right < r));
          min_right = std::min(min_right, r);
        }
      }
    }

    // Depth edges: the farther pixel of a neighbour pair that sees two different surfaces
    // whose true depths differ by more than edge_threshold, and edge_width - 1 more beyond
    // it (and as many on the near side if edge_near_side), may be invalid or flying.
    const double p_inv = cfg.edge_invalid_probability;
    const double p_fly = cfg.edge_flying_probability;
    const double p_inv_near = cfg.edge_near_invalid_probability >= 0.0 ? cfg.edge_near_invalid_probability : p_inv;
    const double p_fly_near = std::min(p_fly, 1.0 - p_inv_near);
    if (cfg.edge_width > 0 && (p_inv > 0.0 || p_fly > 0.0 || (cfg.edge_near_side && p_inv_near > 0.0))) {
      const float thr = static_cast<float>(cfg.edge_threshold);
      const int ew = cfg.edge_width;
      const bool near_side = cfg.edge_near_side;
      constexpr std::uint8_t kEdge = 2;
      std::uint8_t* drop = depth_drop.data();
      float* t = depth_t.data();
      const std::uint16_t* id = depth_id.data();
      edge_pixels.clear();
      edge_other.clear();
      edge_near.clear();
      // From (u, v) on, away from the edge along (du, dv); `other` is the depth across it.
      const auto mark = [&](int u, int v, int du, int dv, float other, bool near) {
        for (int k = 0; k < ew; ++k) {
          const int uu = u + k * du;
          const int vv = v + k * dv;
          if (uu < 0 || uu >= W || vv < 0 || vv >= H) return;
          std::uint8_t& d = drop[static_cast<std::size_t>(vv) * uW + static_cast<std::size_t>(uu)];
          if (d & kEdge) continue;
          d = static_cast<std::uint8_t>(d | kEdge);
          edge_pixels.push_back(static_cast<std::size_t>(vv) * uW + static_cast<std::size_t>(uu));
          edge_other.push_back(other);
          edge_near.push_back(near ? 1 : 0);
        }
      };
      for (int v = 0; v < H; ++v) {
        for (int u = 0; u < W; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
          const float z = t[i];
          if (!std::isfinite(z)) continue;
          if (u + 1 < W) {
            const float zr = t[i + 1];
            if (id[i + 1] != id[i] && std::isfinite(zr) && std::abs(zr - z) > thr) {
              if (zr > z) {
                mark(u + 1, v, 1, 0, z, false);
                if (near_side) mark(u, v, -1, 0, zr, true);
              } else {
                mark(u, v, -1, 0, zr, false);
                if (near_side) mark(u + 1, v, 1, 0, z, true);
              }
            }
          }
          if (v + 1 < H) {
            const float zd = t[i + uW];
            if (id[i + uW] != id[i] && std::isfinite(zd) && std::abs(zd - z) > thr) {
              if (zd > z) {
                mark(u, v + 1, 0, 1, z, false);
                if (near_side) mark(u, v, 0, -1, zd, true);
              } else {
                mark(u, v, 0, -1, zd, false);
                if (near_side) mark(u, v + 1, 0, 1, z, true);
              }
            }
          }
        }
      }
      // One draw per band pixel (two if flying), none for those already occluded.
      for (std::size_t k = 0; k < edge_pixels.size(); ++k) {
        const std::size_t i = edge_pixels[k];
        bool invalid = (drop[i] & 1u) != 0;
        if (!invalid) {
          // The near side's band (as marked: a pixel beyond the first may sit on a third
          // surface) by its own probabilities.
          const bool near_px = edge_near[k] != 0;
          const double pi = near_px ? p_inv_near : p_inv;
          const double pf = near_px ? p_fly_near : p_fly;
          const double x = rng.uniform();
          invalid = x < pi;
          if (!invalid && x < pi + pf) t[i] += static_cast<float>(rng.uniform(0.25, 0.75)) * (edge_other[k] - t[i]);
        }
        drop[i] = invalid ? 1 : 0;
      }
    }

    // Noise (Intel's RMS model with the range-dependent subpixel, in disparity or in z),
    // disparity steps, range limits, 1 mm quantisation. One draw per pixel, returned or
    // not, so that what the scene shows never shifts the noise of other pixels.
    const std::size_t n = depth_t.size();
    if (noise_tile.empty()) drawTable(depth_noise.data(), n, normal_table.data(), bits);
    else tileNoise(bits, noise_tile, depth_noise);
    if (!range_tile.empty()) tileNoise(bits, range_tile, range_noise);
    const float zmin = static_cast<float>(camera.min_range);
    const float zmax = static_cast<float>(camera.max_range);
    const float units = 1000.0f;  // depth units per metre (depth_scale 0.001)
    std::uint16_t* __restrict dst = out.z.data();
    const float* __restrict tz = depth_t.data();
    const float* __restrict e = depth_noise.data();
    const std::uint8_t* __restrict mat = depth_mat.data();
    const std::uint8_t* __restrict drop = depth_drop.data();
    static_assert(kWall < kArm && kArm < kBall);  // returns depth: felt, walls, arm, balls
    const float knee = static_cast<float>(cfg.depth_subpixel_knee);
    if (cfg.depth_noise_in_disparity) {
      const float fb = static_cast<float>(fB);
      const float s0 = static_cast<float>(cfg.depth_noise_scale * camera.subpixel);
      const float s1 = static_cast<float>(cfg.depth_noise_scale * cfg.depth_subpixel_slope);
      const bool quantise = cfg.disparity_step > 0.0;
      const float step = static_cast<float>(cfg.disparity_step);
      const float inv_step = quantise ? 1.0f / step : 0.0f;
      const float qsel = quantise ? 1.0f : 0.0f;
      constexpr float kFar = 1000.0f;  // metres: no hit (inf) computes as this, then is dropped
      // The fixed pattern: its own per-pixel values, or the frame's noise times 0 (so that one loop serves both).
      const bool fixed = !static_noise.empty();
      const float* __restrict fp = fixed ? static_noise.data() : e;
      const float sf = fixed ? static_cast<float>(cfg.depth_static_subpixel) : 0.0f;
      const float s2 = static_cast<float>(cfg.depth_noise_scale * cfg.depth_subpixel_incidence);
      const float* __restrict sec = depth_sec.data();
      // The range-grown part on its own field (rsel 1), or on the frame's, in the same sum
      // as before that field existed (rsel 0: the same bytes).
      const float* __restrict er = range_tile.empty() ? e : range_noise.data();
      const float rsel = range_tile.empty() ? 0.0f : 1.0f;
      // The fixed pattern's RMS goes linearly from depth_static_subpixel at fade_start to
      // depth_static_far_subpixel at fade_end (constant outside); no ramp if end <= start.
      const bool ramp = cfg.depth_static_fade_end > cfg.depth_static_fade_start;
      const float fa = ramp ? static_cast<float>(cfg.depth_static_fade_start) : kFar;
      const float f_inv = ramp ? static_cast<float>(1.0 / (cfg.depth_static_fade_end - cfg.depth_static_fade_start)) : 0.0f;
      const float sf_far = fixed ? static_cast<float>(cfg.depth_static_far_subpixel) : 0.0f;
      for (std::size_t i = 0; i < n; ++i) {
        const float z = tz[i] < kFar ? tz[i] : kFar;
        const float zk = z - knee;  // computed, then selected: a conditional subtraction would not vectorise
        const float beyond = zk > 0.0f ? zk : 0.0f;
        const float fr = (z - fa) * f_inv;  // clamped by selects, so that the loop vectorises
        const float fc = fr > 0.0f ? (fr < 1.0f ? fr : 1.0f) : 0.0f;
        const float grown = s1 * beyond;
        const float dn = fb / z + (s0 + (1.0f - rsel) * grown + s2 * sec[i]) * e[i] + rsel * grown * er[i] +
                         (sf + (sf_far - sf) * fc) * fp[i];
        // Round to the nearest step by truncation (dn >= 0 where it matters; negative
        // disparities truncate to 0 and are dropped).
        const float q = static_cast<float>(static_cast<int>(dn * inv_step + 0.5f)) * step;
        const float d = qsel * q + (1.0f - qsel) * dn;  // exact either way; a branch would not vectorise
        // Unconditional division (a conditional one would not vectorise under trapping
        // maths): a disparity that is not positive gives a depth far beyond max_range.
        const float d_safe = d > 1e-6f ? d : 1e-6f;
        const float zn = fb / d_safe;
        const int returns = (mat[i] == kFelt) | (mat[i] >= kWall);
        const int valid = returns & (drop[i] == 0) & (zn >= zmin) & (zn <= zmax);
        const float qz = zn * units + 0.5f;
        const float q_max = qz < 65535.0f ? qz : 65535.0f;
        const float q_valid = valid ? q_max : 0.0f;
        dst[i] = static_cast<std::uint16_t>(static_cast<int>(q_valid));
      }
    } else {
      const float k = static_cast<float>(depth_k);
      const float k1 = static_cast<float>(depth_k * cfg.depth_subpixel_slope / camera.subpixel);
      for (std::size_t i = 0; i < n; ++i) {
        const float z = tz[i];
        const float zk = z - knee;  // computed, then selected: a conditional subtraction would not vectorise
        const float beyond = zk > 0.0f ? zk : 0.0f;
        const float zn = z + (k + k1 * beyond) * z * z * e[i];
        const int returns = (mat[i] == kFelt) | (mat[i] >= kWall);
        const int valid = returns & (drop[i] == 0) & (zn >= zmin) & (zn <= zmax);
        // Ternaries, not std::min, and no early exit: so that this loop vectorises.
        const float q = zn * units + 0.5f;
        const float q_max = q < 65535.0f ? q : 65535.0f;
        const float q_valid = valid ? q_max : 0.0f;
        dst[i] = static_cast<std::uint16_t>(static_cast<int>(q_valid));
      }
    }

    // Random holes: geometric gaps between them, so that a 0.5 % rate costs ~1500 draws, not 300 000.
    const double ph = cfg.hole_probability;
    if (ph >= 1.0) {
      std::fill(out.z.begin(), out.z.end(), std::uint16_t{0});
    } else if (ph > 0.0) {
      const double inv_log_q = 1.0 / std::log1p(-ph);
      std::size_t i = 0;
      while (true) {
        const double gap = std::floor(std::log1p(-rng.uniform()) * inv_log_q);
        if (gap >= static_cast<double>(n - i)) break;
        i += static_cast<std::size_t>(gap);
        dst[i] = 0;
        ++i;
        if (i >= n) break;
      }
    }

    // Clusters of holes: discs at geometric gaps, each of min + exponential(mean - min) pixels.
    const double pc = cfg.hole_cluster_rate * 1e-6;
    if (pc > 0.0) {
      const double inv_log_q = 1.0 / std::log1p(-std::min(pc, 0.5));
      const double extra = cfg.hole_cluster_mean_pixels - cfg.hole_cluster_min_pixels;
      std::size_t i = 0;
      while (true) {
        const double gap = std::floor(std::log1p(-rng.uniform()) * inv_log_q);
        if (gap >= static_cast<double>(n - i)) break;
        i += static_cast<std::size_t>(gap);
        const double area = cfg.hole_cluster_min_pixels - extra * std::log1p(-rng.uniform());
        const double r = std::sqrt(area / 3.14159265358979323846);
        const int rad = static_cast<int>(r);
        const int cu = static_cast<int>(i % uW), cv = static_cast<int>(i / uW);
        for (int dv = -rad; dv <= rad; ++dv)
          for (int du = -rad; du <= rad; ++du) {
            const int uu = cu + du, vv = cv + dv;
            if (uu < 0 || uu >= W || vv < 0 || vv >= H || du * du + dv * dv > r * r) continue;
            dst[static_cast<std::size_t>(vv) * uW + static_cast<std::size_t>(uu)] = 0;
          }
        ++i;
        if (i >= n) break;
      }
    }
  }

  // Ball shadows in colour row v: a felt or floor pixel whose ground point g sees a ball
  // between it and the light (the line g + s light_W, s > 0, passes within R of its centre
  // at the row's instant) keeps the ambient share of its colour.
  void shadeRow(int v) {
    const Imager& im = imagers[1];
    const Vec3& o = im.o_W;
    const Vec3& row = im.row_term[static_cast<std::size_t>(v)];
    const double tau = rowTime(v);
    const double R2 = ballRadius * ballRadius;
    for (const BallObj& b : balls) {
      const PixelRect& r = b.shadow;
      if (v < r.v0 || v > r.v1) continue;
      const Vec3 c = b.c_W + tau * b.v_W;
      for (int u = r.u0; u <= r.u1; ++u) {
        const std::uint8_t m = row_mat[static_cast<std::size_t>(u)];
        if (m != kFelt && m != kFloor) continue;
        const Vec3 g = o + static_cast<double>(row_t[static_cast<std::size_t>(u)]) * (im.col_term[static_cast<std::size_t>(u)] + row);
        const Vec3 w = c - g;
        const double s = w.dot(light_W);
        if (s > 0.0 && w.squaredNorm() - s * s < R2) row_shade[static_cast<std::size_t>(u)] = shadow_shade;
      }
    }
  }

  void renderColor(Rng& bits, ColorImage& out) {
    const int W = camera.color.width;
    const int H = camera.color.height;
    const std::size_t n = 3u * static_cast<std::size_t>(W);
    float* __restrict f = row_bgr.data();
    float* __restrict e = row_noise.data();
    // Highlights only where balls are: the union of their colour bounds.
    PixelRect sr{W, -1, H, -1};
    if (specular_on)
      for (const BallObj& b : balls) {
        const PixelRect& r = b.rect[1];
        if (r.u0 > r.u1 || r.v0 > r.v1) continue;
        sr = {std::min(sr.u0, r.u0), std::max(sr.u1, r.u1), std::min(sr.v0, r.v0), std::max(sr.v1, r.v1)};
      }
    const float g0 = static_cast<float>(channel_gain[0]), g1 = static_cast<float>(channel_gain[1]),
                g2 = static_cast<float>(channel_gain[2]);
    for (int v = 0; v < H; ++v) {
      float* spec = v >= sr.v0 && v <= sr.v1 ? row_spec.data() : nullptr;
      if (spec != nullptr) std::fill(spec + sr.u0, spec + sr.u1 + 1, 0.0f);
      castRow(1, v, row_t.data(), row_mat.data(), row_id.data(), row_shade.data(), row_alpha.data(), row_bg_mat.data(),
              row_bg_shade.data(), &row_partial, spec);
      if (shadows_on) shadeRow(v);
      for (int u = 0; u < W; ++u) {
        const auto& c = frame_bgr[row_mat[static_cast<std::size_t>(u)]];
        const float s = row_shade[static_cast<std::size_t>(u)];
        f[3 * u] = c[0] * s;
        f[3 * u + 1] = c[1] * s;
        f[3 * u + 2] = c[2] * s;
      }
      // The highlight: white light, through the same channel gains.
      if (spec != nullptr) {
        for (int u = sr.u0; u <= sr.u1; ++u) {
          const float x = spec[u];
          f[3 * u] += g0 * x;
          f[3 * u + 1] += g1 * x;
          f[3 * u + 2] += g2 * x;
        }
      }
      // Where a moving ball covered a pixel for part of the exposure: its colour over what it passed.
      for (const int u : row_partial) {
        const std::size_t i = static_cast<std::size_t>(u);
        const float a = row_alpha[i];
        if (a >= 1.0f) continue;  // drawn over since
        const auto& cb = frame_bgr[row_bg_mat[i]];
        const float sb = row_bg_shade[i];
        for (std::size_t ch = 0; ch < 3; ++ch) f[3 * i + ch] = a * f[3 * i + ch] + (1.0f - a) * (cb[ch] * sb);
      }
      drawTable(e, n, color_noise_table.data(), bits);
      std::uint8_t* __restrict px = out.at(0, v);
      // Round to the nearest DN and clamp to 0..255 by adding 0.5 and truncating: std::nearbyint
      // is a library call on baseline x86-64 and would cost milliseconds a frame.
      for (std::size_t i = 0; i < n; ++i) {
        const float x = f[i] + e[i] + 0.5f;
        const float c = x < 0.0f ? 0.0f : (x > 255.0f ? 255.0f : x);  // ternaries, not std::clamp: they vectorise
        px[i] = static_cast<std::uint8_t>(static_cast<int>(c));
      }
    }
  }
};

D435Renderer::D435Renderer(const CameraConfig& camera, const SimConfig& sim)
    : impl_(std::make_unique<Impl>(camera, sim)) {}
D435Renderer::~D435Renderer() = default;
double D435Renderer::lastColorShift() const { return impl_->color_shift; }
std::array<double, 3> D435Renderer::lastColorGains() const { return impl_->channel_gain; }
D435Renderer::D435Renderer(D435Renderer&&) noexcept = default;
D435Renderer& D435Renderer::operator=(D435Renderer&&) noexcept = default;

void D435Renderer::render(const Scene& scene, double t_exposure, std::int64_t frame_number, Rng& rng,
                          RgbdFrame& out) {
  Impl& m = *impl_;
  m.ballRadius = scene.ball_radius;
  m.beginFrame(t_exposure, rng);
  m.prepare(scene);
  const CameraConfig& c = m.camera;
  out.camera = c.name;
  out.frame_number = frame_number;
  out.t_exposure = t_exposure;
  out.color_intrinsics = c.color;
  out.depth_intrinsics = c.depth;
  out.depth_scale = 0.001;
  out.X_color_depth = c.X_color_depth();
  if (out.color.width != c.color.width || out.color.height != c.color.height ||
      out.color.bgr.size() != static_cast<std::size_t>(c.color.width) * static_cast<std::size_t>(c.color.height) * 3u)
    out.color.resize(c.color.width, c.color.height);
  if (out.depth.width != c.depth.width || out.depth.height != c.depth.height ||
      out.depth.z.size() != static_cast<std::size_t>(c.depth.width) * static_cast<std::size_t>(c.depth.height))
    out.depth.resize(c.depth.width, c.depth.height);
  Rng bits(rng.next());  // a stream of its own for the per-pixel noise
  m.renderDepth(rng, bits, out.depth);
  m.renderColor(bits, out.color);
}

RgbdCamera::RgbdCamera(const CameraConfig& camera, const VisionConfig& vision, const SimConfig& sim, Rng rng,
                       const CameraConfig* true_camera)
    : camera_(camera), renderer_(true_camera ? *true_camera : camera, sim), detector_(camera, vision), rng_(rng) {}

DetectionFrame RgbdCamera::capture(const Scene& scene, double t_exposure, std::int64_t frame_number) {
  renderer_.render(scene, t_exposure, frame_number, rng_, frame_);
  DetectionFrame d = detector_.detect(frame_);
  d.camera = camera_.name;
  d.frame_number = frame_number;
  d.t_exposure = t_exposure;
  return d;
}

SimFrameSource::SimFrameSource(const CameraConfig& camera, const SimConfig& sim, std::function<Scene(double)> scene_at,
                               Rng rng, double t0, std::int64_t max_frames)
    : camera_(camera), renderer_(camera, sim), scene_at_(std::move(scene_at)), rng_(rng), t0_(t0),
      max_frames_(max_frames) {}

FrameStatus SimFrameSource::next(RgbdFrame& frame, std::string& message) {
  if (max_frames_ >= 0 && frame_number_ >= max_frames_) {
    message = "simulated camera '" + camera_.name + "': all " + std::to_string(max_frames_) + " frames delivered";
    return FrameStatus::EndOfStream;
  }
  const double t = t0_ + static_cast<double>(frame_number_) / camera_.rate;
  const Scene scene = scene_at_(t);
  if (scene.balls == nullptr) {
    message = "simulated camera '" + camera_.name + "': the scene callback gave no ball list at t = " + std::to_string(t);
    return FrameStatus::Error;
  }
  renderer_.render(scene, t, frame_number_++, rng_, frame);
  return FrameStatus::Ok;
}

} // namespace gk
