#pragma once
/// The simulated camera pipeline's timing between an exposure and the planner
/// (sim.timing, docs/physics.md): a latency that varies from frame to frame, stalls that
/// hold every frame behind them, frames lost in bursts, and timestamp errors the planner
/// does not know of. Applies alike to both sensors (detections and rendered frames).
#include <cstdint>

#include "gk/common/rng.hpp"
#include "gk/sim/config.hpp"

namespace gk {

/// What became of one exposure on its way to the planner.
struct FrameDelivery {
  bool lost = false;           ///< Never delivered (a burst of lost frames).
  double t_deliver = 0.0;      ///< Seconds, shot clock: when the planner gets it.
  double timestamp_error = 0.0;///< Seconds: the frame's reported t_exposure minus its true mid-exposure.
};

/// One camera's pipeline: call next() once per exposure, in exposure order. Frames leave
/// in order (a frame is never delivered before the one exposed before it). Deterministic
/// given the Rng; with TimingConfig's defaults it draws nothing and every frame arrives
/// exactly `latency` after its mid-exposure with its true timestamp.
class FramePipeline {
public:
  /// `latency`: seconds, the mean from mid-exposure to delivery (camera.latency).
  FramePipeline(const TimingConfig& timing, double latency, Rng rng);

  FrameDelivery next(double t_exposure);

  /// True when no setting of `timing` changes a frame's fate from the fixed latency.
  static bool ideal(const TimingConfig& timing);

private:
  TimingConfig timing_;
  double latency_;
  double mu_log_ = 0.0;    ///< Of the lognormal latency.
  double sigma_log_ = 0.0; ///< Of the lognormal latency.
  Rng rng_;
  bool in_burst_ = false;
  double t_last_ = -1e300;       ///< Seconds: the last delivery (frames leave in order).
  double stall_until_ = -1e300;  ///< Seconds: the pipeline delivers nothing before this.
};

} // namespace gk
