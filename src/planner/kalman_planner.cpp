#include "gk/planner/kalman_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gk {
namespace {

/// The ready pose's joint angles, as the controller takes it from all-zero angles.
JointAngles readyJoints(const ArmConfig& arm) {
  const Pose2 ready{Vec2(arm.ready.x, arm.ready.y), degToRad(arm.ready.heading_deg)};
  const TargetSolution s = solvePaddleTarget(arm, JointAngles{}, ready);
  if (s.code != ArmStatusCode::Moving)
    throw std::invalid_argument("planner: the ready pose (arm.ready) is out of the arm's reach, limits or keep-out");
  return s.q;
}

Plan readyPlan(const ArmConfig& arm) {
  return Plan{PlanTarget{Pose2{Vec2(arm.ready.x, arm.ready.y), degToRad(arm.ready.heading_deg)}, 0, 0.0}};
}

/// Seconds after a planned contact before the ball counts as met: timing slack.
constexpr double kAfterContact = 0.01;

/// Seconds past its contact time that the paddle waits for a ball it lost sight of.
constexpr double kLostHold = 0.1;

/// Marks each track with its place in the schedule (TrackSummary::schedule_rank).
void markSchedule(std::vector<TrackSummary>& tracks, const std::vector<ScheduledBall>& schedule) {
  for (std::size_t k = 0; k < schedule.size(); ++k)
    for (TrackSummary& s : tracks)
      if (s.id == schedule[k].ball_id) {
        s.schedule_rank = static_cast<int>(k) + 1;
        s.t_meet = schedule[k].t_ball;
      }
}

Plan planOf(const std::optional<Intercept>& x) {
  if (!x) return {};
  return Plan{PlanTarget{x->paddle, x->ball_id, x->t_ball}};
}

} // namespace

KalmanPlanner::KalmanPlanner(const PlannerConfig& config, const ArmConfig& arm, std::shared_ptr<const ReachModel> reach)
    : config_(config), arm_(arm), tracker_(config.tracker, config.filter), intercept_(config, reach),
      q_ready_(readyJoints(arm)), arm_state_{q_ready_}, datasheet_(reach), reach_(reach),
      learner_(arm, config.reach_learning) {
  if (config_.reach_learning.enabled) intercept_.setReach(reach_, reachSigma());
}

double KalmanPlanner::reachSigma() const {
  if (!config_.reach_learning.enabled) return 0.0;
  double s = 0.0;
  for (int j = 0; j < 3; ++j) s = std::max(s, learner_.estimate(j).speed_sigma / learner_.estimate(j).speed_scale);
  return s;
}

void KalmanPlanner::retime() {
  const std::array<ServoPlantError, 3>& have = reach_->plant();
  std::array<ServoPlantError, 3> want = learner_.plant();
  const double th = config_.reach_learning.retime_threshold;
  bool moved = false;
  for (std::size_t j = 0; j < 3; ++j) {
    const bool joint_moved = std::abs(want[j].speed_scale / have[j].speed_scale - 1.0) > th ||
                             std::abs(want[j].acceleration_scale / have[j].acceleration_scale - 1.0) > th;
    if (!joint_moved) want[j] = have[j];  // only the joints that moved are retimed
    moved = moved || joint_moved;
  }
  if (moved) reach_ = std::make_shared<const ReachModel>(datasheet_->retimed(want));
  intercept_.setReach(reach_, reachSigma());
}

void KalmanPlanner::learntServos(const ServoLearner& learner, std::shared_ptr<const ReachModel> timed) {
  if (!config_.reach_learning.enabled) return;
  learner_ = learner;
  if (timed) reach_ = std::move(timed);
  retime();
}

void ArmEstimate::report(const JointAngles& q_present, double t_now) {
  const double dt = t_now - t;
  w = t >= 0.0 && dt > 1e-6 && dt <= 0.1
          ? JointAngles{(q_present.shoulder - q.shoulder) / dt, (q_present.elbow - q.elbow) / dt,
                        (q_present.wrist - q.wrist) / dt}
          : JointAngles{};
  q = q_present;
  t = t_now;
}

