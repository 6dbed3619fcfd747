// goalkeeper: the command-line entry point. Sub-commands parse their options here
// and call the libraries; nothing else lives in this file.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "commands.hpp"
#include "gk/config/config.hpp"
#include "calibrate_command.hpp"
#include "servo_command.hpp"

namespace {

// Counts of shots and samples: at least one, and few enough that their results fit in memory
// and their products (4 * samples, shots * balls) in an int.
const CLI::Range kCountRange(1, 1000000);

/// Options every command spells alike get the same checks, so that none ignores a value it
/// cannot use (--seed -5, --jobs 0 and --json "" ran with exit 0): seeds 0..2^31-1, 1..256
/// threads, and output paths that are not empty. Recursive over the sub-commands.
void checkCommonOptions(CLI::App& app) {
  const CLI::Validator not_empty(
      [](std::string& path) { return path.empty() ? std::string("a file path, not an empty string") : std::string(); },
      "PATH");
  for (CLI::Option* o : app.get_options()) {
    const std::string& name = o->get_name();
    if (name == "--seed") o->check(CLI::Range(0, 2147483647));
    if (name == "--jobs") o->check(CLI::Range(1, 256));
    if (name == "--json" || name == "--out" || name == "--save-measurements") o->check(not_empty);
  }
  for (CLI::App* sub : app.get_subcommands({})) checkCommonOptions(*sub);
}

void addConfigOptions(CLI::App* cmd, gk::app::ConfigOptions& o) {
  cmd->add_option("--config", o.path, "YAML configuration file (default: built-in defaults = config/default.yaml)");
  cmd->add_option("--set", o.sets, "override one key, e.g. --set planner.outer_radius=0.2 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
}

int configCommand(const gk::app::ConfigOptions& o, bool defaults_only) {
  try {
    const gk::Config c = defaults_only ? gk::Config{} : gk::loadConfig(o.path, o.sets);
    std::fputs(gk::writeConfigYaml(c).c_str(), stdout);
    return gk::app::kExitOk;
  } catch (const gk::ConfigError& e) {
    spdlog::error("{}", e.what());
    return gk::app::kExitUsage;
  }
}

} // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("goalkeeper"));
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{"goalkeeper: an RGB-D camera and a Dynamixel arm that block rolling balls"};
  app.require_subcommand(1);

  gk::app::SimOptions sim;
  CLI::App* sim_cmd = app.add_subcommand("sim", "run a simulated match and score it by speed band");
  addConfigOptions(sim_cmd, sim.config);
  sim_cmd->add_option("--shots", sim.shots, "number of shots")->capture_default_str()->check(kCountRange);
  sim_cmd->add_option("--seed", sim.seed, "random seed (default: the configuration's sim.seed)");
  sim_cmd->add_option("--json", sim.json_path, "also write the results as JSON to this file");
  sim_cmd->add_option("--jobs", sim.jobs,
                      "worker threads; results do not depend on it. Box2D 2.4 keeps global statistics "
                      "counters (they feed nothing) that threads update unsynchronised, hence 1 by default")
      ->capture_default_str();
  sim_cmd->add_flag("--quiet", sim.quiet, "no line per shot");
  sim_cmd->add_flag("--realtime", sim.realtime,
                    "run at wall-clock speed with one capture thread per camera (frames wait for their thread; "
                    "not deterministic)");
  sim_cmd->add_option("--sensor", sim.sensor, "detections (camera model, fast) or rgbd (rendered D435 frames through the detector)")
      ->check(CLI::IsMember({"detections", "rgbd"}));
  sim_cmd->add_flag("--lcm", sim.lcm,
                    "serve the world over LCM in real time to `goalkeeper vision`, `planner` and `arm`: frames "
                    "(rgbd) or detections out, the servos emulated on a pty (its path is the first line printed)");
  sim_cmd->add_option("--lcm-url", sim.lcm_url, "with --lcm: LCM provider URL (default: lcm.url, multicast TTL 0)");
  sim_cmd->add_option("--servo-link", sim.servo_link, "with --lcm: also make this symlink to the servos' pty");
  sim_cmd->add_option("--wait-arm", sim.wait_arm, "with --lcm: give up after this many seconds without arm status (0: wait)")
      ->capture_default_str();
  sim_cmd->add_option("--lead", sim.lead, "with --lcm: seconds of empty pitch before each shot")->capture_default_str();

