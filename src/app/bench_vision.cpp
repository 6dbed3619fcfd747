// goalkeeper bench vision: BallDetector against the report's pipeline on PCL and OpenCV
// (src/vision/reference), on the same rendered D435 frames: time per frame on one thread
// and accuracy against the simulator's ground truth.
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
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
#include "gk/vision/detector.hpp"
#ifdef GK_HAVE_REFERENCE
#include "reference_detector.hpp"
#endif

namespace gk::app {
namespace {

constexpr int kFeltOnlyEvery = 5;        // Every fifth frame has no balls: false positives on bare felt.
constexpr double kMinRange = 0.5;        // Metres from the camera to a ball centre.
constexpr double kMaxRange = 2.5;
constexpr double kNearRange = 2.0;       // Metres: recall is also given within this range.
constexpr double kMatchRadii = 2.0;      // A detection within this many ball radii of a ball finds it.
constexpr int kUnoccludedTries = 50;     // Draws of a frame's three balls to see all of them whole.
constexpr std::array<double, 5> kBandEdges{0.5, 1.0, 1.5, 2.0, 2.5};  // Metres, centre-error bands.

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// Nearest-rank percentile, p in (0, 100].
double percentile(std::vector<double> x, double p) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(x.size())));
  return x[std::clamp<std::size_t>(rank, 1, x.size()) - 1];
}

// One ball of a frame as the simulator placed it.
struct Truth {
  BallColor color = BallColor::Green;
  Vec3 p_W{0.0, 0.0, 0.0};  // Centre, metres, frame W.
  double range = 0.0;       // Metres from the depth imager's optical centre.
  bool counted = false;     // In the volume and the colour image, wholly visible: recall counts it.
};

// Accuracy of one detector over all frames.
struct Score {
  int counted = 0;
  int found = 0;
  int counted_near = 0;
  int found_near = 0;
  int false_positives = 0;
  int false_positives_felt = 0;
  std::array<double, kBandEdges.size() - 1> sq_error{};  // Sum of squared centre errors, m^2.
  std::array<int, kBandEdges.size() - 1> matches{};

  void add(const std::vector<Truth>& truth, const std::vector<Detection>& found_balls, double R, bool felt_only) {
    const double radius = kMatchRadii * R;
    std::vector<bool> used(found_balls.size(), false);
    for (const Truth& t : truth) {
      if (!t.counted) continue;
      ++counted;
      if (t.range <= kNearRange) ++counted_near;
      std::optional<std::size_t> best;
      double best_d = radius;
      for (std::size_t k = 0; k < found_balls.size(); ++k) {
        if (used[k] || found_balls[k].color != t.color) continue;
        const double d = (found_balls[k].p_W - t.p_W).norm();
        if (d < best_d) {
          best = k;
          best_d = d;
        }
      }
      if (!best) continue;
      used[*best] = true;
      ++found;
      if (t.range <= kNearRange) ++found_near;
      for (std::size_t b = 0; b + 1 < kBandEdges.size(); ++b) {
        if (t.range >= kBandEdges[b] && (t.range < kBandEdges[b + 1] || b + 2 == kBandEdges.size())) {
          sq_error[b] += best_d * best_d;
          ++matches[b];
        }
      }
    }
    // Unmatched detections are false positives, unless they are of a ball recall does not
    // count (partly hidden or at the image edge): a second detection of a counted ball is one.
    for (std::size_t k = 0; k < found_balls.size(); ++k) {
      if (used[k]) continue;
      bool excused = false;
      for (const Truth& t : truth)
        excused =
            excused || (!t.counted && t.color == found_balls[k].color && (found_balls[k].p_W - t.p_W).norm() < radius);
      if (excused) continue;
      ++false_positives;
      if (felt_only) ++false_positives_felt;
    }
  }

  double recall() const { return counted ? static_cast<double>(found) / counted : 0.0; }
  double recallNear() const { return counted_near ? static_cast<double>(found_near) / counted_near : 0.0; }
  std::optional<double> rmsMm(std::size_t band) const {
    if (matches[band] == 0) return std::nullopt;
    return 1e3 * std::sqrt(sq_error[band] / matches[band]);
  }
};

