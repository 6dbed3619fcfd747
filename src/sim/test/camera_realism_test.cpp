// The rendered D435's depth against the real D435 recording in shared/data/realsense, with
// the same statistics code for both (gk/sim/depth_stats.hpp): issue 15's honest camera.
// Deterministic (fixed seed), not timed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gk/config/config.hpp"
#include "gk/sim/depth_stats.hpp"
#include "gk/vision/rosbag_source.hpp"

namespace gk {
namespace {

const std::string kBag = GK_SHARED_DIR "/data/realsense/single_depth_color_640x480.bag";

// A known gap: a check that misses the tolerance for a stated reason. It must still
// lie within [lo, hi] times the real figure, so that it cannot get worse unnoticed.
struct KnownGap {
  std::string statistic;
  double range_lo, range_hi;  // metres; NaN for the all-range figures
  double lo, hi;
  const char* why;
};

const std::vector<KnownGap> kGaps = {
    {"static_fraction", 1.85, 2.8, 0.2, 1.6,
     "the painted wall's fixed pattern beyond 1.85 m (30 and 9 blocks): 0.065 and 0.055 px of disparity against "
     "0.04 px at 1.76 m (462 blocks), which the renderer's one far value (0.045 px) follows; at 2.36 m the rendered "
     "share itself moves between 0.29 and 0.53 of the real with the seed and with draws elsewhere (few blocks)"},
    {"lag8_temporal", 0.95, 1.3, 0.5, 1.5,
     "the 72-degree surfaces at 1.08 m: their frame-to-frame error reaches farther (0.47 at 8 px) than the "
     "renderer's, whose incidence term rides on the fine field"},
    {"lag8_temporal", 1.6, 2.8, 0.6, 1.6,
     "the painted wall's error reaches farther at 1.76 m (0.52 at 8 px) than the renderer's 0.38-0.40, and the "
     "rendered figure itself moves by 0.1 from seed to seed at 1.76-2.36 m (seeds 2 and 3: 0.75, 1.46)"},
};

const KnownGap* gapFor(const DepthStatCheck& c) {
  for (const KnownGap& g : kGaps) {
    if (g.statistic != c.statistic) continue;
    if (std::isnan(g.range_lo) ? std::isnan(c.range_m) : (c.range_m >= g.range_lo && c.range_m < g.range_hi))
      return &g;
  }
  return nullptr;
}

// Every depth statistic of the rendered D435 lies within the tolerance of the real
// recording's (25 %, the ball patch's σ within a factor 1.5) at every range it covers,
// except the known gaps above, which stay within their own bounds.
TEST(CameraRealism, RenderedDepthMatchesRecording) {
  if (!std::filesystem::exists(kBag)) GTEST_SKIP() << "no real recording at " << kBag << " (shared/data absent)";
  const CameraConfig camera;
  RosbagSource bag(kBag, camera);
  RgbdFrame f0, f1;
  std::string message;
  ASSERT_EQ(bag.next(f0, message), FrameStatus::Ok) << message;
  ASSERT_EQ(bag.next(f1, message), FrameStatus::Ok) << message;
  DepthStatsOptions o;
  o.fx = f0.depth_intrinsics.fx;
  if (bag.info().baseline > 0.0) o.baseline = bag.info().baseline;
  const DepthStats real = computeDepthStats({&f0.depth, &f1.depth}, f0.depth_intrinsics, f0.depth_scale, o);
  // The realistic preset's renderer: the one fitted to this recording (gk/sim/presets.hpp).
  const SimConfig sim = loadConfigFromString("", "test", {"sim.preset=realistic"}).sim;
  const DepthStats rendered = renderedDepthStats(real, camera, sim, 1, o);
  const std::vector<DepthStatCheck> checks = compareDepthStats(real, rendered);
  ASSERT_GE(checks.size(), 42u);  // six ranges of seven statistics, holes and edges
  int gaps = 0;
  for (const DepthStatCheck& c : checks) {
    const std::string what = c.statistic + " at " + (std::isnan(c.range_m) ? "all ranges" : std::to_string(c.range_m)) +
                             ": real " + std::to_string(c.real) + ", rendered " + std::to_string(c.rendered);
    if (const KnownGap* g = gapFor(c); g != nullptr && !c.pass) {
      ++gaps;
      EXPECT_GE(c.ratio, g->lo) << what << " (known gap: " << g->why << ")";
      EXPECT_LE(c.ratio, g->hi) << what << " (known gap: " << g->why << ")";
      continue;
    }
    EXPECT_TRUE(c.pass) << what << ", ratio " << c.ratio;
  }
  // Not a figure to aim at: how many of the checks are known gaps today.
  RecordProperty("known_gaps", gaps);
}

} // namespace
} // namespace gk
