// The rendered colour image's realism (issue 15): ball highlights and shadows, the camera's
// gain and white balance, skin and distractors near a ball's hue, the colour-depth offset
// and unpaired frames.
#include "gk/config/config.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../../vision/hsv.hpp"

namespace gk {
namespace {

using test::quietSim;
using test::renderOnce;
using test::ballAt;
using test::sceneOf;
using detail::bgrToHsv;
using detail::Hsv;

Vec3 unit(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]).normalized(); }

// Where colour pixel (u, v)'s ray meets the ground (frame W).
Vec3 groundPoint(const CameraConfig& cam, double u, double v) {
  const Iso3 X = cam.X_W_color();
  const Vec3 d = X.linear() * Vec3((u - cam.color.cx) / cam.color.fx, (v - cam.color.cy) / cam.color.fy, 1.0);
  return X.translation() + (-X.translation().z() / d.z()) * d;
}

int sumDiff(const std::uint8_t* a, const std::uint8_t* b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// The highlight is a small spot of near-white on the ball, centred where the normal is the
// half vector between the light and the camera, and it leaves the ball's HSV range.
TEST(D435RendererColour, SpecularSpotSitsWhereTheHalfVectorPredicts) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  const std::vector<BallState> one{ballAt(BallColor::Green, 1.0, 0.1)};
  const RgbdFrame matte = renderOnce(cam, sim, sceneOf(one));
  sim.render.specular = 1.0;
  sim.render.shininess = 60.0;
  const RgbdFrame glossy = renderOnce(cam, sim, sceneOf(one));
  EXPECT_EQ(matte.depth.z, glossy.depth.z);  // colour only

  // The surface point whose normal is the half vector towards the camera (fixed-point iteration).
  const double R = sim.ball.radius;
  const Vec3 c(1.0, 0.1, R), L = unit(sim.render.light_direction), o = cam.X_W_color().translation();
  Vec3 n = (L + (o - c).normalized()).normalized();
  for (int i = 0; i < 10; ++i) n = (L + (o - (c + R * n)).normalized()).normalized();
  const Vec2 uv = cam.color.project(cam.X_W_color().inverse() * (c + R * n));

  int best = -1, bu = 0, bv = 0, lit = 0, ball = 0;
  double su = 0.0, sv = 0.0, sw = 0.0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const int d = sumDiff(glossy.color.at(u, v), matte.color.at(u, v));
      const int h = matte.color.at(u, v)[1];  // green channel: the ball
      if (h > 60) ++ball;
      if (d == 0) continue;
      su += d * u;
      sv += d * v;
      sw += d;
      if (d > 3 * 128) ++lit;
      if (d > best) {
        best = d;
        bu = u;
        bv = v;
      }
    }
  ASSERT_GT(best, 0);
  EXPECT_NEAR(su / sw, uv.x(), 1.0);
  EXPECT_NEAR(sv / sw, uv.y(), 1.0);
  EXPECT_NEAR(bu, uv.x(), 1.5);
  EXPECT_NEAR(bv, uv.y(), 1.5);
  // Saturated towards white at its centre: out of the green range; and small.
  const std::uint8_t* p = glossy.color.at(bu, bv);
  EXPECT_GE(std::min({p[0], p[1], p[2]}), 200);
  const Hsv x = bgrToHsv(p[0], p[1], p[2]);
  EXPECT_FALSE(DetectorConfig{}.green.contains(x.h, x.s, x.v));
  EXPECT_GT(lit, 0);
  EXPECT_LT(lit, ball / 10);
}

