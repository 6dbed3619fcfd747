#include "gk/sim/detection_stats.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace gk {
namespace {

constexpr double kMatchRadii = 2.0;   // A detection within this many ball radii of a ball finds it.
constexpr int kPlacementTries = 200;  // Draws for one ball to land in view.
constexpr int kUnoccludedTries = 50;  // Draws of a sequence's three balls to see all of them whole.
constexpr BallColor kColors[] = {BallColor::Green, BallColor::Blue, BallColor::Orange};

double rms(double sum_sq, int n) { return n ? std::sqrt(sum_sq / n) : 0.0; }

// Index of the bin [edges[b], edges[b+1]) holding x (the last bin closed), or nullopt.
std::optional<std::size_t> rangeBin(const std::vector<double>& edges, double x) {
  for (std::size_t b = 0; b + 1 < edges.size(); ++b)
    if (x >= edges[b] && (x < edges[b + 1] || (b + 2 == edges.size() && x <= edges[b + 1]))) return b;
  return std::nullopt;
}

// One ball of a sequence, at the sequence's middle frame.
struct Placed {
  BallState ball;
  std::size_t speed_bin = 0;
};

// A ball whose centre is `range` from the camera at a bearing inside the colour image
// (with a ball's margin) and in the volume, rolling at `speed` towards the goal.
BallState place(const Config& config, BallColor color, double range, double speed, Rng& rng, double spread) {
  BallState b;
  b.color = color;
  b.fate = BallFate::Rolling;
  b.p = placeInColourView(config, rng, [range](Rng&) { return range; });
  const double heading = kPi + rng.uniform(-spread, spread);
  b.v = speed * unitVector(heading);
  b.v_spin = b.v;
  return b;
}

} // namespace

Vec2 placeInColourView(const Config& config, Rng& rng, const std::function<double(Rng&)>& range) {
  const CameraConfig& cam = config.camera;
  const double R = config.sim.ball.radius;
  const Iso3 X_WC = cam.X_WC();
  const Iso3 X_color_W = cam.X_W_color().inverse();
  const Vec3 o = X_WC.translation();
  const double half_fov = 0.5 * cam.color.hfov();
  const double height = o.z() - R;  // Metres, the camera above a ball centre.
  Vec2 p = o.head<2>();
  for (int k = 0; k < kPlacementTries; ++k) {
    const double r = std::max(range(rng), std::abs(height) + 1e-3);
    const double bearing = degToRad(cam.yaw_deg) + rng.uniform(-half_fov, half_fov);
    const double ground = std::sqrt(r * r - height * height);
    p = o.head<2>() + ground * unitVector(bearing);
    const Vec3 c_W(p.x(), p.y(), R);
    const Vec3 c_color = X_color_W * c_W;
    const double margin = cam.color.fx * R / c_color.z() + 2.0;  // Pixels: the ball's image radius.
    const Vec2 uv = cam.color.project(c_color);
    const bool in_image = c_color.z() > 0.0 && uv.x() >= margin && uv.x() < cam.color.width - margin &&
                          uv.y() >= margin && uv.y() < cam.color.height - margin;
    if (in_image && config.vision.volume.contains(c_W)) break;
  }
  return p;
}

double DetectionBin::rmsRange() const { return rms(sum_sq_range, found); }
double DetectionBin::rmsAlong() const { return rms(sum_sq_along, found); }
double DetectionBin::rmsAcross() const { return rms(sum_sq_across, found); }

double DetectionBin::missLag1() const {
  if (pairs < 2) return 0.0;
  const double n = pairs;
  const double cov = sum_xy / n - (sum_x / n) * (sum_y / n);
  const double vx = sum_xx / n - (sum_x / n) * (sum_x / n);
  const double vy = sum_yy / n - (sum_y / n) * (sum_y / n);
  if (vx <= 0.0 || vy <= 0.0) return 0.0;
  return cov / std::sqrt(vx * vy);
}