struct Timing {
  std::vector<double> cpu_ms;   // Per frame: the median of its repeats, thread CPU time.
  std::vector<double> wall_ms;  // The same, wall clock.
};

// Runs `detect` `repeats` times on one frame and keeps the median times and the last result.
template <class F>
DetectionFrame timed(int repeats, Timing& timing, F&& detect) {
  std::vector<double> cpu, wall;
  DetectionFrame result;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = threadCpuMs();
    const auto w0 = std::chrono::steady_clock::now();
    result = detect();
    const auto w1 = std::chrono::steady_clock::now();
    cpu.push_back(threadCpuMs() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(w1 - w0).count());
  }
  timing.cpu_ms.push_back(median(cpu));
  timing.wall_ms.push_back(median(wall));
  return result;
}

// Places three balls (one of each colour) 0.5-2.5 m from the camera, inside the volume
// and the colour image with a ball's margin, redrawn until none hides another (if it can).
std::vector<BallState> placeBalls(const Config& config, const DetectionCamera& viewer, Rng& rng) {
  const double R = config.sim.ball.radius;
  const double height = config.camera.X_WC().translation().z() - R;  // Metres, the camera above a ball centre.
  const auto draw = [&](BallColor color) {
    BallState b;
    b.color = color;
    b.p = placeInColourView(config, rng, [height](Rng& r) {
      return r.uniform(std::max(kMinRange, std::abs(height) + 1e-3), kMaxRange);
    });
    return b;
  };
  std::vector<BallState> balls;
  for (int attempt = 0; attempt < kUnoccludedTries; ++attempt) {
    balls = {draw(BallColor::Green), draw(BallColor::Blue), draw(BallColor::Orange)};
    Scene scene;
    scene.balls = &balls;
    scene.ball_radius = R;
    bool whole = true;
    for (std::size_t i = 0; i < balls.size() && whole; ++i) whole = viewer.visibleFraction(scene, i) >= 1.0;
    if (whole) break;
  }
  return balls;
}

std::string jsonNumber(std::optional<double> x) { return x ? fmt::format("{:.4f}", *x) : "null"; }

} // namespace

