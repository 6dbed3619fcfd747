#include "gk/sim/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gk {
namespace {

// Box2D is tuned for objects of 0.1 to 10 units and has fixed tolerances (a 5 mm
// linear slop, a 10 mm polygon skin at one unit per metre) that would be half a golf
// ball. Ten units per metre brings the ball to 0.21 units and the skin to 1 mm.
constexpr double kUnitsPerMetre = 10.0;

float toB2(double metres) { return static_cast<float>(metres * kUnitsPerMetre); }
b2Vec2 toB2(const Vec2& p) { return {toB2(p.x()), toB2(p.y())}; }
double fromB2(float units) { return static_cast<double>(units) / kUnitsPerMetre; }
Vec2 fromB2(const b2Vec2& p) { return {fromB2(p.x), fromB2(p.y)}; }

enum FixtureKind : std::uintptr_t { kBallFixture = 1, kArmFixture = 2 };

FixtureKind kindOf(b2Fixture* f) { return static_cast<FixtureKind>(f->GetUserData().pointer); }

} // namespace

struct World::Impl : public b2ContactListener {
  Impl(const SimConfig& sim_, const ArmConfig& arm_, bool with_keeper_)
      : sim(sim_), arm(arm_), geometry(ArmGeometry::from(arm_)), with_keeper(with_keeper_), world(b2Vec2(0.0f, 0.0f)) {
    world.SetContactListener(this);
    world.SetAllowSleeping(false);
    world.SetContinuousPhysics(sim.continuous_collision);
    if (!with_keeper) return;
    if (sim.base_half_length > 0.0 && sim.base_half_width > 0.0) {
      b2BodyDef def;
      def.type = b2_staticBody;
      base = world.CreateBody(&def);
      addBox(base, {0.0, 0.0}, 0.0, {sim.base_half_length, sim.base_half_width});
    }
    const double w = arm.link_width;
    upper = makeKinematic();
    fore = makeKinematic();
    if (arm.link_clearance < 2.0 * sim.ball.radius) {  // links low enough to meet a ball
      addBox(upper, {0.5 * arm.upper_length, 0.0}, 0.0, {0.5 * (arm.upper_length + w), 0.5 * w});
      addBox(fore, {0.5 * arm.fore_length, 0.0}, 0.0, {0.5 * (arm.fore_length + w), 0.5 * w});
    }
    paddle = makeKinematic();
    addBox(paddle, {arm.paddle_offset - 0.5 * arm.paddle_thickness, 0.0}, 0.0,
           {0.5 * arm.paddle_thickness, 0.5 * arm.paddle_width});
  }

  b2Body* makeKinematic() {
    b2BodyDef def;
    def.type = b2_kinematicBody;
    return world.CreateBody(&def);
  }

  void addBox(b2Body* body, const Vec2& center, double angle, const Vec2& half) {
    // Box2D collides polygons at their outline plus a skin of b2_polygonRadius; shrink the
    // box by it so the collision outline is the part's true size.
    const double skin = static_cast<double>(b2_polygonRadius) / kUnitsPerMetre;
    b2PolygonShape shape;
    shape.SetAsBox(toB2(std::max(half.x() - skin, 0.25 * half.x())), toB2(std::max(half.y() - skin, 0.25 * half.y())),
                   toB2(center), static_cast<float>(angle));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = static_cast<float>(sim.ball.friction);
    fd.restitution = static_cast<float>(sim.ball.restitution_arm);
    fd.userData.pointer = kArmFixture;
    body->CreateFixture(&fd);
  }

  // Restitution per pair of materials: Box2D's default mixing takes the larger of the
  // two fixtures' values, which would give ball-on-arm contacts the ball-on-ball figure.
  void PreSolve(b2Contact* contact, const b2Manifold* /*old*/) override {
    const bool ball_ball = kindOf(contact->GetFixtureA()) == kBallFixture && kindOf(contact->GetFixtureB()) == kBallFixture;
    contact->SetRestitution(static_cast<float>(ball_ball ? sim.ball.restitution_ball : sim.ball.restitution_arm));
  }

  void BeginContact(b2Contact* contact) override {
    b2Fixture* a = contact->GetFixtureA();
    b2Fixture* b = contact->GetFixtureB();
    if (kindOf(a) == kBallFixture && kindOf(b) == kArmFixture) ++pending_contacts[ballIndex(a)];
    if (kindOf(b) == kBallFixture && kindOf(a) == kArmFixture) ++pending_contacts[ballIndex(b)];
  }

