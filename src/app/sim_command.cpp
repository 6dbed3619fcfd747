#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "gk/config/config.hpp"
#include "gk/sim/match.hpp"
#include "gk/sim/scoreboard.hpp"

namespace gk::app {

std::string matchSummary(const Scoreboard& board, const Config& config) {
  return fmt::format("\n{} shots, {} balls, seed {}, preset {}, planner {}: {} of {} on target saved ({:.1f} %), {} goals\n",
                     board.shots(), board.balls(), config.sim.seed, choiceName(kSimPresetChoices, config.sim.preset),
                     choiceName(kPlannerKindChoices, config.planner.kind), board.saves(), board.onTarget(),
                     100.0 * board.saveRate(), board.goals()) +
         board.table();
}

int runSim(const SimOptions& options) {
  std::vector<std::string> extra = seedOverride(options.seed);
  if (!options.sensor.empty()) extra.push_back("sim.sensor=" + options.sensor);
  const std::optional<Config> loaded = loadCommandConfig(options.config, extra, kSimCommandDefaults);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (options.lcm) return runSimLcm(options, config);
  if (options.shots < 1) {
    spdlog::error("--shots: {} is not a positive number of shots", options.shots);
    return kExitUsage;
  }
  std::optional<MatchRunner> runner;
  try {
    runner.emplace(config);
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }

  const int n = options.shots;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  // Real time means one shot at a time, at the wall clock's pace.
  const int jobs = options.realtime ? 1 : std::clamp(options.jobs > 0 ? options.jobs : static_cast<int>(cores), 1, n);
  auto run_shot = [&](int i) { return options.realtime ? runner->runShotRealTime(i) : runner->runShot(i); };
  // Box2D 2.4 fills its contact-function table lazily on the first contact; run the first
  // shot here, before any worker starts, so that happens on one thread.
  std::optional<ShotResult> first;
  try {
    first = run_shot(0);
  } catch (const std::exception& e) {
    spdlog::error("shot 1: {}", e.what());
    return kExitFailure;
  }
  // Shots are independent and deterministic, so workers may take them in any order;
  // results are printed and scored in shot order so the output never depends on timing.
  std::vector<std::optional<ShotResult>> results(static_cast<std::size_t>(n));
  std::string failure;
  std::mutex mutex;
  std::condition_variable ready;
  results[0] = std::move(first);
  std::atomic<int> next{1};
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w) {
    workers.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        ShotResult r;
        try {
          r = run_shot(i);
        } catch (const std::exception& e) {
          std::lock_guard lock(mutex);
          failure = fmt::format("shot {}: {}", i + 1, e.what());
          next = n;
        }
        std::lock_guard lock(mutex);
        results[static_cast<std::size_t>(i)] = std::move(r);
        ready.notify_all();
      }
    });
  }

  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto started = std::chrono::steady_clock::now();
  Scoreboard board(config.sim.shots.speed_max);
  for (int i = 0; i < n; ++i) {
    std::unique_lock lock(mutex);
    ready.wait(lock, [&] { return results[static_cast<std::size_t>(i)].has_value() || !failure.empty(); });
    if (!failure.empty()) break;
    const ShotResult r = *results[static_cast<std::size_t>(i)];
    lock.unlock();
    board.add(r);
    if (progress) std::fputs("\r\033[K", stderr);
    if (!options.quiet) std::fputs(Scoreboard::shotLine(r).c_str(), stdout);
    if (progress) {
      std::fflush(stdout);
      std::fprintf(stderr, "[%d/%d] %d%%  saves %d of %d on target", i + 1, n, 100 * (i + 1) / n, board.saves(),
                   board.onTarget());
      std::fflush(stderr);
    }
  }
  for (std::thread& t : workers) t.join();
  if (progress) std::fputs("\r\033[K", stderr);
  if (!failure.empty()) {
    spdlog::error("{}", failure);
    return kExitFailure;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::fputs(matchSummary(board, config).c_str(), stdout);
  long lost = 0;
  for (const auto& r : results) lost += r->stats.frames_lost;
  if (lost > 0)
    std::fputs(fmt::format("camera pipeline: {} exposures lost in bursts (sim.timing)\n", lost).c_str(), stdout);
  if (options.realtime) {
    int dropped = 0;
    double slowest = 0.0;
    for (const auto& r : results) {
      dropped += r->stats.frames_dropped;
      slowest = std::max(slowest, r->stats.max_processing);
    }
    std::fputs(fmt::format("real time: {} camera(s), {} exposures dropped (capture thread busy), slowest capture {:.1f} ms\n",
                           1 + config.extra_cameras.size(), dropped, 1000.0 * slowest)
                   .c_str(),
               stdout);
  }
  double played = 0.0;  // seconds of play, the keeper's runs (each shot also runs once without it)
  // Shot 1 ran before the clock started (see above): it is not counted in the speed.
  for (std::size_t i = 1; i < results.size(); ++i) played += results[i]->stats.duration;
  // Play over the CPU time it took (wall time x threads): how much faster than real time
  // one core runs this sensor and preset.
  std::fputs(fmt::format("simulated {:.1f} s of play (shots 2 on) in {:.1f} s on {} thread(s): {:.1f}x real time per thread\n",
                         played, seconds, jobs, seconds > 0.0 ? played / (seconds * jobs) : 0.0)
                 .c_str(),
             stdout);
  if (!options.json_path.empty()) return writeJsonFile(options.json_path, board.json(config));
  return kExitOk;
}

} // namespace gk::app
