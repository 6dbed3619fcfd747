#pragma once
/// The whole configuration of a goalkeeper: one struct per module, one file.
#include <stdexcept>
#include <string>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/planner/config.hpp"
#include "gk/sim/config.hpp"
#include "gk/vision/config.hpp"

namespace gk {

/// The processes' transport (report Fig. 3: vision, planner and arm over LCM).
struct LcmConfig {
  /// LCM provider URL. Multicast with TTL 0 by default: nothing leaves this machine until
  /// the user raises the TTL (ttl=1 reaches the local network, e.g. a laptop and the robot).
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  /// LCM provider URL of the raw RGB-D frames (GK_FRAMES, ~1.5 MB each, from `sim --lcm` to
  /// `goalkeeper vision`): a group of their own, so that the planner, the arm and a logger
  /// never receive 45 MB/s they do not want. A 4 MB receive buffer holds a few frames; the
  /// kernel caps it at net.core.rmem_max (208 KB on a stock Linux: raise it, or frames drop).
  std::string frames_url = "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304";
  /// Seconds without a message from a peer after which a process says it has gone (and
  /// keeps running, waiting for it).
  double peer_timeout = 1.0;
  /// Seconds without a plan after which the arm process sends the arm home (arm.home): a
  /// planner that has gone must not leave the paddle wherever it last was.
  double plan_timeout = 0.5;

  template <class V>
  void visit(V& v) {
    v.value("url", url, "LCM provider URL (udpm://group:port?ttl=N; ttl=0 keeps traffic on this machine)");
    v.value("frames_url", frames_url,
            "LCM provider URL of the raw RGB-D frames (GK_FRAMES), apart from the rest; recv_buf_size in bytes");
    v.value("peer_timeout", peer_timeout, Range{0.05, 60.0}, "s without a peer's message before it counts as gone");
    v.value("plan_timeout", plan_timeout, Range{0.01, 60.0}, "s without a plan before the arm goes home");
  }
};

struct Config {
  CameraConfig camera;
  /// Cameras besides `camera`, each with its own name and pose in frame W.
  std::vector<CameraConfig> extra_cameras;
  VisionConfig vision;
  PlannerConfig planner;
  ArmConfig arm;
  SimConfig sim;
  LcmConfig lcm;
  /// Not a key: the keys of sim.preset's settings that the file or --set set to their own
  /// values (set by the loader), so that a run can say its preset was not all applied.
  std::vector<std::string> preset_overridden;

  template <class V>
  void visit(V& v) {
    v.section("camera", camera, "RealSense D435 and its mounting");
    v.list("extra_cameras", extra_cameras, 2, "more cameras (up to two), each calibrated into the same world frame");
    v.section("vision", vision, "ball detection");
    v.section("planner", planner, "central planner");
    v.section("arm", arm, "arm geometry, servos and controller");
    v.section("sim", sim, "simulator");
    v.section("lcm", lcm, "transport between the vision, planner and arm processes");
  }
};

/// A configuration that cannot be used. what() names the source (file and line,
/// or the --set argument) and the key path, e.g.
/// "config/my.yaml:12:5: planner.outer_radius: 5 is out of range [0.01, 2]".
class ConfigError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Built-in defaults, then the file (if `path` is not empty), then the overrides in
/// order. Each override is "key.path=value" (the --set argument); its value is parsed
/// as YAML, e.g. "planner.outer_radius=0.2" or "camera.position=[-0.3, 0, 0.35]".
/// A list is replaced whole ("extra_cameras=[{name: side}]"), or an element it
/// already has is edited through its index ("extra_cameras.0.pitch_deg=30").
/// Keys the file leaves out keep their defaults. Unknown keys, wrong types,
/// out-of-range values and inconsistent values (e.g. a minimum above its maximum)
/// throw ConfigError.
/// sim.preset (gk/sim/presets.hpp) is a layer of settings beneath the file: the preset the
/// file or an override names, else the one `beneath` names. `beneath` holds a command's
/// own defaults ("key=value", applied beneath the file and the overrides): `goalkeeper sim`
/// runs sim.preset=realistic unless the configuration says otherwise.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {},
                  const std::vector<std::string>& beneath = {});

/// Parses YAML text as if read from a file named `source_name` (for tests and tools).
Config loadConfigFromString(const std::string& yaml, const std::string& source_name,
                            const std::vector<std::string>& overrides = {},
                            const std::vector<std::string>& beneath = {});

/// The configuration as commented YAML: every key, its value and its unit.
/// config/default.yaml is exactly writeConfigYaml(Config{}).
std::string writeConfigYaml(const Config& config);

/// Checks relations between keys that no single range can express (e.g. every
/// camera, in `camera` and `extra_cameras`, has its own name); throws ConfigError.
void validate(const Config& config);

} // namespace gk
