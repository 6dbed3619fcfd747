// The whole detector on synthetic frames (felt plane and balls ray-cast into both imagers,
// test/synthetic_scene.hpp): what it finds, what it must not, bad input, and the fast
// path equal to the plain one.
#include <gtest/gtest.h>

#include "gk/common/rng.hpp"
#include "gk/vision/detector.hpp"
#include "pixel_stage.hpp"
#include "test/synthetic_scene.hpp"

namespace gk {
namespace {

using synth::restingBall;

synth::Scene threeBalls() {
  synth::Scene s;
  s.balls = {restingBall(BallColor::Green, 0.20, 0.05), restingBall(BallColor::Blue, 0.90, -0.15),
             restingBall(BallColor::Orange, 2.00, 0.20)};
  return s;
}

RgbdFrame render(const CameraConfig& camera, const synth::Scene& s, std::uint64_t seed, std::int64_t frame = 0) {
  Rng rng(seed);
  RgbdFrame f;
  synth::render(camera, s, rng, f, frame);
  return f;
}

/// Fast and plain agree exactly: detections, prototypes and counts.
void expectSame(BallDetector& det, const RgbdFrame& f, const std::string& what) {
  DetectorTrace tf, tp;
  std::string ef, ep;
  const DetectionFrame a = det.detect(f, &tf, &ef);
  const DetectionFrame b = det.detectPlain(f, &tp, &ep);
  EXPECT_EQ(ef, ep) << what;
  ASSERT_EQ(a.balls.size(), b.balls.size()) << what;
  for (std::size_t k = 0; k < a.balls.size(); ++k) {
    EXPECT_EQ(a.balls[k].color, b.balls[k].color) << what;
    EXPECT_EQ(a.balls[k].p_W, b.balls[k].p_W) << what;  // bit for bit
    EXPECT_EQ(a.balls[k].quality, b.balls[k].quality) << what;
  }
  EXPECT_EQ(tf.colored_points, tp.colored_points) << what;
  EXPECT_EQ(tf.rejected_by_ransac, tp.rejected_by_ransac) << what;
  ASSERT_EQ(tf.prototypes.size(), tp.prototypes.size()) << what;
  for (std::size_t k = 0; k < tf.prototypes.size(); ++k) {
    EXPECT_EQ(tf.prototypes[k].color, tp.prototypes[k].color) << what;
    EXPECT_EQ(tf.prototypes[k].pixels, tp.prototypes[k].pixels) << what;
    EXPECT_EQ(tf.prototypes[k].points_W, tp.prototypes[k].points_W) << what;
    EXPECT_EQ(tf.prototypes[k].centroid_W, tp.prototypes[k].centroid_W) << what;
  }
}

double errorTo(const synth::Scene& s, const Detection& d) {
  double best = 1e9;
  for (const synth::Ball& b : s.balls)
    if (b.color == d.color) best = std::min(best, (b.center_W - d.p_W).norm());
  return best;
}

// A flat patch of green in the volume becomes one prototype holding exactly the points of
// the depth pixels that map onto it, with their mean as centroid.
TEST(DetectorSteps, BlobBecomesPrototype) {
  CameraConfig camera;
  camera.pitch_deg = 0.0;  // level: depth pixel rows are world heights
  camera.position = {-0.33, 0.0, 0.05};
  VisionConfig vision;
  vision.detector.min_inlier_ratio = 0.0;
  RgbdFrame f = render(camera, synth::Scene{{}, 0.02135, false, 0.0, 0.0}, 1);  // no felt: nothing
  // Depth pixels 300..309 x 240..249 see a wall 0.8 m ahead; its colour is green everywhere.
  const detail::PixelMap map(camera);
  std::vector<Vec3> want;
  for (int v = 240; v < 250; ++v)
    for (int u = 300; u < 310; ++u) {
      f.depth.at(u, v) = 800;
      want.push_back(map.toWorld(map.deproject(u, v, 0.8)));
    }
  for (std::size_t i = 0; i < f.color.bgr.size(); i += 3) {
    f.color.bgr[i] = 60;
    f.color.bgr[i + 1] = 190;
    f.color.bgr[i + 2] = 40;
  }
  BallDetector det(camera, vision);
  for (bool fast : {true, false}) {
    DetectorTrace trace;
    if (fast) det.detect(f, &trace);
    else det.detectPlain(f, &trace);
    ASSERT_EQ(trace.prototypes.size(), 1u);
    const BallPrototype& p = trace.prototypes[0];
    EXPECT_EQ(p.color, BallColor::Green);
    EXPECT_EQ(trace.colored_points, 100);
    EXPECT_EQ(p.points_W.size(), 100u);  // 1.57 colour pixels per depth pixel: no two share one
    Vec3 sum = Vec3::Zero();
    for (const Vec3& q : want) {
      sum += q;
      EXPECT_NE(std::find(p.points_W.begin(), p.points_W.end(), q), p.points_W.end());
    }
    EXPECT_LT((p.centroid_W - sum / 100.0).norm(), 1e-12);
    // The blob spans the mapped pixels, about 10 x 1.57 = 16 colour pixels a side.
    EXPECT_GT(p.pixels, 14 * 14);
    EXPECT_LT(p.pixels, 19 * 19);
    if (!fast) {
      EXPECT_EQ(trace.points_in_volume, 100);
    }
  }
}

// Prototypes of one colour whose centroids are closer than a ball radius merge; a smaller
// one within prune_distance of a larger one of its colour is dropped, one of another
// colour is not; one with fewer than min_points points is dropped.
TEST(DetectorSteps, MergesAndPrunesPrototypes) {
  CameraConfig camera;
  camera.pitch_deg = 0.0;
  const DetectorConfig config;  // merge 21.35 mm, prune 42.7 mm, min_points 12
  const detail::PixelMap map(camera);
  detail::ObjectStage stage(camera, config, map);
  detail::BlobList blobs;
  // A blob of n points: depth pixels (u0 .. u0 + n - 1, 240) at 0.8 m, about 2 mm apart.
  auto add = [&](BallColor c, int u0, int n) {
    const std::size_t begin = blobs.keys.size();
    for (int i = 0; i < n; ++i) blobs.keys.push_back(detail::makeKey(800, static_cast<std::uint32_t>(240 * 640 + u0 + i)));
    blobs.blobs.push_back({c, 10 * n, 10 * n, begin, blobs.keys.size()});
  };
  add(BallColor::Green, 300, 20);   // A: centroid at u = 309.5
  add(BallColor::Green, 305, 20);   // B: u = 314.5, 10 mm from A: merges
  add(BallColor::Green, 340, 13);   // C: u = 346, 70 mm away: kept
  add(BallColor::Green, 320, 12);   // D: u = 325.5, 28 mm from A + B, fewer points: pruned
  add(BallColor::Blue, 320, 12);    // E: D's place, but blue: kept
  add(BallColor::Orange, 200, 11);  // F: under min_points: dropped
  std::vector<Detection> out;
  DetectorTrace trace;
  stage.run(blobs, 0.001, 0, out, &trace);
  ASSERT_EQ(trace.prototypes.size(), 3u);
  EXPECT_EQ(trace.prototypes[0].color, BallColor::Green);
  EXPECT_EQ(trace.prototypes[0].points_W.size(), 40u);
  EXPECT_EQ(trace.prototypes[0].pixels, 400);
  const Vec3 mid = map.toWorld(map.deproject(312, 240, 0.8));  // A + B's mean column is 312
  EXPECT_NEAR(trace.prototypes[0].centroid_W.y(), mid.y(), 1e-9);
  EXPECT_EQ(trace.prototypes[1].points_W.size(), 13u);
  EXPECT_EQ(trace.prototypes[2].color, BallColor::Blue);
  // Flat rows of points are no balls: RANSAC purges all three.
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(trace.rejected_by_ransac, 3);
}

// The volume mask drops points above z_max or outside the felt area, and only the points
// inside it are segmented.
TEST(DetectorSteps, VolumeMaskDropsPointsOutside) {
  CameraConfig camera;
  camera.pitch_deg = 0.0;
  camera.position = {-0.33, 0.0, 0.05};
  VisionConfig vision;
  RgbdFrame f = render(camera, synth::Scene{{}, 0.02135, false, 0.0, 0.0}, 1);
  std::fill(f.color.bgr.begin(), f.color.bgr.end(), std::uint8_t{255});  // white: no colour
  f.depth.at(320, 240) = 800;  // 0.47 m ahead of the origin, at the camera's height: inside
  f.depth.at(320, 100) = 800;  // 0.29 m above the camera: above z_max = 0.10
  f.depth.at(320, 300) = 200;  // x = -0.13: before the felt
  BallDetector det(camera, vision);
  DetectorTrace trace;
  det.detectPlain(f, &trace);
  EXPECT_EQ(trace.points_in_volume, 1);
  EXPECT_EQ(trace.colored_points, 0);
}

// The default scene: three balls, each found once with its colour, near ones within a
// few millimetres; output in colour order.
TEST(Detector, FindsThreeBallsWithTheirColours) {
  const CameraConfig camera;
  const VisionConfig vision;
  BallDetector det(camera, vision);
  const synth::Scene s = threeBalls();
  const RgbdFrame f = render(camera, s, 7, 3);
  std::string error;
  const DetectionFrame d = det.detect(f, nullptr, &error);
  EXPECT_TRUE(error.empty());
  EXPECT_EQ(d.camera, camera.name);
  EXPECT_EQ(d.frame_number, 3);
  EXPECT_EQ(d.t_exposure, f.t_exposure);
  ASSERT_EQ(d.balls.size(), 3u);
  EXPECT_EQ(d.balls[0].color, BallColor::Green);
  EXPECT_EQ(d.balls[1].color, BallColor::Blue);
  EXPECT_EQ(d.balls[2].color, BallColor::Orange);
  EXPECT_LT(errorTo(s, d.balls[0]), 0.002);  // 0.6 m
  EXPECT_LT(errorTo(s, d.balls[1]), 0.004);  // 1.3 m
  EXPECT_LT(errorTo(s, d.balls[2]), 0.040);  // 2.4 m: 16 mm depth noise per pixel
  for (const Detection& b : d.balls) EXPECT_GT(b.quality, 0.6);
}

// The blur keys (realistic's) leave still balls found where they were; a centre below min_center_height is dropped.
TEST(Detector, BlurKeysKeepStillBallsAndDropCentresBelowTheFelt) {
  const CameraConfig camera;
  VisionConfig blur;
  blur.detector.ignore_points_behind = true;
  blur.detector.depth_refit_iterations = 2;
  blur.detector.min_center_height = 0.0;
  blur.detector.smear_variance_scale = 0.15;
  BallDetector plain(camera, VisionConfig{}), det(camera, blur);
  const synth::Scene s = threeBalls();
  const RgbdFrame f = render(camera, s, 7, 3);
  const DetectionFrame a = plain.detect(f), b = det.detect(f);
  ASSERT_EQ(a.balls.size(), 3u);
  ASSERT_EQ(b.balls.size(), 3u);
  EXPECT_LT(errorTo(s, b.balls[0]), 0.002);  // 0.6 m, refitted on its depth
  EXPECT_LT(errorTo(s, b.balls[1]), 0.004);  // 1.3 m, refitted
  EXPECT_EQ(b.balls[2].p_W, a.balls[2].p_W);  // 2.4 m: beyond depth_refit_max_range
  VisionConfig high = blur;
  high.detector.min_center_height = 0.03;  // above every centre (a radius up)
  EXPECT_TRUE(BallDetector(camera, high).detect(f).balls.empty());
}

// At 0.5-1 m the sphere fit's centre is within 3 mm RMS; the centroid option sits about
// 2r/3 nearer the camera (depth pixels sample the visible cap evenly in the image).
TEST(Detector, SphereFitRemovesTheCentroidBias) {
  const CameraConfig camera;
  VisionConfig centroid;
  centroid.detector.center = CenterMethod::Centroid;
  BallDetector fit(camera, VisionConfig{}), cen(camera, centroid);
  Rng rng(8);
  double se = 0.0, bias = 0.0;
  int n = 0;
  for (int k = 0; k < 24; ++k) {
    synth::Scene s;
    s.balls = {restingBall(BallColor::Blue, rng.uniform(0.15, 0.6), rng.uniform(-0.15, 0.15))};
    const RgbdFrame f = render(camera, s, 100 + static_cast<std::uint64_t>(k), k);
    const DetectionFrame a = fit.detect(f), b = cen.detect(f);
    ASSERT_EQ(a.balls.size(), 1u);
    ASSERT_EQ(b.balls.size(), 1u);
    const Vec3 towards = (camera.X_WC().translation() - s.balls[0].center_W).normalized();
    se += (a.balls[0].p_W - s.balls[0].center_W).squaredNorm();
    bias += (b.balls[0].p_W - s.balls[0].center_W).dot(towards);
    ++n;
  }
  EXPECT_LT(std::sqrt(se / n), 0.003);
  EXPECT_NEAR(bias / n, 2.0 * 0.02135 / 3.0, 0.003);
}

// Every unoccluded ball within 2 m whose image lies inside the colour image is found once,
// with its colour, on felt with floor tiles around it, colour noise and depth holes.
TEST(Detector, FindsEveryUnoccludedBallWithinTwoMetres) {
  const CameraConfig camera;
  const VisionConfig vision;
  BallDetector det(camera, vision);
  const Iso3 X_color_W = camera.X_W_color().inverse();
  Rng rng(20);
  int tried = 0, found = 0;
  while (tried < 60) {
    synth::Scene s;
    s.felt_x_min = vision.volume.x_min;
    s.felt_x_max = vision.volume.x_max;
    s.felt_y_min = vision.volume.y_min;
    s.felt_y_max = vision.volume.y_max;
    s.color_noise = rng.uniform(0.0, 6.0);
    s.hole_probability = rng.uniform(0.0, 0.05);
    const synth::Ball b = restingBall(static_cast<BallColor>(rng.below(3)), rng.uniform(0.0, 1.8), rng.uniform(-0.6, 0.6));
    const Vec3 p_color = X_color_W * b.center_W;
    const Vec2 uv = camera.color.project(p_color);
    const double radius_px = camera.color.fx * s.radius / p_color.z();
    const double range = (b.center_W - camera.X_WC().translation()).norm();
    if (range > 2.0 || uv.x() < radius_px + 2 || uv.x() > 637 - radius_px || uv.y() < radius_px + 2 ||
        uv.y() > 477 - radius_px)
      continue;
    s.balls = {b};
    ++tried;
    const DetectionFrame d = det.detect(render(camera, s, 500 + static_cast<std::uint64_t>(tried), tried));
    if (d.balls.size() == 1 && d.balls[0].color == b.color && (d.balls[0].p_W - b.center_W).norm() < 0.03) ++found;
  }
  EXPECT_EQ(found, tried);
}

// Felt only, at several poses and noise draws: nothing.
TEST(Detector, NoDetectionOnFeltOnly) {
  VisionConfig vision;
  Rng rng(9);
  for (int k = 0; k < 6; ++k) {
    CameraConfig camera;
    camera.pitch_deg = rng.uniform(10.0, 35.0);
    camera.yaw_deg = rng.uniform(-10.0, 10.0);
    BallDetector det(camera, vision);
    const RgbdFrame f = render(camera, synth::Scene{}, 200 + static_cast<std::uint64_t>(k), k);
    DetectorTrace trace;
    EXPECT_TRUE(det.detect(f, &trace).balls.empty());
    EXPECT_EQ(trace.colored_points, 0);
    EXPECT_TRUE(det.detectPlain(f).balls.empty());
  }
}

// Every colour pixel random (over felt depth): segmentation finds colour everywhere, the
// morphology leaves no blob, and nothing is detected.
TEST(Detector, NoDetectionOnColourNoise) {
  const CameraConfig camera;
  BallDetector det(camera, VisionConfig{});
  synth::Scene s;
  s.color_chaos = true;
  for (std::uint64_t seed : {10u, 11u, 12u}) {
    const RgbdFrame f = render(camera, s, seed);
    DetectorTrace trace;
    EXPECT_TRUE(det.detect(f, &trace).balls.empty());
    EXPECT_GT(trace.colored_points, 1000);
    expectSame(det, f, "colour noise");
  }
}

// Zero depth everywhere (balls in colour only) and an all-zero frame: no detection, no error.
TEST(Detector, ZeroDepthAndAllZeroFrames) {
  const CameraConfig camera;
  BallDetector det(camera, VisionConfig{});
  RgbdFrame f = render(camera, threeBalls(), 13);
  std::fill(f.depth.z.begin(), f.depth.z.end(), std::uint16_t{0});
  std::string error = "stale";
  DetectorTrace trace;
  EXPECT_TRUE(det.detect(f, &trace, &error).balls.empty());
  EXPECT_TRUE(error.empty());
  EXPECT_EQ(trace.colored_points, 0);
  EXPECT_TRUE(det.detectPlain(f, nullptr, &error).balls.empty());
  std::fill(f.color.bgr.begin(), f.color.bgr.end(), std::uint8_t{0});
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_TRUE(det.detectPlain(f, nullptr, &error).balls.empty());
  EXPECT_TRUE(error.empty());
}

// Images of the wrong size, short buffers or a bad depth scale: no detections and a
// message naming the mismatch.
TEST(Detector, BadFramesAreReported) {
  const CameraConfig camera;
  BallDetector det(camera, VisionConfig{});
  const RgbdFrame good = render(camera, threeBalls(), 14);
  std::string error;

  RgbdFrame f = good;
  f.color.resize(320, 240);
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("colour image is 320x240"), std::string::npos) << error;
  EXPECT_NE(error.find("640x480"), std::string::npos) << error;
  EXPECT_NE(error.find("front"), std::string::npos) << error;
  EXPECT_TRUE(det.detectPlain(f, nullptr, &error).balls.empty());