int runBenchVision(const BenchVisionOptions& options) {
  const std::optional<Config> loaded = loadCommandConfig(options.config);
  if (!loaded) return kExitUsage;
  Config config = *loaded;
  if (options.frames < 1) {
    spdlog::error("--frames: {} is not a positive number of frames", options.frames);
    return kExitUsage;
  }
  if (options.repeats < 1) {
    spdlog::error("--repeats: {} is not a positive number of runs", options.repeats);
    return kExitUsage;
  }
  const std::uint64_t seed = static_cast<std::uint64_t>(options.seed >= 0 ? options.seed : config.sim.seed);
  VisionConfig centroid_vision = config.vision;
  config.vision.detector.center = CenterMethod::SphereFit;
  centroid_vision.detector.center = CenterMethod::Centroid;

  std::optional<D435Renderer> renderer;
  std::optional<BallDetector> detector, detector_centroid;
  try {
    renderer.emplace(config.camera, config.sim);
    detector.emplace(config.camera, config.vision);
    detector_centroid.emplace(config.camera, centroid_vision);
  } catch (const std::exception& e) {
    spdlog::error("configuration: {}", e.what());
    return kExitUsage;
  }
#ifdef GK_HAVE_REFERENCE
  ReferenceDetector::useOneThread();
  ReferenceDetector reference(config.camera, config.vision);
  ReferenceDetector reference_centroid(config.camera, centroid_vision);
#endif
  const DetectionCamera viewer(config.camera, config.vision, config.sim.camera_model, Rng(seed));
  const Vec3 o = config.camera.X_WC().translation();
  const double R = config.sim.ball.radius;

  Timing det_time, ref_time;
  Score det, det_centroid, ref, ref_centroid;
  int felt_frames = 0;
  RgbdFrame frame;
  for (int i = 0; i < options.frames; ++i) {
    // Each frame's scene and noise from its own stream: frame i is the same whatever --frames.
    Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(i));
    const bool felt_only = i % kFeltOnlyEvery == kFeltOnlyEvery - 1;
    std::vector<BallState> balls;
    if (!felt_only) balls = placeBalls(config, viewer, rng);
    felt_frames += felt_only ? 1 : 0;
    Scene scene;
    scene.balls = &balls;
    scene.ball_radius = R;
    renderer->render(scene, i / config.camera.rate, i, rng, frame);

    std::vector<Truth> truth;
    for (std::size_t k = 0; k < balls.size(); ++k) {
      Truth t;
      t.color = balls[k].color;
      t.p_W = Vec3(balls[k].p.x(), balls[k].p.y(), R);
      t.range = (t.p_W - o).norm();
      t.counted = config.vision.volume.contains(t.p_W) && viewer.visibleFraction(scene, k) >= 1.0;
      truth.push_back(t);
    }

    if (i == 0) {
      // Warm-up, untimed: first calls size their buffers. A frame the detector refuses
      // (sizes against the configuration) is a usage error, not a result.
      std::string error;
      detector->detect(frame, nullptr, &error);
      if (!error.empty()) {
        spdlog::error("detector: {}", error);
        return kExitUsage;
      }
#ifdef GK_HAVE_REFERENCE
      reference.detect(frame, &error);
      if (!error.empty()) {
        spdlog::error("{}", error);
        return kExitUsage;
      }
#endif
    }
    // Interleaved per frame, so that both see the same machine load.
    const DetectionFrame d = timed(options.repeats, det_time, [&] { return detector->detect(frame); });
    det.add(truth, d.balls, R, felt_only);
    det_centroid.add(truth, detector_centroid->detect(frame).balls, R, felt_only);
#ifdef GK_HAVE_REFERENCE
    const DetectionFrame r = timed(options.repeats, ref_time, [&] { return reference.detect(frame); });
    ref.add(truth, r.balls, R, felt_only);
    ref_centroid.add(truth, reference_centroid.detect(frame).balls, R, felt_only);
#endif
  }
#ifdef GK_HAVE_REFERENCE
  const bool have_reference = true;
#else
  const bool have_reference = false;