// A ball's shadow darkens the felt to the ambient share of its colour, inside the ellipse
// the ball casts along the light (its centre displaced from the ball's foot away from the
// light by R / tan(elevation)), and nothing else changes.
TEST(D435RendererColour, ShadowDarkensFeltAwayFromTheLightOnly) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  sim.render.felt_bgr = {90.0, 100.0, 110.0};  // brighter than the asphalt, so that 1 DN rounding is small
  sim.render.light_direction = {0.0, 1.0, 0.6};  // low, from the left: a long shadow to the right, in view
  const std::vector<BallState> one{ballAt(BallColor::Blue, 0.7, -0.1)};
  const RgbdFrame lit = renderOnce(cam, sim, sceneOf(one));
  sim.render.ball_shadows = true;
  const RgbdFrame shadowed = renderOnce(cam, sim, sceneOf(one));
  EXPECT_EQ(lit.depth.z, shadowed.depth.z);

  const Vec3 L = unit(sim.render.light_direction);
  const double a = sim.render.ambient;
  const double factor = a / (a + (1.0 - a) * L.z());
  const double R = sim.ball.radius;
  const Vec2 expected = Vec2(0.7, -0.1) - (R / L.z()) * L.head<2>();
  int n = 0;
  Vec2 mean(0.0, 0.0);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* p = shadowed.color.at(u, v);
      const std::uint8_t* q = lit.color.at(u, v);
      if (sumDiff(p, q) == 0) continue;
      ++n;
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(q[k], static_cast<int>(sim.render.felt_bgr[static_cast<std::size_t>(k)] + 0.5)) << "not felt: " << u << "," << v;
        EXPECT_NEAR(p[k], factor * q[k], 1.0);
      }
      const Vec3 g = groundPoint(cam, u, v);
      mean += g.head<2>();
      // The ray from g towards the light passes within R (and a pixel's footprint) of the centre.
      const Vec3 w = Vec3(0.7, -0.1, R) - g;
      EXPECT_LT(std::sqrt(w.squaredNorm() - w.dot(L) * w.dot(L)), R + 0.002);
    }
  ASSERT_GT(n, 100);
  mean /= n;
  // The ball hides a part of its shadow from the camera, so the visible part's mean is near,
  // not at, the ellipse's centre; it is well away from the ball's foot, away from the light.
  EXPECT_LT((mean - expected).norm(), 0.5 * R);
  EXPECT_LT((mean - Vec2(0.7, -0.1)).dot(L.head<2>().normalized()), -0.5 * (R / L.z()) * L.head<2>().norm());
}

// The run's gain and white balance stay within their configured spreads, are the same for a
// seed whatever is rendered and differ between seeds; the frames' pixels carry them.
TEST(D435RendererColour, RunGainsWithinSpreadAndFromTheSeed) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  sim.render.felt_bgr = {90.0, 100.0, 110.0};
  sim.render.gain_spread = 0.1;
  sim.render.white_balance_spread = 0.05;
  const std::vector<BallState> none;
  std::vector<std::array<double, 3>> seen;
  for (int seed = 1; seed <= 20; ++seed) {
    sim.seed = seed;
    D435Renderer r(cam, sim);
    Rng rng(99);
    RgbdFrame f;
    r.render(sceneOf(none), 0.0, 0, rng, f);
    const std::array<double, 3> g = r.lastColorGains();
    EXPECT_LE(std::abs(g[1] - 1.0), 0.1);
    EXPECT_LE(std::abs(g[0] / g[1] - 1.0), 0.05 + 1e-12);
    EXPECT_LE(std::abs(g[2] / g[1] - 1.0), 0.05 + 1e-12);
    r.render(sceneOf(none), 1.0, 1, rng, f);
    EXPECT_EQ(r.lastColorGains(), g);  // no drift configured: constant over the run
    // A felt pixel carries the gains.
    const std::uint8_t* p = f.color.at(320, 470);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(p[k], sim.render.felt_bgr[k] * g[k], 0.5 + 1e-6);
    for (const auto& s : seen) EXPECT_NE(s, g);
    seen.push_back(g);
  }
  sim.seed = 3;
  EXPECT_EQ(D435Renderer(cam, sim).lastColorGains(), D435Renderer(cam, sim).lastColorGains());
}