  gk::app::ConfigOptions cfg;
  CLI::App* config_cmd = app.add_subcommand("config", "inspect configuration");
  config_cmd->require_subcommand(1);
  CLI::App* defaults_cmd = config_cmd->add_subcommand("defaults", "print the built-in defaults as YAML (config/default.yaml)");
  CLI::App* show_cmd = config_cmd->add_subcommand("show", "print the effective configuration after --config and --set");
  addConfigOptions(show_cmd, cfg);

  gk::app::BenchVisionOptions bench_vision;
  CLI::App* bench_cmd = app.add_subcommand("bench", "measure parts of the pipeline");
  bench_cmd->require_subcommand(1);
  CLI::App* bench_vision_cmd = bench_cmd->add_subcommand(
      "vision", "time and score the ball detector against the report's PCL/OpenCV pipeline on rendered frames");
  addConfigOptions(bench_vision_cmd, bench_vision.config);
  bench_vision_cmd->add_option("--frames", bench_vision.frames, "rendered frames (every fifth has no balls)")
      ->capture_default_str();
  bench_vision_cmd->add_option("--repeats", bench_vision.repeats, "runs of each detector per frame (median timed)")
      ->capture_default_str();
  bench_vision_cmd->add_option("--seed", bench_vision.seed, "random seed (default: the configuration's sim.seed)");
  bench_vision_cmd->add_option("--json", bench_vision.json_path, "also write the results as JSON to this file");

  gk::app::BenchCameraModelOptions bench_camera;
  CLI::App* bench_camera_cmd = bench_cmd->add_subcommand(
      "camera-model", "the rendered D435's depth noise, holes and edges against a real recording's, range by range");
  addConfigOptions(bench_camera_cmd, bench_camera.config);
  bench_camera_cmd->add_option("--bag", bench_camera.bag, "RealSense recording (ROS bag) of a static scene")
      ->required()
      ->check(CLI::ExistingFile);
  bench_camera_cmd->add_option("--seed", bench_camera.seed, "random seed (default: the configuration's sim.seed)");
  bench_camera_cmd->add_option("--json", bench_camera.json_path, "also write the results as JSON to this file");

  gk::app::BenchServoOptions bench_servo;
  CLI::App* bench_servo_cmd = bench_cmd->add_subcommand(
      "servo", "the arm's control cycle through the driver, a serial port and the emulated servos on a pty, timed on "
               "the client's side against the wire time");
  addConfigOptions(bench_servo_cmd, bench_servo.config);
  bench_servo_cmd->add_option("--cycles", bench_servo.cycles, "control cycles to time")->capture_default_str();
  bench_servo_cmd->add_option("--protocol", bench_servo.protocol, "the MX-28s' firmware protocol")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  bench_servo_cmd->add_option("--timeout-ms", bench_servo.timeout_ms, "ms added to every reply timeout beyond the byte times")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  bench_servo_cmd->add_option("--baud", bench_servo.baud, "bits/s")->check(CLI::IsMember({57600, 115200, 1000000}))->capture_default_str();