  f = good;
  f.depth.resize(848, 480);
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("depth image is 848x480"), std::string::npos) << error;

  f = good;
  f.depth.z.resize(100);
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("depth buffer"), std::string::npos) << error;

  f = good;
  f.color.bgr.clear();
  EXPECT_TRUE(det.detectPlain(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("colour buffer"), std::string::npos) << error;

  f = good;
  f.depth_scale = std::nan("");
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("depth_scale"), std::string::npos) << error;

  EXPECT_EQ(det.detect(good, nullptr, &error).balls.size(), 3u);
  EXPECT_TRUE(error.empty());
}

// A NaN in the camera's pose or the volume: no crash, no detections.
TEST(Detector, NanInConfigurationDoesNotCrash) {
  const RgbdFrame f = render(CameraConfig{}, threeBalls(), 15);
  CameraConfig camera;
  camera.position[0] = std::nan("");
  BallDetector det(camera, VisionConfig{});
  std::string error;
  EXPECT_TRUE(det.detect(f, nullptr, &error).balls.empty());
  EXPECT_NE(error.find("not finite"), std::string::npos);
  EXPECT_TRUE(det.detectPlain(f, nullptr, &error).balls.empty());
  VisionConfig vision;
  vision.volume.z_max = std::nan("");
  BallDetector det2(CameraConfig{}, vision);
  EXPECT_TRUE(det2.detect(f).balls.empty());
  EXPECT_TRUE(det2.detectPlain(f).balls.empty());
}

