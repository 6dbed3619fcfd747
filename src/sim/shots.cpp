#include "gk/sim/shots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gk {
namespace {

constexpr double kGravity = 9.81;  ///< m/s^2.

bool releaseVisible(const Vec2& p, const SimConfig& sim, const CameraConfig& camera, const VisionConfig& vision,
                    const Iso3& X_CW) {
  const double R = sim.ball.radius;
  const Vec3 c_W(p.x(), p.y(), R);
  if (!vision.volume.contains(c_W)) return false;
  const Vec3 c_C = X_CW * c_W;
  if (c_C.z() < camera.min_range || c_C.z() > camera.max_range) return false;
  // Keep the whole ball in the image so it is seen from its first frame.
  const Vec2 uv = camera.color.project(camera.X_color_depth() * c_C);
  const double r_px = camera.color.fx * R / c_C.z();
  return uv.x() - r_px >= 0.0 && uv.x() + r_px < camera.color.width && uv.y() - r_px >= 0.0 &&
         uv.y() + r_px < camera.color.height;
}

// An integer uniform in lo..hi; no draw when they are equal.
int uniformCount(Rng& rng, int lo, int hi) {
  if (hi <= lo) return lo;
  const int k = lo + static_cast<int>(rng.uniform() * static_cast<double>(hi - lo + 1));
  return std::min(k, hi);
}

// A count in lo..hi, by the weights of 1, 2 and 3 (equal weights: uniform, drawn as
// before the weights existed). One uniform draw either way.
int ballCount(Rng& rng, int lo, int hi, const std::array<double, 3>& weights) {
  if (hi <= lo) return lo;
  const double u = rng.uniform();
  const auto w = [&](int k) { return weights[static_cast<std::size_t>(k - 1)]; };
  bool equal = true;
  for (int k = lo + 1; k <= hi; ++k) equal = equal && w(k) == w(lo);
  if (equal) return std::min(lo + static_cast<int>(u * static_cast<double>(hi - lo + 1)), hi);
  double total = 0.0;
  for (int k = lo; k <= hi; ++k) total += w(k);
  double cum = 0.0;
  for (int k = lo; k < hi; ++k) {
    cum += w(k);
    if (u * total < cum) return k;
  }
  return hi;
}

BallColor colorOf(const SimConfig& sim, std::size_t k) {
  const auto color = parseBallColor(sim.colors[k]);
  if (!color) throw std::runtime_error("sim.colors: unknown colour '" + sim.colors[k] + "'");
  return *color;
}

FeltState drawFelt(const BallConfig& ball, Rng rng) {
  FeltState felt;
  const double tilt = degToRad(rng.uniform(0.0, ball.felt_tilt_max_deg));
  const double downhill = rng.uniform(-kPi, kPi);
  const double seam_x = rng.uniform(ball.seam_x_min, ball.seam_x_max);
  const double kick = rng.uniform(-ball.seam_kick_max, ball.seam_kick_max);
  if (tilt > 0.0) felt.g_slope = kGravity * std::sin(tilt) * unitVector(downhill);
  if (ball.seam_kick_max > 0.0) {
    felt.seam = true;
    felt.seam_x = seam_x;
    felt.seam_kick = kick;
  }
  return felt;
}

} // namespace

