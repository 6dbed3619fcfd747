// The known-radius sphere fit against PCL's SACSegmentation (SACMODEL_SPHERE) on PCL's
// own test case, a cap of a 5 cm sphere 1 m from the camera.
#include <gtest/gtest.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "gk/common/rng.hpp"
#include "gk/vision/calibration.hpp"
#include "gk/vision/detector.hpp"

namespace gk {
namespace {

// Both find the centre of a noisy cap to a millimetre; ours, knowing the radius, no worse.
TEST(PclSphere, KnownRadiusFitAgreesWithSacSegmentation) {
  const Vec3 c(0.0, 0.0, 1.0);
  const double r = 0.05;
  Rng rng(21);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<Vec3> pts;
  while (pts.size() < 400) {
    // Uniform over the image of the cap that faces the camera (up to 60 degrees), noise 0.5 mm along the ray.
    const double rho = std::sin(degToRad(60.0)) * std::sqrt(rng.uniform());
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const Vec3 n(rho * std::cos(phi), rho * std::sin(phi), -std::sqrt(1.0 - rho * rho));
    Vec3 p = c + r * n;
    p += 0.0005 * rng.normal() * p.normalized();
    pts.push_back(p);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_SPHERE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.002);
  seg.setRadiusLimits(0.04, 0.06);
  seg.setMaxIterations(1000);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  ASSERT_EQ(coefficients.values.size(), 4u);
  const Vec3 pcl_c(coefficients.values[0], coefficients.values[1], coefficients.values[2]);

  Vec3 ours;
  double rms = 0.0;
  ASSERT_TRUE(fitSphereKnownRadius(pts, r, pcl_c, ours, rms));
  EXPECT_LT((pcl_c - c).norm(), 0.002);
  EXPECT_LT((ours - c).norm(), 0.0005);
  EXPECT_LT((ours - c).norm(), (pcl_c - c).norm() + 1e-4);
  EXPECT_LT((ours - pcl_c).norm(), 0.002);
  EXPECT_NEAR(coefficients.values[3], r, 0.002);
}

// The calibration's plane fit against PCL's SACMODEL_PLANE on a felt-like cloud (depth noise
// growing with range) with 30 % clutter: the same plane to 0.05 degrees and a millimetre,
// both within 0.1 degrees of the true one.
TEST(PclPlane, RansacPlaneAgreesWithSacSegmentation) {
  Rng rng(22);
  const Vec3 n = Vec3(0.02, -0.94, -0.34).normalized();  // a camera 18 degrees down, as configured
  const double d = 0.35;
  const Vec3 u = n.unitOrthogonal();
  const Vec3 v = n.cross(u);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i) {
    Vec3 p;
    if (i % 10 < 7) {
      p = -d * n + u * rng.uniform(-0.6, 0.6) + v * rng.uniform(-0.6, 0.6);
      p += p.normalized() * rng.normal(0.0, 0.001 * p.squaredNorm());
    } else {
      p = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.2), rng.uniform(0.3, 2.0));
    }
    pts.push_back(p);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.01);
  seg.setMaxIterations(200);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  ASSERT_EQ(coefficients.values.size(), 4u);
  Vec3 pcl_n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double pcl_d = coefficients.values[3];
  if (pcl_n.dot(n) < 0.0) {
    pcl_n = -pcl_n;
    pcl_d = -pcl_d;
  }
  std::size_t ours_inliers = 0;
  const std::optional<PlaneC> ours = fitPlaneRansac(pts, 200, 0.01, 0.5, rng, &ours_inliers);
  ASSERT_TRUE(ours);
  Vec3 on = ours->n;
  double od = ours->d;
  if (on.dot(n) < 0.0) {
    on = -on;
    od = -od;
  }
  EXPECT_LT(radToDeg(std::acos(std::min(1.0, on.dot(pcl_n.normalized())))), 0.05);
  EXPECT_NEAR(od, pcl_d, 0.001);
  // Against the true plane both are as good as the noise allows.
  EXPECT_LT(radToDeg(std::acos(std::min(1.0, on.dot(n)))), 0.1);
  EXPECT_LT(radToDeg(std::acos(std::min(1.0, pcl_n.normalized().dot(n)))), 0.1);
  EXPECT_NEAR(static_cast<double>(ours_inliers), static_cast<double>(inliers.indices.size()), 60.0);
}

} // namespace
} // namespace gk