// Settings the detector cannot work with throw at construction.
TEST(Detector, RejectsUnusableSettings) {
  const CameraConfig camera;
  auto with = [](auto change) {
    VisionConfig v;
    change(v.detector);
    return v;
  };
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.erode_2 = 4; })), std::invalid_argument);
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.green.s_min = 200; d.green.s_max = 100; })),
               std::invalid_argument);
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.ball_radius = 0.0; })), std::invalid_argument);
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.min_points = 2; })), std::invalid_argument);
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.depth_refit_band = 0.0; })), std::invalid_argument);
  EXPECT_THROW(BallDetector(camera, with([](DetectorConfig& d) { d.smear_variance_scale = -1.0; })),
               std::invalid_argument);
  CameraConfig bad = camera;
  bad.depth.fx = -1.0;
  EXPECT_THROW(BallDetector(bad, VisionConfig{}), std::invalid_argument);
  EXPECT_NO_THROW(BallDetector(camera, VisionConfig{}));
}

// The same frame twice gives the same detections, and a moved detector works.
TEST(Detector, DeterministicAndMovable) {
  const CameraConfig camera;
  BallDetector a(camera, VisionConfig{});
  const RgbdFrame f = render(camera, threeBalls(), 16, 5);
  const DetectionFrame d1 = a.detect(f);
  BallDetector b = std::move(a);
  const DetectionFrame d2 = b.detect(f);
  ASSERT_EQ(d1.balls.size(), d2.balls.size());
  for (std::size_t k = 0; k < d1.balls.size(); ++k) EXPECT_EQ(d1.balls[k].p_W, d2.balls[k].p_W);
}