  static std::size_t ballIndex(b2Fixture* f) { return f->GetBody()->GetUserData().pointer - 1; }

  struct LinkPoses {
    Pose2 upper, fore, paddle;
  };
  LinkPoses poses(const JointAngles& q) const {
    const ArmPose p = forwardKinematics(geometry, q);
    return {{{0.0, 0.0}, q.shoulder}, {p.p_BElbow, q.shoulder + q.elbow}, {p.p_BWrist, p.phi}};
  }

  static void place(b2Body* body, const Pose2& pose) {
    body->SetTransform(toB2(pose.p), static_cast<float>(pose.theta));
    body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    body->SetAngularVelocity(0.0f);
  }

  // Velocities that carry the body from where it is now to `next` in one step; the
  // pose is re-set exactly first so float drift never accumulates.
  static void drive(b2Body* body, const Pose2& now, const Pose2& next, double dt) {
    body->SetTransform(toB2(now.p), static_cast<float>(now.theta));
    const Vec2 v = (next.p - now.p) / dt;
    body->SetLinearVelocity(toB2(v));
    body->SetAngularVelocity(static_cast<float>(wrapAngle(next.theta - now.theta) / dt));
  }

  SimConfig sim;
  ArmConfig arm;
  ArmGeometry geometry;
  bool with_keeper;
  b2World world;
  b2Body* base = nullptr;
  b2Body* upper = nullptr;
  b2Body* fore = nullptr;
  b2Body* paddle = nullptr;
  std::vector<b2Body*> ball_bodies;
  std::vector<int> pending_contacts;
  std::vector<bool> rebound_rolling;  ///< Per ball: v_rebound is the rolled-out velocity.
  std::vector<double> t_hand_off;     ///< Per ball: seconds (world time) its thrower's hand lets go.
  std::vector<double> hand_heading;   ///< Per ball: radians, frame W, the direction it was thrown.
  FeltState felt;
  bool sloped = false;                ///< felt.g_slope is not zero.
  JointAngles q_now{};
  JointAngles q_next{};  ///< Where the arm will be after the next step; equals q_now when it holds still.
};

World::World(const SimConfig& sim, const ArmConfig& arm, bool with_keeper)
    : impl_(std::make_unique<Impl>(sim, arm, with_keeper)) {}

World::~World() = default;

int World::addBall(BallColor color, const Vec2& p, const Vec2& v, double rolling_decel) {
  return addBall(color, p, v, rolling_decel, v, 0.0);  // released rolling, seen at once
}

void World::setFelt(const FeltState& felt) {
  impl_->felt = felt;
  impl_->sloped = felt.g_slope.x() != 0.0 || felt.g_slope.y() != 0.0;
}

int World::addBall(BallColor color, const Vec2& p, const Vec2& v, double rolling_decel, const Vec2& v_spin,
                   double hand_time) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = toB2(p);
  def.linearVelocity = toB2(v);
  def.bullet = true;         // continuous collision against other balls too, not only the arm
  def.fixedRotation = true;  // spin about the vertical axis means nothing for a rolling ball
  def.userData.pointer = balls_.size() + 1;
  b2Body* body = impl_->world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = toB2(impl_->sim.ball.radius);
  b2FixtureDef fd;
  fd.shape = &circle;
  // Density in Box2D's scaled units so the body's mass is the ball's in kilograms.
  const double area_units = kPi * static_cast<double>(circle.m_radius) * static_cast<double>(circle.m_radius);
  fd.density = static_cast<float>(impl_->sim.ball.mass / area_units);
  fd.friction = static_cast<float>(impl_->sim.ball.friction);
  fd.restitution = static_cast<float>(impl_->sim.ball.restitution_ball);
  fd.userData.pointer = kBallFixture;
  body->CreateFixture(&fd);
  impl_->ball_bodies.push_back(body);
  impl_->pending_contacts.push_back(0);
  impl_->rebound_rolling.push_back(false);
  impl_->t_hand_off.push_back(t_ + hand_time);
  impl_->hand_heading.push_back(v.norm() > 0.0 ? std::atan2(v.y(), v.x()) : kPi);
  BallState s;
  s.id = static_cast<int>(balls_.size()) + 1;
  s.color = color;
  s.p = p;
  s.v = v;
  s.v_spin = v_spin;
  s.rolling_decel = rolling_decel;
  balls_.push_back(s);
  return s.id;
}

