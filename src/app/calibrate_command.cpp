// `goalkeeper calibrate`: the report's extrinsic calibration (II.A.2) as a tool: collect
// ground planes and ball centres from a simulated or recorded camera, solve, report as
// Fig. 10 does, write the calibrated configuration; `calibrate solve` from saved
// measurements; `calibrate check` compares what several cameras see of the same balls.
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "calibrate_command.hpp"
#include "command_io.hpp"
#include "gk/messages/convert.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "gk/vision/calibration.hpp"
#include "gk/vision/rosbag_source.hpp"

namespace gk::app {
namespace {

constexpr BallColor kColours[] = {BallColor::Green, BallColor::Orange, BallColor::Blue};

std::string vec(const Vec3& v) { return fmt::format("[{:.6f}, {:.6f}, {:.6f}]", v.x(), v.y(), v.z()); }

/// The camera named `name` (camera or an extra_cameras entry); nullptr if none is.
CameraConfig* cameraNamed(Config& c, const std::string& name) {
  if (name.empty() || c.camera.name == name) return &c.camera;
  for (CameraConfig& e : c.extra_cameras)
    if (e.name == name) return &e;
  return nullptr;
}

std::string cameraNames(const Config& c) {
  std::string s = c.camera.name;
  for (const CameraConfig& e : c.extra_cameras) s += ", " + e.name;
  return s;
}

std::map<BallColor, Vec3> truthOf(const CalibrationConfig& c) {
  std::map<BallColor, Vec3> t;
  for (const BallColor col : kColours) t[col] = c.truth(col);
  return t;
}

/// The report's Fig. 10, in right-handed frames.
std::string report(const CalibrationResult& r, const std::map<BallColor, Vec3>& truth) {
  std::string s;
  s += fmt::format("ground planes: {} of {} kept\n", r.planes_kept, r.planes_total);
  for (const auto& [c, kt] : r.balls_kept) s += fmt::format("{} ball: {} of {} detections kept\n", toString(c), kt.first, kt.second);
  for (const auto& [c, p] : r.measured_C) s += fmt::format("{} centroid (camera frame): {}\n", toString(c), vec(p));
  s += "rotation matrix (camera to world):\n";
  for (int i = 0; i < 3; ++i) s += fmt::format("  {:+.6f} {:+.6f} {:+.6f}\n", r.R_WC(i, 0), r.R_WC(i, 1), r.R_WC(i, 2));
  s += fmt::format("translation: {} m\n", vec(r.p_WC));
  s += fmt::format("height above the fitted ground: {:.4f} m\n", r.plane_height);
  s += fmt::format("roll {:+.3f} deg, pitch {:+.3f} deg (down), yaw {:+.3f} deg (left)\n", radToDeg(r.roll),
                   radToDeg(r.pitch), radToDeg(r.yaw));
  for (const auto& [c, p] : r.transformed_W) {
    const Vec3 e = r.residual_W.at(c);
    s += fmt::format("transformed {} centroid: {} m, true {} m, residual {:.1f} mm\n", toString(c), vec(p),
                     vec(truth.at(c)), 1000.0 * e.norm());
  }
  return s;
}

std::string resultYaml(const CalibrationResult& r) {
  std::string s = "# goalkeeper calibrate: camera (depth imager) to world, right-handed, metres and radians\n";
  s += "rotation:\n";
  for (int i = 0; i < 3; ++i) s += fmt::format("  - [{:.9f}, {:.9f}, {:.9f}]\n", r.R_WC(i, 0), r.R_WC(i, 1), r.R_WC(i, 2));
  s += fmt::format("translation: [{:.9f}, {:.9f}, {:.9f}]\n", r.p_WC.x(), r.p_WC.y(), r.p_WC.z());
  s += fmt::format("height: {:.9f}\nroll: {:.9f}\npitch: {:.9f}\nyaw: {:.9f}\n", r.plane_height, r.roll, r.pitch, r.yaw);
  s += "transformed:\n";
  for (const auto& [c, p] : r.transformed_W) s += fmt::format("  {}: [{:.9f}, {:.9f}, {:.9f}]\n", toString(c), p.x(), p.y(), p.z());
  return s;
}

std::string measurementsYaml(const CalibrationMeasurements& m, const std::map<BallColor, Vec3>& truth) {
  std::string s = "# goalkeeper calibrate measurements: camera frame (planes n.p + d = 0), truth in world frame, metres\n";
  s += "planes:\n";
  for (const PlaneC& p : m.planes) s += fmt::format("  - [{:.9f}, {:.9f}, {:.9f}, {:.9f}]\n", p.n.x(), p.n.y(), p.n.z(), p.d);
  s += "balls:\n";
  for (const auto& [c, v] : m.balls) {
    s += fmt::format("  {}:\n", toString(c));
    for (const Vec3& p : v) s += fmt::format("    - [{:.9f}, {:.9f}, {:.9f}]\n", p.x(), p.y(), p.z());
  }
  s += "truth:\n";
  for (const auto& [c, p] : truth) s += fmt::format("  {}: [{:.9f}, {:.9f}, {:.9f}]\n", toString(c), p.x(), p.y(), p.z());
  return s;
}

/// An error in the measurements file, with its line and column.
[[noreturn]] void bad(const std::string& path, const YAML::Node& n, const std::string& what) {
  const YAML::Mark m = n.Mark();
  if (m.line >= 0) throw std::runtime_error(fmt::format("{}:{}:{}: {}", path, m.line + 1, m.column + 1, what));
  throw std::runtime_error(path + ": " + what);
}

std::vector<double> numbers(const std::string& path, const YAML::Node& n, std::size_t count, const std::string& key) {
  if (!n.IsSequence() || n.size() != count) bad(path, n, fmt::format("{}: expected a list of {} numbers", key, count));
  std::vector<double> v;
  for (const YAML::Node& x : n) {
    double d = 0.0;
    if (!x.IsScalar() || !YAML::convert<double>::decode(x, d) || !std::isfinite(d))
      bad(path, x, key + ": '" + (x.IsScalar() ? x.Scalar() : std::string("?")) + "' is not a finite number");
    v.push_back(d);
  }
  return v;
}

BallColor colourKey(const std::string& path, const YAML::Node& key, const std::string& section) {
  const std::optional<BallColor> c = parseBallColor(key.Scalar());
  if (!c) bad(path, key, section + ": '" + key.Scalar() + "' is not a ball colour (green, blue, orange)");
  return *c;
}

/// Reads the `calibrate solve` input: planes, balls (camera frame) and truth (world frame).
void readMeasurements(const std::string& path, CalibrationMeasurements& m, std::map<BallColor, Vec3>& truth) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) bad(path, root, "expected a map with planes, balls and truth");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "planes" && key != "balls" && key != "truth")
      bad(path, kv.first, "'" + key + "': unknown key (expected planes, balls, truth)");
  }
  for (const char* key : {"planes", "balls", "truth"})
    if (!root[key]) bad(path, root, std::string("missing '") + key + "'");
  const YAML::Node planes = root["planes"];
  if (!planes.IsSequence()) bad(path, planes, "planes: expected a list of [nx, ny, nz, d]");
  for (const YAML::Node& p : planes) {
    const std::vector<double> v = numbers(path, p, 4, "planes");
    m.planes.push_back({Vec3(v[0], v[1], v[2]), v[3]});
  }
  const YAML::Node balls = root["balls"];
  if (!balls.IsMap()) bad(path, balls, "balls: expected a map of colour to a list of [x, y, z]");
  for (const auto& kv : balls) {
    const BallColor c = colourKey(path, kv.first, "balls");
    if (!kv.second.IsSequence()) bad(path, kv.second, "balls." + kv.first.Scalar() + ": expected a list of [x, y, z]");
    for (const YAML::Node& p : kv.second) {
      const std::vector<double> v = numbers(path, p, 3, "balls." + kv.first.Scalar());
      m.balls[c].push_back(Vec3(v[0], v[1], v[2]));
    }
  }
  const YAML::Node t = root["truth"];
  if (!t.IsMap()) bad(path, t, "truth: expected a map of colour to [x, y, z]");
  for (const auto& kv : t) {
    const BallColor c = colourKey(path, kv.first, "truth");
    const std::vector<double> v = numbers(path, kv.second, 3, "truth." + kv.first.Scalar());
    truth[c] = Vec3(v[0], v[1], v[2]);
  }
}

