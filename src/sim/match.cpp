#include "gk/sim/match.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <stdexcept>
#include <tuple>

#include "gk/arm/controller.hpp"
#include "gk/planner/intercept.hpp"
#include "gk/planner/kalman_tracker.hpp"
#include "gk/planner/planner.hpp"
#include "gk/planner/seed_planner.hpp"
#include "gk/planner/tracker.hpp"
#include "gk/sim/camera_model.hpp"
#include "gk/sim/capture_worker.hpp"
#include "gk/sim/rgbd_camera.hpp"
#include "gk/drivers/dynamixel/emulated_arm_bus.hpp"
#include "gk/sim/sim_servo_bus.hpp"
#include "gk/sim/model_error.hpp"
#include "gk/sim/timing.hpp"

namespace gk {
namespace {

struct CameraSlot {
  std::unique_ptr<SimCamera> camera;
  std::optional<FramePipeline> pipeline; ///< Latency, stalls, lost frames, timestamp errors.
  double period = 0.0;       ///< Seconds between exposures.
  double t_next_frame = 0.0; ///< Seconds, next mid-exposure.
  std::int64_t frame_number = 0;
};

// One simulated camera per configured camera, each with its own random stream and a
// random phase: cameras run free of the shots and of each other.
std::vector<CameraSlot> makeCameras(const Config& c, const TruePlant& plant, int shot) {
  std::vector<const CameraConfig*> configs{&c.camera};
  for (const CameraConfig& extra : c.extra_cameras) configs.push_back(&extra);
  std::vector<CameraSlot> slots;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const CameraConfig& cam = *configs[k];
    Rng rng = shotRng(c.sim.seed, shot, ShotStream::FirstCamera, k);
    CameraSlot slot;
    slot.period = 1.0 / cam.rate;
    slot.t_next_frame = rng.uniform(0.0, slot.period);
    slot.pipeline.emplace(c.sim.timing, cam.latency, shotRng(c.sim.seed, shot, ShotStream::FirstPipeline, k));
    switch (c.sim.sensor) {
    case SensorKind::Detections:
      slot.camera = std::make_unique<DetectionCamera>(cam, c.vision, c.sim, rng, &plant.cameras[k]);
      break;
    case SensorKind::Rgbd:
      slot.camera = std::make_unique<RgbdCamera>(cam, c.vision, c.sim, rng, &plant.cameras[k]);
      break;
    }
    slots.push_back(std::move(slot));
  }
  return slots;
}

std::unique_ptr<SimulatedServoBus> makeServoBus(const Config& c, const TruePlant& plant) {
  std::unique_ptr<SimulatedServoBus> bus;
  switch (c.sim.servo_bus) {
  case ServoBusKind::Emulated:
    bus = std::make_unique<dxl::EmulatedArmBus>(c.arm);
    break;
  case ServoBusKind::Direct:
    bus = std::make_unique<SimServoBus>(c.arm);
    break;
  }
  bus->setPlantError(plant.servos);
  return bus;
}

/// Whether camera `cam` exposes a frame by t_after (seconds); if so its frame number,
/// and the slot moves on to its next exposure.
std::optional<std::int64_t> dueExposure(CameraSlot& cam, double t_after) {
  if (t_after + 1e-9 < cam.t_next_frame) return std::nullopt;
  cam.t_next_frame += cam.period;
  return cam.frame_number++;
}

struct Clock {
  double dt;
  long step = 0;
  double now() const { return static_cast<double>(step) * dt; }
};

/// Puts every ball due by t in play; `planner` (the keeper's run only) is told the truth,
/// which only the oracle uses, and its answer replaces `target` when it has one.
void releaseDue(World& world, const Shot& shot, std::size_t& released, double t, Planner* planner = nullptr,
                std::optional<Pose2>* target = nullptr, std::map<int, double>* t_in_view = nullptr) {
  while (released < shot.balls.size() && shot.balls[released].t_release <= t + 1e-12) {
    const BallRelease& b = shot.balls[released];
    const int id = throwBall(world, b);
    ++released;
    if (t_in_view) (*t_in_view)[id] = t + b.hand_time;  // s: the hand leaves it
    if (!planner) continue;
    const Plan plan = planner->onTruth(BallTruth{id, b.color, RollingBall{t, b.p0, b.v0, b.rolling_decel}}, t);
    if (plan.target) *target = plan.target->paddle;
  }
}

} // namespace

void prepareWorld(World& world, const Shot& shot) {
  world.setFelt(shot.felt);
  for (const LyingBall& l : shot.lying) world.addBall(l.color, l.p, Vec2(0.0, 0.0), l.rolling_decel);
}