void World::placeArm(const JointAngles& q) {
  Impl& m = *impl_;
  m.q_now = m.q_next = q;
  if (!m.with_keeper) return;
  const auto p = m.poses(q);
  Impl::place(m.upper, p.upper);
  Impl::place(m.fore, p.fore);
  Impl::place(m.paddle, p.paddle);
}

void World::moveArm(const JointAngles& q_next) { impl_->q_next = q_next; }

void World::step(double dt) {
  Impl& m = *impl_;
  const ShotConfig& shots = m.sim.shots;
  if (m.with_keeper) {
    const auto now = m.poses(m.q_now);
    const auto next = m.poses(m.q_next);
    Impl::drive(m.upper, now.upper, next.upper, dt);
    Impl::drive(m.fore, now.fore, next.fore, dt);
    Impl::drive(m.paddle, now.paddle, next.paddle, dt);
  }
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    BallState& s = balls_[i];
    if (s.fate != BallFate::Rolling && s.fate != BallFate::Stopped) continue;
    b2Body* body = m.ball_bodies[i];
    Vec2 v = fromB2(body->GetLinearVelocity());
    const Vec2 slip = v - s.v_spin;
    const double slip_speed = slip.norm();
    if (slip_speed > 1e-4) {
      // Sliding (after a contact changed v but not the spin): felt friction mu*m*g acts
      // against the slip at the contact point. For a solid sphere (I = 2/5 m R^2) it
      // slows v by a and speeds the spin velocity by 5/2 a, so the slip shrinks at 7/2 a
      // until the ball rolls at (5 v + 2 v_spin) / 7 (angular momentum about the contact).
      const double a = m.sim.ball.sliding_decel;
      const Vec2 dir = slip / slip_speed;
      if (slip_speed <= 3.5 * a * dt) {
        v = (5.0 * v + 2.0 * s.v_spin) / 7.0;
        if (m.sloped) v += m.felt.g_slope * (5.0 / 7.0 * dt);  // rolling from here on (below)
        s.v_spin = v;
      } else {
        v -= dir * (a * dt);
        s.v_spin += dir * (2.5 * a * dt);
        // On a slope gravity's component along the felt acts through the centre: it changes
        // v and not the spin, and the friction above then works on the slip it makes.
        if (m.sloped) v += m.felt.g_slope * dt;
      }
    } else {
      // A rolling ball on a slope: gravity along the felt and the friction that keeps it
      // rolling give a solid sphere 5/7 of g sin(tilt). Before the rolling resistance, so
      // a ball at rest stays at rest while that is below rolling_decel.
      if (m.sloped) v += m.felt.g_slope * (5.0 / 7.0 * dt);
      // Rolling resistance: a constant deceleration against the motion (RoboCup teams'
      // model for golf balls on carpet), applied as a velocity change so it is exact.
      const double speed = v.norm();
      const double dv = s.rolling_decel * dt;
      v = speed <= dv ? Vec2(0.0, 0.0) : Vec2(v * ((speed - dv) / speed));
      s.v_spin = v;
    }
    body->SetLinearVelocity(toB2(v));
  }
  m.world.Step(static_cast<float>(dt), m.sim.velocity_iterations, m.sim.position_iterations);
  m.q_now = m.q_next;
  t_ += dt;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    BallState& s = balls_[i];
    const int began = m.pending_contacts[i];
    s.arm_contacts += began;
    m.pending_contacts[i] = 0;
    if (s.fate != BallFate::Rolling && s.fate != BallFate::Stopped) continue;
    b2Body* body = m.ball_bodies[i];
    const Vec2 prev = s.p;
    s.p = fromB2(body->GetPosition());
    s.v = fromB2(body->GetLinearVelocity());
    if (m.felt.seam && (prev.x() - m.felt.seam_x) * (s.p.x() - m.felt.seam_x) < 0.0) {
      // Crossing the seam: a sideways kick through the centre, so the ball keeps rolling
      // on its new heading (a push at the contact point alone would be undone by the
      // slide that follows: it changes v and the spin in proportion 2 : -5).
      s.v.y() += m.felt.seam_kick;
      s.v_spin.y() += m.felt.seam_kick;
      body->SetLinearVelocity(toB2(s.v));
    }
    if (began > 0) {
      s.p_rebound = s.p;
      s.v_rebound = s.v;  // until it rolls again: then where it really goes
      m.rebound_rolling[i] = false;
    } else if (s.p_rebound && !m.rebound_rolling[i] && (s.v - s.v_spin).norm() < 1e-4) {
      // Sliding friction has brought spin and velocity together: the heading from here on.
      s.v_rebound = s.v;
      m.rebound_rolling[i] = true;
    }
    if (prev.x() > 0.0 && s.p.x() <= 0.0) {
      const double y0 = prev.y() + (s.p.y() - prev.y()) * prev.x() / (prev.x() - s.p.x());
      s.fate = std::abs(y0) <= shots.goal_half_width ? BallFate::Goal : BallFate::Wide;
    } else if (s.p.x() > 10.0 || std::abs(s.p.y()) > 5.0) {
      s.fate = BallFate::Away;
    } else {
      s.fate = s.v.squaredNorm() > 0.0 || s.v_spin.squaredNorm() > 0.0 ? BallFate::Rolling : BallFate::Stopped;
    }
    if (s.fate != BallFate::Rolling && s.fate != BallFate::Stopped) body->SetEnabled(false);
  }
}

