// `goalkeeper eval-prediction --track FILE.csv`: a recorded ball track through the seed's
// least-squares line and through the Kalman filter, scored at several horizons.
#include <algorithm>
#include <array>
#include <cctype>
#include <iterator>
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
  double t = 0.0;              ///< Seconds.
  std::optional<Vec3> p;       ///< Metres, frame W; unset: a frame with no ball in it.
  std::optional<Mat3> cov;     ///< m^2, the detection's covariance when the row carries one.
};

/// The columns a header may name (lower case): time, position, and a covariance as one
/// standard deviation (sigma, m) or the ground-plane covariance (cov_xx, cov_xy, cov_yy, m^2).
constexpr const char* kColumnNames = "t (or time, timestamp), x, y, z, sigma, cov_xx, cov_xy, cov_yy";

enum Column { kT, kX, kY, kZ, kSigma, kCovXX, kCovXY, kCovYY, kColumns };

std::optional<Column> columnNamed(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto trim = [](std::string& x) {
    x.erase(0, x.find_first_not_of(" \t\""));
    x.erase(x.find_last_not_of(" \t\"") + 1);
  };
  trim(name);
  if (name == "t" || name == "time" || name == "timestamp") return kT;
  if (name == "x") return kX;
  if (name == "y") return kY;
  if (name == "z") return kZ;
  if (name == "sigma") return kSigma;
  if (name == "cov_xx") return kCovXX;
  if (name == "cov_xy") return kCovXY;
  if (name == "cov_yy") return kCovYY;
  return std::nullopt;
}

std::string trimmed(const std::string& c) {
  const auto a = c.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return c.substr(a, c.find_last_not_of(" \t") - a + 1);
}