/// A random scene: 0-6 balls of random colours on the felt (some touching, some at the
/// image edges or outside the volume), random noise and holes.
synth::Scene randomScene(Rng& rng) {
  synth::Scene s;
  const int n = static_cast<int>(rng.below(7));
  for (int i = 0; i < n; ++i) {
    const auto color = static_cast<BallColor>(rng.below(3));
    s.balls.push_back(restingBall(color, rng.uniform(-0.1, 2.6), rng.uniform(-1.1, 1.1)));
    if (rng.bernoulli(0.2)) {  // a touching neighbour
      const Vec3 c = s.balls.back().center_W;
      const double a = rng.uniform(0.0, 2.0 * kPi);
      s.balls.push_back(restingBall(static_cast<BallColor>(rng.below(3)), c.x() + 2.0 * s.radius * std::cos(a),
                                    c.y() + 2.0 * s.radius * std::sin(a)));
    }
  }
  s.depth_noise = rng.uniform(0.0, 2.0);
  s.color_noise = rng.uniform(0.0, 8.0);
  s.hole_probability = rng.bernoulli(0.5) ? rng.uniform(0.0, 0.2) : 0.0;
  s.color_chaos = rng.bernoulli(0.08);
  return s;
}

// The fast path equals the plain one, detections, prototypes and counts, on many frames:
// random poses, scenes, noise, holes, felt-only and colour-noise frames.
TEST(Detector, FastEqualsPlainOnManyFrames) {
  Rng rng(17);
  int with_balls = 0;
  for (int k = 0; k < 40; ++k) {
    CameraConfig camera;
    if (k % 4 != 0) {
      camera.pitch_deg = rng.uniform(8.0, 40.0);
      camera.yaw_deg = rng.uniform(-15.0, 15.0);
      camera.roll_deg = rng.uniform(-4.0, 4.0);
      camera.position = {rng.uniform(-0.5, -0.2), rng.uniform(-0.2, 0.2), rng.uniform(0.2, 0.6)};
      camera.depth_to_color = {rng.uniform(0.0, 0.03), rng.uniform(-0.005, 0.005), rng.uniform(-0.005, 0.005)};
    }
    VisionConfig vision;
    if (k % 5 == 1) vision.detector.center = CenterMethod::Centroid;
    if (k % 7 == 2) vision.detector.dilate_2 = 9;
    BallDetector det(camera, vision);
    const synth::Scene s = randomScene(rng);
    const RgbdFrame f = render(camera, s, 300 + static_cast<std::uint64_t>(k), k);
    expectSame(det, f, "frame " + std::to_string(k));
    with_balls += det.detect(f).balls.empty() ? 0 : 1;
  }
  EXPECT_GT(with_balls, 15);  // the comparison covered frames with detections
}

// The pixel stages themselves give equal blob lists (keys in the same order).
TEST(Detector, PixelStagesGiveEqualBlobs) {
  const CameraConfig camera;
  const VisionConfig vision;
  const detail::PixelMap map(camera);
  const detail::PixelParams params(vision);
  detail::FastPixelStage fast(map, params);
  Rng rng(18);
  for (int k = 0; k < 8; ++k) {
    const RgbdFrame f = render(camera, randomScene(rng), 400 + static_cast<std::uint64_t>(k), k);
    detail::BlobList a, b;
    detail::PixelCounts ca, cb;
    fast.run(f, a, ca);
    detail::plainPixelStage(f, map, params, b, cb);
    EXPECT_EQ(a, b) << "frame " << k;
    EXPECT_EQ(ca.colored_points, cb.colored_points);
  }
  // A felt-only frame classifies no colour pixel, so no depth tile is deprojected.
  fast.run(render(camera, synth::Scene{}, 19), *std::make_unique<detail::BlobList>(), *std::make_unique<detail::PixelCounts>());
  EXPECT_EQ(fast.classifiedPixels(), 0u);
  EXPECT_EQ(fast.mappedTiles(), 0u);
}

} // namespace
} // namespace gk
