#pragma once
/// Sub-commands of the goalkeeper executable. Each returns the process exit code.
#include <string>
#include <vector>

#include "gk/config/config.hpp"

namespace gk {
class Scoreboard;
}

namespace gk::app {

/// Exit codes: 0 success, 1 runtime failure, 2 bad configuration or usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct ConfigOptions {
  std::string path;                ///< --config, empty for the built-in defaults.
  std::vector<std::string> sets;   ///< --set key=value, in order.
};

struct SimOptions {
  ConfigOptions config;
  int shots = 100;
  int seed = -1;                   ///< -1: the configuration's sim.seed.
  std::string json_path;
  int jobs = 1;                    ///< Worker threads (results do not depend on it).
  bool quiet = false;              ///< No per-shot lines.
  bool realtime = false;           ///< Pace to the wall clock, one capture thread per camera.
  std::string sensor;              ///< --sensor: detections or rgbd; empty for the configuration's sim.sensor.
  bool lcm = false;                ///< --lcm: serve the world over LCM in real time to the processes.
  std::string lcm_url;             ///< --lcm-url; empty for the configuration's lcm.url.
  std::string servo_link;          ///< --servo-link: a symlink made to the emulated servos' pty.
  double wait_arm = 0.0;           ///< --wait-arm: seconds to wait for the arm's status (0: no limit).
  double lead = 1.0;               ///< --lead: seconds of empty pitch before each shot (the arm settles).
};

int runSim(const SimOptions& options);
/// `goalkeeper sim --lcm`, with the configuration loaded.
int runSimLcm(const SimOptions& options, const Config& config);
/// The headline and speed-band table printed after a match.
std::string matchSummary(const Scoreboard& board, const Config& config);

struct BenchVisionOptions {
  ConfigOptions config;
  int frames = 200;                ///< Rendered frames; every fifth has no balls.
  int repeats = 3;                 ///< Runs of each detector per frame; the median is timed.
  int seed = -1;                   ///< -1: the configuration's sim.seed.
  std::string json_path;
};

/// `goalkeeper bench vision`: BallDetector against the report's PCL/OpenCV pipeline.
int runBenchVision(const BenchVisionOptions& options);

struct BenchCameraModelOptions {
  ConfigOptions config;
  std::string bag;                 ///< A RealSense recording of a static scene (two depth frames or more).
  int seed = -1;                   ///< -1: the configuration's sim.seed.
  std::string json_path;
};

/// `goalkeeper bench camera-model`: the rendered D435's depth statistics against a recording's.
int runBenchCameraModel(const BenchCameraModelOptions& options);

struct BenchServoOptions {
  ConfigOptions config;
  int cycles = 2000;  ///< Control cycles to time.
  int protocol = 1;   ///< The MX-28s' firmware protocol, 1 or 2.
  int baud = 1'000'000;
  int timeout_ms = 5;  ///< Added to every reply timeout, as `goalkeeper arm --timeout-ms`.
};

/// `goalkeeper bench servo`: the control cycle through the driver and the pty emulator, timed by the client.
int runBenchServo(const BenchServoOptions& options);

struct BenchDetectionModelOptions {
  ConfigOptions config;
  int sequences = 20;              ///< Sequences per (range, speed) cell.
  int frames = 8;                  ///< Consecutive frames per sequence.
  int seed = -1;                   ///< -1: the configuration's sim.seed.
  bool model_only = false;         ///< Only the detection-level model (no rendering).
  std::vector<double> range_edges; ///< Metres, bin edges; empty: DetectionStatsOptions' defaults.
  std::vector<double> speed_edges; ///< m/s, bin edges (0, 0 first: balls at rest); empty: the defaults.
  std::string json_path;
  std::string preset;              ///< sim.preset for the run; empty: the configuration's.
};

/// `goalkeeper bench detection-model`: the detection-level camera against the rendered D435 + detector.
int runBenchDetectionModel(const BenchDetectionModelOptions& options);

struct BenchPlannerOptions {
  ConfigOptions config;
  int shots = 1000;
  int seed = -1;                   ///< -1: the configuration's sim.seed.
  int jobs = 1;
  std::string json_path;
  std::string preset;              ///< sim.preset for the run; empty: the configuration's.
};

/// `goalkeeper bench planner`: seed, kalman, oracle and none on the same shots; prediction error.
int runBenchPlanner(const BenchPlannerOptions& options);

struct EvalPredictionOptions {
  ConfigOptions config;
  /// CSVs: t, x, y[, z] in seconds and metres, frame W. Several are one session in the
  /// order given: the filter keeps what it learnt of the surface from one to the next.
  std::vector<std::string> track_paths;
  std::vector<double> horizons{0.1, 0.2, 0.3, 0.5}; ///< Seconds ahead.
  std::string json_path;
  std::string time_unit = "s";    ///< --time-unit: s, ms or us, the unit of the t column.
  std::string length_unit = "m";  ///< --length-unit: m, cm or mm, the unit of x, y, z and sigma.
  double max_gap = 0.5;           ///< --max-gap: seconds; rows further apart split the track there.
};

/// `goalkeeper eval-prediction`: a recorded track through each predictor.
int runEvalPrediction(const EvalPredictionOptions& options);

struct ProcessOptions {
  ConfigOptions config;
  std::string lcm_url;             ///< --lcm-url; empty for the configuration's lcm.url.
  double seconds = 0.0;            ///< --seconds: run this long, then stop (0: until Ctrl-C / SIGTERM).
};

/// `goalkeeper planner`: the central planner as an LCM process.
int runPlannerProcess(const ProcessOptions& options);

struct VisionOptions {
  ProcessOptions process;
  std::string bag;                 ///< --bag: frames from this recording instead of GK_FRAMES.
};
/// `goalkeeper vision`: frames in (GK_FRAMES or a recording), detections out.
int runVisionProcess(const VisionOptions& options);

struct ArmOptions {
  ProcessOptions process;
  std::string port;                ///< --port: the servos' serial port.
  int baud = 1'000'000;            ///< --baud, bits/s.
  int protocol = 1;                ///< --protocol: the MX-28s' firmware, 1 or 2.
  int timeout_ms = 5;              ///< --timeout-ms: added to every reply timeout beyond the byte times, ms.
};
/// `goalkeeper arm`: plans in, the servos driven, arm status out.
int runArmProcess(const ArmOptions& options);

struct RunOptions {
  ProcessOptions process;          ///< --lcm-url is not used: everything stays in the process.
  ArmOptions arm;                  ///< --port, --baud, --protocol, --timeout-ms.
  std::string bag;                 ///< --bag: the camera's frames (no live RealSense source in Debian 12).
  bool hold = false;               ///< --hold: keep the arm under control after the recording ends.
};
/// `goalkeeper run`: vision, planner and arm in one process (threads, in-process LCM).
int runAll(const RunOptions& options);

struct ReplayOptions {
  ConfigOptions config;
  std::string log;                 ///< The lcm-logger file.
  std::string arm = "log";         ///< --arm: the planner's arm state from the log or from the replayed controller (sim).
  std::string json_path;
  bool quiet = false;              ///< No line per target change.
};
/// `goalkeeper replay LOG`: a recorded session through planner and controller on a virtual clock.
int runReplay(const ReplayOptions& options);

} // namespace gk::app
