#include "gk/vision/calibration.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <string>

#include "gk/common/rng.hpp"
#include "gk/vision/config.hpp"

namespace gk {
namespace {

using Colour = BallColor;

std::map<Colour, Vec3> layout(const CalibrationConfig& c) {
  return {{Colour::Green, c.truth(Colour::Green)}, {Colour::Orange, c.truth(Colour::Orange)},
          {Colour::Blue, c.truth(Colour::Blue)}};
}

/// What a camera at `pose` measures of the ground and of the layout's balls: `n` planes and
/// `n` centres of each ball, with D435-like noise (ball centres 1 mm + 2 mm per metre along
/// the line of sight, 0.5 mm across; planes 0.05 degrees and 1 mm), a fraction `outliers`
/// of each replaced by junk.
CalibrationMeasurements measure(const CameraConfig& pose, const std::map<Colour, Vec3>& balls, int n, double outliers,
                                Rng& rng) {
  CalibrationMeasurements m;
  const Iso3 X_CW = pose.X_WC().inverse();
  const Vec3 up_C = X_CW.linear() * Vec3::UnitZ();
  const double height = pose.position[2];
  for (int i = 0; i < n; ++i) {
    if (rng.uniform() < outliers) {
      // Junk: a wall, a tilted patch of felt, the arm's top.
      m.planes.push_back({Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized(),
                          rng.uniform(-1.0, 2.0)});
      continue;
    }
    const Vec3 tilt(rng.normal(0.0, degToRad(0.05)), rng.normal(0.0, degToRad(0.05)), rng.normal(0.0, degToRad(0.05)));
    const Vec3 n_C = (Eigen::AngleAxisd(tilt.norm(), tilt.norm() > 0 ? Vec3(tilt.normalized()) : Vec3::UnitX()) * up_C);
    // Either sign of the plane equation, as PCL returns them.
    const double sign = rng.uniform() < 0.5 ? 1.0 : -1.0;
    m.planes.push_back({sign * n_C, sign * (height + rng.normal(0.0, 0.001))});
  }
  for (const auto& [colour, p_W] : balls) {
    const Vec3 p_C = X_CW * p_W;
    const Vec3 ray = p_C.normalized();
    const Vec3 a = ray.cross(Vec3::UnitY()).normalized();
    const Vec3 b = ray.cross(a);
    for (int i = 0; i < n; ++i) {
      if (rng.uniform() < outliers) {
        m.balls[colour].push_back(p_C + Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)));
        continue;
      }
      const double range_sigma = 0.001 + 0.002 * p_C.norm();
      m.balls[colour].push_back(p_C + ray * rng.normal(0.0, range_sigma) + a * rng.normal(0.0, 0.0005) +
                                b * rng.normal(0.0, 0.0005));
    }
  }
  return m;
}

/// A camera pose drawn from the ranges: height 0.2-0.6 m, pitch 5-45 degrees down,
/// roll +-5, yaw +-10, 0.2-0.45 m behind the goal.
CameraConfig randomPose(Rng& rng) {
  CameraConfig c;
  c.position = {rng.uniform(-0.45, -0.2), rng.uniform(-0.1, 0.1), rng.uniform(0.2, 0.6)};
  c.pitch_deg = rng.uniform(5.0, 45.0);
  c.roll_deg = rng.uniform(-5.0, 5.0);
  c.yaw_deg = rng.uniform(-10.0, 10.0);
  return c;
}

void expectRecovered(const CalibrationResult& r, const CameraConfig& truth, const std::string& what) {
  EXPECT_LT((r.p_WC - Vec3(truth.position[0], truth.position[1], truth.position[2])).norm(), 0.002) << what;
  const Eigen::AngleAxisd error(r.R_WC * truth.R_WC().transpose());
  EXPECT_LT(radToDeg(std::abs(error.angle())), 0.2) << what;
  EXPECT_NEAR(radToDeg(r.roll), truth.roll_deg, 0.2) << what;
  EXPECT_NEAR(radToDeg(r.pitch), truth.pitch_deg, 0.2) << what;
  EXPECT_NEAR(radToDeg(r.yaw), truth.yaw_deg, 0.2) << what;
  EXPECT_NEAR(r.R_WC.determinant(), 1.0, 1e-9) << what << ": right-handed";
}

