// `goalkeeper eval-prediction --track FILE.csv`: a recorded ball track through the seed's
// least-squares line and through the Kalman filter, scored at several horizons.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "gk/common/json.hpp"
#include "commands.hpp"
#include "gk/config/config.hpp"
#include "gk/planner/kalman_tracker.hpp"
#include "gk/planner/tracker.hpp"

namespace gk::app {
namespace {

struct TrackRow {
  double t = 0.0;
  Vec3 p{0.0, 0.0, 0.0};
};

/// Parses "t,x,y[,z]" rows (a header line of names is allowed first; blank lines and
/// lines starting with # are skipped). Throws std::runtime_error naming file:line.
std::vector<TrackRow> readTrack(const std::string& path, double default_z) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a CSV file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::vector<TrackRow> rows;
  std::string line;
  int number = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    const auto where = [&] { return fmt::format("{}:{}", path, number); };
    std::vector<double> v;
    int numeric = 0;
    for (const std::string& c : cells) {
      try {
        std::size_t used = 0;
        const double x = std::stod(c, &used);
        if (c.find_first_not_of(" \t", used) == std::string::npos) {
          v.push_back(x);
          ++numeric;
        }
      } catch (const std::exception&) {
      }
    }
    // The first line that is not a comment may be a header: names only, no number.
    const bool is_header = header_allowed && numeric == 0;
    header_allowed = false;
    if (is_header) continue;
    if (numeric != static_cast<int>(cells.size()))
      throw std::runtime_error(where() + ": '" + line + "' is not numbers t, x, y[, z]");
    if (v.size() < 3 || v.size() > 4)
      throw std::runtime_error(where() + ": " + std::to_string(v.size()) + " columns, expected t, x, y and optionally z");
    for (const double x : v)
      if (!std::isfinite(x)) throw std::runtime_error(where() + ": a value is not finite");
    TrackRow r{v[0], Vec3(v[1], v[2], v.size() == 4 ? v[3] : default_z)};
    if (!rows.empty() && !(r.t > rows.back().t))
      throw std::runtime_error(where() + fmt::format(": t = {} s does not follow {} s", r.t, rows.back().t));
    rows.push_back(r);
  }
  if (rows.size() < 3) throw std::runtime_error(path + ": " + std::to_string(rows.size()) + " samples, need at least 3");
  return rows;
}

/// The recorded position at time t, linear between samples; nullopt outside the record.
std::optional<Vec2> recordedAt(const std::vector<TrackRow>& rows, double t) {
  if (t < rows.front().t || t > rows.back().t) return std::nullopt;
  const auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const TrackRow& r, double x) { return r.t < x; });
  if (it == rows.begin()) return rows.front().p.head<2>();
  const TrackRow& b = *it;
  const TrackRow& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  return Vec2(a.p.head<2>() + f * (b.p.head<2>() - a.p.head<2>()));
}

/// The report's prediction: along its least-squares line at its mean speed.
std::optional<Vec2> seedPredict(const Tracker& tracker, double t) {
  const TrackedBall* best = nullptr;
  for (const TrackedBall& b : tracker.balls())
    if (tracker.confirmed(b) && b.best_fit_line && (!best || b.hits > best->hits)) best = &b;
  if (!best) return std::nullopt;
  Line2 line = *best->best_fit_line;
  double speed = best->velocity.dot(line.direction);
  if (speed < 0.0) {
    line.direction = -line.direction;
    speed = -speed;
  }
  return Vec2(line.project(best->coordinate) + line.direction * speed * (t - best->t_coordinate));
}

std::optional<Vec2> kalmanPredict(const KalmanTracker& tracker, double t) {
  const FilteredBall* best = tracker.mostEvident();
  if (!best) return std::nullopt;
  return best->filter->ball().position(t);
}

double rms(const std::vector<double>& e) {
  if (e.empty()) return 0.0;
  double s = 0.0;
  for (const double x : e) s += x * x;
  return std::sqrt(s / static_cast<double>(e.size()));
}

} // namespace