bool World::allSettled() const {
  for (const BallState& s : balls_)
    if (s.fate == BallFate::Rolling) return false;
  return true;
}

std::vector<GroundBox> World::armBoxes() const {
  const Impl& m = *impl_;
  std::vector<GroundBox> boxes;
  if (!m.with_keeper) return boxes;
  const auto p = m.poses(m.q_now);
  const double w = m.arm.link_width;
  const double h = m.arm.height;
  auto along = [&](const Pose2& pose, double centre_offset, Vec2 half, double z_min) {
    boxes.push_back({pose.p + unitVector(pose.theta) * centre_offset, pose.theta, half, z_min + h, z_min});
  };
  const double links_z = m.arm.link_clearance;
  along(p.upper, 0.5 * m.arm.upper_length, {0.5 * (m.arm.upper_length + w), 0.5 * w}, links_z);
  along(p.fore, 0.5 * m.arm.fore_length, {0.5 * (m.arm.fore_length + w), 0.5 * w}, links_z);
  along(p.paddle, m.arm.paddle_offset - 0.5 * m.arm.paddle_thickness,
        {0.5 * m.arm.paddle_thickness, 0.5 * m.arm.paddle_width}, 0.0);
  if (m.base) boxes.push_back({{0.0, 0.0}, 0.0, {m.sim.base_half_length, m.sim.base_half_width}, links_z + h, 0.0});
  return boxes;
}

std::vector<GroundBox> World::handBoxes() const {
  const Impl& m = *impl_;
  std::vector<GroundBox> boxes;
  // An adult hand is about 19 cm long and 8.5 cm broad (anthropometric tables); cupped
  // over a golf ball, fingertips on the felt, it covers some 11 x 9 cm and rises 6.5 cm
  // (the ball's 4.3 cm and the back of the hand). The forearm, 7 cm across, leaves it
  // backwards and upwards; as a level box it spans 4-12 cm above the felt over 26 cm [E].
  constexpr double kHandHalfLength = 0.055, kHandHalfWidth = 0.045, kHandTop = 0.065;
  constexpr double kArmHalfLength = 0.13, kArmHalfWidth = 0.035, kArmBottom = 0.04, kArmTop = 0.12;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    const BallState& b = balls_[i];
    if (t_ >= m.t_hand_off[i] || (b.fate != BallFate::Rolling && b.fate != BallFate::Stopped)) continue;
    const double heading = m.hand_heading[i];
    const Vec2 back = -unitVector(heading);  // towards the thrower
    const Vec2 hand = b.p + back * 0.01;     // the palm is a little behind the ball's centre
    // The hand goes with its ball until it lets go (and the forearm with it).
    boxes.push_back({hand, heading, {kHandHalfLength, kHandHalfWidth}, kHandTop, 0.0, BoxSurface::Skin, b.v});
    boxes.push_back({hand + back * (kHandHalfLength + kArmHalfLength), heading, {kArmHalfLength, kArmHalfWidth}, kArmTop,
                     kArmBottom, BoxSurface::Skin, b.v});
  }
  return boxes;
}

std::vector<GroundBox> World::sceneBoxes() const {
  std::vector<GroundBox> boxes = armBoxes();
  const std::vector<GroundBox> hands = handBoxes();
  boxes.insert(boxes.end(), hands.begin(), hands.end());
  return boxes;
}

} // namespace gk
