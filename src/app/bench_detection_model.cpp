// goalkeeper bench detection-model: the detection-level camera (DetectionCamera,
// sim.camera_model) against the rendered D435 run through the real detector (RgbdCamera), on
// the same scenes and the same statistics (gk/sim/detection_stats.hpp): per range and speed
// bin, recall, centre error along the line of sight and across it, NIS of the reported
// covariance and the lag-1 correlation of misses; then the model's figures against the
// rendered camera's.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_io.hpp"
#include "commands.hpp"
#include "gk/config/config.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/detection_stats.hpp"
#include "gk/sim/rgbd_camera.hpp"

namespace gk::app {
namespace {

std::string speedLabel(const DetectionBin& b) {
  return b.speed_max <= 0.0 ? std::string("0") : fmt::format("{:.0f}-{:.0f}", b.speed_min, b.speed_max);
}

std::string table(const DetectionStats& s) {
  std::string out = fmt::format("{:<11}{:>7}{:>6}{:>8}{:>9}{:>8}{:>8}{:>8}{:>8}{:>8}{:>7}{:>7}\n", "range m", "m/s", "n",
                                "recall", "rng bias", "rng rms", "alg bias", "alg rms", "acr rms", "NIS/3", "lag1",
                                "pairs");
  for (const DetectionBin& b : s.bins) {
    out += fmt::format("{:<11}{:>7}{:>6}{:>7.1f}%{:>9.1f}{:>8.1f}{:>8.1f}{:>8.1f}{:>8.1f}{:>8.2f}{:>7.2f}{:>7}\n",
                       fmt::format("{:.2f}-{:.2f}", b.range_min, b.range_max), speedLabel(b), b.counted,
                       100.0 * b.recall(), 1e3 * b.biasRange(), 1e3 * b.rmsRange(), 1e3 * b.biasAlong(),
                       1e3 * b.rmsAlong(), 1e3 * b.rmsAcross(), b.nisRatio(), b.missLag1(), b.pairs);
  }
  return out;
}

std::string ratio(double model, double rendered) {
  return rendered > 0.0 ? fmt::format("{:.2f}", model / rendered) : std::string("-");
}

std::string binJson(const DetectionBin& b) {
  return fmt::format(
      "{{\"range_min_m\": {:.2f}, \"range_max_m\": {:.2f}, \"speed_min\": {:.2f}, \"speed_max\": {:.2f}, "
      "\"counted\": {}, \"found\": {}, \"recall\": {:.4f}, \"range_bias_mm\": {:.3f}, \"range_rms_mm\": {:.3f}, "
      "\"along_bias_mm\": {:.3f}, \"along_rms_mm\": {:.3f}, \"across_bias_mm\": {:.3f}, \"across_rms_mm\": {:.3f}, "
      "\"nis_ratio\": {:.4f}, \"miss_lag1\": {:.4f}, \"pairs\": {}}}",
      b.range_min, b.range_max, b.speed_min, b.speed_max, b.counted, b.found, b.recall(), 1e3 * b.biasRange(),
      1e3 * b.rmsRange(), 1e3 * b.biasAlong(), 1e3 * b.rmsAlong(), 1e3 * b.biasAcross(), 1e3 * b.rmsAcross(),
      b.nisRatio(), b.missLag1(), b.pairs);
}

std::string statsJson(const DetectionStats& s) {
  std::string j = fmt::format("{{\"frames\": {}, \"false_positives\": {}, \"bins\": [", s.frames, s.false_positives);
  for (std::size_t i = 0; i < s.bins.size(); ++i) j += (i ? ",\n      " : "\n      ") + binJson(s.bins[i]);
  return j + "]}";
}

} // namespace

int runBenchDetectionModel(const BenchDetectionModelOptions& options) {
  std::vector<std::string> overrides = seedOverride(options.seed);
  if (!options.preset.empty()) overrides.push_back("sim.preset=" + options.preset);
  const std::optional<Config> loaded = loadCommandConfig(options.config, overrides, kSimCommandDefaults);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (options.sequences < 1) {
    spdlog::error("--sequences: {} is not a positive number of sequences", options.sequences);
    return kExitUsage;
  }
  if (options.frames < 2) {
    spdlog::error("--frames: {} frames per sequence give no consecutive pair (at least 2)", options.frames);
    return kExitUsage;
  }
  DetectionStatsOptions o;
  if (!options.range_edges.empty()) o.range_edges = options.range_edges;
  if (!options.speed_edges.empty()) o.speed_edges = options.speed_edges;
  const auto ascending = [](const std::vector<double>& e, bool ties) {
    if (e.size() < 2) return false;
    for (const double x : e)
      if (!std::isfinite(x)) return false;
    for (std::size_t i = 0; i + 1 < e.size(); ++i)
      if (e[i + 1] < e[i] || (!ties && e[i + 1] == e[i])) return false;
    return e.front() >= 0.0;
  };
  if (!ascending(o.range_edges, false)) {
    spdlog::error("--range-edges: need at least two finite, ascending, non-negative edges (metres)");
    return kExitUsage;
  }
  if (!ascending(o.speed_edges, true)) {
    spdlog::error("--speed-edges: need at least two finite, non-decreasing, non-negative edges (m/s)");
    return kExitUsage;
  }
  o.sequences_per_cell = options.sequences;
  o.frames_per_sequence = options.frames;
  o.seed = static_cast<std::uint64_t>(config.sim.seed);

  std::optional<DetectionStats> rendered;
  DetectionStats model;
  try {
    if (!options.model_only) {
      RgbdCamera rgbd(config.camera, config.vision, config.sim, Rng::stream(o.seed, 1));
      rendered = measureDetections(config, rgbd, o);
    }
    DetectionCamera detections(config.camera, config.vision, config.sim, Rng::stream(o.seed, 2));
    model = measureDetections(config, detections, o);
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("bench detection-model: {}", e.what());
    return kExitFailure;
  }

  std::string out = fmt::format(
      "bench detection-model: preset {}, seed {}, {} sequences of {} frames per (range, speed) cell, 3 balls a "
      "frame\n",
      choiceName(kSimPresetChoices, config.sim.preset), o.seed, o.sequences_per_cell, o.frames_per_sequence);
  out += fmt::format("colour exposed {:+.2f} ms after depth this run (both sensors; the model blurs over {:.2f} ms at the middle row)\n",
                     1e3 * colourTimeOffset(config.sim),
                     config.sim.camera_model.blur_exposure > 0.0
                         ? 1e3 * (config.sim.camera_model.blur_exposure + std::abs(colourTimeOffset(config.sim)))
                         : 0.0);
  out += "centre errors in mm, camera frame: rng along the line of sight (+ farther), alg along the ball's image\n"
         "motion (+ ahead), acr across both; NIS/3 = mean e' C^-1 e / 3 of the reported covariance C (1 = honest);\n"
         "lag1 = correlation of a ball's misses in consecutive frames\n\n";
  if (rendered) {
    out += fmt::format("rendered D435 + detector (sensor rgbd): {} frames, {} false positives\n", rendered->frames,
                       rendered->false_positives);
    out += table(*rendered) + "\n";
  }
  out += fmt::format("detection-level model (sensor detections): {} frames, {} false positives\n", model.frames,
                     model.false_positives);
  out += table(model);
  if (rendered) {
    out += "\nmodel against rendered: recall difference in points, RMS ratios model / rendered\n";
    out += fmt::format("{:<11}{:>7}{:>9}{:>9}{:>9}{:>9}{:>9}{:>9}\n", "range m", "m/s", "recall", "rng rms", "alg rms",
                       "acr rms", "NIS", "lag1 d");
    for (std::size_t i = 0; i < model.bins.size(); ++i) {
      const DetectionBin& m = model.bins[i];
      const DetectionBin& r = rendered->bins[i];
      out += fmt::format("{:<11}{:>7}{:>+9.1f}{:>9}{:>9}{:>9}{:>9}{:>+9.2f}\n",
                         fmt::format("{:.2f}-{:.2f}", m.range_min, m.range_max), speedLabel(m),
                         100.0 * (m.recall() - r.recall()), ratio(m.rmsRange(), r.rmsRange()),
                         ratio(m.rmsAlong(), r.rmsAlong()), ratio(m.rmsAcross(), r.rmsAcross()),
                         ratio(m.nisRatio(), r.nisRatio()), m.missLag1() - r.missLag1());
    }
  }
  std::fputs(out.c_str(), stdout);

  if (!options.json_path.empty()) {
    std::string j = "{\n";
    j += fmt::format("  \"preset\": \"{}\",\n  \"seed\": {},\n  \"sequences_per_cell\": {},\n"
                     "  \"frames_per_sequence\": {},\n",
                     choiceName(kSimPresetChoices, config.sim.preset), o.seed, o.sequences_per_cell,
                     o.frames_per_sequence);
    if (rendered) j += "  \"rendered\": " + statsJson(*rendered) + ",\n";
    j += "  \"model\": " + statsJson(model) + "\n}\n";
    return writeJsonFile(options.json_path, j);
  }
  return kExitOk;
}

} // namespace gk::app