  gk::app::BenchDetectionModelOptions bench_detmodel;
  CLI::App* bench_detmodel_cmd = bench_cmd->add_subcommand(
      "detection-model",
      "the detection-level camera model against the rendered D435 + detector on the same scenes, by range and speed");
  addConfigOptions(bench_detmodel_cmd, bench_detmodel.config);
  bench_detmodel_cmd->add_option("--sequences", bench_detmodel.sequences, "sequences per (range, speed) cell")
      ->capture_default_str();
  bench_detmodel_cmd->add_option("--frames", bench_detmodel.frames, "consecutive frames per sequence")
      ->capture_default_str();
  bench_detmodel_cmd->add_option("--seed", bench_detmodel.seed, "random seed (default: the configuration's sim.seed)");
  bench_detmodel_cmd->add_option("--range-edges", bench_detmodel.range_edges,
                                 "m from the camera, bin edges (default 0.5 1 1.5 2 2.5)");
  bench_detmodel_cmd->add_option("--speed-edges", bench_detmodel.speed_edges,
                                 "m/s, bin edges; a bin 0-0 holds balls at rest (default 0 0 2 4 6)");
  bench_detmodel_cmd->add_flag("--model-only", bench_detmodel.model_only, "only the detection-level model (fast)");
  bench_detmodel_cmd->add_option("--json", bench_detmodel.json_path, "also write the results as JSON to this file");
  bench_detmodel_cmd->add_option("--preset", bench_detmodel.preset, "the world: ideal, realistic or hard (sim.preset)")
      ->check(CLI::IsMember({"ideal", "realistic", "hard"}));

  gk::app::BenchPlannerOptions bench_planner;
  CLI::App* bench_planner_cmd = bench_cmd->add_subcommand(
      "planner", "save rates of the seed, kalman and oracle planners on the same shots, and prediction error");
  addConfigOptions(bench_planner_cmd, bench_planner.config);
  bench_planner_cmd->add_option("--shots", bench_planner.shots, "shots per planner")->capture_default_str()->check(kCountRange);
  bench_planner_cmd->add_option("--seed", bench_planner.seed, "random seed (default: the configuration's sim.seed)");
  bench_planner_cmd->add_option("--jobs", bench_planner.jobs, "worker threads; results do not depend on it")
      ->capture_default_str();
  bench_planner_cmd->add_option("--json", bench_planner.json_path, "also write the results as JSON to this file");
  bench_planner_cmd->add_option("--preset", bench_planner.preset, "the world: ideal, realistic or hard (sim.preset)")
      ->check(CLI::IsMember({"ideal", "realistic", "hard"}));

  gk::app::EvalPredictionOptions eval;
  CLI::App* eval_cmd = app.add_subcommand(
      "eval-prediction", "replay a recorded ball track through each predictor and print its error at several horizons");
  addConfigOptions(eval_cmd, eval.config);
  eval_cmd
      ->add_option("--track", eval.track_paths,
                   "CSV with columns t, x, y and optionally z (s, m, world frame), or the columns a header names (t, x, y, z, sigma, cov_xx, cov_xy, cov_yy; an unnamed first column is skipped); a row with empty x and y is a frame with no ball; several (repeat or list them) are "
                   "played in order as one session, the filter learning the surface from one to the next, and "
                   "scored together")
      ->required();
  eval_cmd->add_option("--horizons", eval.horizons, "seconds ahead to score (repeatable)")->capture_default_str();
  eval_cmd->add_option("--json", eval.json_path, "also write the results as JSON to this file");
  eval_cmd->add_option("--time-unit", eval.time_unit, "unit of the t column (a track whose rate says otherwise is refused)")
      ->check(CLI::IsMember({"s", "ms", "us"}))
      ->capture_default_str();
  eval_cmd
      ->add_option("--length-unit", eval.length_unit,
                   "unit of x, y, z and sigma (cov_* in its square; a track whose speed says otherwise is refused)")
      ->check(CLI::IsMember({"m", "cm", "mm"}))
      ->capture_default_str();
  eval_cmd->add_option("--max-gap", eval.max_gap, "seconds: rows further apart split the track into parts scored apart")
      ->capture_default_str();