DetectionBin DetectionStats::merged(std::size_t r0, std::size_t r1, std::size_t s0, std::size_t s1) const {
  DetectionBin m;
  m.range_min = options.range_edges[r0];
  m.range_max = options.range_edges[r1 + 1];
  m.speed_min = options.speed_edges[s0];
  m.speed_max = options.speed_edges[s1 + 1];
  for (std::size_t r = r0; r <= r1; ++r) {
    for (std::size_t s = s0; s <= s1; ++s) {
      const DetectionBin& b = bin(r, s);
      m.counted += b.counted;
      m.found += b.found;
      m.sum_range += b.sum_range;
      m.sum_sq_range += b.sum_sq_range;
      m.sum_along += b.sum_along;
      m.sum_sq_along += b.sum_sq_along;
      m.sum_across += b.sum_across;
      m.sum_sq_across += b.sum_sq_across;
      m.sum_nis += b.sum_nis;
      m.nis_count += b.nis_count;
      m.pairs += b.pairs;
      m.sum_x += b.sum_x;
      m.sum_y += b.sum_y;
      m.sum_xy += b.sum_xy;
      m.sum_xx += b.sum_xx;
      m.sum_yy += b.sum_yy;
    }
  }
  return m;
}

DetectionStats measureDetections(const Config& config, SimCamera& camera, const DetectionStatsOptions& options) {
  DetectionStats stats;
  stats.options = options;
  const std::size_t n_range = options.range_edges.size() - 1;
  const std::size_t n_speed = options.speed_edges.size() - 1;
  for (std::size_t r = 0; r < n_range; ++r) {
    for (std::size_t s = 0; s < n_speed; ++s) {
      DetectionBin b;
      b.range_min = options.range_edges[r];
      b.range_max = options.range_edges[r + 1];
      b.speed_min = options.speed_edges[s];
      b.speed_max = options.speed_edges[s + 1];
      stats.bins.push_back(b);
    }
  }
  const CameraConfig& cam = config.camera;
  const double R = config.sim.ball.radius;
  const Iso3 X_WC = cam.X_WC();
  const Iso3 X_CW = X_WC.inverse();
  const Iso3 X_color_W = cam.X_W_color().inverse();
  const Vec3 o = X_WC.translation();
  const double dt = 1.0 / cam.rate;
  const int K = std::max(1, options.frames_per_sequence);
  // Sees which balls are whole in view: the truth's visibility, no noise drawn.
  const DetectionCamera viewer(cam, config.vision, config.sim.camera_model, Rng(0));

  const std::size_t cells = n_range * n_speed;
  const std::size_t sequences = (cells * static_cast<std::size_t>(std::max(0, options.sequences_per_cell)) + 2) / 3;
  std::int64_t frame_number = 0;
  for (std::size_t q = 0; q < sequences; ++q) {
    Rng rng = Rng::stream(options.seed, q);
    // Three balls, one per colour, in cells 3q, 3q+1, 3q+2 (cycling through all cells).
    std::vector<Placed> placed;
    for (int attempt = 0; attempt < kUnoccludedTries; ++attempt) {
      placed.clear();
      for (std::size_t j = 0; j < 3; ++j) {
        const std::size_t cell = (3 * q + j) % cells;
        const std::size_t rb = cell / n_speed;
        const std::size_t sb = cell % n_speed;
        const double range = rng.uniform(options.range_edges[rb], options.range_edges[rb + 1]);
        const double s_lo = options.speed_edges[sb];
        const double s_hi = options.speed_edges[sb + 1];
        const double speed = s_hi <= 0.0 ? 0.0 : rng.uniform(s_lo, s_hi);
        Placed p;
        // The colours take turns by sequence: with a cell count divisible by 3 a fixed colour per
        // slot would tie each cell (e.g. every fast ball) to one colour.
        p.ball = place(config, kColors[(j + q) % 3], range, speed, rng, options.heading_spread);
        p.ball.id = static_cast<int>(3 * q + j + 1);
        p.speed_bin = sb;
        placed.push_back(p);
      }
      std::vector<BallState> mid;
      for (const Placed& p : placed) mid.push_back(p.ball);
      Scene scene;
      scene.balls = &mid;
      scene.ball_radius = R;
      bool whole = true;
      for (std::size_t i = 0; i < mid.size() && whole; ++i) whole = viewer.visibleFraction(scene, i) >= 1.0;
      if (whole) break;
    }
    std::vector<int> last_missed(placed.size(), -1);  // -1: not counted last frame; else 0/1
    const double t_base = static_cast<double>(q) * (K + 2) * dt;
    for (int k = 0; k < K; ++k) {
      const double tau = (k - 0.5 * (K - 1)) * dt;  // seconds from the middle frame
      std::vector<BallState> balls;
      for (const Placed& p : placed) {
        BallState b = p.ball;
        b.p = p.ball.p + tau * p.ball.v;
        balls.push_back(b);
      }
      Scene scene;
      scene.balls = &balls;
      scene.ball_radius = R;
      const double t = t_base + (k + 1) * dt;
      const DetectionFrame frame = camera.capture(scene, t, frame_number++);
      ++stats.frames;
      std::vector<bool> used(frame.balls.size(), false);
      for (std::size_t i = 0; i < balls.size(); ++i) {
        const Vec3 c_W(balls[i].p.x(), balls[i].p.y(), R);
        const double range = (c_W - o).norm();
        const std::optional<std::size_t> rb = rangeBin(options.range_edges, range);
        const Vec3 c_color = X_color_W * c_W;
        const double margin = cam.color.fx * R / c_color.z() + 2.0;
        const Vec2 uv = cam.color.project(c_color);
        const bool in_image = c_color.z() > 0.0 && uv.x() >= margin && uv.x() < cam.color.width - margin &&
                              uv.y() >= margin && uv.y() < cam.color.height - margin;
        const bool counted = rb && in_image && config.vision.volume.contains(c_W) &&
                             viewer.visibleFraction(scene, i) >= 1.0;
        // The nearest detection of its colour, whether counted or not (so that a detection
        // of an uncounted ball is no false positive).
        std::optional<std::size_t> best;
        double best_d = kMatchRadii * R;
        for (std::size_t d = 0; d < frame.balls.size(); ++d) {
          if (used[d] || frame.balls[d].color != balls[i].color) continue;
          const double dist = (frame.balls[d].p_W - c_W).norm();
          if (dist < best_d) {
            best = d;
            best_d = dist;
          }
        }
        if (best) used[*best] = true;
        if (!counted) {
          last_missed[i] = -1;
          continue;
        }
        DetectionBin& bin = stats.bins[*rb * n_speed + placed[i].speed_bin];
        ++bin.counted;
        const int missed = best ? 0 : 1;
        if (last_missed[i] >= 0) {
          const double x = last_missed[i];
          const double y = missed;
          ++bin.pairs;
          bin.sum_x += x;
          bin.sum_y += y;
          bin.sum_xy += x * y;
          bin.sum_xx += x * x;
          bin.sum_yy += y * y;
        }
        last_missed[i] = missed;
        if (!best) continue;
        ++bin.found;
        const Detection& det = frame.balls[*best];
        const Vec3 c_C = X_CW * c_W;
        const Vec3 e_C = X_CW.linear() * (det.p_W - c_W);
        const Vec3 ray = c_C.normalized();
        const Vec3 v_C = X_CW.linear() * Vec3(balls[i].v.x(), balls[i].v.y(), 0.0);
        Vec3 along = v_C - v_C.dot(ray) * ray;
        if (along.norm() < 1e-9) along = ray.cross(Vec3::UnitY());
        along.normalize();
        const Vec3 across = ray.cross(along);
        const double er = e_C.dot(ray), ea = e_C.dot(along), ex = e_C.dot(across);
        bin.sum_range += er;
        bin.sum_sq_range += er * er;
        bin.sum_along += ea;
        bin.sum_sq_along += ea * ea;
        bin.sum_across += ex;
        bin.sum_sq_across += ex * ex;
        if (!det.cov_W.isZero()) {
          const Vec3 e_W = det.p_W - c_W;
          bin.sum_nis += e_W.dot(det.cov_W.ldlt().solve(e_W));
          ++bin.nis_count;
        }
      }
      for (std::size_t d = 0; d < frame.balls.size(); ++d) {
        if (used[d]) continue;
        bool near_ball = false;
        for (const BallState& b : balls)
          near_ball = near_ball || (b.color == frame.balls[d].color &&
                                    (frame.balls[d].p_W - Vec3(b.p.x(), b.p.y(), R)).norm() < kMatchRadii * R);
        if (!near_ball) ++stats.false_positives;
      }
    }
  }
  return stats;
}

} // namespace gk
