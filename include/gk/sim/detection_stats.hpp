#pragma once
/// What a simulated camera's detections are worth, by range and speed: recall, centre error
/// along the line of sight and across it (along the ball's image motion and perpendicular to
/// it), the reported covariance against the error it has (NIS), and how misses follow one
/// another from frame to frame. The same scenes and the same code for any SimCamera, so that
/// the rendered D435 with the real detector (RgbdCamera) and the detection-level model
/// (DetectionCamera) are compared on the same truth (`goalkeeper bench detection-model`).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gk/config/config.hpp"
#include "gk/sim/camera_model.hpp"

namespace gk {

struct DetectionStatsOptions {
  /// Metres from the depth imager's optical centre to the ball centre: bin edges.
  std::vector<double> range_edges{0.5, 1.0, 1.5, 2.0, 2.5};
  /// m/s, bin edges; a bin whose upper edge is 0 holds balls at rest. Balls are drawn in each
  /// (range, speed) cell alike: a speed uniform in its bin, a range uniform in its bin at the
  /// sequence's middle frame.
  std::vector<double> speed_edges{0.0, 0.0, 2.0, 4.0, 6.0};
  int sequences_per_cell = 20;  ///< Sequences of frames per (range, speed) cell.
  int frames_per_sequence = 8;  ///< Consecutive frames (camera.rate) of each sequence.
  /// Radians either side of straight at the goal (-x) that a rolling ball's heading is drawn
  /// in: shots roll towards the camera, a little across.
  double heading_spread = 0.6;
  std::uint64_t seed = 1;
};

/// Sums over the frames whose ball fell in one (range, speed) bin.
struct DetectionBin {
  double range_min = 0.0, range_max = 0.0;
  double speed_min = 0.0, speed_max = 0.0;
  int counted = 0;  ///< Ball-frames wholly visible, in the volume and the image.
  int found = 0;    ///< Of those, detected (same colour, within two radii).
  // Centre error, metres, camera frame: along the line of sight (+ = farther), along the
  // ball's image motion (+ = ahead; for a ball at rest an arbitrary fixed direction), and
  // across both.
  double sum_range = 0.0, sum_sq_range = 0.0;
  double sum_along = 0.0, sum_sq_along = 0.0;
  double sum_across = 0.0, sum_sq_across = 0.0;
  double sum_nis = 0.0;  ///< e^T cov^-1 e over detections with a covariance (3 if honest).
  int nis_count = 0;
  // Misses of consecutive frames of one ball, both counted: x = 1 for a miss.
  int pairs = 0;
  double sum_x = 0.0, sum_y = 0.0, sum_xy = 0.0, sum_xx = 0.0, sum_yy = 0.0;

  double recall() const { return counted ? static_cast<double>(found) / counted : 0.0; }
  double biasRange() const { return found ? sum_range / found : 0.0; }
  double biasAlong() const { return found ? sum_along / found : 0.0; }
  double biasAcross() const { return found ? sum_across / found : 0.0; }
  /// Root mean square (bias included), metres.
  double rmsRange() const;
  double rmsAlong() const;
  double rmsAcross() const;
  /// Mean NIS / 3: 1 when the reported covariance is honest, > 1 when it is too small.
  double nisRatio() const { return nis_count ? sum_nis / (3.0 * nis_count) : 0.0; }
  /// Lag-1 correlation of misses (0 independent; 0 where it cannot be computed).
  double missLag1() const;
};

struct DetectionStats {
  DetectionStatsOptions options;
  std::vector<DetectionBin> bins;  ///< Range-major: bins[r * speeds + s].
  int frames = 0;                  ///< Frames captured.
  int false_positives = 0;         ///< Detections matching no ball.
  std::size_t speeds() const { return options.speed_edges.size() - 1; }
  const DetectionBin& bin(std::size_t r, std::size_t s) const { return bins[r * speeds() + s]; }
  /// Bins merged: range bins r0..r1 and speed bins s0..s1 (inclusive).
  DetectionBin merged(std::size_t r0, std::size_t r1, std::size_t s0, std::size_t s1) const;
};

/// Runs `camera` over the scenes `options` describes (three balls, one of each colour, in
/// three cells, redrawn until none hides another) and scores its detections. `camera` is
/// constructed by the caller from `config` (camera, vision, sim) without model error: the
/// truth is in the configured camera's frame. Deterministic given options.seed and the
/// camera's own seed.
DetectionStats measureDetections(const Config& config, SimCamera& camera, const DetectionStatsOptions& options);

/// Metres, frame W: a ball centre on the felt at a bearing inside the colour image (with a
/// ball's margin) and in the volume mask, `range(rng)` metres from the camera (clamped to
/// the camera's height), redrawn up to 200 times; the last draw if none fits. For benches
/// that need balls the camera can see.
Vec2 placeInColourView(const Config& config, Rng& rng, const std::function<double(Rng&)>& range);

} // namespace gk
