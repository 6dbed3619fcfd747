#pragma once
/// Random shots: where balls are released, how fast, and at which point of the goal mouth they are aimed.
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/common/rng.hpp"
#include "gk/sim/config.hpp"
#include "gk/sim/world.hpp"
#include "gk/vision/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

struct BallRelease {
  BallColor color = BallColor::Green;
  double t_release = 0.0;    ///< Seconds after the shot starts.
  Vec2 p0{0.0, 0.0};         ///< Metres, release point, frame W.
  Vec2 v0{0.0, 0.0};         ///< m/s, initial velocity.
  double speed = 0.0;        ///< m/s, |v0|.
  double aim_y = 0.0;        ///< Metres: the point (0, aim_y) of the goal mouth it is rolled at.
  double rolling_decel = 0.0;///< m/s^2.
  /// Released with the spin velocity (1 - slip) v0 (sim.shots.release_slip_*): 0 rolls.
  double slip = 0.0;
  double hand_time = 0.0;    ///< Seconds after release the thrower's hand hides it (sim.shots.hand_time_*).

  Vec2 v_spin0() const { return (1.0 - slip) * v0; }
};

/// A ball left lying still on the felt at the shot's start (sim.shots.lying_balls_*):
/// not thrown and not scored.
struct LyingBall {
  BallColor color = BallColor::Green;
  Vec2 p{0.0, 0.0};          ///< Metres, frame W.
  double rolling_decel = 0.0;///< m/s^2, once something sets it rolling.
};

struct Shot {
  int index = 0;
  std::vector<BallRelease> balls;  ///< The thrown balls, the ones scored, in release order.
  std::vector<LyingBall> lying;    ///< On the felt from the start; in the world before the thrown ones.
  FeltState felt;                  ///< This shot's slope and seam (sim.ball.felt_tilt_max_deg, seam_*).
};

/// The random streams of one shot, kept apart so that, e.g., a camera that draws
/// more noise never changes where the balls go. Camera k uses FirstCamera + k for its
/// images and FirstPipeline + k for its timing (sim.timing); the throws' later effects
/// have their own streams, so that with all of them off a shot draws exactly what it drew
/// before they existed.
enum class ShotStream : std::uint64_t {
  Balls = 0,
  FirstCamera = 1,
  FirstPipeline = 0x40,
  Count = 0x80,  ///< How many balls are thrown.
  Throw = 0x81,  ///< Per thrown ball: slip and hand time.
  Felt = 0x82,   ///< The felt's tilt and seam.
  Lying = 0x83,  ///< Balls lying on the felt.
};

/// The generator for one purpose of shot `index` under `seed`.
inline Rng shotRng(int seed, int index, ShotStream purpose, std::uint64_t sub = 0) {
  return Rng::stream(static_cast<std::uint64_t>(seed),
                     (static_cast<std::uint64_t>(index) << 8) | (static_cast<std::uint64_t>(purpose) + sub));
}

/// Draws shot `index` from its own random streams of `seed`: the shot does not depend
/// on how many shots came before it or what they drew. Release points lie
/// release_distance_min..max from the base, inside the volume mask and the camera's
/// colour image; aim points are uniform on the goal mouth; speeds, decelerations, slips
/// and hand times uniform in their ranges; the release times of balls after the first
/// are in release order. Lying balls lie lying_distance_min..max from the base, and beyond
/// `keep_clear` (metres: the arm's sweep plus a ball's radius, so that none starts inside
/// the arm), inside the volume mask, clear of each other and of every release point.
/// Throws std::runtime_error naming the settings if no release point or no place for a
/// lying ball can be found (e.g. a camera that cannot see the release ring).
Shot makeShot(const SimConfig& sim, const CameraConfig& camera, const VisionConfig& vision, int seed, int index,
              double keep_clear = 0.0);

/// The keep_clear of makeShot for `config`'s arm and balls, metres.
inline double lyingKeepClear(const ArmConfig& arm, const BallConfig& ball) { return arm.sweepRadius() + ball.radius; }

/// The release time at which shots start, seconds: the arm settles in its ready pose first.
inline constexpr double kFirstReleaseTime = 0.2;

} // namespace gk