/// Parses a track: rows "t,x,y[,z]", or the columns its header names (kColumnNames, any
/// order; an unnamed first column, a pandas index, is skipped). A row whose position cells
/// are empty is a frame with no ball. Blank lines and lines starting with # are skipped.
/// Times are scaled by time_scale to seconds and lengths by length_scale to metres; a
/// track whose rate or speed says otherwise is refused, as is a first column counting
/// rows. Throws std::runtime_error naming file:line.
std::vector<TrackRow> readTrack(const std::string& path, double default_z, double time_scale, double length_scale) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a CSV file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::vector<TrackRow> rows;
  std::string line;
  int number = 0;
  bool header_allowed = true;
  // Cell index of each column; -1: absent. Without a header: t, x, y[, z] in that order.
  std::array<int, kColumns> at{};
  at.fill(-1);
  bool named = false;
  int width = 0;  // cells a row must have once known
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(trimmed(cell));
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // a trailing empty cell
    const auto where = [&] { return fmt::format("{}:{}", path, number); };
    // Each cell: a number, empty, or text.
    std::vector<std::optional<double>> v(cells.size());
    int numeric = 0;
    int empty = 0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::string& c = cells[k];
      if (c.empty()) {
        ++empty;
        continue;
      }
      try {
        std::size_t used = 0;
        const double x = std::stod(c, &used);
        if (used == c.size()) {
          v[k] = x;
          ++numeric;
        }
      } catch (const std::exception&) {
      }
    }
    // The first line that is not a comment may be a header: names only, no number.
    const bool is_header = header_allowed && numeric == 0;
    header_allowed = false;
    if (is_header) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::optional<Column> c = columnNamed(cells[k]);
        if (!c) {
          const std::string lower = [&] {
            std::string x = cells[k];
            std::transform(x.begin(), x.end(), x.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
            return x;
          }();
          // pandas writes its index as an unnamed (or "Unnamed: 0", "index") first column.
          if (k == 0 && (lower.empty() || lower.rfind("unnamed", 0) == 0 || lower == "index" || lower == "frame")) continue;
          throw std::runtime_error(where() + ": column '" + cells[k] + "' is not one of " + kColumnNames +
                                   " (an unnamed first column is taken for a row index and skipped)");
        }
        if (at[*c] >= 0) throw std::runtime_error(where() + ": column '" + cells[k] + "' is named twice");
        at[*c] = static_cast<int>(k);
      }
      if (at[kT] < 0 || at[kX] < 0 || at[kY] < 0)
        throw std::runtime_error(where() + ": the header names no t, x and y columns (names: " + kColumnNames + ")");
      const bool any_cov = at[kCovXX] >= 0 || at[kCovXY] >= 0 || at[kCovYY] >= 0;
      if (any_cov && (at[kCovXX] < 0 || at[kCovXY] < 0 || at[kCovYY] < 0))
        throw std::runtime_error(where() + ": a covariance needs all of cov_xx, cov_xy and cov_yy");
      if (any_cov && at[kSigma] >= 0) throw std::runtime_error(where() + ": give sigma or cov_xx, cov_xy, cov_yy, not both");
      named = true;
      width = static_cast<int>(cells.size());
      continue;
    }
    if (!named) {
      if (numeric + empty != static_cast<int>(cells.size()))
        throw std::runtime_error(where() + ": '" + line + "' is not numbers t, x, y[, z]");
      if (cells.size() < 3 || cells.size() > 4)
        throw std::runtime_error(where() + ": " + std::to_string(cells.size()) +
                                 " columns, expected t, x, y and optionally z (or name them in a header: " +
                                 kColumnNames + ")");
      if (width == 0) {
        width = static_cast<int>(cells.size());
        at[kT] = 0;
        at[kX] = 1;
        at[kY] = 2;
        if (width == 4) at[kZ] = 3;
      }
    }
    if (static_cast<int>(cells.size()) != width)
      throw std::runtime_error(where() + ": " + std::to_string(cells.size()) + " cells, the rows before have " +
                               std::to_string(width));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!cells[k].empty() && !v[k])
        throw std::runtime_error(where() + ": '" + cells[k] + "' is not a number");
      if (v[k] && !std::isfinite(*v[k])) throw std::runtime_error(where() + ": a value is not finite");
    }
    const auto cellOf = [&](Column c) -> std::optional<double> { return at[c] < 0 ? std::nullopt : v[static_cast<std::size_t>(at[c])]; };
    if (!cellOf(kT)) throw std::runtime_error(where() + ": no time");
    TrackRow r;
    r.t = *cellOf(kT) * time_scale;
    const std::optional<double> x = cellOf(kX);
    const std::optional<double> y = cellOf(kY);
    if (x.has_value() != y.has_value())
      throw std::runtime_error(where() + ": x and y must both be given, or both be empty for a frame with no ball");
    if (x) {
      const double z = cellOf(kZ).value_or(default_z / length_scale);
      r.p = Vec3(*x, *y, z) * length_scale;
      if (const std::optional<double> sigma = cellOf(kSigma)) {
        if (!(*sigma > 0.0)) throw std::runtime_error(where() + ": sigma " + cells[static_cast<std::size_t>(at[kSigma])] + " is not positive");
        r.cov = Mat3::Identity() * (*sigma * length_scale) * (*sigma * length_scale);
      } else if (at[kCovXX] >= 0) {
        const std::optional<double> xx = cellOf(kCovXX), xy = cellOf(kCovXY), yy = cellOf(kCovYY);
        if (!xx || !xy || !yy) throw std::runtime_error(where() + ": a ball row needs cov_xx, cov_xy and cov_yy");
        const double l2 = length_scale * length_scale;
        if (!(*xx > 0.0) || !(*yy > 0.0) || !(*xx * *yy - *xy * *xy > 0.0))
          throw std::runtime_error(where() + ": the covariance is not positive definite");
        Mat3 c = Mat3::Zero();
        c(0, 0) = *xx * l2;
        c(0, 1) = c(1, 0) = *xy * l2;
        c(1, 1) = *yy * l2;
        c(2, 2) = std::max(c(0, 0), c(1, 1));
        r.cov = c;
      }
    }
    if (!rows.empty() && !(r.t > rows.back().t))
      throw std::runtime_error(where() + fmt::format(": t = {} s does not follow {} s", r.t, rows.back().t));
    rows.push_back(r);
  }
  const auto balls = std::count_if(rows.begin(), rows.end(), [](const TrackRow& r) { return r.p.has_value(); });
  if (balls < 3) throw std::runtime_error(path + ": " + std::to_string(balls) + " samples with a ball, need at least 3");
  // The units, by what they imply. Rows 0, 1, 2, ... apart by one: a row index read as time.
  if (!named && rows.size() >= 3 && width == 4 && time_scale == 1.0) {
    bool counts = true;
    for (std::size_t i = 0; i < rows.size() && counts; ++i)
      counts = rows[i].t / time_scale == std::round(rows[i].t / time_scale) &&
               (i == 0 || rows[i].t / time_scale - rows[i - 1].t / time_scale == 1.0);
    if (counts)
      throw std::runtime_error(path + ": the first column counts the rows (" + fmt::format("{}", rows[0].t / time_scale) +
                               ", " + fmt::format("{}", rows[1].t / time_scale) +
                               ", ...): a row index, not time? Name the columns in a header line (" + kColumnNames +
                               "; an unnamed first column is skipped)");
  }
  std::vector<double> dt;
  std::vector<double> speed;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    dt.push_back(rows[i].t - rows[i - 1].t);
    if (rows[i].p && rows[i - 1].p) speed.push_back((*rows[i].p - *rows[i - 1].p).head<2>().norm() / dt.back());
  }
  const auto median = [](std::vector<double> x) {
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  // Cameras and trackers give 10-1000 frames a second; balls roll at most tens of m/s.
  const double frame = median(dt);
  if (frame > 0.5)
    throw std::runtime_error(path + fmt::format(": rows {} s apart (median), fewer than 2 a second: is t in {}? "
                                                "Say so with --time-unit {}",
                                                fmt::format("{}", frame), frame > 500.0 ? "microseconds" : "milliseconds",
                                                frame > 500.0 ? "us" : "ms"));
  if (frame < 1e-4)
    throw std::runtime_error(path + fmt::format(": rows {} s apart (median), over 10 000 a second: is t in microseconds "
                                                "or milliseconds? Say so with --time-unit", fmt::format("{}", frame)));
  if (!speed.empty() && median(speed) > 50.0)
    throw std::runtime_error(path + fmt::format(": the ball moves {} m/s (median): are x and y in millimetres or "
                                                "centimetres? Say so with --length-unit", fmt::format("{}", median(speed))));
  return rows;
}