// The drift is a first-order random walk: standard deviation as configured, correlation
// exp(-lag / drift_time), the same sequence for the same seed and Rng.
TEST(D435RendererColour, GainDriftHasConfiguredSpreadAndTimeConstant) {
  CameraConfig cam;
  cam.color = Intrinsics{64, 48, 61.3, 61.3, 32.0, 24.0};  // small: only the gains matter here
  cam.depth = Intrinsics{64, 48, 39.0, 39.0, 32.0, 24.0};
  SimConfig sim = quietSim();
  sim.render.gain_drift = 0.03;
  sim.render.white_balance_drift = 0.02;
  sim.render.drift_time = 0.5;
  const std::vector<BallState> none;
  const auto run = [&](std::uint64_t seed) {
    D435Renderer r(cam, sim);
    Rng rng(seed);
    RgbdFrame f;
    std::vector<std::array<double, 3>> g;
    for (int i = 0; i < 6000; ++i) {
      r.render(sceneOf(none), i / 60.0, i, rng, f);
      g.push_back(r.lastColorGains());
    }
    return g;
  };
  const auto a = run(5);
  EXPECT_EQ(a, run(5));
  EXPECT_NE(a, run(6));
  // Overall gain = green; blue / green is the blue walk's.
  double s = 0.0, s2 = 0.0, sb = 0.0, sb2 = 0.0, lag = 0.0;
  const std::size_t n = a.size(), k = 30;  // 30 frames = 0.5 s = one time constant
  for (std::size_t i = 0; i < n; ++i) {
    const double x = a[i][1] - 1.0, y = a[i][0] / a[i][1] - 1.0;
    s += x;
    s2 += x * x;
    sb += y;
    sb2 += y * y;
    if (i + k < n) lag += x * (a[i + k][1] - 1.0);
  }
  const double N = static_cast<double>(n);
  const double sd = std::sqrt(s2 / N - (s / N) * (s / N));
  EXPECT_NEAR(sd, 0.03, 0.006);
  EXPECT_NEAR(std::sqrt(sb2 / N - (sb / N) * (sb / N)), 0.02, 0.004);
  EXPECT_NEAR(lag / static_cast<double>(n - k) / (s2 / N), std::exp(-1.0), 0.12);
}

// Colour exposed color_time_offset after depth: a moving ball's colour image is where the
// ball is then (v * offset further on), its depth image where it is at t_exposure.
TEST(D435RendererColour, ColourOffsetMovesTheColourBallByVelocityTimesOffset) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  std::vector<BallState> moving{ballAt(BallColor::Orange, 1.0, 0.0)};
  moving[0].v = Vec2(-1.0, 3.0);
  const RgbdFrame paired = renderOnce(cam, sim, sceneOf(moving));
  sim.render.color_time_offset = 0.01;
  const RgbdFrame offset = renderOnce(cam, sim, sceneOf(moving));
  std::vector<BallState> later{ballAt(BallColor::Orange, 1.0 - 0.01, 0.03)};  // p + v * 0.01, still
  sim.render.color_time_offset = 0.0;
  const RgbdFrame moved = renderOnce(cam, sim, sceneOf(later));
  EXPECT_EQ(offset.depth.z, paired.depth.z);
  int differ = 0;
  for (std::size_t i = 0; i < offset.color.bgr.size(); ++i)
    differ += std::abs(offset.color.bgr[i] - moved.color.bgr[i]) > 1 ? 1 : 0;
  EXPECT_LE(differ, 3);  // the same image up to rounding at the silhouette
  EXPECT_NE(offset.color.bgr, paired.color.bgr);
}