void KalmanPlanner::armState(const JointAngles& q_present, double t) {
  arm_state_.report(q_present, t);
  if (!config_.reach_learning.enabled) return;
  learner_.observe(q_present, t);
  retime();
}

void KalmanPlanner::reset() {
  tracker_.reset();
  intercept_.reset();
  threats_.clear();
  last_.reset();
  met_.clear();
  arm_state_ = ArmEstimate{q_ready_};
}

Plan KalmanPlanner::update(const DetectionFrame& frame, double now) {
  const Plan plan = decide(frame, now);
  if (config_.reach_learning.enabled && plan.target)
    learner_.goal(plan.target->ball_id == 0 || !last_ ? q_ready_ : last_->q_goal, now);
  return plan;
}

Plan KalmanPlanner::decide(const DetectionFrame& frame, double now) {
  tracker_.update(frame, now);
  // The ball met last is dealt with once its contact time, as last predicted from its
  // latest detections, is past: the paddle was there then, and whether it bounced off or
  // slipped by, the arm is free for the next ball. (Waiting for a frame taken after the
  // contact would cost the camera's latency, 40 ms, on every second ball.)
  if (last_ && now > last_->t_ball + kAfterContact) {
    for (const FilteredBall& b : tracker_.balls())
      if (b.id == last_->ball_id && std::find(met_.begin(), met_.end(), b.id) == met_.end()) met_.push_back(b.id);
  }
  std::erase_if(met_, [&](int id) {
    return std::none_of(tracker_.balls().begin(), tracker_.balls().end(), [&](const FilteredBall& b) { return b.id == id; });
  });
  threats_.clear();
  for (const FilteredBall& b : tracker_.balls()) {
    if (!tracker_.confirmed(b) || !tracker_.moving(b)) continue;
    if (std::find(met_.begin(), met_.end(), b.id) != met_.end()) continue;
    // Two standard deviations off its deceleration: a slow ball that may just reach the
    // line counts, and the paddle is in place for the ball arriving as soon as it may.
    RollingBall path = b.filter->ball();
    const double decel_sigma = std::sqrt(std::max(0.0, b.filter->covariance()(4, 4)));
    path.decel = std::max(0.0, path.decel - 2.0 * decel_sigma);
    if (!intercept_.threatens(path)) continue;
    // The filter's along-track covariance at its time, for the margin (state px py vx vy a).
    const auto& P = b.filter->covariance();
    const Vec2 u = path.direction();
    const auto quad = [&](int i, int k) {  // u' P_ik u over the 2x2 blocks i, k in {0 (p), 2 (v)}
      return u.x() * (P(i, k) * u.x() + P(i, k + 1) * u.y()) + u.y() * (P(i + 1, k) * u.x() + P(i + 1, k + 1) * u.y());
    };
    AlongTrackCovariance along;
    along.ss = quad(0, 0);
    along.sv = quad(0, 2);
    along.vv = quad(2, 2);
    along.sa = u.x() * P(0, 4) + u.y() * P(1, 4);
    along.va = u.x() * P(2, 4) + u.y() * P(3, 4);
    along.aa = P(4, 4);
    // Its chance of scoring, from the filter's position and velocity covariance: a ball
    // heading near a post is worth less to the schedule than one heading in.
    const double on_target =
        goalMouthProbability(path.p0, path.v0, P.topLeftCorner<4, 4>(), config_.intercept.goal_half_width);
    threats_.push_back(Threat{b.id, path, b.p_first, along, on_target});
  }
  if (threats_.empty()) {
    // A ball lost while the paddle waits for it (hidden behind the arm, as the camera
    // behind the goal sees it near the paddle) is still coming: hold until it is due.
    if (last_ && now <= last_->t_ball + kLostHold &&
        std::find(met_.begin(), met_.end(), last_->ball_id) == met_.end()) {
      const auto& balls = tracker_.balls();
      const bool gone = std::none_of(balls.begin(), balls.end(), [&](const FilteredBall& b) {
        return b.id == last_->ball_id && tracker_.confirmed(b);
      });
      if (gone) return planOf(last_);
    }
    last_.reset();
    intercept_.reset();
    return readyPlan(arm_);
  }
  const InterceptRule rule =
      config_.intercept.choice == InterceptChoice::Earliest ? InterceptRule::EarliestBall : InterceptRule::SoonestArm;
  const std::optional<Intercept> x = intercept_.plan(threats_, arm_state_.q, now, rule, &arm_state_.w);
  last_ = x;
  if (!x) return readyPlan(arm_);
  return planOf(x);
}