int throwBall(World& world, const BallRelease& b) {
  return world.addBall(b.color, b.p0, b.v0, b.rolling_decel, b.v_spin0(), b.hand_time);
}

std::vector<BallFate> runUnguarded(const Config& config, const Shot& shot) {
  World world(config.sim, config.arm, false);
  prepareWorld(world, shot);
  Clock clock{config.sim.physics_dt};
  std::size_t released = 0;
  while (clock.now() < config.sim.shots.max_duration) {
    releaseDue(world, shot, released, clock.now());
    world.step(clock.dt);
    ++clock.step;
    if (released == shot.balls.size() && world.allSettled()) break;
  }
  std::vector<BallFate> fates;
  for (std::size_t i = shot.lying.size(); i < world.balls().size(); ++i) fates.push_back(world.balls()[i].fate);
  fates.resize(shot.balls.size(), BallFate::Rolling);
  return fates;
}

std::vector<LyingOutcome> lyingOutcomes(const Shot& shot, const World& world) {
  std::vector<LyingOutcome> result;
  for (std::size_t k = 0; k < shot.lying.size(); ++k) {
    LyingOutcome o;
    o.ball = shot.lying[k];
    o.fate = world.balls()[k].fate;
    o.p_final = world.balls()[k].p;
    result.push_back(o);
  }
  return result;
}

std::vector<BallOutcome> scoreShot(const Config& c, const Shot& shot, const std::vector<BallFate>& unguarded,
                                   const World& world) {
  std::vector<BallOutcome> result;
  const std::size_t first = shot.lying.size();  // the world's balls before it lay on the pitch
  for (std::size_t i = 0; i < shot.balls.size(); ++i) {
    BallOutcome o;
    o.release = shot.balls[i];
    o.fate_unguarded = unguarded[i];
    o.on_target = unguarded[i] == BallFate::Goal;
    if (first + i < world.balls().size()) {
      const BallState& b = world.balls()[first + i];
      o.fate = b.fate;
      o.arm_contacts = b.arm_contacts;
      o.p_final = b.p;
      if (b.v_rebound && b.p_rebound && b.v_rebound->norm() > 1e-6) {
        o.rebound_heading = std::atan2(b.v_rebound->y(), b.v_rebound->x());
        const Vec2 want = reboundDirection(c.planner.rebound, *b.p_rebound, shot.balls[i].p0);
        if (want.norm() > 0.5) o.aim_error = wrapAngle(*o.rebound_heading - std::atan2(want.y(), want.x()));
      }
    }
    result.push_back(o);
  }
  return result;
}