/// The still scene of the calibration: the three balls at their true places on the felt.
std::vector<BallState> calibrationBalls(const Config& c) {
  std::vector<BallState> balls;
  int id = 1;
  for (const BallColor col : kColours) {
    BallState b;
    b.id = id++;
    b.color = col;
    const Vec3 p = c.vision.calibration.truth(col);
    b.p = p.head<2>();
    b.fate = BallFate::Stopped;
    balls.push_back(b);
  }
  return balls;
}

/// With --publish: the result on GK_CALIBRATION, for a running `goalkeeper vision` to take.
int publishCalibration(const CalibrateOptions& o, const Config& config, const std::string& camera,
                       const CalibrationResult& r) {
  if (!o.publish) return kExitOk;
  lcm::LCM bus(config.lcm.url);
  if (!bus.good()) {
    spdlog::error("--publish: lcm.url {}: cannot open the LCM provider", config.lcm.url);
    return kExitFailure;
  }
  const std::vector<std::uint8_t> bytes = msg::encodeCalibration(camera, r, msg::utimeNow());
  bus.publish(msg::kCalibrationChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  std::fputs(fmt::format("published camera {}'s calibration on {} ({})\n", camera, msg::kCalibrationChannel,
                         config.lcm.url)
                 .c_str(),
             stdout);
  return kExitOk;
}

int solveAndWrite(const CalibrationMeasurements& m, const std::map<BallColor, Vec3>& truth, const Config& config,
                  const std::string& out_path, CalibrationResult* result = nullptr) {
  CalibrationResult r;
  try {
    r = solveCalibration(m, truth, config.vision.calibration);
  } catch (const CalibrationError& e) {
    spdlog::error("calibration: {}", e.what());
    return kExitFailure;
  }
  std::fputs(report(r, truth).c_str(), stdout);
  if (result) *result = r;
  if (!out_path.empty()) return writeTextFile(out_path, resultYaml(r), "--out");
  return kExitOk;
}

} // namespace

