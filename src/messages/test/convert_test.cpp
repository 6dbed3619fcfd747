#include "gk/messages/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gk/common/rng.hpp"
#include "gklcm/detections_t.hpp"

namespace gk::msg {
namespace {

DetectionFrame sampleFrame() {
  DetectionFrame f;
  f.camera = "front";
  f.frame_number = 42;
  f.t_exposure = 1.2345;
  Detection d;
  d.color = BallColor::Orange;
  d.p_W = Vec3(1.5, -0.25, 0.021);
  d.quality = 0.9;
  d.cov_W << 1e-6, 2e-7, 0, 2e-7, 3e-6, 0, 0, 0, 4e-6;
  f.balls.push_back(d);
  d.color = BallColor::Blue;
  d.p_W = Vec3(0.7, 0.1, 0.02);
  f.balls.push_back(d);
  return f;
}

// Detections go out and come back bit for bit.
TEST(Messages, DetectionsRoundTrip) {
  const DetectionFrame f = sampleFrame();
  const std::vector<std::uint8_t> bytes = encodeDetections(f, 123);
  const Decoded<DetectionFrame> back = decodeDetections(bytes.data(), bytes.size());
  ASSERT_TRUE(back.value) << back.error;
  EXPECT_EQ(back.value->camera, "front");
  EXPECT_EQ(back.value->frame_number, 42);
  EXPECT_EQ(back.value->t_exposure, 1.2345);
  ASSERT_EQ(back.value->balls.size(), 2u);
  EXPECT_EQ(back.value->balls[0].color, BallColor::Orange);
  EXPECT_EQ(back.value->balls[0].p_W, f.balls[0].p_W);
  EXPECT_EQ(back.value->balls[0].cov_W, f.balls[0].cov_W);
  EXPECT_EQ(back.value->balls[1].color, BallColor::Blue);
}

// The plan, the world state, the arm status and a calibration round-trip too.
TEST(Messages, OtherTypesRoundTrip) {
  Plan plan{PlanTarget{Pose2{Vec2(0.15, -0.05), 0.3}, 7, 2.5}};
  const auto p = encodePlan(plan, 1);
  const Decoded<Plan> pb = decodePlan(p.data(), p.size());
  ASSERT_TRUE(pb.value && pb.value->target) << pb.error;
  EXPECT_EQ(pb.value->target->paddle.p, plan.target->paddle.p);
  EXPECT_EQ(pb.value->target->ball_id, 7);
  const auto empty = encodePlan(Plan{}, 1);
  EXPECT_FALSE(decodePlan(empty.data(), empty.size()).value->target);

  WorldState w;
  w.t = 3.0;
  TrackSummary s;
  s.id = 4;
  s.color = BallColor::Green;
  s.confirmed = true;
  s.p = Vec2(1.0, 0.2);
  s.v = Vec2(-2.0, 0.1);
  s.decel = 0.3;
  s.goal_line_y = 0.05;
  s.schedule_rank = 2;
  s.t_meet = 3.4;
  w.balls.push_back(s);
  w.plan = plan;
  const auto wb = encodeWorld(w, 2);
  const Decoded<WorldState> wd = decodeWorld(wb.data(), wb.size());
  ASSERT_TRUE(wd.value) << wd.error;
  ASSERT_EQ(wd.value->balls.size(), 1u);
  EXPECT_EQ(wd.value->balls[0].v, s.v);
  EXPECT_EQ(*wd.value->balls[0].goal_line_y, 0.05);
  EXPECT_EQ(wd.value->balls[0].schedule_rank, 2);
  EXPECT_EQ(wd.value->balls[0].t_meet, 3.4);
  EXPECT_EQ(wd.value->plan.target->paddle.theta, 0.3);

  ArmStatus a;
  a.code = ArmStatusCode::KeepOut;
  a.q_present = {0.1, -0.2, 0.3};
  a.q_goal = {0.2, -0.1, 0.0};
  a.way = 2;
  a.detail = "forearm 0.041 m from the shoulder axis";
  const auto ab = encodeArmStatus(a, 9.5, 3);
  const Decoded<TimedArmStatus> ad = decodeArmStatus(ab.data(), ab.size());
  ASSERT_TRUE(ad.value) << ad.error;
  EXPECT_EQ(ad.value->status.code, ArmStatusCode::KeepOut);
  EXPECT_EQ(ad.value->status.q_present.elbow, -0.2);
  EXPECT_EQ(ad.value->status.detail, a.detail);
  EXPECT_EQ(ad.value->t, 9.5);

  CalibrationResult r;
  r.R_WC = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  r.p_WC = Vec3(-0.33, 0.0, 0.35);
  r.pitch = 0.31;
  const auto cb = encodeCalibration("front", r, 4);
  const Decoded<CameraCalibration> cd = decodeCalibration(cb.data(), cb.size());
  ASSERT_TRUE(cd.value) << cd.error;
  EXPECT_EQ(cd.value->camera, "front");
  EXPECT_EQ(cd.value->result.R_WC, r.R_WC);
  EXPECT_EQ(cd.value->result.pitch, 0.31);
}

// A calibration message may not put the camera where a configuration could not: far away,
// underground, turned by absurd angles, or "rotated" by a shear of determinant 1 (issue 18 item 8).
TEST(Messages, ImplausibleCalibrationIsRefused) {
  const auto refused = [](const CalibrationResult& r, const std::string& why) {
    const auto b = encodeCalibration("front", r, 4);
    const Decoded<CameraCalibration> d = decodeCalibration(b.data(), b.size());
    EXPECT_FALSE(d.value) << why;
    EXPECT_NE(d.error.find(why), std::string::npos) << d.error;
  };
  CalibrationResult good;
  good.p_WC = Vec3(-0.33, 0.0, 0.35);
  good.plane_height = 0.35;
  CalibrationResult r = good;
  r.p_WC.x() = 1e300;
  refused(r, "outside -10..10 m");
  r = good;
  r.p_WC.z() = -3.0;
  refused(r, "below the felt");
  r = good;
  r.yaw = 1e10;
  refused(r, "outside");
  r = good;
  r.R_WC << 1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0;  // a shear: determinant 1
  refused(r, "not orthonormal");
  const auto b = encodeCalibration("front", good, 4);
  EXPECT_TRUE(decodeCalibration(b.data(), b.size()).value);
}

// Malformed input is refused with the reason, never a crash: truncations at every length,
// random bytes, another type's bytes, an oversized buffer, bad values inside a valid encoding.
TEST(Messages, MalformedIsRefused) {
  const std::vector<std::uint8_t> good = encodeDetections(sampleFrame(), 5);
  for (std::size_t n = 0; n < good.size(); ++n) {
    const Decoded<DetectionFrame> d = decodeDetections(good.data(), n);
    EXPECT_FALSE(d.value) << "truncated to " << n << " bytes";
    EXPECT_FALSE(d.error.empty());
  }
  Rng rng(4);
  for (int k = 0; k < 2000; ++k) {
    std::vector<std::uint8_t> junk(static_cast<std::size_t>(rng.uniform(1.0, 400.0)));
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng.uniform(0.0, 256.0));
    const Decoded<DetectionFrame> d = decodeDetections(junk.data(), junk.size());
    EXPECT_TRUE(d.value || !d.error.empty());
  }
  const auto plan = encodePlan(Plan{}, 1);
  const Decoded<DetectionFrame> wrong = decodeDetections(plan.data(), plan.size());
  EXPECT_FALSE(wrong.value);
  EXPECT_NE(wrong.error.find("detections_t"), std::string::npos) << wrong.error;