// With unpaired_probability p, a fraction p of the frames show the colour frame one period
// earlier; the others the paired one.
TEST(D435RendererColour, UnpairedFramesAtTheConfiguredRate) {
  CameraConfig cam;
  cam.color = Intrinsics{64, 48, 61.3, 61.3, 32.0, 24.0};
  cam.depth = Intrinsics{64, 48, 39.0, 39.0, 32.0, 24.0};
  SimConfig sim = quietSim();
  sim.render.unpaired_probability = 0.1;
  sim.render.color_time_offset = 0.002;
  D435Renderer r(cam, sim);
  Rng rng(8);
  RgbdFrame f;
  const std::vector<BallState> none;
  const int n = 5000;
  int unpaired = 0;
  for (int i = 0; i < n; ++i) {
    r.render(sceneOf(none), i / cam.rate, i, rng, f);
    const double s = r.lastColorShift();
    if (std::abs(s - (0.002 - 1.0 / cam.rate)) < 1e-12) ++unpaired;
    else EXPECT_DOUBLE_EQ(s, 0.002);
  }
  const double sd = std::sqrt(n * 0.1 * 0.9);
  EXPECT_NEAR(unpaired, 0.1 * n, 4.0 * sd);
}

// The per-run colour-depth offset is drawn once from sim.seed (colourTimeOffset), the same
// for the renderer and the detection-level model: within the spread, fixed by the seed.
TEST(D435RendererColour, RunOffsetIsTheSeedsAndSharedWithTheModel) {
  CameraConfig cam;
  cam.color = Intrinsics{64, 48, 61.3, 61.3, 32.0, 24.0};
  cam.depth = Intrinsics{64, 48, 39.0, 39.0, 32.0, 24.0};
  SimConfig sim = quietSim();
  sim.render.color_time_offset_spread = 0.0083;
  const std::vector<BallState> none;
  std::vector<double> offsets;
  for (const int seed : {1, 2, 3}) {
    sim.seed = seed;
    D435Renderer r(cam, sim);
    Rng rng(4);
    RgbdFrame f;
    r.render(sceneOf(none), 0.0, 0, rng, f);
    EXPECT_DOUBLE_EQ(r.lastColorShift(), colourTimeOffset(sim));
    EXPECT_DOUBLE_EQ(colourTimeOffset(sim), colourTimeOffset(sim));
    EXPECT_LE(std::abs(colourTimeOffset(sim)), 0.0083);
    offsets.push_back(colourTimeOffset(sim));
  }
  EXPECT_NE(offsets[0], offsets[1]);
  EXPECT_NE(offsets[1], offsets[2]);
  sim.render.color_time_offset_spread = 0.0;
  sim.render.color_time_offset = 0.0083;
  EXPECT_DOUBLE_EQ(colourTimeOffset(sim), 0.0083);
}

// An unpaired frame's colour shows a moving ball one frame period back along its path.
TEST(D435RendererColour, UnpairedFrameShowsTheBallOnePeriodEarlier) {
  const CameraConfig cam;
  SimConfig sim = quietSim();
  sim.render.unpaired_probability = 1.0;
  std::vector<BallState> moving{ballAt(BallColor::Green, 1.2, 0.1)};
  moving[0].v = Vec2(-3.0, 0.0);
  const RgbdFrame f = renderOnce(cam, sim, sceneOf(moving));
  sim.render.unpaired_probability = 0.0;
  const std::vector<BallState> earlier{ballAt(BallColor::Green, 1.2 + 3.0 / cam.rate, 0.1)};
  const RgbdFrame g = renderOnce(cam, sim, sceneOf(earlier));
  int differ = 0;
  for (std::size_t i = 0; i < f.color.bgr.size(); ++i) differ += std::abs(f.color.bgr[i] - g.color.bgr[i]) > 1 ? 1 : 0;
  EXPECT_LE(differ, 3);
}