int runCalibrateSolve(const CalibrateOptions& o) {
  const std::optional<Config> config = loadCommandConfig(o.config);
  if (!config) return kExitUsage;
  CalibrationMeasurements m;
  std::map<BallColor, Vec3> truth;
  try {
    readMeasurements(o.measurements_path, m, truth);
  } catch (const std::exception& e) {
    spdlog::error("--measurements {}", e.what());
    return kExitUsage;
  }
  CalibrationResult r;
  if (const int rc = solveAndWrite(m, truth, *config, o.out_path, &r); rc != kExitOk) return rc;
  Config named = *config;
  const CameraConfig* cam = cameraNamed(named, o.camera);
  if (!cam) {
    spdlog::error("--camera {}: no camera of that name (configured: {})", o.camera, cameraNames(named));
    return kExitUsage;
  }
  return publishCalibration(o, *config, cam->name, r);
}

int runCalibrate(const CalibrateOptions& o) {
  std::optional<Config> loaded = loadCommandConfig(o.config);
  if (!loaded) return kExitUsage;
  Config config = *loaded;
  if (o.samples > 0) {
    config.vision.calibration.plane_samples = o.samples;
    config.vision.calibration.ball_samples = o.samples;
  }
  CameraConfig* cam = cameraNamed(config, o.camera);
  if (!cam) {
    spdlog::error("--camera {}: no camera of that name (configured: {})", o.camera, cameraNames(config));
    return kExitUsage;
  }
  // The camera as it really stands: in simulation --sim-pose, else the configured pose.
  CameraConfig true_cam = *cam;
  if (!o.sim_pose.empty()) {
    if (o.sim_pose.size() != 6) {
      spdlog::error("--sim-pose: expected x,y,z,roll_deg,pitch_deg,yaw_deg, got {} values", o.sim_pose.size());
      return kExitUsage;
    }
    true_cam.position = {o.sim_pose[0], o.sim_pose[1], o.sim_pose[2]};
    true_cam.roll_deg = o.sim_pose[3];
    true_cam.pitch_deg = o.sim_pose[4];
    true_cam.yaw_deg = o.sim_pose[5];
  }
  std::unique_ptr<FrameSource> source;
  std::vector<BallState> balls = calibrationBalls(config);
  try {
    if (!o.bag_path.empty()) {
      source = std::make_unique<RosbagSource>(o.bag_path, *cam);
    } else {
      const double radius = config.sim.ball.radius;
      source = std::make_unique<SimFrameSource>(
          true_cam, config.sim, [&balls, radius](double) { return Scene{&balls, {}, radius}; },
          Rng::stream(static_cast<std::uint64_t>(config.sim.seed), 0xCA11B));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  CalibrationCollector collector(*cam, config.vision);
  const int max_frames = 4 * std::max(config.vision.calibration.plane_samples, config.vision.calibration.ball_samples);
  RgbdFrame frame;
  int frames = 0;
  std::string message;
  while (!collector.done() && frames < max_frames) {
    const FrameStatus st = source->next(frame, message);
    if (st == FrameStatus::EndOfStream) break;
    if (st != FrameStatus::Ok) {
      spdlog::error("camera {}: {}", cam->name, message);
      return kExitFailure;
    }
    ++frames;
    std::string why;
    if (!collector.add(frame, &why)) {
      spdlog::error("camera {}, frame {}: {}", cam->name, frame.frame_number, why);
      return kExitFailure;
    }
    if (frames % 25 == 0) spdlog::info("camera {}: {} frames, {}", cam->name, frames, collector.progress());
  }
  spdlog::info("camera {}: {} frames, {}", cam->name, frames, collector.progress());
  if (!collector.done())
    spdlog::warn("camera {}: the source ended before every quantity reached its sample count; solving with what there is",
                 cam->name);
  const std::map<BallColor, Vec3> truth = truthOf(config.vision.calibration);
  if (!o.measurements_out.empty()) {
    if (const int rc = writeTextFile(o.measurements_out, measurementsYaml(collector.measurements(), truth), "--save-measurements"); rc != kExitOk)
      return rc;
  }
  CalibrationResult r;
  if (const int rc = solveAndWrite(collector.measurements(), truth, config, "", &r); rc != kExitOk) return rc;
  if (!o.sim_pose.empty()) {
    const Vec3 p_true(true_cam.position[0], true_cam.position[1], true_cam.position[2]);
    const double angle = radToDeg(Eigen::AngleAxisd(r.R_WC * true_cam.R_WC().transpose()).angle());
    std::fputs(fmt::format("against the simulated camera's true pose: position {:.1f} mm, rotation {:.3f} deg off\n",
                           1000.0 * (r.p_WC - p_true).norm(), angle)
                   .c_str(),
               stdout);
  }
  applyCalibration(*cam, r);
  if (const int rc = publishCalibration(o, config, cam->name, r); rc != kExitOk) return rc;
  if (o.out_path.empty()) return kExitOk;
  if (const int rc = writeTextFile(o.out_path, writeConfigYaml(config), "--out"); rc != kExitOk) return rc;
  std::fputs(fmt::format("wrote {}: the configuration with camera {} calibrated (use --config {})\n", o.out_path,
                         cam->name, o.out_path)
                 .c_str(),
             stdout);
  return kExitOk;
}

int runCalibrateCheck(const CalibrateOptions& o) {
  const std::optional<Config> loaded = loadCommandConfig(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  std::vector<const CameraConfig*> cams{&config.camera};
  for (const CameraConfig& e : config.extra_cameras) cams.push_back(&e);
  // Where the simulated cameras really stand: --truth-config, else where they are configured.
  std::optional<Config> truth_config = config;
  if (!o.truth_config_path.empty()) {
    truth_config = loadCommandConfig(ConfigOptions{o.truth_config_path, {}});
    if (!truth_config) return kExitUsage;
  }
  std::vector<CameraConfig> true_cams;
  for (const CameraConfig* c : cams) {
    const CameraConfig* t = cameraNamed(*truth_config, c->name);
    if (!t || t->name != c->name) {
      spdlog::error("--truth-config {}: no camera named {} (it has: {})", o.truth_config_path, c->name,
                    cameraNames(*truth_config));
      return kExitUsage;
    }
    true_cams.push_back(*t);
  }
  std::vector<BallState> balls = calibrationBalls(config);
  const Scene scene{&balls, {}, config.sim.ball.radius};
  // Each camera's mean detection of each ball over `frames` rendered frames, world frame.
  std::vector<std::map<BallColor, Vec3>> seen(cams.size());
  const int frames = std::max(1, o.samples > 0 ? o.samples : 30);
  for (std::size_t k = 0; k < cams.size(); ++k) {
    // Rendered from the true pose, detected with the configured one, as on the robot.
    D435Renderer renderer(true_cams[k], config.sim);
    BallDetector detector(*cams[k], config.vision);
    Rng rng = Rng::stream(static_cast<std::uint64_t>(config.sim.seed), 0xC4EC + k);
    RgbdFrame frame;
    std::map<BallColor, std::pair<Vec3, int>> sum;
    for (int f = 0; f < frames; ++f) {
      renderer.render(scene, f / cams[k]->rate, f, rng, frame);
      for (const Detection& d : detector.detect(frame).balls) {
        auto& [s, n] = sum[d.color];
        if (n == 0) s = Vec3::Zero();
        s += d.p_W;
        ++n;
      }
    }
    for (const auto& [c, sn] : sum) seen[k][c] = sn.first / sn.second;
  }
  int worst_rc = kExitOk;
  std::string out = "camera agreement on the calibration balls (mean of each camera's detections, world frame):\n";
  for (const BallColor c : kColours) {
    const Vec3 t = config.vision.calibration.truth(c);
    for (std::size_t k = 0; k < cams.size(); ++k) {
      if (!seen[k].contains(c)) {
        out += fmt::format("  {:<7} {:<10} not seen\n", toString(c), cams[k]->name);
        continue;
      }
      out += fmt::format("  {:<7} {:<10} {}  {:.1f} mm from the true centre\n", toString(c), cams[k]->name,
                         vec(seen[k][c]), 1000.0 * (seen[k][c] - t).norm());
    }
    for (std::size_t a = 0; a < cams.size(); ++a)
      for (std::size_t b = a + 1; b < cams.size(); ++b) {
        if (!seen[a].contains(c) || !seen[b].contains(c)) continue;
        const double d = (seen[a][c] - seen[b][c]).norm();
        const bool ok = d <= o.tolerance;
        if (!ok) worst_rc = kExitFailure;
        out += fmt::format("  {:<7} {} vs {}: {:.1f} mm apart{}\n", toString(c), cams[a]->name, cams[b]->name, 1000.0 * d,
                           ok ? "" : fmt::format("  > {:.0f} mm: recalibrate one of them", 1000.0 * o.tolerance));
      }
  }
  std::fputs(out.c_str(), stdout);
  return worst_rc;
}

} // namespace gk::app