/// The rows split at gaps longer than max_gap seconds (rows with or without a ball), each
/// part a track of its own: a straight line across a gap is no recording.
std::vector<std::vector<TrackRow>> splitAtGaps(const std::vector<TrackRow>& rows, double max_gap) {
  std::vector<std::vector<TrackRow>> parts(1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i].t - rows[i - 1].t > max_gap) parts.emplace_back();
    parts.back().push_back(rows[i]);
  }
  return parts;
}

/// The recorded position at time t, linear between the rows with a ball; nullopt outside
/// them, and between two of them more than max_gap apart (frames with no ball in between:
/// where the ball went then is not recorded).
std::optional<Vec2> recordedAt(const std::vector<TrackRow>& balls, double t, double max_gap) {
  if (balls.empty() || t < balls.front().t || t > balls.back().t) return std::nullopt;
  const auto it = std::lower_bound(balls.begin(), balls.end(), t, [](const TrackRow& r, double x) { return r.t < x; });
  if (it == balls.begin()) return balls.front().p->head<2>();
  const TrackRow& b = *it;
  const TrackRow& a = *(it - 1);
  if (b.t - a.t > max_gap) return std::nullopt;
  const double f = (t - a.t) / (b.t - a.t);
  return Vec2(a.p->head<2>() + f * (b.p->head<2>() - a.p->head<2>()));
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
  if (!(options.max_gap > 0.0) || !std::isfinite(options.max_gap)) {
    spdlog::error("--max-gap: {} s is not a positive time", options.max_gap);
    return kExitUsage;
  }
  const double time_scale = options.time_unit == "ms" ? 1e-3 : options.time_unit == "us" ? 1e-6 : 1.0;
  const double length_scale = options.length_unit == "mm" ? 1e-3 : options.length_unit == "cm" ? 1e-2 : 1.0;
  Tracker seed(config.planner.tracker);
  KalmanTracker kalman(config.planner.tracker, config.planner.filter);
  const std::size_t nh = options.horizons.size();
  // Paired: the moments both predict, so the two are compared on the same moments. Own:
  // every moment each one predicts, so neither is judged by when the other has nothing.
  std::vector<std::vector<double>> err_seed(nh);
  std::vector<std::vector<double>> err_kalman(nh);
  std::vector<std::vector<double>> own_seed(nh);
  std::vector<std::vector<double>> own_kalman(nh);
  std::size_t samples = 0;
  std::size_t no_ball = 0;
  std::size_t parts = 0;
  double seconds = 0.0;
  for (const std::string& path : options.track_paths) {
    std::vector<TrackRow> rows;
    try {
      rows = readTrack(path, config.planner.intercept.ball_radius, time_scale, length_scale);
    } catch (const std::exception& e) {
      spdlog::error("--track {}", e.what());
      return kExitUsage;
    }
    for (const std::vector<TrackRow>& part : splitAtGaps(rows, options.max_gap)) {
      ++parts;
      samples += part.size();
      seconds += part.back().t - part.front().t;
      std::vector<TrackRow> balls;
      std::copy_if(part.begin(), part.end(), std::back_inserter(balls), [](const TrackRow& r) { return r.p.has_value(); });
      // Each track (and each part of one split at a gap) is its own clock: the balls are
      // forgotten, the surface learnt is kept.
      seed.reset();
      kalman.reset();
      for (std::size_t i = 0; i < part.size(); ++i) {
        DetectionFrame frame;
        frame.camera = "track";
        frame.frame_number = static_cast<std::int64_t>(i);
        frame.t_exposure = part[i].t;
        if (part[i].p) {
          Detection d;
          d.p_W = *part[i].p;
          if (part[i].cov) d.cov_W = *part[i].cov;
          frame.balls.push_back(d);
        } else {
          ++no_ball;
        }
        seed.update(frame);
        // The frame "arrives" its latency after exposure, so arrival timestamps see it as hardware would.
        kalman.update(frame, part[i].t + (config.planner.filter.timestamps == TimestampSource::Arrival
                                              ? config.planner.filter.camera_latency
                                              : 0.0));
        for (std::size_t h = 0; h < nh; ++h) {
          const double t = part[i].t + options.horizons[h];
          const std::optional<Vec2> truth = recordedAt(balls, t, options.max_gap);
          if (!truth) continue;
          const std::optional<Vec2> ps = seedPredict(seed, t);
          const std::optional<Vec2> pk = kalmanPredict(kalman, t);
          if (ps) own_seed[h].push_back((*ps - *truth).norm());
          if (pk) own_kalman[h].push_back((*pk - *truth).norm());
          if (!ps || !pk) continue;
          err_seed[h].push_back((*ps - *truth).norm());
          err_kalman[h].push_back((*pk - *truth).norm());
        }
      }
    }
  }
  const std::string name = options.track_paths.size() == 1 ? options.track_paths.front()
                                                            : fmt::format("{} tracks", options.track_paths.size());
  std::string out = fmt::format("{}: {} samples over {:.2f} s", name, samples, seconds);
  if (no_ball > 0) out += fmt::format(", {} of them frames with no ball", no_ball);
  if (parts > options.track_paths.size())
    out += fmt::format(", split into {} parts at gaps over {} s", parts, options.max_gap);
  out += "\n";
  out += "horizon   own: seed n  rms, mm   kalman n  rms, mm   both: n   seed rms, mm   kalman rms, mm   kalman/seed\n";
  for (std::size_t h = 0; h < nh; ++h) {
    const double s = 1000.0 * rms(err_seed[h]);
    const double k = 1000.0 * rms(err_kalman[h]);
    out += fmt::format("{:>5.0f} ms  {:>11} {:>8.1f}   {:>8} {:>8.1f}   {:>7}   {:>12.1f}   {:>14.1f}   {:>11}\n",
                       1000.0 * options.horizons[h], own_seed[h].size(), 1000.0 * rms(own_seed[h]),
                       own_kalman[h].size(), 1000.0 * rms(own_kalman[h]), err_seed[h].size(), s, k,
                       s > 0.0 ? fmt::format("{:.2f}", k / s) : "-");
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
                                "\"no_ball_frames\": {},\n  \"parts\": {},\n  \"surface_decel\": {},\n  \"horizons\": [",
                                jsonString(name), tracks, samples, no_ball, parts, jsonNumber(kalman.surfaceDecel(), 4));
    // A track's values of 1.7e308 give errors of inf: null in the JSON, not "inf".
    for (std::size_t h = 0; h < nh; ++h) {
      j += fmt::format(R"({}{{"horizon_s": {}, "scored": {}, "seed_rms_mm": {}, "kalman_rms_mm": {}, )"
                       R"("seed_own_scored": {}, "seed_own_rms_mm": {}, "kalman_own_scored": {}, "kalman_own_rms_mm": {}}})",
                       h ? ", " : "", jsonNumber(options.horizons[h], 4), err_seed[h].size(),
                       jsonNumber(1000.0 * rms(err_seed[h]), 3), jsonNumber(1000.0 * rms(err_kalman[h]), 3),
                       own_seed[h].size(), jsonNumber(1000.0 * rms(own_seed[h]), 3), own_kalman[h].size(),
                       jsonNumber(1000.0 * rms(own_kalman[h]), 3));
    }
    j += "]\n}\n";
    return writeJsonFile(options.json_path, j);
  }
  return kExitOk;
}

} // namespace gk::app
