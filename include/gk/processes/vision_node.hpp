#pragma once
/// The vision process's shell (report Fig. 3): RGB-D frames in (over LCM from `sim --lcm`,
/// or handed over by a local frame source), the ball detector of the frame's camera in
/// between, the detections out on GK_DETECTIONS. A camera pose on GK_CALIBRATION
/// (`goalkeeper calibrate --publish`) replaces that camera's from the next frame on.
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "gk/config/config.hpp"
#include "gk/vision/detector.hpp"
#include "gk/vision/rgbd.hpp"

#include "gk/processes/lcm_subscribe.hpp"

namespace gk {

class VisionNode {
public:
  /// One detector per configured camera (camera and extra_cameras); detections go out on
  /// `lcm`. With `frames` (lcm.frames_url), frames are taken from its GK_FRAMES; without,
  /// they are handed to process(). Throws std::invalid_argument on detector settings it refuses.
  VisionNode(const Config& config, lcm::LCM& lcm, lcm::LCM* frames);
  VisionNode(const VisionNode&) = delete;
  VisionNode& operator=(const VisionNode&) = delete;

  /// Detects the balls of one frame and publishes them; false (logged, counted) for a frame
  /// of an unknown camera or one its detector refuses. Never throws. May run on a camera
  /// thread while another thread spins (a calibration then waits for the frame).
  bool process(const RgbdFrame& frame);
  /// Handles the frames that arrive within `timeout` seconds; false if LCM itself failed.
  bool spinOnce(double timeout);

  struct Stats {
    long calibrations = 0; ///< Camera poses taken from GK_CALIBRATION.
    long frames = 0;     ///< Frames detected and published.
    long balls = 0;      ///< Ball detections published.
    long rejected = 0;   ///< Frames refused: malformed, oversized, unknown camera, wrong size.
  };
  Stats stats() const {
    const std::lock_guard lock(mutex_);
    return stats_;
  }

  /// The configured camera of that name as the detector uses it now (with any calibration taken).
  const CameraConfig* camera(const std::string& name) const;

private:
  void onFrame(const void* data, std::size_t size, const std::string& channel);
  void onCalibration(const void* data, std::size_t size, const std::string& channel);

  lcm::LCM& lcm_;
  lcm::LCM* frames_;
  VisionConfig vision_;
  mutable std::mutex mutex_;                       ///< Guards cameras_, detectors_ and stats_.
  std::map<std::string, CameraConfig> cameras_;    ///< By camera name.
  std::map<std::string, BallDetector> detectors_;  ///< By camera name.
  std::set<std::string> unknown_cameras_;          ///< Named once in the log each.
  Stats stats_;
  LcmSubscription frames_sub_;
  LcmSubscription calibration_sub_;
};

} // namespace gk
