#include "gk/sim/depth_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gk/common/rng.hpp"

namespace gk {
namespace {

const Intrinsics kK{640, 480, 390.43, 390.43, 331.39, 242.19};
constexpr double kScale = 0.0001;  // 0.1 mm depth units, so that rounding is negligible

// A plane 1 m ahead, tilted, with independent Gaussian noise of `sigma` metres.
DepthImage noisyPlane(double sigma, Rng& rng) {
  DepthImage d;
  d.resize(kK.width, kK.height);
  for (int v = 0; v < kK.height; ++v)
    for (int u = 0; u < kK.width; ++u) {
      const double x = (u - kK.cx) / kK.fx, y = (v - kK.cy) / kK.fy;
      const double z = 1.0 / (1.0 + 0.2 * x + 0.1 * y) + sigma * rng.normal();
      d.at(u, v) = static_cast<std::uint16_t>(std::lround(z / kScale));
    }
  return d;
}

// Plane-residual, temporal and patch σ find independent noise's σ, and no correlation.
TEST(DepthStats, IndependentNoiseOnAPlane) {
  Rng rng(7);
  const DepthImage a = noisyPlane(0.004, rng), b = noisyPlane(0.004, rng);
  const DepthStats s = computeDepthStats({&a, &b}, kK, kScale);
  const DepthBinStats& bin = s.bins[2];  // 0.95-1.30 m
  ASSERT_GT(bin.blocks, 100);
  EXPECT_NEAR(bin.sigma_plane, 0.004, 0.0003);
  EXPECT_NEAR(bin.sigma_temporal, 0.004, 0.0002);
  EXPECT_NEAR(bin.lag1, 0.0, 0.05);
  EXPECT_NEAR(bin.lag1_temporal, 0.0, 0.03);
  // A patch of N independent pixels: σ / √N.
  ASSERT_GT(bin.patches, 50);
  EXPECT_NEAR(bin.sigma_patch, 0.004 / std::sqrt(static_cast<double>(bin.patch_pixels)), 0.0001);
  EXPECT_EQ(s.hole_fraction, 0.0);
  EXPECT_EQ(s.edges.steps, 0);
}

// Holes: the fraction on smooth surfaces and the share in clusters of >= 20 pixels.
TEST(DepthStats, CountsHoleClusters) {
  Rng rng(8);
  DepthImage a = noisyPlane(0.001, rng);
  for (int v = 200; v < 205; ++v)
    for (int u = 300; u < 306; ++u) a.at(u, v) = 0;  // one cluster of 30
  for (int k = 0; k < 10; ++k) a.at(100 + 20 * k, 300) = 0;  // ten single holes
  const DepthStats s = computeDepthStats({&a}, kK, kScale);
  ASSERT_GT(s.smooth_pixels, 200000);
  EXPECT_NEAR(s.hole_fraction, 40.0 / static_cast<double>(s.smooth_pixels), 1e-9);
  EXPECT_NEAR(s.hole_cluster_fraction, 0.75, 1e-9);
  EXPECT_NEAR(s.hole_cluster_mean_pixels, 30.0, 1e-9);
}

// A clean step: its crossing pixels are half foreground, half background.
TEST(DepthStats, ClassifiesStepCrossingPixels) {
  DepthImage a;
  a.resize(kK.width, kK.height);
  for (int v = 0; v < kK.height; ++v)
    for (int u = 0; u < kK.width; ++u) a.at(u, v) = static_cast<std::uint16_t>(u < 320 ? 10000 : 20000);
  a.at(321, 10) = 0;      // one invalid,
  a.at(322, 20) = 15000;  // one flying pixel
  const DepthStats s = computeDepthStats({&a}, kK, kScale);
  EXPECT_EQ(s.edges.steps, 480);
  EXPECT_EQ(s.edges.pixels, 4 * 480);
  EXPECT_NEAR(s.edges.invalid, 1.0 / 1920.0, 1e-12);
  EXPECT_NEAR(s.edges.intermediate, 1.0 / 1920.0, 1e-12);
  EXPECT_NEAR(s.edges.foreground, 0.5, 2.0 / 1920.0);  // the flying pixel may shift its step's centre
  EXPECT_NEAR(s.edges.near_median, 1.0, 1e-9);
  EXPECT_NEAR(s.edges.far_median, 2.0, 1e-9);
}

} // namespace
} // namespace gk
