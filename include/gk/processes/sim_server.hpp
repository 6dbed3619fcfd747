#pragma once
/// `goalkeeper sim --lcm`: the simulated world served in real time to the three processes.
/// Its cameras publish whole RGB-D frames (GK_FRAMES, for `goalkeeper vision`) or, with the
/// detection-level camera model, detections (GK_DETECTIONS, straight to the planner). Its
/// servos are emulated Dynamixels on a pseudo-terminal that `goalkeeper arm --port` opens
/// like a USB adapter: the arm process's driver bytes move the simulated arm. Times are the
/// wall clock (seconds since the epoch), which every process shares on one machine.
#include <atomic>
#include <memory>
#include <string>

#include "gk/config/config.hpp"
#include "gk/sim/match.hpp"

#include "gk/processes/lcm_subscribe.hpp"
#include "gk/processes/peer_watch.hpp"

namespace gk {

namespace dxl {
class EmulatedBus;
class PtyEmulator;
} // namespace dxl

class SimServer {
public:
  /// Opens the servos' pseudo-terminal, the arm at rest in its ready pose. Frames go out on
  /// `frames` (lcm.frames_url), everything else on `lcm`; `frames` may be null with the
  /// detection-level camera. Throws ConfigError / std::invalid_argument on settings no shot
  /// can run with (or rendered frames without `frames`), std::runtime_error if no
  /// pseudo-terminal can be opened.
  SimServer(const Config& config, lcm::LCM& lcm, lcm::LCM* frames);
  ~SimServer();
  SimServer(const SimServer&) = delete;
  SimServer& operator=(const SimServer&) = delete;

  /// The emulated servos' serial port (a /dev/pts path) at arm_baud bits/s.
  const std::string& servoPort() const;
  static constexpr int kServoBaud = 1'000'000;

  /// Waits until an arm status arrives on GK_ARM_STATUS (true), `stop` is set or `timeout`
  /// seconds pass (false; timeout <= 0: no limit). The cameras are not running yet.
  bool waitForArm(double timeout, const std::atomic<bool>& stop);

  /// Shot `index` of the configured seed, in real time: `lead` seconds of the empty pitch
  /// (the arm settling from the last shot), then the shot's releases as `goalkeeper sim`
  /// rolls them. Returns early, with the balls scored as they are, when `stop` is set.
  ShotResult runShot(int index, double lead, const std::atomic<bool>& stop);

  struct Stats {
    long frames = 0;        ///< Frames (or detection messages) published.
    long frames_dropped = 0; ///< Exposures skipped: that camera's render thread was still busy.
    long frames_lost = 0;    ///< Exposures the simulated camera pipeline lost (sim.timing).
    long arm_status = 0;    ///< Arm status messages heard.
    long rejected = 0;      ///< Arm status messages refused.
    long steps = 0;         ///< Physics steps run.
    long late_steps = 0;    ///< Steps that began more than a physics step behind the wall clock.
    /// Seconds: the most the world has been behind the wall clock. The emulated servos move
    /// on the world's clock, so a lag delays what the processes hear, never helps the arm.
    double max_lag = 0.0;
  };
  const Stats& stats() const { return stats_; }

private:
  void onArmStatus(const void* data, std::size_t size, const std::string& channel);
  void spin();

  Config config_;
  lcm::LCM& lcm_;
  lcm::LCM* frames_;
  MatchRunner runner_;  ///< Validates the configuration, as `goalkeeper sim` does.
  std::unique_ptr<dxl::EmulatedBus> bus_;
  std::unique_ptr<dxl::PtyEmulator> pty_;
  Stats stats_;
  PeerWatch arm_watch_;  ///< On the wall clock (epoch seconds).
  LcmSubscription arm_sub_;
};

} // namespace gk
