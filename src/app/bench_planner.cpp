// `goalkeeper bench planner`: the seed, kalman and oracle planners on the same seeded
// shots, and how well the seed's line and the filter predict the goal-line crossing.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "gk/config/config.hpp"
#include "gk/sim/match.hpp"
#include "gk/sim/scoreboard.hpp"
#include "parallel.hpp"

namespace gk::app {
namespace {

// The oracle is the physical limit; the sighted oracle the limit of a keeper that knows all
// its camera could show it (sim.oracle_sight first_sight: told a thrown ball's truth only
// from the first frame exposed after the hand left it, with the camera's latency), so that
// the gap between the two is the camera's and the gap below it the planner's; none, an arm
// that never moves, the floor (balls that hit it standing at the ready pose).
struct BenchedPlanner {
  const char* name;  ///< Its column and its JSON key.
  PlannerKind kind;
  OracleSight sight;
};
constexpr std::array<BenchedPlanner, 5> kKinds{{{"seed", PlannerKind::Seed, OracleSight::Release},
                                                {"kalman", PlannerKind::Kalman, OracleSight::Release},
                                                {"sighted", PlannerKind::Oracle, OracleSight::FirstSight},
                                                {"oracle", PlannerKind::Oracle, OracleSight::Release},
                                                {"none", PlannerKind::None, OracleSight::Release}}};
constexpr std::size_t kSeed = 0, kKalman = 1, kSighted = 2, kOracle = 3, kNone = 4;
constexpr std::array<int, 3> kHorizonsMs{300, 200, 100};

struct ErrorStats {
  int n = 0;
  double rms_mm = 0.0;
  double median_mm = 0.0;
  double p90_mm = 0.0;
};

ErrorStats stats(std::vector<double> e_m) {
  ErrorStats s;
  s.n = static_cast<int>(e_m.size());
  if (e_m.empty()) return s;
  double sum = 0.0;
  for (const double e : e_m) sum += e * e;
  s.rms_mm = 1000.0 * std::sqrt(sum / static_cast<double>(e_m.size()));
  std::sort(e_m.begin(), e_m.end());
  const auto at = [&](double q) { return 1000.0 * e_m[static_cast<std::size_t>(q * static_cast<double>(e_m.size() - 1))]; };
  s.median_mm = at(0.5);
  s.p90_mm = at(0.9);
  return s;
}

/// The save rate with its 95 % interval, e.g. "93.1 [91.2-94.6]".
std::string pctInterval(const BandScore& b) {
  if (b.on_target == 0) return "-";
  const auto [lo, hi] = b.saveRateInterval95();
  return fmt::format("{:.1f} [{:.1f}-{:.1f}]", 100.0 * b.saveRate(), 100.0 * lo, 100.0 * hi);
}

std::string gap(const BandScore& b, const BandScore& oracle) {
  if (b.on_target == 0 || oracle.on_target == 0) return "-";
  return fmt::format("{:+.1f}", 100.0 * (b.saveRate() - oracle.saveRate()));
}

} // namespace

int runBenchPlanner(const BenchPlannerOptions& options) {
  std::vector<std::string> overrides = seedOverride(options.seed);
  if (!options.preset.empty()) overrides.push_back("sim.preset=" + options.preset);
  const std::optional<Config> loaded = loadCommandConfig(options.config, overrides, kSimCommandDefaults);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (options.shots < 1) {
    spdlog::error("--shots: {} is not a positive number of shots", options.shots);
    return kExitUsage;
  }
  const int n = options.shots;
  const Scoreboard bands(config.sim.shots.speed_max);
  std::array<Scoreboard, kKinds.size()> boards;
  boards.fill(bands);
  std::array<double, kKinds.size()> seconds{};
  std::array<double, kKinds.size()> simulated{};  // seconds of simulated time
  std::vector<PredictionTrace> traces;
  try {
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      Config c = config;
      c.planner.kind = kKinds[k].kind;
      c.sim.oracle_sight = kKinds[k].sight;
      const MatchRunner runner(c);
      const auto t0 = std::chrono::steady_clock::now();
      for (const ShotResult& r : parallelMap(n, options.jobs, [&](int i) { return runner.runShot(i); })) {
        boards[k].add(r);
        simulated[k] += r.stats.duration;
      }
      seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const MatchRunner runner(config);
    traces = parallelMap(n, options.jobs, [&](int i) { return runner.tracePrediction(i); });
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("bench planner: {}", e.what());
    return kExitFailure;
  }

  // Prediction error: the last prediction each had when the ball was h before the line.
  // Only balls both predict at that moment, so the two are compared on the same balls.
  std::array<std::vector<double>, 3> err_seed;
  std::array<std::vector<double>, 3> err_kalman;
  for (const PredictionTrace& tr : traces) {
    if (!tr.crossed) continue;
    for (std::size_t h = 0; h < kHorizonsMs.size(); ++h) {
      const double t_h = tr.t_cross - kHorizonsMs[h] / 1000.0;
      const PredictionTrace::Sample* last = nullptr;
      for (const PredictionTrace::Sample& s : tr.samples)
        if (s.t <= t_h + 1e-9) last = &s;
      if (!last || !last->y_seed || !last->y_kalman) continue;
      err_seed[h].push_back(std::abs(*last->y_seed - tr.y_cross));
      err_kalman[h].push_back(std::abs(*last->y_kalman - tr.y_cross));
    }
  }

  const Scoreboard& oracle = boards[kOracle];
  std::string out = fmt::format("bench planner: {} shots, seed {}, preset {}, {} camera, sensor {}\n\n", n,
                                config.sim.seed, choiceName(kSimPresetChoices, config.sim.preset), config.camera.name,
                                choiceName(kSensorKindChoices, config.sim.sensor));
  out += "save rate, % of balls on target [95 % interval]; sighted = the oracle from the camera's first sight\n";
  constexpr int kLabel = 30;  // "1.0-1.5 m/s ( 140 on target)", "2-ball shots ( 310 on target)"
  out += fmt::format("{:<{}} {:>18} {:>18} {:>18} {:>18} {:>18}   {:>13}  {:>14}  {:>11}\n", "speed band", kLabel, "seed",
                     "kalman", "sighted", "oracle", "none", "kalman-oracle", "kalman-sighted", "seed-oracle");
  const auto row = [&](const std::string& name, const auto& band) {
    out += fmt::format("{:<{}} {:>18} {:>18} {:>18} {:>18} {:>18}   {:>13}  {:>14}  {:>11}\n",
                       fmt::format("{:<12} ({:>4} on target)", name, band(oracle).on_target), kLabel,
                       pctInterval(band(boards[kSeed])), pctInterval(band(boards[kKalman])),
                       pctInterval(band(boards[kSighted])), pctInterval(band(oracle)), pctInterval(band(boards[kNone])),
                       gap(band(boards[kKalman]), band(oracle)), gap(band(boards[kKalman]), band(boards[kSighted])),
                       gap(band(boards[kSeed]), band(oracle)));
  };
  for (std::size_t b = 0; b <= oracle.bands().size(); ++b) {
    const bool all = b == oracle.bands().size();
    const auto band = [&](const Scoreboard& s) -> const BandScore& { return all ? s.total() : s.bands()[b]; };
    if (band(oracle).balls == 0) continue;
    row(all ? "all" : fmt::format("{:.1f}-{:.1f} m/s", band(oracle).min_speed, band(oracle).max_speed), band);
  }
  // Every planner meets the same shots, so the oracle's counts stand for all of them.
  if (oracle.byBallsPerShot().size() > 1) {
    for (std::size_t k = 0; k < oracle.byBallsPerShot().size(); ++k) {
      const auto band = [&](const Scoreboard& s) -> const BandScore& { return s.byBallsPerShot()[k]; };
      if (band(oracle).balls > 0) row(fmt::format("{}-ball shots", k + 1), band);
    }
  }
  out += fmt::format("{:<{}} {:>18.1f} {:>18.1f} {:>18.1f} {:>18.1f} {:>18.1f}\n", "wall time, s", kLabel, seconds[0],
                     seconds[1], seconds[2], seconds[3], seconds[4]);
  // Simulated time over the CPU time it took (wall time x threads): how much faster than
  // real time one core runs the match.
  const auto speed = [&](std::size_t k) {
    return seconds[k] > 0.0 ? fmt::format("{:.0f}x", simulated[k] / (seconds[k] * std::max(1, options.jobs))) : "-";
  };
  out += fmt::format("{:<{}} {:>18} {:>18} {:>18} {:>18} {:>18}\n\n", "real time per core", kLabel, speed(0), speed(1),
                     speed(2), speed(3), speed(4));
  out += "goal-line crossing error, mm (balls that reached the line, both predicting)\n";
  // The RMS is ruled by a few balls whose short track points nearly along the line (a
  // 1 m miss or two); the median and the 90th percentile show the typical ball and the tail.
  out += "before crossing   balls   seed rms  median     p90    kalman rms  median     p90   kalman/seed (rms)\n";
  std::array<ErrorStats, 3> es;
  std::array<ErrorStats, 3> ek;
  for (std::size_t h = 0; h < kHorizonsMs.size(); ++h) {
    es[h] = stats(err_seed[h]);
    ek[h] = stats(err_kalman[h]);
    out += fmt::format("{:>6} ms       {:>7}   {:>8.1f} {:>7.1f} {:>7.1f}    {:>10.1f} {:>7.1f} {:>7.1f}   {:>17}\n",
                       kHorizonsMs[h], es[h].n, es[h].rms_mm, es[h].median_mm, es[h].p90_mm, ek[h].rms_mm,
                       ek[h].median_mm, ek[h].p90_mm,
                       es[h].rms_mm > 0.0 ? fmt::format("{:.2f}", ek[h].rms_mm / es[h].rms_mm) : "-");
  }
  std::fputs(out.c_str(), stdout);

  if (!options.json_path.empty()) {
    std::string j = "{\n";
    j += fmt::format("  \"shots\": {},\n  \"seed\": {},\n  \"preset\": \"{}\",\n  \"sensor\": \"{}\",\n", n,
                     config.sim.seed, choiceName(kSimPresetChoices, config.sim.preset),
                     choiceName(kSensorKindChoices, config.sim.sensor));
    j += "  \"planners\": {\n";
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      const Scoreboard& s = boards[k];
      const auto [lo, hi] = s.total().saveRateInterval95();
      j += fmt::format("    \"{}\": {{\"save_rate\": {:.6f}, \"save_rate_ci95\": [{:.6f}, {:.6f}], \"on_target\": {}, "
                       "\"saves\": {}, \"wall_time_s\": {:.3f}, \"simulated_s\": {:.3f}, \"bands\": [",
                       kKinds[k].name, s.saveRate(), lo, hi, s.onTarget(), s.saves(),
                       seconds[k], simulated[k]);
      for (std::size_t b = 0; b < s.bands().size(); ++b) j += (b ? ", " : "") + Scoreboard::bandJson(s.bands()[b]);
      j += "], \"by_balls_per_shot\": [";
      for (std::size_t b = 0; b < s.byBallsPerShot().size(); ++b)
        j += (b ? ", " : "") + Scoreboard::bandJson(s.byBallsPerShot()[b]);
      j += "]";
      if (k != kOracle) {
        j += ", \"gap_to_oracle_points\": [";
        for (std::size_t b = 0; b < s.bands().size(); ++b)
          j += fmt::format("{}{:.3f}", b ? ", " : "", 100.0 * (s.bands()[b].saveRate() - oracle.bands()[b].saveRate()));
        j += "]";
      }
      j += k + 1 < kKinds.size() ? "},\n" : "}\n";
    }
    j += "  },\n";
    const auto errors = [&](const std::array<ErrorStats, 3>& e, auto field) {
      std::string o = "{";
      for (std::size_t h = 0; h < kHorizonsMs.size(); ++h)
        o += fmt::format("{}\"{}\": {:.3f}", h ? ", " : "", kHorizonsMs[h], field(e[h]));
      return o + "}";
    };
    const auto rms = [](const ErrorStats& e) { return e.rms_mm; };
    const auto median = [](const ErrorStats& e) { return e.median_mm; };
    const auto count = [](const ErrorStats& e) { return static_cast<double>(e.n); };
    j += fmt::format("  \"prediction_error_mm\": {{\"seed\": {}, \"kalman\": {}}},\n", errors(es, rms), errors(ek, rms));
    j += fmt::format("  \"prediction_median_mm\": {{\"seed\": {}, \"kalman\": {}}},\n", errors(es, median),
                     errors(ek, median));
    const auto p90 = [](const ErrorStats& e) { return e.p90_mm; };
    j += fmt::format("  \"prediction_p90_mm\": {{\"seed\": {}, \"kalman\": {}}},\n", errors(es, p90), errors(ek, p90));
    j += fmt::format("  \"prediction_balls\": {}\n", errors(es, count));
    j += "}\n";
    return writeJsonFile(options.json_path, j);
  }
  return kExitOk;
}

} // namespace gk::app
