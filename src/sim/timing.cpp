#include "gk/sim/timing.hpp"

#include <algorithm>
#include <cmath>

namespace gk {

FramePipeline::FramePipeline(const TimingConfig& timing, double latency, Rng rng)
    : timing_(timing), latency_(latency), rng_(rng) {
  // A lognormal of mean `latency` and standard deviation latency_jitter: never negative,
  // with a tail of late frames as USB transfers and the host's scheduling give.
  if (timing_.latency_jitter > 0.0 && latency_ > 0.0) {
    const double cv = timing_.latency_jitter / latency_;
    sigma_log_ = std::sqrt(std::log1p(cv * cv));
    mu_log_ = std::log(latency_) - 0.5 * sigma_log_ * sigma_log_;
  }
}

bool FramePipeline::ideal(const TimingConfig& t) {
  return t.latency_jitter == 0.0 && t.stall_probability == 0.0 && t.drop_probability == 0.0 &&
         t.timestamp_bias == 0.0 && t.timestamp_jitter == 0.0;
}

FrameDelivery FramePipeline::next(double t_exposure) {
  FrameDelivery d;
  d.t_deliver = t_exposure + latency_;
  if (ideal(timing_)) return d;
  // Every draw is made for every frame, lost or not, so that one effect's setting never
  // shifts another's random numbers.
  const double u_drop = rng_.uniform();
  const double z_latency = rng_.normal();
  const double u_stall = rng_.uniform();
  const double u_stall_length = rng_.uniform();
  const double z_stamp = rng_.normal();

  // Lost frames come in bursts (a two-state Gilbert model): a burst starts with
  // drop_probability and goes on from frame to frame with 1 - 1 / drop_burst_frames.
  if (in_burst_) in_burst_ = u_drop < 1.0 - 1.0 / timing_.drop_burst_frames;
  else in_burst_ = u_drop < timing_.drop_probability;
  d.lost = in_burst_;

  double latency = latency_;
  if (sigma_log_ > 0.0) latency = std::exp(mu_log_ + sigma_log_ * z_latency);
  double t = t_exposure + latency;
  // A stall (USB, driver, the host) holds this frame and every later one until it ends.
  if (timing_.stall_probability > 0.0 && u_stall < timing_.stall_probability)
    stall_until_ = std::max(stall_until_, t - timing_.stall_duration * std::log(1.0 - u_stall_length));
  t = std::max({t, stall_until_, t_last_});
  d.t_deliver = t;
  d.timestamp_error = timing_.timestamp_bias + timing_.timestamp_jitter * z_stamp;
  if (!d.lost) t_last_ = t;
  return d;
}

} // namespace gk