int runEvalPrediction(const EvalPredictionOptions& options) {
  const std::optional<Config> loaded = loadCommandConfig(options.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  for (const double h : options.horizons) {
    if (!(h > 0.0) || !std::isfinite(h)) {
      spdlog::error("--horizons: {} s is not a positive horizon", h);
      return kExitUsage;
    }
  }
  Tracker seed(config.planner.tracker);
  KalmanTracker kalman(config.planner.tracker, config.planner.filter);
  const std::size_t nh = options.horizons.size();
  std::vector<std::vector<double>> err_seed(nh);
  std::vector<std::vector<double>> err_kalman(nh);
  std::size_t samples = 0;
  double seconds = 0.0;
  for (const std::string& path : options.track_paths) {
    std::vector<TrackRow> rows;
    try {
      rows = readTrack(path, config.planner.intercept.ball_radius);
    } catch (const std::exception& e) {
      spdlog::error("--track {}", e.what());
      return kExitUsage;
    }
    samples += rows.size();
    seconds += rows.back().t - rows.front().t;
    // Each track is its own clock: the balls are forgotten, the surface learnt is kept.
    seed.reset();
    kalman.reset();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      DetectionFrame frame;
      frame.camera = "track";
      frame.frame_number = static_cast<std::int64_t>(i);
      frame.t_exposure = rows[i].t;
      Detection d;
      d.p_W = rows[i].p;
      frame.balls.push_back(d);
      seed.update(frame);
      // The frame "arrives" its latency after exposure, so arrival timestamps see it as hardware would.
      kalman.update(frame, rows[i].t + (config.planner.filter.timestamps == TimestampSource::Arrival
                                            ? config.planner.filter.camera_latency
                                            : 0.0));
      for (std::size_t h = 0; h < nh; ++h) {
        const double t = rows[i].t + options.horizons[h];
        const std::optional<Vec2> truth = recordedAt(rows, t);
        const std::optional<Vec2> ps = seedPredict(seed, t);
        const std::optional<Vec2> pk = kalmanPredict(kalman, t);
        // Scored only where both predict, so they are compared on the same moments.
        if (!truth || !ps || !pk) continue;
        err_seed[h].push_back((*ps - *truth).norm());
        err_kalman[h].push_back((*pk - *truth).norm());
      }
    }
  }
  const std::string name = options.track_paths.size() == 1 ? options.track_paths.front()
                                                            : fmt::format("{} tracks", options.track_paths.size());
  std::string out = fmt::format("{}: {} samples over {:.2f} s\n", name, samples, seconds);
  out += "horizon   scored   seed rms, mm   kalman rms, mm   kalman/seed\n";
  for (std::size_t h = 0; h < nh; ++h) {
    const double s = 1000.0 * rms(err_seed[h]);
    const double k = 1000.0 * rms(err_kalman[h]);
    out += fmt::format("{:>5.0f} ms  {:>7}   {:>12.1f}   {:>14.1f}   {:>11}\n", 1000.0 * options.horizons[h],
                       err_seed[h].size(), s, k, s > 0.0 ? fmt::format("{:.2f}", k / s) : "-");
  }
  out += fmt::format("kalman: surface deceleration {:.3f} m/s^2, learnt from {} balls (prior {:.3f})\n",
                     kalman.surfaceDecel(), kalman.surfaceSamples(), config.planner.filter.decel_prior);
  std::fputs(out.c_str(), stdout);
  const bool scored = std::any_of(err_seed.begin(), err_seed.end(), [](const auto& e) { return !e.empty(); });
  if (!scored) {
    spdlog::error("{}: no moment where both predictors had a prediction and the track went on for the horizon "
                  "(a ball at rest gives the report's line nothing to fit; a track shorter than the horizons "
                  "leaves nothing to compare)",
                  name);
    return kExitFailure;
  }
  if (!options.json_path.empty()) {
    std::string tracks;
    for (const std::string& path : options.track_paths) tracks += (tracks.empty() ? "" : ", ") + jsonString(path);
    std::string j = fmt::format("{{\n  \"track\": {},\n  \"tracks\": [{}],\n  \"samples\": {},\n  "
                                "\"surface_decel\": {},\n  \"horizons\": [",
                                jsonString(name), tracks, samples, jsonNumber(kalman.surfaceDecel(), 4));
    // A track's values of 1.7e308 give errors of inf: null in the JSON, not "inf".
    for (std::size_t h = 0; h < nh; ++h) {
      j += fmt::format(R"({}{{"horizon_s": {}, "scored": {}, "seed_rms_mm": {}, "kalman_rms_mm": {}}})", h ? ", " : "",
                       jsonNumber(options.horizons[h], 4), err_seed[h].size(), jsonNumber(1000.0 * rms(err_seed[h]), 3),
                       jsonNumber(1000.0 * rms(err_kalman[h]), 3));
    }
    j += "]\n}\n";
    return writeJsonFile(options.json_path, j);
  }
  return kExitOk;
}

} // namespace gk::app