Shot makeShot(const SimConfig& sim, const CameraConfig& camera, const VisionConfig& vision, int seed, int index,
              double keep_clear) {
  Rng rng = shotRng(seed, index, ShotStream::Balls);
  Rng count_rng = shotRng(seed, index, ShotStream::Count);
  Rng throw_rng = shotRng(seed, index, ShotStream::Throw);
  const Iso3 X_CW = camera.X_WC().inverse();
  const ShotConfig& sc = sim.shots;
  Shot shot;
  shot.index = index;
  shot.felt = drawFelt(sim.ball, shotRng(seed, index, ShotStream::Felt));
  const int n = std::min<int>(ballCount(count_rng, sc.balls_per_shot_min, sc.balls_per_shot_max, sc.balls_per_shot_weights),
                              static_cast<int>(sim.colors.size()));
  for (int k = 0; k < n; ++k) {
    BallRelease b;
    b.color = colorOf(sim, static_cast<std::size_t>(k));
    bool found = false;
    for (int attempt = 0; attempt < 10000 && !found; ++attempt) {
      const double r = rng.uniform(sc.release_distance_min, sc.release_distance_max);
      const double bearing = rng.uniform(-0.5 * kPi, 0.5 * kPi);
      const Vec2 p = r * unitVector(bearing);
      if (!releaseVisible(p, sim, camera, vision, X_CW)) continue;
      bool clear = true;  // balls of one shot must not start overlapping
      for (const BallRelease& other : shot.balls) clear = clear && (other.p0 - p).norm() > 4.0 * sim.ball.radius;
      if (!clear) continue;
      b.p0 = p;
      found = true;
    }
    if (!found)
      throw std::runtime_error("sim.shots: no release point " + std::to_string(sc.release_distance_min) + "-" +
                               std::to_string(sc.release_distance_max) +
                               " m from the base is inside both the volume mask and camera '" + camera.name +
                               "''s view");
    b.aim_y = rng.uniform(-sc.goal_half_width, sc.goal_half_width);
    b.speed = rng.uniform(sc.speed_min, sc.speed_max);
    b.v0 = (Vec2(0.0, b.aim_y) - b.p0).normalized() * b.speed;
    b.rolling_decel = rng.uniform(sim.ball.rolling_decel_min, sim.ball.rolling_decel_max);
    b.t_release = kFirstReleaseTime + (k == 0 ? 0.0 : rng.uniform(0.0, sc.release_spread));
    b.slip = throw_rng.uniform(sc.release_slip_min, sc.release_slip_max);
    b.hand_time = throw_rng.uniform(sc.hand_time_min, sc.hand_time_max);
    shot.balls.push_back(b);
  }
  // The match releases balls in their order, so the later ones' times are put in order
  // (the draws stay those of each ball; only which ball leaves when among balls 2..n).
  if (shot.balls.size() > 2) {
    std::vector<double> times;
    for (std::size_t k = 1; k < shot.balls.size(); ++k) times.push_back(shot.balls[k].t_release);
    std::sort(times.begin(), times.end());
    for (std::size_t k = 1; k < shot.balls.size(); ++k) shot.balls[k].t_release = times[k - 1];
  }
  Rng lying_rng = shotRng(seed, index, ShotStream::Lying);
  const int n_lying = uniformCount(lying_rng, sc.lying_balls_min, sc.lying_balls_max);
  for (int k = 0; k < n_lying; ++k) {
    LyingBall l;
    l.color = colorOf(sim, static_cast<std::size_t>(
                               std::min<int>(static_cast<int>(lying_rng.uniform() * static_cast<double>(sim.colors.size())),
                                             static_cast<int>(sim.colors.size()) - 1)));
    l.rolling_decel = lying_rng.uniform(sim.ball.rolling_decel_min, sim.ball.rolling_decel_max);
    bool found = false;
    // Just beyond the sweep when the configured nearest distance is inside it (a long arm).
    const double r_min = std::max(sc.lying_distance_min, std::nextafter(keep_clear, std::numeric_limits<double>::infinity()));
    for (int attempt = 0; attempt < 10000 && !found && r_min <= sc.lying_distance_max; ++attempt) {
      const double r = lying_rng.uniform(r_min, sc.lying_distance_max);
      const double bearing = lying_rng.uniform(-0.5 * kPi, 0.5 * kPi);
      const Vec2 p = r * unitVector(bearing);
      if (!vision.volume.contains(Vec3(p.x(), p.y(), sim.ball.radius))) continue;
      bool clear = true;  // apart from each other and from where the thrown balls start
      for (const BallRelease& other : shot.balls) clear = clear && (other.p0 - p).norm() > 4.0 * sim.ball.radius;
      for (const LyingBall& other : shot.lying) clear = clear && (other.p - p).norm() > 4.0 * sim.ball.radius;
      if (!clear) continue;
      l.p = p;
      found = true;
    }
    if (!found)
      throw std::runtime_error("sim.shots: no place for a lying ball " + std::to_string(r_min) + "-" +
                               std::to_string(sc.lying_distance_max) +
                               " m from the base (sim.shots.lying_distance_min/max, beyond the arm's sweep) inside "
                               "the volume mask and clear of the other balls");
    shot.lying.push_back(l);
  }
  return shot;
}

} // namespace gk
