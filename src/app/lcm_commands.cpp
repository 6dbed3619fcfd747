// `goalkeeper vision`, `goalkeeper arm` and `goalkeeper sim --lcm`: the report's Fig. 3
// processes and the simulated world they run against, over LCM.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "process_io.hpp"
#include "gk/drivers/dynamixel/last_word.hpp"
#include "gk/drivers/dynamixel/serial_port.hpp"
#include "gk/drivers/dynamixel/servo_bus.hpp"
#include "gk/messages/convert.hpp"
#include "gk/processes/arm_node.hpp"
#include "gk/processes/peer_watch.hpp"
#include "gk/processes/planner_node.hpp"
#include "gk/processes/recording_pace.hpp"
#include "gk/processes/replay.hpp"
#include "gk/processes/sim_server.hpp"
#include "gk/processes/vision_node.hpp"
#include "gk/sim/scoreboard.hpp"
#include "gk/vision/rosbag_source.hpp"

namespace gk::app {
namespace {

/// Sleeps, in slices of at most 0.1 s so that a stop signal (or `stop`, when given) ends it.
void sleepFor(double seconds, const std::atomic<bool>* stop = nullptr) {
  while (seconds > 0.0 && !stopRequested() && !(stop && *stop)) {
    const double slice = std::min(seconds, 0.1);
    std::this_thread::sleep_for(std::chrono::duration<double>(slice));
    seconds -= slice;
  }
}

/// Frames of a recording, paced as they were recorded and restamped onto the wall clock,
/// until the recording ends, --seconds are up, a stop signal, or `stop` (set by the thread
/// that runs the arm, so that it can join this one at once).
int visionFromSource(const VisionOptions& o, const Config& config, VisionNode& node, FrameSource& source,
                     const std::atomic<bool>* stop = nullptr) {
  // A jump in the recording's timestamps of more than a second is played on without the wait.
  RecordingPace pace(1.0 / config.camera.rate, 1.0);
  const double start = epochSeconds();
  RgbdFrame frame;
  std::string message;
  while (!stopRequested() && !timeUp(o.process, start) && !(stop && *stop)) {
    const FrameStatus s = source.next(frame, message);
    if (s == FrameStatus::EndOfStream) {
      spdlog::info("--bag {}: end of the recording", o.bag);
      break;
    }
    if (s != FrameStatus::Ok) {
      spdlog::error("--bag {}: {}", o.bag, message);
      return kExitFailure;
    }
    const RecordingPace::Step step = pace.next(frame.t_exposure);
    if (step.jump)
      spdlog::warn("--bag {}: frame {}'s timestamp jumps {:.3f} s from the one before; played on without the wait",
                   o.bag, frame.frame_number, *step.jump);
    const double t_wall = start + step.offset;
    // Never past --seconds: the wait ends where the run does.
    const double until = o.process.seconds > 0.0 ? std::min(t_wall, start + o.process.seconds) : t_wall;
    sleepFor(until - epochSeconds(), stop);
    if (timeUp(o.process, start) || (stop && *stop)) break;
    frame.t_exposure = t_wall;
    frame.camera = config.camera.name;
    node.process(frame);
  }
  return kExitOk;
}

/// The configuration with the camera's intrinsics those the recording holds (its
/// CameraInfo), which its frames were taken with: the detector must use them, not the
/// configured ones of another unit or resolution. Says so, naming both, where they differ.
Config withRecordedIntrinsics(const Config& config, const RosbagSource& source, const std::string& bag) {
  Config c = config;
  const RosbagInfo& info = source.info();
  const auto text = [](const Intrinsics& i) {
    return fmt::format("{}x{}, fx {:.2f}, fy {:.2f}, cx {:.2f}, cy {:.2f}", i.width, i.height, i.fx, i.fy, i.cx, i.cy);
  };
  const auto take = [&](bool from_bag, const Intrinsics& recorded, Intrinsics& configured, const char* key) {
    if (!from_bag) return;
    // A hundredth of a pixel: what a YAML written with two decimals keeps.
    const bool differ = recorded.width != configured.width || recorded.height != configured.height ||
                        std::abs(recorded.fx - configured.fx) > 0.01 || std::abs(recorded.fy - configured.fy) > 0.01 ||
                        std::abs(recorded.cx - configured.cx) > 0.01 || std::abs(recorded.cy - configured.cy) > 0.01;
    if (differ)
      spdlog::warn("--bag {}: the recording's {} intrinsics ({}) differ from {}'s ({}); detecting with the recording's",
                   bag, key == std::string("camera.depth") ? "depth" : "colour", text(recorded), key, text(configured));
    configured = recorded;
  };
  take(info.depth_intrinsics_from_bag, info.depth_intrinsics, c.camera.depth, "camera.depth");
  take(info.color_intrinsics_from_bag, info.color_intrinsics, c.camera.color, "camera.color");
  return c;
}

/// The servos' serial port from --port and --baud, and the driver's options from
/// --protocol and --timeout-ms; nullptr after logging why the port did not open.
std::unique_ptr<dxl::SerialPort> openServoPort(const ArmOptions& o, dxl::DynamixelBusOptions& options) {
  std::unique_ptr<dxl::SerialPort> port;
  try {
    port = std::make_unique<dxl::SerialPort>(o.port, o.baud);
  } catch (const std::exception& e) {
    spdlog::error("--port {}: {}", o.port, e.what());
    return nullptr;
  }
  for (const std::string& w : port->warnings()) spdlog::warn("{}", w);
  options.mx28_protocol = o.protocol == 2 ? dxl::Protocol::V2 : dxl::Protocol::V1;
  options.client.extra_timeout = o.timeout_ms * 1e-3;
  return port;
}

/// The arm's last word (gk/drivers/dynamixel/last_word.hpp): from here on, however this
/// process ends (a crash, SIGKILL, the OOM killer), torque goes off on every servo, written
/// by a supervising parent and by the fatal-signal handler. Call before any thread starts.
void guardWithLastWord(const dxl::SerialPort& port, const dxl::DynamixelServoBus& servos) {
  const std::vector<std::uint8_t> word = servos.torqueOffPackets();
  std::string error;
  if (dxl::superviseWithLastWord(port.fd(), word, error) == dxl::Supervision::Failed)
    spdlog::warn("--port {}: no supervising process ({}): if this one is killed the torque stays on", port.path(),
                 error);
  if (!dxl::installFatalSignalLastWord(port.fd(), word, error))
    spdlog::warn("--port {}: no torque-off on a crash ({})", port.path(), error);
}

/// Waits until the next control cycle is due, `period` seconds after the last; a cycle
/// late by more than a period does not race to catch up.
void awaitCycle(double& t_next, double period) {
  t_next += period;
  const double now = epochSeconds();
  if (t_next < now - period) t_next = now;
  sleepFor(t_next - now);
}

/// Shutdown: home (for at most 3 s), then torque off, as `servo home` leaves the arm.
/// Returns `rc`, or kExitFailure if the torque would not go off.
int parkAndRelease(ArmNode& arm, dxl::DynamixelServoBus& servos, double period, int rc) {
  const double t_park = epochSeconds();
  while (epochSeconds() - t_park < 3.0) {
    const ArmStatus s = arm.park(epochSeconds());
    if (s.code == ArmStatusCode::BusError) break;
    bool there = true;
    for (int i = 0; i < 3; ++i) there = there && std::abs(s.q_present[i] - s.q_goal[i]) < degToRad(2.0);
    if (there) break;
    sleepFor(period);
  }
  if (const BusResult r = servos.setTorque(false); !r.ok()) {
    spdlog::error("switching torque off: {}; cut the servo power", r.detail);
    return kExitFailure;
  }
  spdlog::info("torque off; stopped");
  return rc;
}

} // namespace

int runVisionProcess(const VisionOptions& o) {
  const std::optional<Config> config = loadProcessConfig(o.process);
  if (!config) return kExitUsage;
  const std::unique_ptr<lcm::LCM> bus = openLcm(*config);
  if (!bus) return kExitFailure;
  std::unique_ptr<lcm::LCM> frames;
  if (o.bag.empty()) {
    Config f = *config;
    f.lcm.url = config->lcm.frames_url;
    frames = openLcm(f);
    if (!frames) return kExitFailure;
  }
  std::optional<RosbagSource> source;
  Config detecting = *config;
  if (!o.bag.empty()) {
    try {
      source.emplace(o.bag, config->camera);
    } catch (const std::exception& e) {
      spdlog::error("--bag {}: {}", o.bag, e.what());
      return kExitFailure;
    }
    detecting = withRecordedIntrinsics(*config, *source, o.bag);
  }
  std::optional<VisionNode> node;
  try {
    node.emplace(detecting, *bus, frames.get());
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  installStopSignals();
  int rc = kExitOk;
  if (!o.bag.empty()) {
    spdlog::info("vision on {}: frames from {}", config->lcm.url, o.bag);
    rc = visionFromSource(o, detecting, *node, *source);
  } else {
    spdlog::info("vision on {}: frames from {} on {}", config->lcm.url, msg::kFramesChannel, config->lcm.frames_url);
    const double start = epochSeconds();
    PeerWatch frames_watch(msg::kFramesChannel, "frames", "is the camera (or `sim --lcm`) running?",
                           config->lcm.peer_timeout);
    long frames_seen = 0;
    while (!stopRequested() && !timeUp(o.process, start)) {
      if (!node->spinOnce(0.1)) {
        spdlog::error("lcm.url {}: the LCM provider failed", config->lcm.url);
        return kExitFailure;
      }
      const long seen = node->stats().frames + node->stats().rejected;
      if (seen != frames_seen) frames_watch.heard(epochSeconds());
      frames_seen = seen;
      frames_watch.check(epochSeconds());
    }
  }
  const VisionNode::Stats& s = node->stats();
  spdlog::info("vision: {} frames, {} balls detected, {} frames refused", s.frames, s.balls, s.rejected);
  return rc;
}

int runArmProcess(const ArmOptions& o) {
  const std::optional<Config> config = loadProcessConfig(o.process);
  if (!config) return kExitUsage;
  dxl::DynamixelBusOptions options;
  const std::unique_ptr<dxl::SerialPort> port = openServoPort(o, options);
  if (!port) return kExitFailure;
  std::unique_ptr<dxl::DynamixelServoBus> servos;
  try {
    servos = std::make_unique<dxl::DynamixelServoBus>(*port, config->arm, options);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  // Before LCM, whose receive thread a fork would not copy.
  guardWithLastWord(*port, *servos);
  const std::unique_ptr<lcm::LCM> bus = openLcm(*config);
  if (!bus) return kExitFailure;
  std::unique_ptr<ArmNode> node;
  try {
    node = std::make_unique<ArmNode>(*config, *bus, *servos);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  installStopSignals();
  const double start = epochSeconds();
  // Bring-up until the servos answer: powering the arm after starting the process is fine.
  for (int attempt = 0;; ++attempt) {
    const BusResult up = servos->connect();
    if (up.ok()) break;
    if (attempt == 0) spdlog::error("bring-up on {}: {}; retrying every second", o.port, up.detail);
    if (stopRequested() || timeUp(o.process, start)) return kExitFailure;
    sleepFor(1.0);
  }
  spdlog::info("arm on {} at {} bps, {} Hz, plans from {} on {}", o.port, o.baud, config->arm.control_rate,
               msg::kPlanChannel, config->lcm.url);
  const double period = 1.0 / config->arm.control_rate;
  double t_next = epochSeconds();
  long cycles = 0;
  long bus_errors = 0;
  bool failing = false;
  while (!stopRequested() && !timeUp(o.process, start)) {
    if (!node->spinOnce(0.0)) {
      spdlog::error("lcm.url {}: the LCM provider failed", config->lcm.url);
      break;
    }
    const ArmStatus s = node->cycle(epochSeconds());
    ++cycles;
    if (s.code == ArmStatusCode::BusError) {
      ++bus_errors;
      if (!failing) spdlog::error("servo bus: {}; the arm keeps trying", s.bus.detail);
      failing = true;
    } else if (failing) {
      spdlog::info("servo bus: answering again");
      failing = false;
    }
    awaitCycle(t_next, period);
  }
  spdlog::info("arm: stopping; going home ({} cycles, {} plans, {} refused, {} bus errors)", cycles,
               node->plansReceived(), node->rejected(), bus_errors);
  return parkAndRelease(*node, *servos, period, kExitOk);
}

int runAll(const RunOptions& o) {
  std::optional<Config> config = loadProcessConfig(o.process);
  if (!config) return kExitUsage;
  // One in-process LCM: the same nodes as the separate processes, no sockets.
  config->lcm.url = "memq://";
  const std::unique_ptr<lcm::LCM> bus = openLcm(*config);
  if (!bus) return kExitFailure;
  dxl::DynamixelBusOptions options;
  const std::unique_ptr<dxl::SerialPort> port = openServoPort(o.arm, options);
  if (!port) return kExitFailure;
  std::optional<RosbagSource> source;
  try {
    source.emplace(o.bag, config->camera);
  } catch (const std::exception& e) {
    spdlog::error("--bag {}: {}", o.bag, e.what());
    return kExitFailure;
  }
  std::unique_ptr<dxl::DynamixelServoBus> servos;
  std::unique_ptr<VisionNode> vision;
  std::unique_ptr<PlannerNode> planner;
  std::unique_ptr<ArmNode> arm;
  try {
    servos = std::make_unique<dxl::DynamixelServoBus>(*port, config->arm, options);
    vision = std::make_unique<VisionNode>(withRecordedIntrinsics(*config, *source, o.bag), *bus, nullptr);
    planner = std::make_unique<PlannerNode>(*config, *bus, epochSeconds);
    arm = std::make_unique<ArmNode>(*config, *bus, *servos);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  guardWithLastWord(*port, *servos);  // before the camera's thread
  installStopSignals();
  const double start = epochSeconds();
  if (const BusResult up = servos->connect(); !up.ok()) {
    spdlog::error("bring-up on {}: {}", o.arm.port, up.detail);
    return kExitFailure;
  }
  spdlog::info("run: frames from {}, servos on {}; vision, planner and arm in one process", o.bag, o.arm.port);
  // The camera's thread: frames at their recorded pace through the detector; detections
  // are published into the in-process LCM (lcm_publish is thread-safe).
  std::atomic<bool> camera_done{false};
  std::atomic<bool> camera_stop{false};
  std::atomic<int> camera_rc{kExitOk};
  std::thread camera([&] {
    VisionOptions vo;
    vo.process = o.process;
    vo.bag = o.bag;
    camera_rc = visionFromSource(vo, *config, *vision, *source, &camera_stop);
    camera_done = true;
  });
  // The control thread (this one): messages to the planner and the arm, then a control cycle.
  const double period = 1.0 / config->arm.control_rate;
  double t_next = epochSeconds();
  long cycles = 0;
  while (!stopRequested() && !timeUp(o.process, start) && !(camera_done && !o.hold)) {
    spinLcm(*bus, 0.0);
    const ArmStatus s = arm->cycle(epochSeconds());
    ++cycles;
    if (s.code == ArmStatusCode::BusError) spdlog::error("servo bus: {}", s.bus.detail);
    awaitCycle(t_next, period);
  }
  // The arm's loop is over: the camera's thread stops now (within a frame), not when its
  // recording would next have paced a frame, so the arm parks and lets go at once.
  camera_stop = true;
  camera.join();
  spinLcm(*bus, 0.0);
  const VisionNode::Stats& v = vision->stats();
  const PlannerNode::Stats& p = planner->stats();
  spdlog::info("run: {} frames, {} balls detected; {} frames planned on; {} arm cycles, {} plans taken", v.frames,
               v.balls, p.frames, cycles, arm->plansReceived());
  return parkAndRelease(*arm, *servos, period, camera_rc);
}

int runReplay(const ReplayOptions& o) {
  const std::optional<Config> config = loadCommandConfig(o.config);
  if (!config) return kExitUsage;
  std::optional<LcmLogReader> log;
  try {
    log.emplace(o.log);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  ReplayReport r;
  try {
    gk::ReplayOptions options;
    options.arm_from_log = o.arm == "log";
    r = replayLog(*config, *log, options);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
  if (!o.quiet) {
    // A line whenever the planner changes its mind about which ball to meet.
    std::optional<int> last;
    for (const ReplayDecision& d : r.decisions) {
      const int ball = d.has_target ? d.ball_id : -1;
      if (last && *last == ball) continue;
      last = ball;
      const double t = d.t - r.t_first;
      if (!d.has_target) std::fputs(fmt::format("{:9.3f} s  no target\n", t).c_str(), stdout);
      else if (d.ball_id == 0) std::fputs(fmt::format("{:9.3f} s  ready pose\n", t).c_str(), stdout);
      else
        std::fputs(fmt::format("{:9.3f} s  ball {}: paddle to ({:+.3f}, {:+.3f}) m facing {:+.0f} deg, ball due in {:.0f} ms\n",
                               t, d.ball_id, d.paddle.p.x(), d.paddle.p.y(), radToDeg(d.paddle.theta),
                               1000.0 * (d.t_arrival - d.t))
                       .c_str(),
                   stdout);
    }
  }
  std::fputs(fmt::format("{}: {} events over {:.1f} s: {} detection frames planned on, {} arm status, {} logged plans, "
                         "{} world states, {} other, {} refused\n",
                         o.log, r.events, r.t_last - r.t_first, r.frames, r.arm_status, r.logged_plans, r.logged_worlds,
                         r.other, r.rejected)
                 .c_str(),
             stdout);
  if (r.compared > 0) {
    std::fputs(fmt::format("decisions against the logged plans: {} of {} the same ({:.1f} %)", r.agreeing, r.compared,
                           100.0 * static_cast<double>(r.agreeing) / static_cast<double>(r.compared))
                   .c_str(),
               stdout);
    if (r.first_disagreement) {
      const ReplayDecision& d = r.decisions[static_cast<std::size_t>(*r.first_disagreement)];
      std::fputs(fmt::format("; the first differs at {:.3f} s (camera {} frame {})", d.t - r.t_first, d.camera,
                             d.frame_number)
                     .c_str(),
                 stdout);
    }
    std::fputs("\n", stdout);
  } else {
    std::fputs("no logged plans to compare with (record GK_WORLD or GK_PLAN too)\n", stdout);
  }
  std::fputs(fmt::format("controller ({} arm state): {} cycles, {} with the target out of reach, {} sent home\n",
                         o.arm == "log" ? "planner given the logged" : "planner given the replayed", r.cycles,
                         r.unreachable, r.home_cycles)
                 .c_str(),
             stdout);
  int rc = kExitOk;
  if (!r.error.empty()) {
    spdlog::error("{}", r.error);
    rc = kExitUsage;
  }
  if (!o.json_path.empty())
    if (const int w = writeJsonFile(o.json_path, replayJson(r)); w != kExitOk) rc = w;
  return rc;
}

int runSimLcm(const SimOptions& options, const Config& c) {
  Config config = c;
  if (!options.lcm_url.empty()) config.lcm.url = options.lcm_url;
  if (options.shots < 1 || options.lead < 0.0 || options.wait_arm < 0.0) {
    spdlog::error("--shots must be positive, --lead and --wait-arm not negative");
    return kExitUsage;
  }
  const std::unique_ptr<lcm::LCM> bus = openLcm(config);
  if (!bus) return kExitFailure;
  const bool frames = config.sim.sensor == SensorKind::Rgbd;
  std::unique_ptr<lcm::LCM> frames_bus;
  if (frames) {
    Config f = config;
    f.lcm.url = config.lcm.frames_url;
    frames_bus = openLcm(f);
    if (!frames_bus) return kExitFailure;
  }
  std::unique_ptr<SimServer> server;
  try {
    server = std::make_unique<SimServer>(config, *bus, frames_bus.get());
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
  installStopSignals();
  std::printf("%s\n", server->servoPort().c_str());
  std::fflush(stdout);
  std::filesystem::path link;
  if (!options.servo_link.empty()) {
    link = options.servo_link;
    std::error_code ec;
    if (std::filesystem::is_symlink(link, ec)) std::filesystem::remove(link, ec);
    std::filesystem::create_symlink(server->servoPort(), link, ec);
    if (ec) {
      spdlog::error("--servo-link {}: {}", options.servo_link, ec.message());
      return kExitFailure;
    }
  }
  spdlog::info("sim on {}: {} out on {}, servos on {} at {} bps; waiting for the arm's status on {} "
               "(goalkeeper arm --port {})",
               config.lcm.url, frames ? "RGB-D frames" : "detections",
               frames ? fmt::format("{} on {}", msg::kFramesChannel, config.lcm.frames_url)
                      : std::string(msg::kDetectionsChannel),
               server->servoPort(), SimServer::kServoBaud,
               msg::kArmStatusChannel, link.empty() ? server->servoPort() : link.string());
  int rc = kExitOk;
  Scoreboard board(config.sim.shots.speed_max);
  if (!server->waitForArm(options.wait_arm, stopRequested())) {
    spdlog::error("no arm status on {}{}: nothing to play against", msg::kArmStatusChannel,
                  stopRequested() ? "" : fmt::format(" within --wait-arm {} s", options.wait_arm));
    rc = kExitFailure;
  } else {
    spdlog::info("the arm answers; {} shots", options.shots);
    for (int i = 0; i < options.shots && !stopRequested(); ++i) {
      ShotResult r;
      try {
        r = server->runShot(i, options.lead, stopRequested());
      } catch (const std::exception& e) {  // e.g. a shot that cannot be laid out under this configuration
        spdlog::error("shot {}: {}", i + 1, e.what());
        rc = kExitFailure;
        break;
      }
      if (stopRequested()) break;  // a shot cut short is not scored
      board.add(r);
      if (!options.quiet) {
        std::fputs(Scoreboard::shotLine(r).c_str(), stdout);
        std::fflush(stdout);
      }
    }
    if (board.shots() < options.shots) {
      spdlog::warn("stopped after {} of {} shots", board.shots(), options.shots);
      rc = kExitFailure;
    }
    std::fputs(matchSummary(board, config).c_str(), stdout);
    const SimServer::Stats& s = server->stats();
    std::fputs(fmt::format("over LCM: {} {} published ({} exposures dropped: render thread busy; {} lost by the "
                           "simulated camera pipeline, sim.timing), {} arm status messages heard, {} refused\n",
                           s.frames, frames ? "frames" : "detection messages", s.frames_dropped, s.frames_lost,
                           s.arm_status, s.rejected)
                   .c_str(),
               stdout);
    const double late = s.steps > 0 ? 100.0 * static_cast<double>(s.late_steps) / static_cast<double>(s.steps) : 0.0;
    std::fputs(fmt::format("real time: the world was at most {:.1f} ms behind the wall clock; {:.2f} % of steps began "
                           "more than a step late\n",
                           1000.0 * s.max_lag, late)
                   .c_str(),
               stdout);
    // The servos move on the world's clock; what lags is the world's messages to the
    // processes, so a lagging world hands the keeper its news late (saves pessimistic).
    if (s.max_lag > 0.010)
      spdlog::warn("the world fell up to {:.0f} ms behind real time (a busy machine?): the processes heard it that much "
                   "late, so these saves may be pessimistic",
                   1000.0 * s.max_lag);
    if (!options.json_path.empty() && board.shots() > 0) {
      if (const int w = writeJsonFile(options.json_path, board.json(config, options.shots)); w != kExitOk) rc = w;
    }
  }
  if (!link.empty()) {
    std::error_code ec;
    std::filesystem::remove(link, ec);
  }
  return rc;
}

} // namespace gk::app
