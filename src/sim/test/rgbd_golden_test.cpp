// The ideal renderer's frames, byte for byte: every realism key added after issue 15's
// depth work defaults to off, and off must render exactly what the renderer rendered before.
#include "gk/sim/rgbd_camera.hpp"
#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <vector>

namespace gk {
namespace {

using test::ballAt;
using test::sceneOf;

// FNV-1a, 64 bits, over the colour bytes then the depth values' bytes of `frames`.
std::uint64_t hashFrames(const std::vector<RgbdFrame>& frames) {
  std::uint64_t h = 14695981039346656037ull;
  const auto add = [&h](std::uint8_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  for (const RgbdFrame& f : frames) {
    for (const std::uint8_t b : f.color.bgr) add(b);
    for (const std::uint16_t z : f.depth.z) {
      add(static_cast<std::uint8_t>(z & 0xFFu));
      add(static_cast<std::uint8_t>(z >> 8));
    }
  }
  return h;
}

// Three consecutive 60 fps frames of a scene with a still ball, a moving one, an arm box
// and a thrower's hand, rendered by one renderer from one Rng.
std::uint64_t renderHash(const SimConfig& sim) {
  const CameraConfig cam;
  std::vector<BallState> balls{ballAt(BallColor::Green, 0.8, 0.1), ballAt(BallColor::Orange, 1.5, -0.2),
                               ballAt(BallColor::Blue, 2.2, 0.4)};
  balls[1].v = Vec2(-2.5, 1.0);
  std::vector<GroundBox> boxes{{{0.1, 0.0}, 0.3, {0.08, 0.02}, 0.09, 0.02},
                               {{2.2, 0.5}, 0.2, {0.055, 0.045}, 0.065, 0.0}};
  D435Renderer r(cam, sim);
  Rng rng(7);
  std::vector<RgbdFrame> frames(3);
  for (int i = 0; i < 3; ++i) r.render(sceneOf(balls, boxes), i / 60.0, i, rng, frames[static_cast<std::size_t>(i)]);
  return hashFrames(frames);
}

// The built-in defaults (the ideal preset) render as they did before the colour-realism keys.
TEST(D435RendererGolden, IdealFramesUnchanged) {
  const SimConfig plain;
  SimConfig dressed;
  dressed.render.walls = true;
  dressed.render.sun_patches = 3;
  // And the measured renderer's depth, exposure blur and rolling shutter, with the colour keys off.
  SimConfig measured = test::realisticSim();
  const RenderConfig off;
  measured.render.specular = off.specular;
  measured.render.ball_shadows = off.ball_shadows;
  measured.render.skin_bgr = off.skin_bgr;
  measured.render.distractors = off.distractors;
  measured.render.gain_spread = off.gain_spread;
  measured.render.white_balance_spread = off.white_balance_spread;
  measured.render.gain_drift = off.gain_drift;
  measured.render.white_balance_drift = off.white_balance_drift;
  measured.render.color_time_offset = off.color_time_offset;
  measured.render.color_time_offset_spread = off.color_time_offset_spread;
  measured.render.unpaired_probability = off.unpaired_probability;
  // The measured depth of session 23, before the range-grown field, the fixed pattern's fade
  // and the near side's own edge probability: with them off and that session's fit, the
  // same bytes.
  SimConfig s23 = measured;
  s23.render.depth_range_correlation_px = 0.0;
  s23.render.depth_static_fade_start = 0.0;
  s23.render.depth_static_fade_end = 0.0;
  s23.render.depth_noise_correlation_px = 3.2;
  s23.render.depth_subpixel_slope = 0.044;
  s23.render.edge_invalid_probability = 0.65;
  s23.render.edge_near_invalid_probability = -1.0;
  s23.render.edge_flying_probability = 0.35;
  // And before the fixed pattern and the incidence term (session 22).
  SimConfig before = s23;
  before.render.depth_static_subpixel = 0.0;
  before.render.depth_subpixel_incidence = 0.0;
  before.render.depth_subpixel_slope = 0.049;
  before.render.depth_subpixel_knee = 0.5;
  const std::uint64_t a = renderHash(plain), b = renderHash(dressed), c = renderHash(measured),
                      d = renderHash(before), e = renderHash(s23);
  std::printf("hashes: 0x%016llx 0x%016llx 0x%016llx 0x%016llx 0x%016llx\n", static_cast<unsigned long long>(a),
              static_cast<unsigned long long>(b), static_cast<unsigned long long>(c),
              static_cast<unsigned long long>(d), static_cast<unsigned long long>(e));
  EXPECT_EQ(a, 0xf7a4c4355624bbeeull);
  EXPECT_EQ(b, 0xd2b26716d3c05dbcull);
  EXPECT_EQ(c, 0x48146b41f8992d39ull);
  EXPECT_EQ(d, 0x33dd008f3734ce01ull);
  EXPECT_EQ(e, 0xce14c7f8ec2caf85ull);
}

} // namespace
} // namespace gk
