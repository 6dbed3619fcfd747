#include "gk/messages/convert.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "gklcm/arm_plan_t.hpp"
#include "gklcm/arm_status_t.hpp"
#include "gklcm/calibration_t.hpp"
#include "gklcm/detections_t.hpp"
#include "gklcm/rgbd_frame_t.hpp"
#include "gklcm/world_state_t.hpp"

namespace gk::msg {
namespace {

template <class M>
std::vector<std::uint8_t> encode(const M& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

/// Decodes the LCM bytes of M, or says why not.
template <class M>
std::optional<M> decodeRaw(const void* data, std::size_t size, const char* type, std::string& error,
                           std::size_t max_bytes = kMaxMessageBytes) {
  if (!data || size == 0) {
    error = fmt::format("{}: empty message", type);
    return std::nullopt;
  }
  if (size > max_bytes) {
    error = fmt::format("{}: {} bytes, more than the {} any message of ours needs", type, size, max_bytes);
    return std::nullopt;
  }
  M m;
  int used = -1;
  // lcm-gen's decoders size their strings and arrays from the counts in the bytes before
  // checking them against the message: a negative count throws from inside them.
  try {
    used = m.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {
    used = -1;
  }
  if (used < 0) {
    error = fmt::format("{}: {} bytes do not decode (wrong type, truncated or corrupt)", type, size);
    return std::nullopt;
  }
  return m;
}

bool finite(double x) { return std::isfinite(x); }

/// Reads LCM's big-endian fields in place, for checking counts before lcm-gen's decoder
/// allocates by them (it resizes first, then finds the bytes missing).
class Peek {
public:
  Peek(const void* data, std::size_t size) : p_(static_cast<const std::uint8_t*>(data)), size_(size) {}
  bool skip(std::size_t n) {
    if (n > size_ - pos_) return false;
    pos_ += n;
    return true;
  }
  std::optional<std::int64_t> int64() {
    if (8 > size_ - pos_) return std::nullopt;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p_[pos_++];
    return static_cast<std::int64_t>(v);
  }
  std::optional<std::int32_t> int32() {
    if (4 > size_ - pos_) return std::nullopt;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | p_[pos_++];
    return static_cast<std::int32_t>(v);
  }
  /// Skips an LCM string (int32 length including the NUL, then the bytes). nullopt if the
  /// message ends first; otherwise why the length cannot be right, or empty. (lcm-gen's
  /// decoder computes length - 1 before checking: INT_MIN overflows there.)
  std::optional<std::string> string(const char* type, const char* field) {
    const std::optional<std::int32_t> n = int32();
    if (!n) return std::nullopt;
    if (*n <= 0 || static_cast<std::size_t>(*n) > left())
      return fmt::format("{}: {} has a length of {} bytes, not 1 .. the {} left in the message", type, field, *n,
                         left());
    skip(static_cast<std::size_t>(*n));
    return std::string();
  }
  std::size_t left() const { return size_ - pos_; }

private:
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Why a detections_t's ball count cannot be right, or empty.
std::string checkDetectionsCounts(const void* data, std::size_t size) {
  Peek k(data, size);
  std::optional<std::int32_t> n;
  if (k.int64() != gklcm::detections_t::getHash()) return {};  // another type: the decoder says so
  if (!k.skip(8)) return {};                                  // cut short: the decoder says so
  const std::optional<std::string> camera = k.string("detections_t", "camera");
  if (!camera || !camera->empty()) return camera.value_or("");
  if (!k.skip(8 + 8) || !(n = k.int32())) return {};
  if (*n < 0 || *n > kMaxBalls) return fmt::format("detections_t: num_balls {} is outside 0..{}", *n, kMaxBalls);
  return {};
}

/// Why an arm_status_t's detail string cannot be right, or empty.
std::string checkArmStatusCounts(const void* data, std::size_t size) {
  Peek k(data, size);
  if (k.int64() != gklcm::arm_status_t::getHash()) return {};
  if (!k.skip(8 + 8 + 1 + 24 + 24 + 1)) return {};
  return k.string("arm_status_t", "detail").value_or("");
}

/// Why a calibration_t's camera string cannot be right, or empty.
std::string checkCalibrationCounts(const void* data, std::size_t size) {
  Peek k(data, size);
  if (k.int64() != gklcm::calibration_t::getHash()) return {};
  if (!k.skip(8)) return {};
  return k.string("calibration_t", "camera").value_or("");
}

/// Why a world_state_t's ball count cannot be right, or empty.
std::string checkWorldCounts(const void* data, std::size_t size) {
  Peek k(data, size);
  std::optional<std::int32_t> n;
  if (k.int64() != gklcm::world_state_t::getHash()) return {};
  if (!k.skip(8 + 8) || !(n = k.int32())) return {};
  if (*n < 0 || *n > kMaxBalls) return fmt::format("world_state_t: num_balls {} is outside 0..{}", *n, kMaxBalls);
  return {};
}

/// Why an rgbd_frame_t's image sizes cannot be right, or empty.
std::string checkFrameCounts(const void* data, std::size_t size) {
  constexpr std::size_t kIntrinsics = 4 + 4 + 4 * 8;
  Peek k(data, size);
  std::optional<std::int32_t> color, depth;
  if (k.int64() != gklcm::rgbd_frame_t::getHash()) return {};
  if (!k.skip(8)) return {};
  const std::optional<std::string> camera = k.string("rgbd_frame_t", "camera");
  if (!camera || !camera->empty()) return camera.value_or("");
  if (!k.skip(8 + 8 + kIntrinsics) || !(color = k.int32())) return {};
  if (*color < 0 || static_cast<std::size_t>(*color) > k.left())
    return fmt::format("rgbd_frame_t: color_size {} bytes is negative or beyond the message's {} bytes", *color, size);
  if (!k.skip(static_cast<std::size_t>(*color)) || !k.skip(kIntrinsics + 8) || !(depth = k.int32())) return {};
  if (*depth < 0 || static_cast<std::size_t>(*depth) > k.left())
    return fmt::format("rgbd_frame_t: depth_size {} bytes is negative or beyond the message's {} bytes", *depth, size);
  return {};
}

template <std::size_t N>
bool allFinite(const double (&a)[N]) {
  for (const double x : a)
    if (!std::isfinite(x)) return false;
  return true;
}

std::optional<BallColor> colourOf(std::int8_t c) {
  if (c < 0 || c > 2) return std::nullopt;
  return static_cast<BallColor>(c);
}

} // namespace

std::int64_t utimeNow() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::vector<std::uint8_t> encodeDetections(const DetectionFrame& frame, std::int64_t utime) {
  gklcm::detections_t m;
  m.utime = utime;
  m.camera = frame.camera;
  m.frame_number = frame.frame_number;
  m.t_exposure = frame.t_exposure;
  for (const Detection& d : frame.balls) {
    gklcm::ball_detection_t b;
    b.color = static_cast<std::int8_t>(d.color);
    for (int i = 0; i < 3; ++i) b.p_W[i] = d.p_W[i];
    b.quality = d.quality;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.cov_W[3 * r + c] = d.cov_W(r, c);
    m.balls.push_back(b);
  }
  m.num_balls = static_cast<std::int32_t>(m.balls.size());
  return encode(m);
}

Decoded<DetectionFrame> decodeDetections(const void* data, std::size_t size) {
  Decoded<DetectionFrame> out;
  if (data && size >= 8 && size <= kMaxMessageBytes) {
    out.error = checkDetectionsCounts(data, size);
    if (!out.error.empty()) return out;
  }
  const std::optional<gklcm::detections_t> m = decodeRaw<gklcm::detections_t>(data, size, "detections_t", out.error);
  if (m) out.utime = m->utime;
  if (!m) return out;
  if (m->num_balls < 0 || m->num_balls > kMaxBalls) {
    out.error = fmt::format("detections_t: num_balls {} is outside 0..{}", m->num_balls, kMaxBalls);
    return out;
  }
  if (!finite(m->t_exposure)) {
    out.error = "detections_t: t_exposure is not finite";
    return out;
  }
  DetectionFrame f;
  f.camera = m->camera;
  f.frame_number = m->frame_number;
  f.t_exposure = m->t_exposure;
  for (std::size_t i = 0; i < m->balls.size(); ++i) {
    const gklcm::ball_detection_t& b = m->balls[i];
    const std::optional<BallColor> c = colourOf(b.color);
    if (!c) {
      out.error = fmt::format("detections_t: balls[{}].color {} is not 0 (green), 1 (blue) or 2 (orange)", i, b.color);
      return out;
    }
    if (!allFinite(b.p_W) || !allFinite(b.cov_W) || !finite(b.quality)) {
      out.error = fmt::format("detections_t: balls[{}] has a value that is not finite", i);
      return out;
    }
    Detection d;
    d.color = *c;
    d.p_W = Vec3(b.p_W[0], b.p_W[1], b.p_W[2]);
    d.quality = b.quality;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) d.cov_W(r, col) = b.cov_W[3 * r + col];
    f.balls.push_back(d);
  }
  out.value = std::move(f);
  return out;
}

namespace {

gklcm::arm_plan_t planMessage(const Plan& plan, std::int64_t utime) {
  gklcm::arm_plan_t m{};
  m.utime = utime;
  m.has_target = plan.target.has_value();
  if (plan.target) {
    m.paddle_p[0] = plan.target->paddle.p.x();
    m.paddle_p[1] = plan.target->paddle.p.y();
    m.paddle_theta = plan.target->paddle.theta;
    m.ball_id = plan.target->ball_id;
    m.t_arrival = plan.target->t_arrival;
  }
  return m;
}

std::optional<Plan> planOf(const gklcm::arm_plan_t& m, std::string& error) {
  Plan p;
  if (!m.has_target) return p;
  if (!allFinite(m.paddle_p) || !finite(m.paddle_theta) || !finite(m.t_arrival)) {
    error = "arm_plan_t: the paddle target is not finite";
    return std::nullopt;
  }
  p.target = PlanTarget{Pose2{Vec2(m.paddle_p[0], m.paddle_p[1]), m.paddle_theta}, m.ball_id, m.t_arrival};
  return p;
}

} // namespace

std::vector<std::uint8_t> encodePlan(const Plan& plan, std::int64_t utime) { return encode(planMessage(plan, utime)); }

Decoded<Plan> decodePlan(const void* data, std::size_t size) {
  Decoded<Plan> out;
  const std::optional<gklcm::arm_plan_t> m = decodeRaw<gklcm::arm_plan_t>(data, size, "arm_plan_t", out.error);
  if (m) out.utime = m->utime;
  if (m) out.value = planOf(*m, out.error);
  return out;
}

std::vector<std::uint8_t> encodeWorld(const WorldState& world, std::int64_t utime) {
  gklcm::world_state_t m{};
  m.utime = utime;
  m.t = world.t;
  for (const TrackSummary& s : world.balls) {
    gklcm::tracked_ball_t b{};
    b.id = s.id;
    b.color = static_cast<std::int8_t>(s.color);
    b.odds = s.odds;
    b.confirmed = s.confirmed;
    b.t = s.t;
    b.p[0] = s.p.x();
    b.p[1] = s.p.y();
    b.v[0] = s.v.x();
    b.v[1] = s.v.y();
    b.decel = s.decel;
    b.has_goal_line_y = s.goal_line_y.has_value();
    b.goal_line_y = s.goal_line_y.value_or(0.0);
    b.schedule_rank = static_cast<std::int8_t>(std::clamp(s.schedule_rank, 0, 127));
    b.t_meet = s.t_meet;
    m.balls.push_back(b);
  }
  m.num_balls = static_cast<std::int32_t>(m.balls.size());
  m.plan = planMessage(world.plan, utime);
  return encode(m);
}

Decoded<WorldState> decodeWorld(const void* data, std::size_t size) {
  Decoded<WorldState> out;
  if (data && size >= 8 && size <= kMaxMessageBytes) {
    out.error = checkWorldCounts(data, size);
    if (!out.error.empty()) return out;
  }
  const std::optional<gklcm::world_state_t> m = decodeRaw<gklcm::world_state_t>(data, size, "world_state_t", out.error);
  if (m) out.utime = m->utime;
  if (!m) return out;
  if (m->num_balls < 0 || m->num_balls > kMaxBalls) {
    out.error = fmt::format("world_state_t: num_balls {} is outside 0..{}", m->num_balls, kMaxBalls);
    return out;
  }
  WorldState w;
  w.t = m->t;
  for (std::size_t i = 0; i < m->balls.size(); ++i) {
    const gklcm::tracked_ball_t& b = m->balls[i];
    const std::optional<BallColor> c = colourOf(b.color);
    if (!c || !allFinite(b.p) || !allFinite(b.v) || !finite(b.t) || !finite(b.odds) || !finite(b.decel) ||
        !finite(b.t_meet)) {
      out.error = fmt::format("world_state_t: balls[{}] has an unknown colour or a value that is not finite", i);
      return out;
    }
    if (b.schedule_rank < 0 || b.schedule_rank > kMaxBalls) {
      out.error = fmt::format("world_state_t: balls[{}].schedule_rank {} is outside 0..{}", i, b.schedule_rank, kMaxBalls);
      return out;
    }
    TrackSummary s;
    s.id = b.id;
    s.color = *c;
    s.odds = b.odds;
    s.confirmed = b.confirmed;
    s.t = b.t;
    s.p = Vec2(b.p[0], b.p[1]);
    s.v = Vec2(b.v[0], b.v[1]);
    s.decel = b.decel;
    if (b.has_goal_line_y) s.goal_line_y = b.goal_line_y;
    s.schedule_rank = b.schedule_rank;
    s.t_meet = b.t_meet;
    w.balls.push_back(s);
  }
  const std::optional<Plan> plan = planOf(m->plan, out.error);
  if (!plan) return out;
  w.plan = *plan;
  out.value = std::move(w);
  return out;
}

std::vector<std::uint8_t> encodeArmStatus(const ArmStatus& status, double t, std::int64_t utime) {
  gklcm::arm_status_t m{};
  m.utime = utime;
  m.t = t;
  m.code = static_cast<std::int8_t>(status.code);
  for (int j = 0; j < 3; ++j) {
    m.q_present[j] = status.q_present[j];
    m.q_goal[j] = status.q_goal[j];
  }
  m.way = static_cast<std::int8_t>(status.way);
  m.detail = !status.detail.empty() ? status.detail : status.bus.detail;
  return encode(m);
}

Decoded<TimedArmStatus> decodeArmStatus(const void* data, std::size_t size) {
  Decoded<TimedArmStatus> out;
  if (data && size >= 8 && size <= kMaxMessageBytes) {
    out.error = checkArmStatusCounts(data, size);
    if (!out.error.empty()) return out;
  }
  const std::optional<gklcm::arm_status_t> m = decodeRaw<gklcm::arm_status_t>(data, size, "arm_status_t", out.error);
  if (m) out.utime = m->utime;
  if (!m) return out;
  if (m->code < 0 || m->code > static_cast<std::int8_t>(ArmStatusCode::BusError)) {
    out.error = fmt::format("arm_status_t: code {} is not a status (0..5)", m->code);
    return out;
  }
  if (!allFinite(m->q_present) || !allFinite(m->q_goal) || !finite(m->t)) {
    out.error = "arm_status_t: a joint angle or the time is not finite";
    return out;
  }
  TimedArmStatus s;
  s.t = m->t;
  s.status.code = static_cast<ArmStatusCode>(m->code);
  for (int j = 0; j < 3; ++j) {
    s.status.q_present[j] = m->q_present[j];
    s.status.q_goal[j] = m->q_goal[j];
  }
  s.status.way = m->way;
  s.status.detail = m->detail;
  out.value = std::move(s);
  return out;
}

std::vector<std::uint8_t> encodeCalibration(const std::string& camera, const CalibrationResult& r, std::int64_t utime) {
  gklcm::calibration_t m{};
  m.utime = utime;
  m.camera = camera;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.rotation[3 * i + j] = r.R_WC(i, j);
  for (int i = 0; i < 3; ++i) m.translation[i] = r.p_WC[i];
  m.height = r.plane_height;
  m.roll = r.roll;
  m.pitch = r.pitch;
  m.yaw = r.yaw;
  return encode(m);
}

Decoded<CameraCalibration> decodeCalibration(const void* data, std::size_t size) {
  Decoded<CameraCalibration> out;
  if (data && size >= 8 && size <= kMaxMessageBytes) {
    out.error = checkCalibrationCounts(data, size);
    if (!out.error.empty()) return out;
  }
  const std::optional<gklcm::calibration_t> m = decodeRaw<gklcm::calibration_t>(data, size, "calibration_t", out.error);
  if (m) out.utime = m->utime;
  if (!m) return out;
  if (!allFinite(m->rotation) || !allFinite(m->translation) || !finite(m->height) || !finite(m->roll) ||
      !finite(m->pitch) || !finite(m->yaw)) {
    out.error = "calibration_t: a value is not finite";
    return out;
  }
  CameraCalibration c;
  c.camera = m->camera;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.result.R_WC(i, j) = m->rotation[3 * i + j];
  if (std::abs(c.result.R_WC.determinant() - 1.0) > 1e-6) {
    out.error = fmt::format("calibration_t: rotation has determinant {:.6f}, not 1", c.result.R_WC.determinant());
    return out;
  }
  // A determinant of 1 is not a rotation: a shear has it too. R^T R must be I.
  const double skew = (c.result.R_WC.transpose() * c.result.R_WC - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (skew > 1e-6) {
    out.error = fmt::format("calibration_t: rotation is not orthonormal (R^T R differs from I by {:.3g})", skew);
    return out;
  }
  // The configuration's own ranges (camera.position, roll_deg, pitch_deg, yaw_deg): a
  // message may not put a camera where a configuration could not.
  constexpr double kMaxOffset = 10.0;  // m, camera.position's range
  for (int i = 0; i < 3; ++i)
    if (std::abs(m->translation[i]) > kMaxOffset) {
      out.error = fmt::format("calibration_t: camera position {} m on axis {} is outside -10..10 m", m->translation[i],
                              "xyz"[i]);
      return out;
    }
  if (m->translation[2] <= 0.0 || m->height < 0.0) {
    out.error = fmt::format("calibration_t: camera at z = {} m, {} m above the ground plane: below the felt",
                            m->translation[2], m->height);
    return out;
  }
  if (std::abs(m->roll) > kPi + 1e-9 || std::abs(m->pitch) > kPi / 2.0 + 1e-9 || std::abs(m->yaw) > kPi + 1e-9) {
    out.error = fmt::format("calibration_t: roll {} / pitch {} / yaw {} rad outside +-pi / +-pi/2 / +-pi", m->roll,
                            m->pitch, m->yaw);
    return out;
  }
  c.result.p_WC = Vec3(m->translation[0], m->translation[1], m->translation[2]);
  c.result.plane_height = m->height;
  c.result.roll = m->roll;
  c.result.pitch = m->pitch;
  c.result.yaw = m->yaw;
  out.value = std::move(c);
  return out;
}

} // namespace gk::msg

namespace gk::msg {
namespace {

gklcm::intrinsics_t intrinsicsMsg(const Intrinsics& k) {
  gklcm::intrinsics_t m;
  m.width = k.width;
  m.height = k.height;
  m.fx = k.fx;
  m.fy = k.fy;
  m.cx = k.cx;
  m.cy = k.cy;
  return m;
}

std::optional<Intrinsics> intrinsicsOf(const gklcm::intrinsics_t& m, const char* field, std::string& error) {
  // The same bounds as the configuration's camera intrinsics.
  if (m.width < 16 || m.width > 8192 || m.height < 16 || m.height > 8192) {
    error = fmt::format("rgbd_frame_t: {} is {}x{} pixels, outside 16..8192", field, m.width, m.height);
    return std::nullopt;
  }
  if (!finite(m.fx) || !finite(m.fy) || !finite(m.cx) || !finite(m.cy) || m.fx <= 0.0 || m.fy <= 0.0) {
    error = fmt::format("rgbd_frame_t: {} has a focal length that is not positive or a value that is not finite", field);
    return std::nullopt;
  }
  Intrinsics k;
  k.width = m.width;
  k.height = m.height;
  k.fx = m.fx;
  k.fy = m.fy;
  k.cx = m.cx;
  k.cy = m.cy;
  return k;
}

} // namespace

std::vector<std::uint8_t> encodeFrame(const RgbdFrame& frame, std::int64_t utime) {
  gklcm::rgbd_frame_t m;
  m.utime = utime;
  m.camera = frame.camera;
  m.frame_number = frame.frame_number;
  m.t_exposure = frame.t_exposure;
  m.color_intrinsics = intrinsicsMsg(frame.color_intrinsics);
  m.color_intrinsics.width = frame.color.width;
  m.color_intrinsics.height = frame.color.height;
  m.color.assign(frame.color.bgr.begin(), frame.color.bgr.end());
  m.color_size = static_cast<std::int32_t>(m.color.size());
  m.depth_intrinsics = intrinsicsMsg(frame.depth_intrinsics);
  m.depth_intrinsics.width = frame.depth.width;
  m.depth_intrinsics.height = frame.depth.height;
  m.depth_scale = frame.depth_scale;
  m.depth.resize(frame.depth.z.size() * 2);
  for (std::size_t i = 0; i < frame.depth.z.size(); ++i) {
    m.depth[2 * i] = static_cast<std::uint8_t>(frame.depth.z[i] & 0xffu);
    m.depth[2 * i + 1] = static_cast<std::uint8_t>(frame.depth.z[i] >> 8);
  }
  m.depth_size = static_cast<std::int32_t>(m.depth.size());
  const Mat3 R = frame.X_color_depth.linear();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.depth_to_color_rotation[3 * r + c] = R(r, c);
  for (int i = 0; i < 3; ++i) m.depth_to_color_translation[i] = frame.X_color_depth.translation()[i];
  return encode(m);
}

Decoded<RgbdFrame> decodeFrame(const void* data, std::size_t size) {
  Decoded<RgbdFrame> out;
  if (data && size >= 8 && size <= kMaxFrameBytes) {
    out.error = checkFrameCounts(data, size);
    if (!out.error.empty()) return out;
  }
  const std::optional<gklcm::rgbd_frame_t> m =
      decodeRaw<gklcm::rgbd_frame_t>(data, size, "rgbd_frame_t", out.error, kMaxFrameBytes);
  if (!m) return out;
  out.utime = m->utime;
  if (!finite(m->t_exposure)) {
    out.error = "rgbd_frame_t: t_exposure is not finite";
    return out;
  }
  const std::optional<Intrinsics> kc = intrinsicsOf(m->color_intrinsics, "color_intrinsics", out.error);
  if (!kc) return out;
  const std::optional<Intrinsics> kd = intrinsicsOf(m->depth_intrinsics, "depth_intrinsics", out.error);
  if (!kd) return out;
  const std::size_t color_bytes = static_cast<std::size_t>(kc->width) * static_cast<std::size_t>(kc->height) * 3u;
  const std::size_t depth_bytes = static_cast<std::size_t>(kd->width) * static_cast<std::size_t>(kd->height) * 2u;
  if (m->color.size() != color_bytes) {
    out.error = fmt::format("rgbd_frame_t: color has {} bytes, {}x{} BGR8 needs {}", m->color.size(), kc->width,
                            kc->height, color_bytes);
    return out;
  }
  if (m->depth.size() != depth_bytes) {
    out.error = fmt::format("rgbd_frame_t: depth has {} bytes, {}x{} uint16 needs {}", m->depth.size(), kd->width,
                            kd->height, depth_bytes);
    return out;
  }
  if (!finite(m->depth_scale) || m->depth_scale <= 0.0 || m->depth_scale > 1.0) {
    out.error = fmt::format("rgbd_frame_t: depth_scale {} m per unit is not in (0, 1]", m->depth_scale);
    return out;
  }
  if (!allFinite(m->depth_to_color_rotation) || !allFinite(m->depth_to_color_translation)) {
    out.error = "rgbd_frame_t: the depth-to-colour extrinsics have a value that is not finite";
    return out;
  }
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m->depth_to_color_rotation[3 * r + c];
  if ((R * R.transpose() - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
    out.error = "rgbd_frame_t: depth_to_color_rotation is not a rotation";
    return out;
  }
  RgbdFrame f;
  f.camera = m->camera;
  f.frame_number = m->frame_number;
  f.t_exposure = m->t_exposure;
  f.color_intrinsics = *kc;
  f.color.width = kc->width;
  f.color.height = kc->height;
  f.color.bgr.assign(m->color.begin(), m->color.end());
  f.depth_intrinsics = *kd;
  f.depth.width = kd->width;
  f.depth.height = kd->height;
  f.depth.z.resize(depth_bytes / 2);
  for (std::size_t i = 0; i < f.depth.z.size(); ++i)
    f.depth.z[i] = static_cast<std::uint16_t>(m->depth[2 * i] | (m->depth[2 * i + 1] << 8));
  f.depth_scale = m->depth_scale;
  f.X_color_depth = Iso3::Identity();
  f.X_color_depth.linear() = R;
  f.X_color_depth.translation() = Vec3(m->depth_to_color_translation[0], m->depth_to_color_translation[1],
                                       m->depth_to_color_translation[2]);
  out.value = std::move(f);
  return out;
}

} // namespace gk::msg