MatchRunner::MatchRunner(const Config& config) : config_(config) {
  validate(config_);
  // The loop takes at most one camera frame and one control cycle per physics step.
  const double max_rate = 1.0 / config_.sim.physics_dt;
  std::vector<std::pair<std::string, const CameraConfig*>> cameras{{"camera", &config_.camera}};
  for (std::size_t k = 0; k < config_.extra_cameras.size(); ++k)
    cameras.emplace_back("extra_cameras[" + std::to_string(k) + "]", &config_.extra_cameras[k]);
  for (const auto& [key, cam] : cameras) {
    if (cam->rate > max_rate + 1e-9)
      throw ConfigError(key + ".rate: " + std::to_string(cam->rate) + " Hz is faster than the physics step (sim.physics_dt " +
                        std::to_string(config_.sim.physics_dt) + " s) can sample");
  }
  if (config_.arm.control_rate > max_rate + 1e-9)
    throw ConfigError("arm.control_rate: " + std::to_string(config_.arm.control_rate) +
                      " Hz is faster than the physics step (sim.physics_dt " + std::to_string(config_.sim.physics_dt) +
                      " s) can run");
  try {
    (void)makeShot(config_.sim, config_.camera, config_.vision, config_.sim.seed, 0, lyingKeepClear(config_.arm, config_.sim.ball));
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  SimServoBus bus(config_.arm);
  ArmController controller(config_.arm, bus);
  if (!controller.readyAngles())
    throw ConfigError("arm.ready: the ready pose (" + std::to_string(config_.arm.ready.x) + ", " +
                      std::to_string(config_.arm.ready.y) + ") m is out of the arm's reach or joint limits");
  plant_ = drawTruePlant(config_);
  // The oracle knows the robot as it truly is (its servos under sim.model_error), so that its
  // figure bounds what a planner could do; every other planner has the datasheet's.
  reach_ = config_.planner.kind == PlannerKind::Oracle
               ? std::make_shared<const ReachModel>(config_.arm, degToRad(config_.planner.intercept.reach_tolerance_deg),
                                                    plant_.servos)
               : makeReachModel(config_.planner, config_.arm);
  (void)makePlanner(config_.planner, config_.arm, reach_);
  if (config_.planner.kind == PlannerKind::Kalman && config_.planner.reach_learning.enabled &&
      config_.sim.arm_warmup_moves > 0) {
    auto learner = std::make_shared<ServoLearner>(config_.arm, config_.planner.reach_learning);
    warmUpArm(config_, plant_, *learner);
    learnt_reach_ = std::make_shared<const ReachModel>(reach_->retimed(learner->plant()));
    learnt_ = std::move(learner);
  }
}

void MatchRunner::warmUpArm(const Config& c, const TruePlant& plant, ServoLearner& learner) {
  const std::unique_ptr<SimulatedServoBus> bus = makeServoBus(c, plant);
  ArmController controller(c.arm, *bus);
  const JointAngles q_ready = *controller.readyAngles();
  bus->reset(q_ready);
  const Pose2 ready{Vec2(c.arm.ready.x, c.arm.ready.y), degToRad(c.arm.ready.heading_deg)};
  // Out to either post and a third of the way, and back to the ready pose each time: the
  // moves a keeper makes.
  const double y_post = c.planner.intercept.goal_half_width;
  const double ys[] = {y_post, -y_post, y_post / 3.0, -y_post / 3.0};
  const double control_period = 1.0 / c.arm.control_rate;
  constexpr double kMoveTime = 0.5;  // seconds per move: every one settles
  double t = 0.0;
  double t_next_control = 0.0;
  for (int m = 0; m < 2 * c.sim.arm_warmup_moves; ++m) {
    const Pose2 target = m % 2 == 1 ? ready : Pose2{Vec2(c.arm.ready.x, ys[(m / 2) % 4]), 0.0};
    const double t_end = t + kMoveTime;
    while (t < t_end) {
      if (t + 1e-9 >= t_next_control) {
        bus->setTime(t);
        const ArmStatus status = controller.cycle(target);
        if (status.code == ArmStatusCode::Moving) learner.goal(status.q_goal, t);
        learner.observe(status.q_present, t);
        t_next_control += control_period;
      }
      bus->setTime(t);
      bus->step(c.sim.physics_dt);
      t += c.sim.physics_dt;
    }
  }
}

ShotResult MatchRunner::runShot(int index) const { return run(index, false); }

ShotResult MatchRunner::runShotRealTime(int index) const { return run(index, true); }

ShotResult MatchRunner::run(int index, bool real_time) const {
  const Config& c = config_;
  const Shot shot = makeShot(c.sim, c.camera, c.vision, c.sim.seed, index, lyingKeepClear(c.arm, c.sim.ball));
  ShotResult result;
  result.index = index;
  const std::vector<BallFate> unguarded = runUnguarded(c, shot);

  World world(c.sim, c.arm, true);
  prepareWorld(world, shot);
  const std::unique_ptr<SimulatedServoBus> bus_ptr = makeServoBus(c, plant_);
  SimulatedServoBus& bus = *bus_ptr;
  ArmController controller(c.arm, bus);
  const JointAngles q_ready = *controller.readyAngles();
  bus.reset(q_ready);
  world.placeArm(q_ready);
  auto planner = makePlanner(c.planner, c.arm, reach_);
  if (learnt_) planner->learntServos(*learnt_, learnt_reach_);
  std::vector<CameraSlot> cameras = makeCameras(c, plant_, index);
  const double control_period = 1.0 / c.arm.control_rate;
  double t_next_control = 0.0;
  // Frames on their way to the planner, ordered by delivery time, then camera, then frame number.
  std::map<std::tuple<double, std::size_t, std::int64_t>, DetectionFrame> in_flight;
  // Real time: the pipeline's verdict on each frame a capture thread is working on, by camera and frame number.
  std::map<std::pair<std::size_t, std::int64_t>, FrameDelivery> pending;
  std::optional<Pose2> target;
  // sim.oracle_sight first_sight: the oracle is told of a thrown ball only from the delivery
  // of the first frame exposed after the hand left it (not at release).
  const bool oracle = c.planner.kind == PlannerKind::Oracle;
  const bool sighted = oracle && c.sim.oracle_sight == OracleSight::FirstSight;
  std::map<int, double> t_in_view;  // thrown ball id -> s, when the thrower's hand leaves it
  std::map<int, double> t_sight;    // thrown ball id -> s, delivery of the first frame exposed after

  Clock clock{c.sim.physics_dt};
  std::size_t released = 0;
  constexpr double kEps = 1e-9;
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<CaptureWorker<DetectionFrame>>> workers;
  if (real_time)
    for (CameraSlot& cam : cameras)
      workers.push_back(std::make_unique<CaptureWorker<DetectionFrame>>(
          [&cam](const Scene& scene, double t, std::int64_t n) { return cam.camera->capture(scene, t, n); }, wall_start));
  while (clock.now() < c.sim.shots.max_duration) {
    const double t = clock.now();
    if (real_time) {
      std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                     std::chrono::duration<double>(t)));
      for (std::size_t k = 0; k < workers.size(); ++k) {
        for (CaptureWorker<DetectionFrame>::Done& d : workers[k]->collect()) {
          result.stats.max_processing = std::max(result.stats.max_processing, d.processing);
          const std::int64_t n = d.frame.frame_number;
          const auto it = pending.find({k, n});
          if (it == pending.end()) continue;  // never submitted: cannot happen, and must not crash
          const FrameDelivery delivery = it->second;
          pending.erase(it);
          d.frame.t_exposure += delivery.timestamp_error;
          in_flight.emplace(std::tuple{std::max(delivery.t_deliver, d.t_done), k, n}, std::move(d.frame));
        }
      }
    }
    if (sighted)
      releaseDue(world, shot, released, t, nullptr, nullptr, &t_in_view);
    else
      releaseDue(world, shot, released, t, planner.get(), &target);
    while (!in_flight.empty() && std::get<0>(in_flight.begin()->first) <= t + kEps) {
      const DetectionFrame& frame = in_flight.begin()->second;
      ++result.stats.frames;
      result.stats.detections += static_cast<int>(frame.balls.size());
      // The oracle is the limit: it is told every ball's true state now, not only at its
      // release, so that a slide, a sloping felt, a seam or a collision does not fool it.
      // Sighted, a thrown ball only once a frame that shows it has arrived (lying balls are
      // in view from the start).
      if (oracle)
        for (const BallState& b : world.balls()) {
          if (b.fate != BallFate::Rolling || b.v.norm() <= 1e-6) continue;
          if (sighted && t_in_view.count(b.id)) {
            const auto seen = t_sight.find(b.id);
            if (seen == t_sight.end() || seen->second > t + kEps) continue;
          }
          (void)planner->onTruth(BallTruth{b.id, b.color, RollingBall{t, b.p, b.v, b.rolling_decel}}, t);
        }
      const Plan plan = planner->update(frame, t);
      if (plan.target) {
        ++result.stats.plans;
        if (plan.target->ball_id != 0 && !result.stats.first_intercept) result.stats.first_intercept = t;
        target = plan.target->paddle;
      } else {
        target.reset();
      }
      in_flight.erase(in_flight.begin());
    }
    if (t + kEps >= t_next_control) {
      bus.setTime(t);
      const ArmStatus status = controller.cycle(target);
      planner->armState(status.q_present, t);
      if (status.code == ArmStatusCode::Unreachable || status.code == ArmStatusCode::JointLimit ||
          status.code == ArmStatusCode::KeepOut)
        ++result.stats.unreachable;
      t_next_control += control_period;
    }
    bus.setTime(t);
    bus.step(clock.dt);
    world.moveArm(bus.truePositions());
    world.step(clock.dt);
    ++clock.step;
    const double t_after = clock.now();
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      CameraSlot& cam = cameras[k];
      const std::optional<std::int64_t> due = dueExposure(cam, t_after);
      if (!due) continue;
      const std::int64_t n = *due;
      const FrameDelivery delivery = cam.pipeline->next(t_after);
      if (delivery.lost) {
        ++result.stats.frames_lost;
        continue;
      }
      if (sighted)
        for (const auto& [id, t_view] : t_in_view)
          if (t_after + kEps >= t_view) {
            const auto [it, fresh] = t_sight.try_emplace(id, delivery.t_deliver);
            if (!fresh) it->second = std::min(it->second, delivery.t_deliver);
          }
      if (real_time) {
        if (!workers[k]->submit(world.balls(), world.sceneBoxes(), c.sim.ball.radius, t_after, n))
          ++result.stats.frames_dropped;
        else
          pending.emplace(std::pair{k, n}, delivery);
        continue;
      }
      Scene scene{&world.balls(), world.sceneBoxes(), c.sim.ball.radius};
      DetectionFrame frame = cam.camera->capture(scene, t_after, n);
      frame.t_exposure += delivery.timestamp_error;
      in_flight.emplace(std::tuple{delivery.t_deliver, k, n}, std::move(frame));
    }
    if (released == shot.balls.size() && world.allSettled()) break;
  }
  result.stats.duration = clock.now();
  result.balls = scoreShot(c, shot, unguarded, world);
  result.lying = lyingOutcomes(shot, world);
  return result;
}

} // namespace gk