// The report's own figures (Fig. 10): its up vector, height and the two ball centres it
// printed give its rotation, translation and transformed centres, with the world y axis
// flipped (the report's rotation has determinant -1: its y points to the camera's right).
TEST(Calibration, ReproducesReportFig10) {
  CalibrationMeasurements m;
  const Vec3 up(0.00670734, -0.951178, -0.308569);  // the third row of the report's rotation
  for (int i = 0; i < 5; ++i) {
    m.planes.push_back({up.normalized(), 0.340299});  // "Filtered Height"
    m.balls[Colour::Green].push_back(Vec3(0.232472, -0.0111394, 1.14555));
    m.balls[Colour::Orange].push_back(Vec3(-0.20424, -0.00951166, 1.14473));
  }
  // The report's truth: 0.758 m out, 0.218347 m either side, its transformed heights' mean.
  const std::map<Colour, Vec3> truth{{Colour::Green, Vec3(0.758, -0.218347, 0.0238)},
                                     {Colour::Orange, Vec3(0.758, 0.218347, 0.0238)}};
  const CalibrationResult r = solveCalibration(m, truth, CalibrationConfig{});
  Mat3 report;
  report << -0.00293042, -0.308594, 0.95119,  //
      0.999973, 0.00547572, 0.0048572,        //
      0.00670734, -0.951178, -0.308569;
  EXPECT_NEAR(report.determinant(), -1.0, 1e-4) << "the report's frame is left-handed";
  Mat3 flipped = report;
  flipped.row(1) *= -1.0;
  EXPECT_LT((r.R_WC - flipped).cwiseAbs().maxCoeff(), 2e-5) << r.R_WC;
  EXPECT_NEAR(r.p_WC.x(), -0.334392, 1e-4);
  EXPECT_NEAR(r.p_WC.y(), 0.0196213, 1e-4);  // the report's -0.0196213, y flipped
  EXPECT_NEAR(r.plane_height, 0.340299, 1e-9);
  EXPECT_NEAR(-(r.pitch) - kPi / 2.0, -1.88448, 1e-4) << "the report's pitch is measured from -pi/2";
  EXPECT_NEAR(-r.roll, 0.0070515, 1e-6);
  EXPECT_NEAR(-r.yaw, 0.0051064, 2e-5);
  EXPECT_NEAR(r.transformed_W.at(Colour::Green).y(), -0.218347, 1e-5);
  EXPECT_NEAR(r.transformed_W.at(Colour::Green).z(), 0.0259024, 2e-4);
  EXPECT_NEAR(r.transformed_W.at(Colour::Orange).z(), 0.0216773, 2e-4);
}

// Cameras at random poses across the ranges are recovered within 2 mm and 0.2 degrees.
TEST(Calibration, RecoversRandomPoses) {
  const CalibrationConfig cfg;
  Rng rng(66);
  for (int k = 0; k < 20; ++k) {
    const CameraConfig pose = randomPose(rng);
    const CalibrationMeasurements m = measure(pose, layout(cfg), 150, 0.0, rng);
    expectRecovered(solveCalibration(m, layout(cfg), cfg), pose, "pose " + std::to_string(k));
  }
}

// With 30 % of every quantity's samples junk, the cluster rejection keeps the result as good.
TEST(Calibration, RejectsThirtyPercentOutliers) {
  const CalibrationConfig cfg;
  Rng rng(67);
  for (int k = 0; k < 10; ++k) {
    const CameraConfig pose = randomPose(rng);
    const CalibrationMeasurements m = measure(pose, layout(cfg), 150, 0.3, rng);
    const CalibrationResult r = solveCalibration(m, layout(cfg), cfg);
    expectRecovered(r, pose, "pose " + std::to_string(k));
    EXPECT_LT(r.planes_kept, r.planes_total);
    EXPECT_GT(r.planes_kept, r.planes_total / 2);
  }
}

// The clusters: the largest group wins, junk and a smaller group are dropped.
TEST(Calibration, LargestCluster) {
  std::vector<Eigen::VectorXd> pts;
  Rng rng(3);
  for (int i = 0; i < 40; ++i) pts.emplace_back(Vec2(1.0 + rng.normal(0, 0.002), 2.0 + rng.normal(0, 0.002)));
  for (int i = 0; i < 25; ++i) pts.emplace_back(Vec2(1.5 + rng.normal(0, 0.002), 2.0 + rng.normal(0, 0.002)));
  for (int i = 0; i < 20; ++i) pts.emplace_back(Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3)));
  const std::vector<std::size_t> kept = largestCluster(pts, 0.02, 10);
  ASSERT_EQ(kept.size(), 40u);
  for (const std::size_t i : kept) EXPECT_LT(i, 40u);
  const ClusterMean mean = clusterMean(pts, 0.02, 10);
  EXPECT_NEAR(mean.mean(0), 1.0, 0.002);
  EXPECT_TRUE(largestCluster(std::vector<Eigen::VectorXd>{}, 0.02, 10).empty());
}