// A thrower's hand (BoxSurface::Skin) is drawn in skin_bgr: in light skin its hue is inside
// the orange range and its saturation below the orange minimum.
// By default it is the arm's grey, as before.
TEST(D435RendererColour, HandIsSkinColouredNearTheOrangeHue) {
  const CameraConfig cam;
  const std::vector<BallState> none;
  const GroundBox hand{{1.0, 0.0}, 0.0, {0.055, 0.045}, 0.065, 0.0, BoxSurface::Skin};
  GroundBox plastic = hand;
  plastic.surface = BoxSurface::Plastic;
  const Vec3 top(1.0, 0.0, 0.065);
  const Vec2 uv = cam.color.project(cam.X_W_color().inverse() * top);
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y())) + 2;
  SimConfig sim = quietSim();
  const RgbdFrame grey = renderOnce(cam, sim, sceneOf(none, {hand}));
  const RgbdFrame arm = renderOnce(cam, sim, sceneOf(none, {plastic}));
  EXPECT_EQ(grey.color.bgr, arm.color.bgr);
  sim.render.skin_bgr = {130.0, 150.0, 194.0};  // the ColorChecker's light skin, the realistic preset's
  const RgbdFrame skin = renderOnce(cam, sim, sceneOf(none, {hand}));
  const std::uint8_t* p = skin.color.at(u, v);
  const Hsv x = bgrToHsv(p[0], p[1], p[2]);
  const HsvRange orange = DetectorConfig{}.orange;
  EXPECT_GE(x.h, orange.h_min);
  EXPECT_LE(x.h, orange.h_max);
  EXPECT_LT(x.s, orange.s_min);
  EXPECT_GT(x.s, 40);
}

// Distractors stand on the felt where the colour camera sees them, inside the detector's
// volume, in distractor_bgr; their places come from sim.seed.
TEST(D435RendererColour, DistractorsInsideTheVolumeNearTheOrangeHue) {
  const CameraConfig cam;
  const VisionConfig vision;
  SimConfig sim = quietSim();
  const std::vector<BallState> none;
  const RgbdFrame empty = renderOnce(cam, sim, sceneOf(none));
  sim.render.distractors = 3;
  const RgbdFrame with = renderOnce(cam, sim, sceneOf(none));
  sim.seed = 2;
  const RgbdFrame other = renderOnce(cam, sim, sceneOf(none));
  EXPECT_NE(with.color.bgr, other.color.bgr);
  EXPECT_EQ(other.color.bgr, renderOnce(cam, sim, sceneOf(none)).color.bgr);
  int pixels = 0, warm = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* p = with.color.at(u, v);
      if (sumDiff(p, empty.color.at(u, v)) == 0) continue;
      ++pixels;
      const Hsv x = bgrToHsv(p[0], p[1], p[2]);
      if (x.h >= vision.detector.orange.h_min && x.h <= vision.detector.orange.h_max && x.s < vision.detector.orange.s_min)
        ++warm;
    }
  EXPECT_GT(pixels, 3 * 100);
  EXPECT_GT(warm, pixels * 9 / 10);
  // Their depth points: in the volume mask.
  const Iso3 X = cam.X_WC();
  int points = 0, inside = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint16_t z = with.depth.at(u, v);
      if (z == empty.depth.at(u, v) || z == 0) continue;
      const double zm = z * 0.001;
      const Vec3 p = X * Vec3((u - cam.depth.cx) / cam.depth.fx * zm, (v - cam.depth.cy) / cam.depth.fy * zm, zm);
      ++points;
      inside += vision.volume.contains(p) ? 1 : 0;
    }
  EXPECT_GT(points, 100);
  EXPECT_GT(inside, points * 95 / 100);
}

// Every colour-realism key rejects a value out of its range, naming the key.
TEST(D435RendererColour, BadKeysAreNamed) {
  for (const std::string key : {"sim.render.specular=-1", "sim.render.shininess=0", "sim.render.gain_spread=1.5",
                                "sim.render.white_balance_drift=2", "sim.render.drift_time=0",
                                "sim.render.color_time_offset=0.5", "sim.render.unpaired_probability=1.5",
                                "sim.render.distractors=-1", "sim.render.skin_bgr=[300, 0, 0]"}) {
    try {
      (void)loadConfigFromString("", "test", {key});
      ADD_FAILURE() << key << " accepted";
    } catch (const std::exception& e) {
      const std::string name = key.substr(0, key.find('='));
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

} // namespace
} // namespace gk