namespace gk {

PredictionTrace MatchRunner::tracePrediction(int index) const {
  const Config& c = config_;
  const Shot shot = makeShot(c.sim, c.camera, c.vision, c.sim.seed, index, lyingKeepClear(c.arm, c.sim.ball));
  PredictionTrace trace;
  trace.release = shot.balls.front();
  const BallColor color = trace.release.color;
  World world(c.sim, c.arm, false);
  prepareWorld(world, shot);
  const std::size_t first = shot.lying.size();  // world ball of the shot's first thrown ball
  std::vector<CameraSlot> cameras = makeCameras(c, plant_, index);
  Tracker seed(c.planner.tracker);
  KalmanTracker kalman(c.planner.tracker, c.planner.filter);
  std::map<std::tuple<double, std::size_t, std::int64_t>, DetectionFrame> in_flight;
  Clock clock{c.sim.physics_dt};
  std::size_t released = 0;
  constexpr double kEps = 1e-9;
  while (clock.now() < c.sim.shots.max_duration) {
    const double t = clock.now();
    releaseDue(world, shot, released, t);
    while (!in_flight.empty() && std::get<0>(in_flight.begin()->first) <= t + kEps) {
      const DetectionFrame& frame = in_flight.begin()->second;
      seed.update(frame);
      kalman.update(frame, t);
      PredictionTrace::Sample sample;
      sample.t = t;
      // The confirmed track of the ball's colour nearest where the thrown ball truly is now
      // (not the one seen most often: a lying ball of its colour is seen from the first
      // frame, while the thrown one is still under the hand).
      const Vec2 p_true = world.balls().size() > first ? world.balls()[first].p : shot.balls.front().p0;
      // Metres: a track farther than this from the ball is another ball's (or none yet).
      constexpr double kSameBall = 0.3;
      double best = kSameBall;
      for (const TrackSummary& s : seedTracks(seed)) {
        if (s.color != color || !s.confirmed) continue;
        const double d = (s.p + s.v * (t - s.t) - p_true).norm();
        if (d < best) {
          best = d;
          sample.y_seed = s.goal_line_y;
        }
      }
      best = kSameBall;
      for (const FilteredBall& b : kalman.balls()) {
        if (b.color != color || !kalman.confirmed(b) || !kalman.moving(b)) continue;
        const double d = (b.filter->ball().position(t) - p_true).norm();
        if (d < best) {
          best = d;
          sample.y_kalman = b.filter->ball().goalLineY();
        }
      }
      trace.samples.push_back(sample);
      in_flight.erase(in_flight.begin());
    }
    const Vec2 before = world.balls().size() <= first ? Vec2(0.0, 0.0) : world.balls()[first].p;
    world.step(clock.dt);
    ++clock.step;
    if (!trace.crossed && world.balls().size() > first) {
      const BallState& b = world.balls()[first];
      if ((b.fate == BallFate::Goal || b.fate == BallFate::Wide) && before.x() > 0.0) {
        const double f = before.x() / (before.x() - b.p.x());
        trace.crossed = true;
        trace.t_cross = clock.now() - clock.dt * (1.0 - f);
        trace.y_cross = before.y() + f * (b.p.y() - before.y());
      }
    }
    const double t_after = clock.now();
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      CameraSlot& cam = cameras[k];
      const std::optional<std::int64_t> due = dueExposure(cam, t_after);
      if (!due) continue;
      const std::int64_t n = *due;
      const FrameDelivery delivery = cam.pipeline->next(t_after);
      if (delivery.lost) continue;
      Scene scene{&world.balls(), world.handBoxes(), c.sim.ball.radius};
      DetectionFrame frame = cam.camera->capture(scene, t_after, n);
      frame.t_exposure += delivery.timestamp_error;
      in_flight.emplace(std::tuple{delivery.t_deliver, k, n}, std::move(frame));
    }
    if (trace.crossed || (released == shot.balls.size() && world.allSettled())) break;
  }
  return trace;
}

} // namespace gk