  std::vector<std::uint8_t> huge(kMaxMessageBytes + 1, 0);
  EXPECT_NE(decodeDetections(huge.data(), huge.size()).error.find("more than"), std::string::npos);

  DetectionFrame nan = sampleFrame();
  nan.balls[1].p_W.y() = std::numeric_limits<double>::quiet_NaN();
  const auto nb = encodeDetections(nan, 1);
  EXPECT_NE(decodeDetections(nb.data(), nb.size()).error.find("balls[1]"), std::string::npos);

  gklcm::detections_t m;
  m.utime = 0;
  m.frame_number = 0;
  m.t_exposure = 0.0;
  gklcm::ball_detection_t b{};
  b.color = 7;
  m.balls.push_back(b);
  m.num_balls = 1;
  std::vector<std::uint8_t> bad(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bad.data(), 0, static_cast<int>(bad.size()));
  EXPECT_NE(decodeDetections(bad.data(), bad.size()).error.find("color 7"), std::string::npos);
}

} // namespace
} // namespace gk::msg

namespace gk::msg {
namespace {

RgbdFrame sampleRgbd(int w, int h) {
  RgbdFrame f;
  f.camera = "front";
  f.frame_number = 7;
  f.t_exposure = 1.8e9 + 0.25;
  f.color.resize(w, h);
  f.depth.resize(w, h);
  Rng rng(5);
  for (std::uint8_t& b : f.color.bgr) b = static_cast<std::uint8_t>(rng.below(256));
  for (std::uint16_t& z : f.depth.z) z = static_cast<std::uint16_t>(rng.below(65536));
  f.color_intrinsics.width = f.depth_intrinsics.width = w;
  f.color_intrinsics.height = f.depth_intrinsics.height = h;
  f.depth_intrinsics.fx = 390.0;
  f.X_color_depth.translation() = Vec3(0.015, 0.0, 0.0);
  f.X_color_depth.linear() = Eigen::AngleAxisd(0.01, Vec3::UnitY()).toRotationMatrix();
  return f;
}

// A whole D435 frame goes out and comes back pixel for pixel, with its timing, imagers and extrinsics.
TEST(Messages, FrameRoundTrip) {
  const RgbdFrame f = sampleRgbd(640, 480);
  const std::vector<std::uint8_t> bytes = encodeFrame(f, 99);
  EXPECT_GT(bytes.size(), 640u * 480u * 5u);
  const Decoded<RgbdFrame> back = decodeFrame(bytes.data(), bytes.size());
  ASSERT_TRUE(back.value) << back.error;
  EXPECT_EQ(back.utime, 99);
  EXPECT_EQ(back.value->camera, "front");
  EXPECT_EQ(back.value->frame_number, 7);
  EXPECT_EQ(back.value->t_exposure, f.t_exposure);
  EXPECT_EQ(back.value->color.bgr, f.color.bgr);
  EXPECT_EQ(back.value->depth.z, f.depth.z);
  EXPECT_EQ(back.value->depth_intrinsics.fx, 390.0);
  EXPECT_EQ(back.value->color.width, 640);
  EXPECT_TRUE(back.value->X_color_depth.isApprox(f.X_color_depth, 1e-15));
}

// A frame whose images disagree with their sizes, or that is cut short, is refused with the reason.
TEST(Messages, MalformedFrameIsRefused) {
  RgbdFrame f = sampleRgbd(64, 48);
  f.color.bgr.resize(f.color.bgr.size() - 3);
  std::vector<std::uint8_t> bytes = encodeFrame(f, 1);
  Decoded<RgbdFrame> back = decodeFrame(bytes.data(), bytes.size());
  EXPECT_FALSE(back.value);
  EXPECT_NE(back.error.find("color has"), std::string::npos) << back.error;

  f = sampleRgbd(64, 48);
  bytes = encodeFrame(f, 1);
  back = decodeFrame(bytes.data(), bytes.size() / 2);
  EXPECT_FALSE(back.value);
  EXPECT_NE(back.error.find("beyond the message"), std::string::npos) << back.error;
  back = decodeFrame(bytes.data(), 40);
  EXPECT_FALSE(back.value);
  EXPECT_NE(back.error.find("do not decode"), std::string::npos) << back.error;

  f.depth_scale = std::numeric_limits<double>::quiet_NaN();
  bytes = encodeFrame(f, 1);
  back = decodeFrame(bytes.data(), bytes.size());
  EXPECT_FALSE(back.value);
  EXPECT_NE(back.error.find("depth_scale"), std::string::npos) << back.error;

  // Detections are not a frame.
  const std::vector<std::uint8_t> det = encodeDetections(DetectionFrame{}, 1);
  EXPECT_FALSE(decodeFrame(det.data(), det.size()).value);
  const std::vector<std::uint8_t> huge(kMaxFrameBytes + 1, 0);
  back = decodeFrame(huge.data(), huge.size());
  EXPECT_NE(back.error.find("more than"), std::string::npos) << back.error;
}

} // namespace
} // namespace gk::msg

