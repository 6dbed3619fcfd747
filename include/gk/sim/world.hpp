#pragma once
/// The simulated world: golf balls rolling on the felt and the arm as kinematic
/// bodies, through Box2D, seen from above (frame W's ground plane).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "gk/arm/config.hpp"
#include "gk/arm/kinematics.hpp"
#include "gk/sim/config.hpp"
#include "gk/vision/detection.hpp"

namespace gk {

/// What a GroundBox is made of, for the rendered camera's colour.
enum class BoxSurface : std::uint8_t {
  Plastic, ///< The arm's printed links, paddle and base (sim.render.arm_bgr).
  Skin,    ///< A thrower's hand and forearm (sim.render.skin_bgr).
};

/// A box above the ground: footprint centre, heading and half extents, and the heights
/// of its underside and top. Metres, radians, frame W.
struct GroundBox {
  Vec2 center{0.0, 0.0};
  double heading = 0.0;
  Vec2 half_extents{0.0, 0.0};
  double height = 0.0;  ///< Top, metres above the felt.
  double z_min = 0.0;   ///< Underside, metres above the felt.
  BoxSurface surface = BoxSurface::Plastic;
  /// m/s, frame W: how fast it moves (a thrower's hand goes with its ball). The rendered
  /// colour image draws it where it is at each row's instant, as it does the balls.
  Vec2 velocity{0.0, 0.0};
};

/// The felt of one shot: its slope and its seam (sim.ball.felt_tilt_max_deg, seam_*).
struct FeltState {
  /// m/s^2, frame W: g sin(tilt) towards downhill. A sliding ball gets all of it, a
  /// rolling one 5/7 of it (a solid sphere rolling down a slope).
  Vec2 g_slope{0.0, 0.0};
  bool seam = false;        ///< Whether there is a seam.
  double seam_x = 0.0;      ///< Metres, frame W: the seam is the line x = seam_x.
  double seam_kick = 0.0;   ///< m/s: the change of v_y (and of the spin's) as a ball crosses it.
};

enum class BallFate {
  Rolling,   ///< Still in play.
  Stopped,   ///< Came to rest in front of the goal line.
  Goal,      ///< Crossed the goal mouth (x = 0, |y| <= goal_half_width).
  Wide,      ///< Crossed the goal line outside the mouth.
  Away,      ///< Left the arena.
};

struct BallState {
  int id = 0;
  BallColor color = BallColor::Green;
  Vec2 p{0.0, 0.0};          ///< Metres, centre, frame W (the centre is one radius above the ground).
  Vec2 v{0.0, 0.0};          ///< m/s, frame W.
  /// m/s, frame W: the velocity the ball's spin alone would give it (omega x r at the
  /// contact with the felt). Equal to v while it rolls; different after a contact, until
  /// sliding friction brings the two together.
  Vec2 v_spin{0.0, 0.0};
  double rolling_decel = 0.0;///< m/s^2.
  BallFate fate = BallFate::Rolling;
  int arm_contacts = 0;      ///< Contacts begun with the paddle, links or base.
  /// Where it was when its last contact with the arm began, and its velocity once felt
  /// friction had turned the slide after the contact back into rolling (until then, the
  /// velocity Box2D left it with): where a blocked ball went. Unset before any contact.
  std::optional<Vec2> p_rebound;  ///< Metres, frame W.
  std::optional<Vec2> v_rebound;  ///< m/s, frame W.
};

class World {
public:
  /// With `with_keeper` false there is no arm and no base: the shot as if nobody guarded the goal.
  World(const SimConfig& sim, const ArmConfig& arm, bool with_keeper);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Puts a ball in play at p (metres) with velocity v (m/s), rolling. Returns its id.
  int addBall(BallColor color, const Vec2& p, const Vec2& v, double rolling_decel);
  /// A thrown ball: released with the spin velocity v_spin (m/s; v_spin != v slides), and
  /// covered by the thrower's hand for hand_time seconds (handBoxes).
  int addBall(BallColor color, const Vec2& p, const Vec2& v, double rolling_decel, const Vec2& v_spin,
              double hand_time);

  /// The felt's slope and seam from now on; flat and seamless until called.
  void setFelt(const FeltState& felt);

  /// Places the arm at q now (no motion); call before the first step.
  void placeArm(const JointAngles& q);
  /// The arm moves from its present pose to q during the next step (kinematic bodies
  /// carry that velocity into contacts).
  void moveArm(const JointAngles& q_next);

  /// Advances dt seconds: rolling resistance or sliding friction, contacts, goal-line and arena checks.
  void step(double dt);

  const std::vector<BallState>& balls() const { return balls_; }
  bool allSettled() const;
  /// The arm's parts (links, paddle, base) as boxes on the ground, for camera occlusion.
  std::vector<GroundBox> armBoxes() const;
  /// The throwers' hands still on balls (hand_time not over): per ball a box around it
  /// (palm and fingers) and the forearm behind it, moving with the ball. They hide the
  /// ball from the cameras and do not collide.
  std::vector<GroundBox> handBoxes() const;
  /// What can hide a ball from a camera: armBoxes() then handBoxes().
  std::vector<GroundBox> sceneBoxes() const;
  double time() const { return t_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<BallState> balls_;
  double t_ = 0.0;
};

} // namespace gk
