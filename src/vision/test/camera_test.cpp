#include <gtest/gtest.h>

#include <cmath>

#include "gk/vision/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

// A level camera's optical axis is world +x, its image right is world -y, image down world -z.
TEST(CameraPose, LevelCameraAxes) {
  CameraConfig c;
  c.pitch_deg = 0.0;
  const Mat3 R = c.R_WC();
  EXPECT_TRUE(R.col(2).isApprox(Vec3::UnitX()));
  EXPECT_TRUE(R.col(0).isApprox(-Vec3::UnitY()));
  EXPECT_TRUE(R.col(1).isApprox(-Vec3::UnitZ()));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

// The report's Fig. 10 pose (18 degrees down) looks at the ground 0.35/tan(18 deg) ahead.
TEST(CameraPose, PitchLooksDown) {
  CameraConfig c;  // defaults: 0.35 m high, pitched 18 degrees down
  const Vec3 axis_W = c.R_WC().col(2);
  EXPECT_NEAR(axis_W.z(), -std::sin(degToRad(18.0)), 1e-12);
  const double t = c.position[2] / -axis_W.z();
  const Vec3 ground = c.X_WC().translation() + t * axis_W;
  EXPECT_NEAR(ground.x(), -0.33 + 0.35 / std::tan(degToRad(18.0)), 1e-9);
  EXPECT_NEAR(ground.y(), 0.0, 1e-12);
}

// Positive yaw turns the camera to the left (+y_W); positive roll keeps it right-handed.
TEST(CameraPose, YawLeftRollRightHanded) {
  CameraConfig c;
  c.pitch_deg = 0.0;
  c.yaw_deg = 90.0;
  c.roll_deg = 10.0;
  const Mat3 R = c.R_WC();
  EXPECT_TRUE(R.col(2).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

// Intel's RMS model gives the figure shared/reference.md quotes: about 4.1 mm at 1 m, 640x480.
TEST(DepthRms, MatchesReference) {
  CameraConfig c;
  EXPECT_NEAR(depthRms(c, 1.0), 0.0041, 0.0001);
  EXPECT_NEAR(depthRms(c, 2.0) / depthRms(c, 1.0), 4.0, 1e-12);
}

// Range sigma along the line of sight in camera frame C, metres, of a detection covariance.
double rangeSigma(const Mat3& cov_C, const Vec3& p_C) {
  const Vec3 ray = p_C.normalized();
  return std::sqrt(ray.dot(cov_C * ray));
}

// Independent pixels average as 1 / sqrt(N); correlated ones as 1 / sqrt(1 + N / (4 pi l^2)).
TEST(DetectionCovariance, CorrelatedPixelsAverageLess) {
  const CameraConfig c;
  DetectorConfig d;
  d.range_noise_scale = 1.0;
  const Vec3 p_C(0.1, 0.0, 1.5);
  const double n = 400.0;
  const double rms = depthRms(c, p_C.z());
  EXPECT_NEAR(rangeSigma(detectionCovariance_C(c, p_C, n, d), p_C), rms / 20.0, 1e-12);
  d.range_noise_correlation_px = 3.2;
  const double n_eff = 1.0 + n / (4.0 * kPi * 3.2 * 3.2);
  EXPECT_NEAR(rangeSigma(detectionCovariance_C(c, p_C, n, d), p_C), rms / std::sqrt(n_eff), 1e-12);
  // A subpixel growing 0.049 px/m beyond 0.5 m: 1 + 0.049 * 1.0 / 0.08 times the RMS at 1.5 m.
  d.range_noise_subpixel_slope = 0.049;
  EXPECT_NEAR(rangeSigma(detectionCovariance_C(c, p_C, n, d), p_C),
              rms * (1.0 + 0.049 / c.subpixel) / std::sqrt(n_eff), 1e-12);
}

// The centres a failed fit does not report are missing from the variance: a normal truncated
// at +-c keeps sigma where c is far out, and tends to c / sqrt(3) where sigma is far larger.
TEST(DetectionCovariance, FailedFitsTruncateTheRangeNoise) {
  const CameraConfig c;
  DetectorConfig d;
  d.range_noise_scale = 1.0;
  d.lateral_noise_px = 0.0;
  d.lateral_depth_fraction = 0.7;
  const Vec3 p_C(0.0, 0.0, 2.0);
  const Mat3 free = detectionCovariance_C(c, p_C, 1.0, d);
  d.range_noise_reject = 1.0;  // 60 sigma
  EXPECT_NEAR(rangeSigma(detectionCovariance_C(c, p_C, 1.0, d), p_C), rangeSigma(free, p_C), 1e-9);
  d.range_noise_reject = 1e-3 * rangeSigma(free, p_C);
  const Mat3 cut = detectionCovariance_C(c, p_C, 1.0, d);
  EXPECT_NEAR(rangeSigma(cut, p_C) / (d.range_noise_reject / std::sqrt(3.0)), 1.0, 1e-3);
  // Across the line of sight the depth term is cut by the same fraction.
  EXPECT_NEAR(std::sqrt(cut(0, 0) / free(0, 0)), rangeSigma(cut, p_C) / rangeSigma(free, p_C), 1e-6);
  EXPECT_NEAR(std::sqrt(free(0, 0)), 0.7 * depthRms(c, 2.0), 1e-12);
}

// Colour names parse and print both ways; anything else is rejected.
TEST(BallColor, NamesRoundTrip) {
  for (BallColor col : {BallColor::Green, BallColor::Blue, BallColor::Orange})
    EXPECT_EQ(parseBallColor(toString(col)), col);
  EXPECT_FALSE(parseBallColor("red").has_value());
}

} // namespace gk