std::vector<TrackSummary> KalmanPlanner::tracks() const {
  std::vector<TrackSummary> out;
  for (const FilteredBall& b : tracker_.balls()) {
    TrackSummary s;
    s.id = b.id;
    s.color = b.color;
    s.odds = b.odds;
    s.confirmed = tracker_.confirmed(b);
    s.t = b.t_last;
    s.p = b.p_last;
    if (b.filter) {
      s.t = b.filter->time();
      s.p = b.filter->position();
      s.v = b.filter->velocity();
      s.decel = b.filter->decel();
      if (tracker_.moving(b)) s.goal_line_y = b.filter->ball().goalLineY();
    }
    out.push_back(s);
  }
  markSchedule(out, intercept_.schedule());
  return out;
}

OraclePlanner::OraclePlanner(const PlannerConfig& config, const ArmConfig& arm, std::shared_ptr<const ReachModel> reach)
    : config_(config), intercept_(config, std::move(reach)), q_ready_(readyJoints(arm)), arm_state_{q_ready_},
      ready_{Vec2(arm.ready.x, arm.ready.y), degToRad(arm.ready.heading_deg)} {}

void OraclePlanner::armState(const JointAngles& q_present, double t) { arm_state_.report(q_present, t); }

void OraclePlanner::reset() {
  balls_.clear();
  done_.clear();
  plan_.reset();
  intercept_.reset();
  arm_state_ = ArmEstimate{q_ready_};
}

void OraclePlanner::replan(double now) {
  std::vector<Threat> threats;
  for (const BallTruth& b : balls_) {
    if (std::find(done_.begin(), done_.end(), b.id) != done_.end()) continue;
    if (!intercept_.threatens(b.path)) continue;
    // A ball whose path has already crossed the line is past saving.
    const std::optional<double> t_line = b.path.timeAtX(0.0);
    if (t_line && *t_line < now) continue;
    threats.push_back(Threat{b.id, b.path, b.path.p0, {}});
  }
  plan_ = intercept_.plan(threats, arm_state_.q, now, InterceptRule::SoonestArm, &arm_state_.w);
}

Plan OraclePlanner::current() const {
  if (!plan_) return Plan{PlanTarget{ready_, 0, 0.0}};
  return planOf(plan_);
}

Plan OraclePlanner::onTruth(const BallTruth& ball, double now) {
  // A ball it already knows has a new true path (it slid, the felt curved it, it was hit).
  const auto known = std::find_if(balls_.begin(), balls_.end(), [&](const BallTruth& b) { return b.id == ball.id; });
  if (known != balls_.end()) *known = ball;
  else balls_.push_back(ball);
  replan(now);
  return current();
}

Plan OraclePlanner::update(const DetectionFrame& /*frame*/, double now) {
  // Once the planned contact is past, that ball is dealt with (or lost): the next one.
  if (plan_ && now > plan_->t_ball + 0.02) {
    done_.push_back(plan_->ball_id);
    replan(now);
  }
  return current();
}

std::vector<TrackSummary> OraclePlanner::tracks() const {
  std::vector<TrackSummary> out;
  for (const BallTruth& b : balls_) {
    TrackSummary s;
    s.id = b.id;
    s.color = b.color;
    s.confirmed = true;
    s.t = b.path.t0;
    s.p = b.path.p0;
    s.v = b.path.v0;
    s.decel = b.path.decel;
    s.goal_line_y = b.path.goalLineY();
    out.push_back(s);
  }
  markSchedule(out, intercept_.schedule());
  return out;
}

} // namespace gk
