#pragma once
/// Statistics of a depth camera's error, the same code for a real recording and for the
/// rendered D435, so that the two can be compared figure by figure (`goalkeeper bench
/// camera-model`, docs/physics.md). Needs no ground truth: the scene is taken to be made
/// of smooth surfaces (walls), found by local plane fits, and steps between them.
#include <cstdint>
#include <string>
#include <vector>

#include "gk/sim/config.hpp"
#include "gk/vision/config.hpp"
#include "gk/vision/rgbd.hpp"

namespace gk {

struct DepthStatsOptions {
  /// Metres: range bins, by a block's median depth. Default: around the real recording's
  /// surfaces (shared/data/realsense: walls at about 0.5, 0.75, 1.45, 1.75, 1.95 and 2.5 m).
  std::vector<double> bin_edges{0.40, 0.62, 0.95, 1.30, 1.62, 1.85, 2.20, 2.80};
  int block = 16;              ///< Pixels, side of the square blocks a plane is fitted to.
  double min_valid = 0.75;     ///< Fraction of a block's pixels with depth for it to be fitted.
  /// A block is smooth when its plane-fit residual RMS is at most this many times Intel's
  /// per-pixel σ at its depth (subpixel 0.08) and it has no neighbour step above `step_min`.
  double max_rms_factor = 5.0;
  /// Holes are counted on smooth blocks whose neighbours this many blocks around are smooth too.
  int hole_margin_blocks = 1;
  double ball_diameter = 0.04267;  ///< Metres: the patch is this ball's pixel area at the bin's range.
  double step_min = 0.10;          ///< Metres, and at least `step_rel` of the nearer depth: a depth step.
  double step_rel = 0.10;
  double fx = 390.43;              ///< Pixels; the intrinsics' fx is used when given.
  double baseline = 0.050;         ///< Metres, for Intel's σ (the smoothness test only).
};

/// Figures for one range bin. Lengths in metres; NaN where there was nothing to measure.
struct DepthBinStats {
  double z_lo = 0.0, z_hi = 0.0;
  double z_median = 0.0;          ///< Median depth of its smooth blocks.
  double incidence_deg = 0.0;     ///< Median angle between the surface normal and the line of sight.
  int blocks = 0;                 ///< Smooth blocks.
  std::int64_t pixels = 0;        ///< Valid pixels in them.
  double sigma_plane = 0.0;       ///< Per-pixel residual RMS about each block's plane (robust: 4σ clipped).
  double sigma_temporal = 0.0;    ///< RMS of (z1 - z2) / √2 over pixels valid in both of two frames.
  double lag1 = 0.0;              ///< Lag-1 autocorrelation of the plane residual (rows and columns).
  double lag1_temporal = 0.0;     ///< The same of z1 - z2.
  /// Autocorrelation of z1 - z2 at a lag of 8 pixels (pairs within a block): how far the
  /// frame-to-frame error's correlation reaches, which decides how much of it a ball-sized
  /// patch keeps.
  double lag8_temporal = 0.0;
  /// Correlation of the two frames' plane residuals (each frame about its own plane): the
  /// share of the residual's variance the scene shows the same in both, a fixed pattern
  /// (or the surface's own shape). NaN with one frame.
  double static_fraction = 0.0;
  int patch_pixels = 0;           ///< The ball's area at z_median, pixels (a square of this area).
  int patches = 0;
  double sigma_patch = 0.0;       ///< σ of a ball-sized patch's mean of (z1 - z2) / √2 (one frame: of the residual).
  double sigma_formula = 0.0;     ///< Intel's σ at z_median, subpixel 0.08.
  double subpixel_effective = 0.0;  ///< Pixels: sigma_temporal (or sigma_plane) as Intel's formula's subpixel.
};

/// Pixels crossing depth steps (rows and columns): the four pixels between two flat
/// runs of four whose depths differ by a step, classed by where their depth lies.
struct EdgeStats {
  std::int64_t steps = 0;
  std::int64_t pixels = 0;
  double invalid = 0.0;         ///< Fractions of the crossing pixels: depth 0,
  double foreground = 0.0;      ///< within the quarter of the step next to the near side (or nearer),
  double background = 0.0;      ///< within the quarter next to the far side (or farther),
  double intermediate = 0.0;    ///< in between: flying pixels.
  double near_median = 0.0;     ///< Metres, median depth of the steps' near and far sides.
  double far_median = 0.0;
};

struct DepthStats {
  std::vector<DepthBinStats> bins;
  std::int64_t smooth_pixels = 0;       ///< Pixels of smooth blocks whose neighbours are smooth too.
  double hole_fraction = 0.0;           ///< Of those, the fraction with depth 0.
  double hole_cluster_fraction = 0.0;   ///< Of those holes, the fraction in 4-connected clusters of >= 20 px.
  double hole_cluster_mean_pixels = 0.0;  ///< Mean size of the clusters of >= 20 px.
  EdgeStats edges;
  int frames = 0;
};

/// Statistics of one or two depth frames of the same static scene (two: temporal figures
/// too; the first frame gives the spatial ones, holes and edges come from both).
DepthStats computeDepthStats(const std::vector<const DepthImage*>& frames, const Intrinsics& K, double depth_scale,
                             const DepthStatsOptions& options = {});

/// The rendered D435 on scenes like a recording's: for each range bin the recording has,
/// a flat felt wall filling the view at the bin's median depth and incidence (the
/// renderer's own walls, camera level 2.5 m above the felt, yawed by the incidence), two
/// frames each; and, for the edges, posts (arm boxes) in front of a wall at the
/// recording's median step depths. Deterministic given the seed.
DepthStats renderedDepthStats(const DepthStats& real, const CameraConfig& camera, const SimConfig& sim,
                              std::uint64_t seed, const DepthStatsOptions& options = {});

/// One statistic at one range, real against rendered.
struct DepthStatCheck {
  std::string statistic;   ///< e.g. "sigma_temporal_mm".
  double range_m = 0.0;    ///< The real bin's median depth; NaN for figures over all ranges.
  double real = 0.0, rendered = 0.0;
  double ratio = 0.0;      ///< rendered / real.
  double tolerance = 0.0;  ///< Relative (0.25: within 25 %), or a factor when `factor`.
  bool factor = false;
  bool pass = false;
};

/// The checks of issue 15: every statistic within 25 % of the real one at each range the
/// real one has in [z_min, z_max] (with at least `min_blocks` smooth blocks), the ball
/// patch's σ within a factor 1.5.
std::vector<DepthStatCheck> compareDepthStats(const DepthStats& real, const DepthStats& rendered, double z_min = 0.4,
                                              double z_max = 2.8, int min_blocks = 4);

/// Intel's per-pixel depth σ (reference.md): z^2 subpixel / (f B), metres.
inline double intelDepthSigma(double z, double subpixel, double f, double baseline) {
  return z * z * subpixel / (f * baseline);
}

} // namespace gk
