#pragma once
#include <string>
#include <vector>

#include "commands.hpp"

namespace gk::app {

struct CalibrateOptions {
  ConfigOptions config;
  std::string camera;              ///< --camera: camera.name or an extra_cameras name; empty for camera.
  int samples = 0;                 ///< --samples: plane and ball samples (0: the configuration's).
  std::string bag_path;            ///< --bag: a RealSense recording instead of the simulated camera.
  std::vector<double> sim_pose;    ///< --sim-pose: the simulated camera's true pose.
  std::string out_path;            ///< --out: where the calibrated configuration (or solve's result) goes.
  std::string measurements_out;    ///< --save-measurements: the collected samples, in solve's input format.
  std::string measurements_path;   ///< solve --measurements.
  double tolerance = 0.02;         ///< check --tolerance, metres.
  std::string truth_config_path;   ///< check --truth-config: where the simulated cameras really stand.
  bool publish = false;            ///< --publish: the result on GK_CALIBRATION (lcm.url) for `goalkeeper vision`.
};

/// `goalkeeper calibrate`: collect, solve, report, write the calibrated configuration.
int runCalibrate(const CalibrateOptions& options);
/// `goalkeeper calibrate solve --measurements FILE [--out FILE]`.
int runCalibrateSolve(const CalibrateOptions& options);
/// `goalkeeper calibrate check`: every configured camera's view of the calibration balls.
int runCalibrateCheck(const CalibrateOptions& options);

} // namespace gk::app
