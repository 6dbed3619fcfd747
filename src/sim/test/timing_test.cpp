#include "gk/sim/timing.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "gk/config/config.hpp"
#include "gk/sim/match.hpp"

namespace gk {
namespace {

constexpr double kPeriod = 1.0 / 60.0;

std::vector<FrameDelivery> run(const TimingConfig& t, double latency, int frames, std::uint64_t seed = 3) {
  FramePipeline p(t, latency, Rng(seed));
  std::vector<FrameDelivery> out;
  for (int i = 0; i < frames; ++i) out.push_back(p.next(i * kPeriod));
  return out;
}

} // namespace

// With the defaults every frame arrives exactly its latency after exposure, with its true timestamp.
TEST(FramePipeline, DefaultsAreTheFixedLatency) {
  const auto d = run(TimingConfig{}, 0.04, 100);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(d[static_cast<std::size_t>(i)].lost);
    EXPECT_DOUBLE_EQ(d[static_cast<std::size_t>(i)].t_deliver, i * kPeriod + 0.04);
    EXPECT_DOUBLE_EQ(d[static_cast<std::size_t>(i)].timestamp_error, 0.0);
  }
}

// Jittered latency keeps its configured mean and standard deviation, is never negative, and frames leave in order.
TEST(FramePipeline, JitterHasTheConfiguredMeanAndSpread) {
  TimingConfig t;
  t.latency_jitter = 0.01;
  const auto d = run(t, 0.085, 20000);
  double sum = 0.0;
  double sum2 = 0.0;
  double last = -1.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double latency = d[i].t_deliver - static_cast<double>(i) * kPeriod;
    ASSERT_GT(latency, 0.0);
    ASSERT_GE(d[i].t_deliver, last);
    last = d[i].t_deliver;
    sum += latency;
    sum2 += latency * latency;
  }
  const double n = static_cast<double>(d.size());
  const double mean = sum / n;
  // In-order delivery pushes a frame behind a late predecessor only rarely at a 16.7 ms
  // period and a 10 ms spread, so the delivered latency stays close to the drawn one.
  EXPECT_NEAR(mean, 0.085, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.01, 0.0015);
}

// Lost frames come at the configured long-run rate and in bursts of the configured mean length.
TEST(FramePipeline, LostFramesComeInBursts) {
  TimingConfig t;
  t.drop_probability = 0.01;
  t.drop_burst_frames = 4.0;
  const auto d = run(t, 0.04, 200000);
  int lost = 0;
  int bursts = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    lost += d[i].lost ? 1 : 0;
    bursts += d[i].lost && (i == 0 || !d[i - 1].lost) ? 1 : 0;
  }
  ASSERT_GT(bursts, 100);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 4.0, 0.3);
  // A burst starts from a good frame with p; the good run between bursts averages 1/p frames.
  const double expected_rate = 4.0 / (4.0 + 1.0 / 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(d.size()), expected_rate, 0.005);
}

// A stall holds the frame it hits and every later one until it ends: they arrive together, in order.
TEST(FramePipeline, StallHoldsEveryFrameBehindIt) {
  TimingConfig t;
  t.stall_probability = 0.02;
  t.stall_duration = 0.1;
  const auto d = run(t, 0.04, 5000);
  int held = 0;
  for (std::size_t i = 1; i < d.size(); ++i) {
    ASSERT_GE(d[i].t_deliver, d[i - 1].t_deliver);
    const double latency = d[i].t_deliver - static_cast<double>(i) * kPeriod;
    ASSERT_GE(latency, 0.04 - 1e-12);
    held += latency > 0.04 + 1e-9 ? 1 : 0;
  }
  // About 2 % of frames start a stall of 0.1 s (6 frames) on average: a good share is held.
  EXPECT_GT(held, 200);
  EXPECT_LT(held, 2500);
}

// The timestamp error has the configured bias and spread, unknown to whoever reads the frame.
TEST(FramePipeline, TimestampErrorHasBiasAndJitter) {
  TimingConfig t;
  t.timestamp_bias = 0.008;
  t.timestamp_jitter = 0.001;
  const auto d = run(t, 0.04, 20000);
  double sum = 0.0;
  double sum2 = 0.0;
  for (const FrameDelivery& f : d) {
    sum += f.timestamp_error;
    sum2 += f.timestamp_error * f.timestamp_error;
  }
  const double n = static_cast<double>(d.size());
  EXPECT_NEAR(sum / n, 0.008, 1e-4);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.001, 1e-4);
}

// The same seed gives the same fates; another seed other ones.
TEST(FramePipeline, Deterministic) {
  TimingConfig t;
  t.latency_jitter = 0.01;
  t.drop_probability = 0.05;
  t.stall_probability = 0.01;
  const auto a = run(t, 0.08, 500, 9);
  const auto b = run(t, 0.08, 500, 9);
  const auto c = run(t, 0.08, 500, 10);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].lost, b[i].lost);
    EXPECT_EQ(a[i].t_deliver, b[i].t_deliver);
    differs = differs || a[i].t_deliver != c[i].t_deliver;
  }
  EXPECT_TRUE(differs);
}

// In a match, the pipeline's lost frames never reach the planner and are counted.
TEST(FramePipeline, MatchCountsLostFrames) {
  const Config ideal = loadConfigFromString("", "test", {"sim.servo_bus=direct"});
  const Config lossy = loadConfigFromString("", "test", {"sim.servo_bus=direct", "sim.timing.drop_probability=0.2",
                                                         "sim.timing.drop_burst_frames=3"});
  const ShotResult a = MatchRunner(ideal).runShot(0);
  const ShotResult b = MatchRunner(lossy).runShot(0);
  EXPECT_EQ(a.stats.frames_lost, 0);
  EXPECT_GT(b.stats.frames_lost, 0);
  // Fewer frames for the same shot length (the shot may end at another time with the keeper acting otherwise).
  EXPECT_LT(static_cast<double>(b.stats.frames) / b.stats.duration, 0.9 * static_cast<double>(a.stats.frames) / a.stats.duration);
}

} // namespace gk
