// The detection-level camera (DetectionCamera, sim.camera_model) against the rendered D435
// run through the real detector (RgbdCamera), on the realistic preset, the same scenes and
// the same statistics (gk/sim/detection_stats.hpp): issue 15 item 6's "the two sensors
// agree". Fixed seeds, coarse bins, small enough for the Debug build.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gk/config/config.hpp"
#include "gk/sim/detection_stats.hpp"
#include "gk/sim/rgbd_camera.hpp"

namespace gk {
namespace {

DetectionStatsOptions coarseBins() {
  DetectionStatsOptions o;
  o.range_edges = {0.5, 1.0, 2.0, 2.5};
  o.speed_edges = {0.0, 0.0, 4.0, 6.0};
  o.sequences_per_cell = 36;
  o.frames_per_sequence = 8;
  o.seed = 7;
  return o;
}

Config realistic() { return loadConfigFromString("", "realistic", {"sim.preset=realistic"}); }

std::string where(const DetectionBin& b) {
  return "range " + std::to_string(b.range_min) + "-" + std::to_string(b.range_max) + " m, speed " +
         std::to_string(b.speed_min) + "-" + std::to_string(b.speed_max) + " m/s";
}

} // namespace

// Recall, range and lateral RMS of the detection model match the rendered detector's bin by
// bin, within the sampling noise of ~50 sequences a bin and the known gaps of docs/physics.md.
TEST(DetectionModelFit, AgreesWithRenderedDetectorOnRealistic) {
  const Config config = realistic();
  const DetectionStatsOptions o = coarseBins();
  RgbdCamera rgbd(config.camera, config.vision, config.sim, Rng::stream(o.seed, 1));
  const DetectionStats rendered = measureDetections(config, rgbd, o);
  DetectionCamera model_camera(config.camera, config.vision, config.sim, Rng::stream(o.seed, 2));
  const DetectionStats model = measureDetections(config, model_camera, o);
  ASSERT_EQ(rendered.bins.size(), model.bins.size());
  for (std::size_t i = 0; i < model.bins.size(); ++i) {
    const DetectionBin& r = rendered.bins[i];
    const DetectionBin& m = model.bins[i];
    SCOPED_TRACE(where(r));
    ASSERT_GT(r.counted, 150);
    ASSERT_EQ(r.counted, m.counted);  // the same truth
    const bool fast = r.speed_min >= 4.0;
    const bool far = r.range_min >= 2.0;
    // Recall: 8 points; 17 below for 4-6 m/s, whose blur misses come in whole sequences
    // (lag-1 0.4-0.6), so that ~50 sequences give each sensor a standard error of ~5 points
    // and their difference ~7 (17: 2.5 of them; bench detection-model's 150 sequences a cell
    // put the model 2-4 points below the rendered detector there). Beyond 2 m 14 points above,
    // and 32 for fast balls (docs/physics.md, known gaps).
    const double d_recall = m.recall() - r.recall();
    EXPECT_GE(d_recall, fast ? -0.17 : -0.08);
    EXPECT_LE(d_recall, far ? (fast ? 0.32 : 0.14) : (fast ? 0.12 : 0.08));
    // Centre RMS within 30 % along the line of sight and across it; 40 % for 4-6 m/s, where
    // the rendered detector's centre also moves with the blur (docs/physics.md).
    const double tol = fast ? 0.4 : 0.3;
    EXPECT_NEAR(m.rmsRange() / r.rmsRange(), 1.0, tol);
    EXPECT_NEAR(m.rmsAcross() / r.rmsAcross(), 1.0, tol);
    // The covariance both report is honest (vision.detector's belief of the measured camera,
    // its correlated pixels and failed fits): NIS / 3 within 0.5 of 1. Not for moving balls
    // within 1 m, whose rendered centre the blur moves ahead (2.5-5.5 there, docs/physics.md).
    if (!(r.range_max <= 1.0 && r.speed_max > 0.0)) {
      EXPECT_NEAR(r.nisRatio(), 1.0, 0.5);
    }
    EXPECT_NEAR(m.nisRatio(), 1.0, 0.5);
  }
}

// The same seed gives the same statistics, to the last bit.
TEST(DetectionModelFit, Deterministic) {
  const Config config = realistic();
  DetectionStatsOptions o = coarseBins();
  o.sequences_per_cell = 3;
  const auto run = [&] {
    DetectionCamera camera(config.camera, config.vision, config.sim, Rng::stream(o.seed, 2));
    return measureDetections(config, camera, o);
  };
  const DetectionStats a = run();
  const DetectionStats b = run();
  ASSERT_EQ(a.bins.size(), b.bins.size());
  for (std::size_t i = 0; i < a.bins.size(); ++i) {
    EXPECT_EQ(a.bins[i].found, b.bins[i].found);
    EXPECT_EQ(a.bins[i].sum_sq_range, b.bins[i].sum_sq_range);
    EXPECT_EQ(a.bins[i].sum_sq_across, b.bins[i].sum_sq_across);
  }
}

// Fast balls close to the rendered D435 are found and centred at mid-exposure with an honest covariance (issue 16 item 1).
TEST(RenderedDetector, FindsBlurredNearBallsAtMidExposure) {
  DetectionStatsOptions o;
  o.range_edges = {0.5, 0.75};
  o.speed_edges = {4.0, 6.0};
  o.sequences_per_cell = 60;
  o.frames_per_sequence = 8;
  o.seed = 3;
  const auto measure = [&](const Config& config) {
    RgbdCamera rgbd(config.camera, config.vision, config.sim, Rng::stream(o.seed, 1));
    return measureDetections(config, rgbd, o);
  };
  const DetectionStats blur = measure(realistic());
  // The report's acceptance and centre (the keys realistic sets off): the smear is lost.
  const DetectionStats plain = measure(loadConfigFromString(
      "", "realistic",
      {"sim.preset=realistic", "vision.detector.ignore_points_behind=false", "vision.detector.depth_refit_iterations=0",
       "vision.detector.min_center_height=-10", "vision.detector.smear_variance_scale=0"}));
  const DetectionBin& b = blur.bins.at(0);
  const DetectionBin& p = plain.bins.at(0);
  ASSERT_GT(b.counted, 150);
  EXPECT_LT(p.recall(), 0.85);
  EXPECT_GT(b.recall(), 0.95);
  EXPECT_GT(std::abs(p.biasAlong()), 0.0045);  // metres: the colour mask's lead
  EXPECT_LT(std::abs(b.biasAlong()), 0.0035);
  // NIS / 3: 10-12 with the report's keys here; 1.7-2.1 with the blur keys (the refit's
  // remaining lead, docs/physics.md), 1.3 over 0.5-1 m.
  EXPECT_GT(p.nisRatio(), 5.0);
  EXPECT_LT(b.nisRatio(), 2.5);
  EXPECT_LE(blur.false_positives, plain.false_positives);
}

// With the ideal preset's camera model every fitted term is off: no blur misses, N pixels average as independent ones.
TEST(DetectionModelFit, IdealTermsAreOff) {
  const CameraModelConfig ideal;
  EXPECT_EQ(ideal.depth_subpixel_slope, 0.0);
  EXPECT_EQ(ideal.depth_noise_correlation_px, 0.0);
  EXPECT_EQ(ideal.range_reject, 0.0);
  EXPECT_EQ(ideal.lateral_depth_fraction, 0.0);
  EXPECT_EQ(ideal.blur_exposure, 0.0);
  EXPECT_EQ(ideal.miss_blur_half_px, 0.0);
  EXPECT_EQ(ideal.min_depth_pixels_width, 0.0);  // the hard reach of 25 px
  EXPECT_EQ(ideal.reach_blur_time, 0.0);
  const Config config = loadConfigFromString("", "ideal", {"sim.preset=ideal"});
  EXPECT_EQ(config.sim.camera_model.range_reject, 0.0);
  EXPECT_EQ(config.sim.camera_model.blur_exposure, 0.0);
}

} // namespace gk
