#pragma once
/// The LCM messages (lcm/*.lcm, generated as gklcm::*) and the core structs, both ways.
/// Decoding never throws and never trusts the bytes: a message that does not decode, is
/// larger than kMaxMessageBytes, or carries values the core cannot use (non-finite
/// numbers, an unknown colour or status code) is refused with a reason naming the field.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gk/arm/controller.hpp"
#include "gk/planner/planner.hpp"
#include "gk/vision/calibration.hpp"
#include "gk/vision/detection.hpp"
#include "gk/vision/rgbd.hpp"

namespace gk::msg {

/// Bytes: no message of ours comes near this (a frame with three balls is ~300 bytes).
inline constexpr std::size_t kMaxMessageBytes = 64 * 1024;
/// Entries in any list: the detector reports a handful of balls.
inline constexpr int kMaxBalls = 64;
/// Bytes: an uncompressed RGB-D frame, up to the D435's 1280x720 colour and depth (4.6 MB).
inline constexpr std::size_t kMaxFrameBytes = 8 * 1024 * 1024;

/// The default channel names.
inline constexpr const char* kDetectionsChannel = "GK_DETECTIONS";
inline constexpr const char* kWorldChannel = "GK_WORLD";
inline constexpr const char* kPlanChannel = "GK_PLAN";
inline constexpr const char* kArmStatusChannel = "GK_ARM_STATUS";
inline constexpr const char* kCalibrationChannel = "GK_CALIBRATION";
inline constexpr const char* kFramesChannel = "GK_FRAMES";

/// The world state a planner publishes after a frame.
struct WorldState {
  double t = 0.0;                  ///< Seconds, planner clock.
  std::vector<TrackSummary> balls;
  Plan plan;
};

/// A decode that may fail: the value, or why not.
template <class T>
struct Decoded {
  std::optional<T> value;
  std::string error; ///< Empty when value is set.
  std::int64_t utime = 0; ///< Microseconds: the message's utime (when its sender published it).
};

/// Seconds on the same clock as utime (microseconds since the epoch).
inline double secondsOfUtime(std::int64_t utime) { return static_cast<double>(utime) * 1e-6; }
/// The wall clock as LCM's utime: microseconds since the epoch.
std::int64_t utimeNow();

std::vector<std::uint8_t> encodeDetections(const DetectionFrame& frame, std::int64_t utime);
Decoded<DetectionFrame> decodeDetections(const void* data, std::size_t size);
/// A whole RGB-D frame (rgbd_frame_t); refused beyond kMaxFrameBytes, or when the image
/// sizes disagree with the intrinsics.
std::vector<std::uint8_t> encodeFrame(const RgbdFrame& frame, std::int64_t utime);
Decoded<RgbdFrame> decodeFrame(const void* data, std::size_t size);

std::vector<std::uint8_t> encodePlan(const Plan& plan, std::int64_t utime);
Decoded<Plan> decodePlan(const void* data, std::size_t size);

std::vector<std::uint8_t> encodeWorld(const WorldState& world, std::int64_t utime);
Decoded<WorldState> decodeWorld(const void* data, std::size_t size);

/// The arm status at controller time t (seconds).
std::vector<std::uint8_t> encodeArmStatus(const ArmStatus& status, double t, std::int64_t utime);
struct TimedArmStatus {
  ArmStatus status;
  double t = 0.0; ///< Seconds, controller clock.
};
Decoded<TimedArmStatus> decodeArmStatus(const void* data, std::size_t size);

std::vector<std::uint8_t> encodeCalibration(const std::string& camera, const CalibrationResult& r, std::int64_t utime);
struct CameraCalibration {
  std::string camera;
  CalibrationResult result; ///< Pose fields only (R_WC, p_WC, plane_height, roll, pitch, yaw).
};
Decoded<CameraCalibration> decodeCalibration(const void* data, std::size_t size);

} // namespace gk::msg