  gk::app::CalibrateOptions cal;
  CLI::App* cal_cmd = app.add_subcommand(
      "calibrate", "the report's extrinsic calibration: ground planes and three balls at known places (simulated camera "
                   "unless --bag)");
  cal_cmd->require_subcommand(0, 1);
  addConfigOptions(cal_cmd, cal.config);
  cal_cmd->add_option("--camera", cal.camera, "camera.name or an extra_cameras name (default: camera)");
  cal_cmd->add_option("--samples", cal.samples, "plane and ball samples to collect (default: vision.calibration.*)")
      ->check(kCountRange);
  cal_cmd->add_option("--bag", cal.bag_path, "collect from a RealSense .bag recording instead of the simulated camera");
  cal_cmd->add_option("--sim-pose", cal.sim_pose, "the simulated camera's true pose: x,y,z (m),roll,pitch,yaw (deg)")
      ->delimiter(',')
      ->expected(6);
  cal_cmd->add_option("--out", cal.out_path, "write the configuration with this camera calibrated to FILE");
  cal_cmd->add_option("--save-measurements", cal.measurements_out, "write the collected samples (calibrate solve's input)");
  cal_cmd->add_flag("--publish", cal.publish, "also publish the result on GK_CALIBRATION (lcm.url): a running `goalkeeper vision` takes it");
  CLI::App* cal_solve = cal_cmd->add_subcommand("solve", "solve from recorded measurements (YAML: planes, balls, truth)");
  addConfigOptions(cal_solve, cal.config);
  cal_solve->add_option("--measurements", cal.measurements_path, "YAML with planes, balls and truth")->required();
  cal_solve->add_option("--camera", cal.camera, "the camera measured, for --publish (default: camera)");
  cal_solve->add_flag("--publish", cal.publish, "also publish the result on GK_CALIBRATION (lcm.url)");
  cal_solve->add_option("--out", cal.out_path, "write rotation, translation, height, roll, pitch, yaw, transformed");
  CLI::App* cal_check = cal_cmd->add_subcommand("check", "do all configured cameras see the calibration balls in the same place?");
  addConfigOptions(cal_check, cal.config);
  cal_check->add_option("--samples", cal.samples, "rendered frames per camera")->capture_default_str()->check(kCountRange);
  cal_check->add_option("--tolerance", cal.tolerance, "metres two cameras may disagree by")->capture_default_str();
  cal_check->add_option("--truth-config", cal.truth_config_path,
                        "configuration with the cameras' true poses, rendered from (default: --config's)");

  gk::app::ProcessOptions planner_proc;
  CLI::App* planner_cmd = app.add_subcommand(
      "planner", "the central planner as its own process: detections and arm status in over LCM, plan and world out");
  addConfigOptions(planner_cmd, planner_proc.config);
  planner_cmd->add_option("--lcm-url", planner_proc.lcm_url, "LCM provider URL (default: lcm.url, multicast TTL 0)");
  planner_cmd->add_option("--seconds", planner_proc.seconds, "stop after this long (default: until Ctrl-C)");

  const auto addProcessOptions = [](CLI::App* cmd, gk::app::ProcessOptions& o) {
    addConfigOptions(cmd, o.config);
    cmd->add_option("--lcm-url", o.lcm_url, "LCM provider URL (default: lcm.url, multicast TTL 0)");
    cmd->add_option("--seconds", o.seconds, "stop after this long (default: until Ctrl-C)");
  };
  gk::app::VisionOptions vision_proc;
  CLI::App* vision_cmd = app.add_subcommand(
      "vision", "the ball detector as its own process: RGB-D frames in (GK_FRAMES or --bag), detections out");
  addProcessOptions(vision_cmd, vision_proc.process);
  vision_cmd->add_option("--bag", vision_proc.bag, "RealSense .bag recording to read frames from, at their pace");