#endif

  const int n = options.frames;
  const auto fpFrame = [&](const Score& s) { return static_cast<double>(s.false_positives) / n; };
  const auto fpFelt = [&](const Score& s) {
    return felt_frames ? static_cast<double>(s.false_positives_felt) / felt_frames : 0.0;
  };
  std::string out;
  out += fmt::format(
      "bench vision: {} frames of {}x{} colour + {}x{} depth ({} with 3 balls at {}-{} m, {} felt only), "
      "seed {}, {} run(s) of each detector per frame, one thread\n",
      n, config.camera.color.width, config.camera.color.height, config.camera.depth.width, config.camera.depth.height,
      n - felt_frames, kMinRange, kMaxRange, felt_frames, seed, options.repeats);
  out += fmt::format("balls wholly visible (counted for recall): {}\n\n", det.counted);
  out += fmt::format("{:<28}{:>10}{:>9}{:>11}{:>9}{:>12}{:>10}{:>13}\n", "ms per frame (thread CPU)", "median",
                     "p99", "wall med.", "recall", "recall<=2m", "FP/frame", "FP/felt frm");
  const auto row = [&](const char* name, const Timing& t, const Score& s) {
    out += fmt::format("{:<28}{:>10.2f}{:>9.2f}{:>11.2f}{:>8.1f}%{:>11.1f}%{:>10.3f}{:>13.3f}\n", name,
                       median(t.cpu_ms), percentile(t.cpu_ms, 99.0), median(t.wall_ms), 100.0 * s.recall(),
                       100.0 * s.recallNear(), fpFrame(s), fpFelt(s));
  };
  row("detector (BallDetector)", det_time, det);
  if (have_reference) {
    row("reference (PCL + OpenCV)", ref_time, ref);
    out += fmt::format("speedup: {:.1f}x (reference median / detector median, thread CPU time)\n",
                       median(ref_time.cpu_ms) / median(det_time.cpu_ms));
  } else {
    out += "reference pipeline not in this build (no PCL/OpenCV, or a sanitizer build; see cmake's messages)\n";
  }
  out += fmt::format("\ncentre RMS error, mm (balls found within {} radii)\n", kMatchRadii);
  out += fmt::format("{:<10}{:>13}{:>11}", "range m", "sphere_fit", "centroid");
  if (have_reference) out += fmt::format("{:>15}{:>15}", "ref sphere", "ref centroid");
  out += fmt::format("{:>8}\n", "found");
  const auto cell = [](std::optional<double> x, int width) {
    return x ? fmt::format("{:>{}.1f}", *x, width) : fmt::format("{:>{}}", "-", width);
  };
  for (std::size_t b = 0; b + 1 < kBandEdges.size(); ++b) {
    out += fmt::format("{:<10}", fmt::format("{:.1f}-{:.1f}", kBandEdges[b], kBandEdges[b + 1]));
    out += cell(det.rmsMm(b), 13) + cell(det_centroid.rmsMm(b), 11);
    if (have_reference) out += cell(ref.rmsMm(b), 15) + cell(ref_centroid.rmsMm(b), 15);
    out += fmt::format("{:>8}\n", det.matches[b]);
  }
  std::fputs(out.c_str(), stdout);

  if (!options.json_path.empty()) {
    const auto timingJson = [&](const Timing& t, const Score& s) {
      return fmt::format("{{\"median_ms\": {:.4f}, \"p99_ms\": {:.4f}, \"wall_median_ms\": {:.4f}, \"recall\": {:.4f}, "
                         "\"recall_within_2m\": {:.4f}, \"false_positives_per_frame\": {:.4f}, "
                         "\"false_positives_per_felt_frame\": {:.4f}}}",
                         median(t.cpu_ms), percentile(t.cpu_ms, 99.0), median(t.wall_ms), s.recall(), s.recallNear(),
                         fpFrame(s), fpFelt(s));
    };
    std::string j = "{\n";
    j += fmt::format("  \"frames\": {},\n  \"felt_only_frames\": {},\n  \"balls_counted\": {},\n  \"seed\": {},\n"
                     "  \"repeats\": {},\n  \"clock\": \"thread_cpu\",\n",
                     n, felt_frames, det.counted, seed, options.repeats);
    j += "  \"detector\": " + timingJson(det_time, det) + ",\n";
    if (have_reference) {
      j += "  \"reference\": " + timingJson(ref_time, ref) + ",\n";
      j += fmt::format("  \"speedup\": {:.4f},\n", median(ref_time.cpu_ms) / median(det_time.cpu_ms));
    }
    j += fmt::format(
        "  \"recall\": {:.4f},\n  \"recall_within_2m\": {:.4f},\n  \"false_positives_per_frame\": {:.4f},\n"
        "  \"false_positives_per_felt_frame\": {:.4f},\n",
        det.recall(), det.recallNear(), fpFrame(det), fpFelt(det));
    j += "  \"center_rms_mm\": [";
    for (std::size_t b = 0; b + 1 < kBandEdges.size(); ++b) {
      j += fmt::format(
          "{}\n    {{\"min_m\": {:.1f}, \"max_m\": {:.1f}, \"sphere_fit\": {}, \"centroid\": {}, \"found\": {}",
          b ? "," : "", kBandEdges[b], kBandEdges[b + 1], jsonNumber(det.rmsMm(b)), jsonNumber(det_centroid.rmsMm(b)),
          det.matches[b]);
      if (have_reference)
        j += fmt::format(", \"reference_sphere_fit\": {}, \"reference_centroid\": {}", jsonNumber(ref.rmsMm(b)),
                         jsonNumber(ref_centroid.rmsMm(b)));
      j += "}";
    }
    j += "\n  ]\n}\n";
    return writeJsonFile(options.json_path, j);
  }
  return kExitOk;
}

} // namespace gk::app