namespace gk::msg {
namespace {

// Bytes with the right fingerprint and hostile counts (a negative ball count, a string
// length of zero, an image size of 2 GB) are refused, not thrown from inside lcm-gen's
// decoder or allocated.
TEST(Messages, HostileCountsWithAValidFingerprintAreRefused) {
  gklcm::detections_t m;
  m.camera = "front";
  m.num_balls = -1;  // lcm-gen encodes no ball for it
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  Decoded<DetectionFrame> d = decodeDetections(bytes.data(), bytes.size());
  EXPECT_FALSE(d.value);
  EXPECT_NE(d.error.find("num_balls -1"), std::string::npos) << d.error;

  m.num_balls = 0;
  bytes.resize(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes[8 + 8 + 3] = 0;  // the camera string's length (big-endian int32 after hash and utime): 0
  d = decodeDetections(bytes.data(), bytes.size());
  EXPECT_FALSE(d.value);
  EXPECT_NE(d.error.find("camera has a length of 0 bytes"), std::string::npos) << d.error;
  bytes[8 + 8] = 0x80;  // INT_MIN: lcm-gen's decoder would overflow computing length - 1
  d = decodeDetections(bytes.data(), bytes.size());
  EXPECT_FALSE(d.value);
  EXPECT_NE(d.error.find("camera has a length of -2147483648"), std::string::npos) << d.error;

  RgbdFrame f = sampleRgbd(16, 16);
  bytes = encodeFrame(f, 1);
  // color_size follows hash, utime, camera ("front": 4 + 6), frame number, exposure and 40 bytes of intrinsics.
  const std::size_t at = 8 + 8 + 4 + 6 + 8 + 8 + 40;
  bytes[at] = 0x7f;
  Decoded<RgbdFrame> r = decodeFrame(bytes.data(), bytes.size());
  EXPECT_FALSE(r.value);
  EXPECT_NE(r.error.find("color_size"), std::string::npos) << r.error;
  bytes[at] = 0xff;  // negative
  r = decodeFrame(bytes.data(), bytes.size());
  EXPECT_FALSE(r.value);
  EXPECT_NE(r.error.find("color_size"), std::string::npos) << r.error;
}

// Every single-byte corruption of a valid message of each type is either decoded or refused
// with a reason: never thrown, never a crash (the random-bytes test never gets past the
// fingerprint; this one does).
TEST(Messages, EveryByteCorruptedIsHandled) {
  DetectionFrame f = sampleFrame();
  const std::vector<std::vector<std::uint8_t>> messages = {
      encodeDetections(f, 1), encodePlan(Plan{PlanTarget{Pose2{Vec2(0.2, 0.1), 0.3}, 2, 4.0}}, 2),
      encodeArmStatus(ArmStatus{}, 1.0, 3), encodeFrame(sampleRgbd(16, 16), 4)};
  for (const std::vector<std::uint8_t>& good : messages) {
    for (std::size_t i = 8; i < std::min<std::size_t>(good.size(), 200); ++i) {
      for (const std::uint8_t v : {std::uint8_t{0x00}, std::uint8_t{0x80}, std::uint8_t{0xff}}) {
        std::vector<std::uint8_t> b = good;
        b[i] = v;
        const auto check = [&](const auto& d) { EXPECT_TRUE(d.value.has_value() || !d.error.empty()) << i; };
        EXPECT_NO_THROW(check(decodeDetections(b.data(), b.size())));
        EXPECT_NO_THROW(check(decodePlan(b.data(), b.size())));
        EXPECT_NO_THROW(check(decodeArmStatus(b.data(), b.size())));
        EXPECT_NO_THROW(check(decodeFrame(b.data(), b.size())));
        EXPECT_NO_THROW(check(decodeWorld(b.data(), b.size())));
      }
    }
  }
}

} // namespace
} // namespace gk::msg