  gk::app::ArmOptions arm_proc;
  CLI::App* arm_cmd = app.add_subcommand(
      "arm", "the arm controller as its own process: plans in over LCM, the servos driven, arm status out");
  addProcessOptions(arm_cmd, arm_proc.process);
  const auto addServoPortOptions = [](CLI::App* cmd, gk::app::ArmOptions& o) {
    cmd->add_option("--port", o.port, "serial port of the servos, e.g. /dev/ttyUSB0")->required();
    cmd->add_option("--baud", o.baud, "bits/s")->capture_default_str();
    cmd->add_option("--protocol", o.protocol, "the MX-28s' firmware protocol, 1 or 2")
        ->check(CLI::IsMember({1, 2}))
        ->capture_default_str();
    cmd->add_option("--timeout-ms", o.timeout_ms, "ms added to every reply timeout beyond the byte times")
        ->capture_default_str();
  };
  addServoPortOptions(arm_cmd, arm_proc);

  gk::app::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "vision, planner and arm in one process for the robot: threads and an in-process LCM, no network");
  addConfigOptions(run_cmd, run.process.config);
  run_cmd->add_option("--seconds", run.process.seconds, "stop after this long (default: until Ctrl-C or the end of --bag)");
  run_cmd->add_option("--bag", run.bag, "RealSense .bag recording the frames come from")->required();
  run_cmd->add_flag("--hold", run.hold, "keep controlling the arm after the recording ends (until Ctrl-C)");
  addServoPortOptions(run_cmd, run.arm);

  gk::app::ReplayOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay", "a recorded session (lcm-logger file) through the planner and controller on a virtual clock: "
                "fast, deterministic, compared with the plans it recorded");
  addConfigOptions(replay_cmd, replay.config);
  replay_cmd->add_option("log", replay.log, "the lcm-logger file")->required();
  replay_cmd->add_option("--arm", replay.arm, "the planner's arm state: log (as recorded) or sim (the replayed controller)")
      ->check(CLI::IsMember({"log", "sim"}))
      ->capture_default_str();
  replay_cmd->add_option("--json", replay.json_path, "also write the decisions as JSON to this file");
  replay_cmd->add_flag("--quiet", replay.quiet, "no line per change of target");

  gk::app::ServoOptions servo;
  CLI::App* servo_cmd = gk::app::addServoCommand(app, servo);

  checkCommonOptions(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : gk::app::kExitUsage;
  }
  const auto dispatch = [&]() -> int {
    if (sim_cmd->parsed()) return gk::app::runSim(sim);
    if (servo_cmd->parsed()) return gk::app::runServo(servo);
    if (defaults_cmd->parsed()) return configCommand(cfg, true);
    if (show_cmd->parsed()) return configCommand(cfg, false);
    if (bench_vision_cmd->parsed()) return gk::app::runBenchVision(bench_vision);
    if (bench_camera_cmd->parsed()) return gk::app::runBenchCameraModel(bench_camera);
    if (bench_detmodel_cmd->parsed()) return gk::app::runBenchDetectionModel(bench_detmodel);
    if (bench_servo_cmd->parsed()) return gk::app::runBenchServo(bench_servo);
    if (bench_planner_cmd->parsed()) return gk::app::runBenchPlanner(bench_planner);
    if (eval_cmd->parsed()) return gk::app::runEvalPrediction(eval);
    if (planner_cmd->parsed()) return gk::app::runPlannerProcess(planner_proc);
    if (vision_cmd->parsed()) return gk::app::runVisionProcess(vision_proc);
    if (arm_cmd->parsed()) return gk::app::runArmProcess(arm_proc);
    if (replay_cmd->parsed()) return gk::app::runReplay(replay);
    if (run_cmd->parsed()) return gk::app::runAll(run);
    if (cal_solve->parsed()) return gk::app::runCalibrateSolve(cal);
    if (cal_check->parsed()) return gk::app::runCalibrateCheck(cal);
    if (cal_cmd->parsed()) return gk::app::runCalibrate(cal);
    return gk::app::kExitUsage;
  };
  // No command ends in std::terminate: what a command did not catch (memory it could not
  // get, a library's exception) is an error with its reason, exit 1.
  try {
    return dispatch();
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory: the command asked for more than this machine has (too many shots, samples or frames?)");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  return gk::app::kExitFailure;
}