// Degenerate input is refused with the reason.
TEST(Calibration, DegenerateInputIsNamed) {
  const CalibrationConfig cfg;
  Rng rng(5);
  const CameraConfig pose = randomPose(rng);
  const auto message = [&](const CalibrationMeasurements& m, const std::map<Colour, Vec3>& truth) {
    try {
      (void)solveCalibration(m, truth, cfg);
    } catch (const CalibrationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CalibrationMeasurements good = measure(pose, layout(cfg), 20, 0.0, rng);

  CalibrationMeasurements no_plane = good;
  no_plane.planes.clear();
  EXPECT_NE(message(no_plane, layout(cfg)).find("no ground plane"), std::string::npos);

  CalibrationMeasurements few = good;
  few.planes.resize(2);
  EXPECT_NE(message(few, layout(cfg)).find("2 ground planes measured, need at least 3"), std::string::npos);

  CalibrationMeasurements few_balls = good;
  few_balls.balls[Colour::Blue].resize(1);
  EXPECT_NE(message(few_balls, layout(cfg)).find("1 detections of the blue ball"), std::string::npos);

  std::map<Colour, Vec3> no_blue = layout(cfg);
  no_blue.erase(Colour::Blue);
  EXPECT_NE(message(good, no_blue).find("the blue ball was measured but has no true position"), std::string::npos);

  CalibrationMeasurements one_colour = good;
  one_colour.balls.erase(Colour::Blue);
  one_colour.balls.erase(Colour::Orange);
  EXPECT_NE(message(one_colour, layout(cfg)).find("need two to fix the yaw"), std::string::npos);

  // Green on a stand straight in front of orange as the camera sees them: it hides orange.
  const Vec3 cam(pose.position[0], pose.position[1], pose.position[2]);
  const Vec3 along = (cfg.truth(Colour::Orange) - cam).normalized();
  std::map<Colour, Vec3> lined{{Colour::Orange, cfg.truth(Colour::Orange)},
                               {Colour::Green, cfg.truth(Colour::Orange) - along * 0.25}};
  const CalibrationMeasurements in_line = measure(pose, lined, 20, 0.0, rng);
  EXPECT_NE(message(in_line, lined).find("in a line with the camera"), std::string::npos) << message(in_line, lined);

  CalibrationMeasurements bad_plane = good;
  bad_plane.planes[0].n = Vec3::Zero();
  EXPECT_NE(message(bad_plane, layout(cfg)).find("plane 1: "), std::string::npos);

  // A true position that is not a number (a hand-edited measurements file): refused, never a
  // NaN pose written out as a calibration.
  std::map<Colour, Vec3> nan_truth = layout(cfg);
  nan_truth[Colour::Blue].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(good, nan_truth).find("not finite"), std::string::npos) << message(good, nan_truth);
}

// The plane fit finds the felt among points with a third of clutter above it.
TEST(Calibration, PlaneRansac) {
  Rng rng(8);
  std::vector<Vec3> pts;
  const Vec3 n = Vec3(0.1, -0.9, -0.3).normalized();
  const double d = 0.4;
  const Vec3 u = n.unitOrthogonal();
  const Vec3 v = n.cross(u);
  for (int i = 0; i < 700; ++i)
    pts.push_back(-d * n + u * rng.uniform(-1, 1) + v * rng.uniform(-1, 1) + n * rng.normal(0.0, 0.002));
  for (int i = 0; i < 300; ++i) pts.push_back(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.5, 3)));
  std::size_t inliers = 0;
  const std::optional<PlaneC> p = fitPlaneRansac(pts, 200, 0.01, 0.5, rng, &inliers);
  ASSERT_TRUE(p);
  EXPECT_GT(std::abs(p->n.dot(n)), std::cos(degToRad(0.2)));
  EXPECT_NEAR(std::abs(p->d), d, 0.001);
  EXPECT_GE(inliers, 690u);
  EXPECT_FALSE(fitPlaneRansac(std::vector<Vec3>(pts.begin(), pts.begin() + 2), 10, 0.01, 0.5, rng));
}

} // namespace
} // namespace gk
