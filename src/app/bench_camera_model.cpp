// goalkeeper bench camera-model: the rendered D435's depth against a real recording's,
// statistic by statistic and range by range (gk/sim/depth_stats.hpp): the recording's
// figures, the renderer's on flat walls at the same ranges and incidence, their ratio and
// the tolerance.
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
#include "gk/sim/depth_stats.hpp"
#include "gk/vision/rosbag_source.hpp"

namespace gk::app {
namespace {

std::string num(double x) {
  if (std::isnan(x)) return "null";
  return fmt::format("{:.6g}", x);
}

std::string binsJson(const DepthStats& s) {
  std::string j = "[";
  for (std::size_t b = 0; b < s.bins.size(); ++b) {
    const DepthBinStats& x = s.bins[b];
    j += fmt::format(
        "{}{{\"z_lo_m\": {}, \"z_hi_m\": {}, \"z_median_m\": {}, \"incidence_deg\": {}, \"blocks\": {}, "
        "\"sigma_plane_mm\": {}, \"sigma_temporal_mm\": {}, \"lag1\": {}, \"lag1_temporal\": {}, \"lag8_temporal\": {}, "
        "\"static_fraction\": {}, "
        "\"patch_pixels\": {}, \"patches\": {}, \"sigma_patch_mm\": {}, \"sigma_formula_mm\": {}, "
        "\"subpixel_effective_px\": {}}}",
        b ? ", " : "", num(x.z_lo), num(x.z_hi), num(x.z_median), num(x.incidence_deg), x.blocks,
        num(1e3 * x.sigma_plane), num(1e3 * x.sigma_temporal), num(x.lag1), num(x.lag1_temporal), num(x.lag8_temporal),
        num(x.static_fraction),
        x.patch_pixels, x.patches, num(1e3 * x.sigma_patch), num(1e3 * x.sigma_formula), num(x.subpixel_effective));
  }
  return j + "]";
}

std::string statsJson(const DepthStats& s) {
  return fmt::format(
      "{{\"frames\": {}, \"bins\": {}, \"smooth_pixels\": {}, \"hole_fraction\": {}, \"hole_cluster_fraction\": {}, "
      "\"hole_cluster_mean_pixels\": {}, \"edges\": {{\"steps\": {}, \"pixels\": {}, \"invalid\": {}, "
      "\"foreground\": {}, \"background\": {}, \"intermediate\": {}, \"near_median_m\": {}, \"far_median_m\": {}}}}}",
      s.frames, binsJson(s), s.smooth_pixels, num(s.hole_fraction), num(s.hole_cluster_fraction),
      num(s.hole_cluster_mean_pixels), s.edges.steps, s.edges.pixels, num(s.edges.invalid), num(s.edges.foreground),
      num(s.edges.background), num(s.edges.intermediate), num(s.edges.near_median), num(s.edges.far_median));
}

} // namespace

int runBenchCameraModel(const BenchCameraModelOptions& options) {
  // The realistic preset is the renderer fitted to the recording; --set sim.preset=ideal compares the ideal one.
  const std::optional<Config> loaded = loadCommandConfig(options.config, {}, kSimCommandDefaults);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  const std::uint64_t seed = static_cast<std::uint64_t>(options.seed >= 0 ? options.seed : config.sim.seed);

  RosbagSource bag(options.bag, config.camera);
  std::vector<RgbdFrame> frames;
  std::string message;
  while (frames.size() < 2) {
    RgbdFrame f;
    const FrameStatus st = bag.next(f, message);
    if (st == FrameStatus::EndOfStream) break;
    if (st != FrameStatus::Ok) {
      spdlog::error("{}", message);
      return kExitFailure;
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty()) {
    spdlog::error("{}: no depth frames", options.bag);
    return kExitFailure;
  }
  std::vector<const DepthImage*> depth;
  for (const RgbdFrame& f : frames) depth.push_back(&f.depth);
  DepthStatsOptions so;
  so.fx = frames[0].depth_intrinsics.fx;
  if (bag.info().baseline > 0.0) so.baseline = bag.info().baseline;
  DepthStats real, rendered;
  try {
    real = computeDepthStats(depth, frames[0].depth_intrinsics, frames[0].depth_scale, so);
    rendered = renderedDepthStats(real, config.camera, config.sim, seed, so);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  const std::vector<DepthStatCheck> checks = compareDepthStats(real, rendered);

  std::printf("camera model: %s (%d depth frames) against the rendered D435 (seed %llu)\n", options.bag.c_str(),
              real.frames, static_cast<unsigned long long>(seed));
  std::printf("%-8s %7s %6s %9s %9s %9s %9s %7s %7s %7s %9s %7s %7s\n", "range_m", "inc_deg", "blocks", "sig_pl",
              "sig_t", "lag1", "lag1_t", "lag8_t", "static", "patch", "sig_pat", "formula", "subpx");
  for (const DepthBinStats& b : real.bins) {
    if (b.blocks == 0) continue;
    std::printf("%-8.2f %7.1f %6d %9.2f %9.2f %9.3f %9.3f %7.2f %7.2f %7d %9.2f %7.2f %7.3f\n", b.z_median,
                b.incidence_deg, b.blocks, 1e3 * b.sigma_plane, 1e3 * b.sigma_temporal, b.lag1, b.lag1_temporal,
                b.lag8_temporal, b.static_fraction,
                b.patch_pixels,
                1e3 * b.sigma_patch, 1e3 * b.sigma_formula, b.subpixel_effective);
  }
  std::printf("(real; lengths in mm; smooth %lld px, holes %.3f %%, %.0f %% in clusters >= 20 px of %.0f px mean; "
              "%lld steps %.2f -> %.2f m)\n\n",
              static_cast<long long>(real.smooth_pixels), 100.0 * real.hole_fraction,
              100.0 * real.hole_cluster_fraction, real.hole_cluster_mean_pixels,
              static_cast<long long>(real.edges.steps), real.edges.near_median, real.edges.far_median);
  std::printf("%-22s %7s %10s %10s %7s %9s %s\n", "statistic", "range_m", "real", "rendered", "ratio", "tolerance",
              "result");
  int failed = 0;
  for (const DepthStatCheck& c : checks) {
    const std::string range = std::isnan(c.range_m) ? "all" : fmt::format("{:.2f}", c.range_m);
    const std::string tol = c.factor ? fmt::format("x{:.2g}", c.tolerance) : fmt::format("{:.0f} %", 100.0 * c.tolerance);
    std::printf("%-22s %7s %10.4g %10.4g %7.2f %9s %s\n", c.statistic.c_str(), range.c_str(), c.real, c.rendered,
                c.ratio, tol.c_str(), c.pass ? "pass" : "FAIL");
    failed += c.pass ? 0 : 1;
  }
  std::printf("\n%zu checks, %d outside tolerance\n", checks.size(), failed);

  if (!options.json_path.empty()) {
    std::string j = fmt::format("{{\"bag\": \"{}\", \"seed\": {}, \"real\": {}, \"rendered\": {}, \"checks\": [",
                                options.bag, seed, statsJson(real), statsJson(rendered));
    for (std::size_t i = 0; i < checks.size(); ++i) {
      const DepthStatCheck& c = checks[i];
      j += fmt::format("{}{{\"statistic\": \"{}\", \"range_m\": {}, \"real\": {}, \"rendered\": {}, \"ratio\": {}, "
                       "\"tolerance\": {}, \"tolerance_is_factor\": {}, \"pass\": {}}}",
                       i ? ", " : "", c.statistic, num(c.range_m), num(c.real), num(c.rendered), num(c.ratio),
                       num(c.tolerance), c.factor, c.pass);
    }
    j += fmt::format("], \"failed\": {}}}\n", failed);
    if (const int rc = writeJsonFile(options.json_path, j); rc != kExitOk) return rc;
  }
  return kExitOk;
}

} // namespace gk::app
