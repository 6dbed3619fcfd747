#include "gk/planner/intercept.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace gk {
namespace {

/// Seconds after a contact before the paddle is free for the next ball.
constexpr double kContactClear = 0.02;
/// Threats scheduled together: 4! = 24 orders at most.
constexpr std::size_t kMaxScheduled = 4;

} // namespace

double aimFacing(const Vec2& v_in, const Vec2& d_out, double restitution, double max_angle) {
  const double facing_ball = std::atan2(-v_in.y(), -v_in.x());
  if (d_out.squaredNorm() < 1e-12 || v_in.squaredNorm() < 1e-12 || !(max_angle > 0.0)) return facing_ball;
  const Vec2 d = d_out.normalized();
  // 0.5 degree steps: finer than the paddle's own angular error.
  const int n = static_cast<int>(std::ceil(max_angle / degToRad(0.5)));
  double best = facing_ball;
  double best_cos = -2.0;
  for (int k = -n; k <= n; ++k) {
    const double theta = facing_ball + max_angle * static_cast<double>(k) / std::max(1, n);
    const Vec2 normal = unitVector(theta);
    const Vec2 v_out = v_in - (1.0 + restitution) * v_in.dot(normal) * normal;
    // The contact reverses the ball's velocity but not its spin (still v_in's); felt
    // friction then turns the slide into rolling at (5 v_out + 2 v_in) / 7 (docs/physics.md),
    // and that is the direction it goes.
    const Vec2 v_rolled = (5.0 * v_out + 2.0 * v_in) / 7.0;
    if (v_rolled.squaredNorm() < 1e-12) continue;
    const double c = v_rolled.normalized().dot(d);
    if (c > best_cos + 1e-12) {
      best_cos = c;
      best = theta;
    }
  }
  return wrapAngle(best);
}

Vec2 reboundDirection(const ReboundConfig& config, const Vec2& p, const Vec2& origin) {
  Vec2 d{0.0, 0.0};
  switch (config.mode) {
  case ReboundMode::Block:
    return d;
  case ReboundMode::Thrower:
    d = origin - p;
    break;
  case ReboundMode::Away:
    d = p;  // from the goal's centre, the origin of W
    if (d.norm() < 1e-6) d = Vec2(1.0, 0.0);
    break;
  case ReboundMode::Point:
    d = Vec2(config.x, config.y) - p;
    break;
  }
  return d.norm() > 1e-6 ? Vec2(d.normalized()) : Vec2(0.0, 0.0);
}

InterceptPlanner::InterceptPlanner(const PlannerConfig& config, std::shared_ptr<const ReachModel> reach)
    : config_(config), reach_(std::move(reach)) {
  if (!reach_) throw std::invalid_argument("InterceptPlanner: no reach model");
  const ArmConfig& a = reach_->arm();
  max_reach_ = a.upper_length + a.fore_length + a.paddle_offset + config_.intercept.ball_radius;
}

void InterceptPlanner::setReach(std::shared_ptr<const ReachModel> reach, double reach_sigma) {
  if (!reach) throw std::invalid_argument("InterceptPlanner::setReach: no reach model");
  reach_ = std::move(reach);
  reach_sigma_ = std::max(0.0, reach_sigma);
}

bool InterceptPlanner::threatens(const RollingBall& path, double decel_margin) const {
  const std::optional<double> y = path.goalLineY();
  if (!y) return false;
  const InterceptConfig& ic = config_.intercept;
  if (std::abs(*y) > ic.goal_half_width + ic.ball_radius + ic.threat_margin) return false;
  RollingBall slow = path;
  slow.decel = std::max(0.0, path.decel - decel_margin);
  return slow.timeAtX(0.0).has_value();
}

std::vector<Intercept> InterceptPlanner::candidates(const Threat& threat, const JointAngles& q_from,
                                                    double t_start, std::optional<double> margin,
                                                    const JointAngles* w_from) const {
  const double floor_margin = margin.value_or(config_.intercept.time_margin);
  const double sigmas = margin ? 0.0 : config_.intercept.margin_sigmas;
  std::vector<Intercept> out;
  const RollingBall& path = threat.path;
  const InterceptConfig& ic = config_.intercept;
  const Vec2 u = path.direction();
  if (path.speed() <= 1e-9) return out;
  const double t_begin = std::max(t_start, path.t0);
  double s_lo = path.distanceAt(t_begin);
  double s_hi = std::min(path.stopDistance(), path.distanceAt(t_begin + ic.horizon));
  // Only the stretch inside the arm's reach; distances along the line from p0.
  double s_in = 0.0;
  double s_out = 0.0;
  if (!rayCircle(path.p0, u, Circle{Vec2(0.0, 0.0), max_reach_}, s_in, s_out)) return out;
  s_lo = std::max(s_lo, s_in);
  s_hi = std::min(s_hi, s_out);
  // The goal line: past it the ball is in.
  if (u.x() < 0.0) s_hi = std::min(s_hi, -path.p0.x() / u.x());
  if (!(s_hi >= s_lo)) return out;
  const double step = ic.sample_step;
  // Samples on a grid fixed to the path's start, so that they do not slide from frame to frame.
  for (double s = std::ceil(s_lo / step) * step; s <= s_hi + 1e-12; s += step) {
    const std::optional<double> t_s = path.timeAtDistance(s);
    if (!t_s) break;
    const Vec2 p_s = path.p0 + u * s;
    const Vec2 v_s = path.velocity(*t_s);
    const Vec2 d = reboundDirection(config_.rebound, p_s, threat.origin);
    const double facing = aimFacing(v_s.norm() > 1e-9 ? v_s : u, d, config_.rebound.restitution,
                                    degToRad(config_.rebound.max_angle_deg));
    // The ball touches the face's centre when its own centre is one radius in front of it.
    const Pose2 paddle{p_s - unitVector(facing) * ic.ball_radius, facing};
    const std::optional<Reach> r = reach_->reach(q_from, paddle, w_from);
    if (!r) continue;
    Intercept x;
    x.ball_id = threat.id;
    x.paddle = paddle;
    x.p_ball = p_s;
    x.t_ball = *t_s;
    x.t_ready = t_start + ic.command_latency + r->time;
    x.q_goal = r->q_goal;
    double time_margin = floor_margin;
    if (sigmas > 0.0) {
      // Ball there minus paddle there: the arrival time's variance (along-track distance
      // over speed) and the reach time's, independent.
      const double speed = std::max(v_s.norm(), 0.05);
      const double var_ball = threat.along.distanceVariance(*t_s - path.t0) / (speed * speed);
      const double sd_reach = reach_sigma_ * r->time;
      time_margin = std::max(time_margin, sigmas * std::sqrt(var_ball + sd_reach * sd_reach));
    }
    x.in_time = x.t_ready + time_margin <= x.t_ball;
    out.push_back(x);
  }
  return out;
}

double goalMouthProbability(const Vec2& p, const Vec2& v, const Eigen::Matrix4d& P_pv, double half_width) {
  if (!(v.x() < 0.0) || !(p.x() > 0.0)) return 0.0;
  const double y = p.y() - p.x() * v.y() / v.x();
  // d y / d (px, py, vx, vy).
  const Eigen::Vector4d J(-v.y() / v.x(), 1.0, p.x() * v.y() / (v.x() * v.x()), -p.x() / v.x());
  const double var = J.dot(P_pv * J);
  if (!(var > 1e-18)) return std::abs(y) <= half_width ? 1.0 : 0.0;
  const double s = std::sqrt(2.0 * var);
  // Phi((w - y) / sigma) - Phi((-w - y) / sigma), each Phi(x) = erfc(-x / sqrt 2) / 2.
  return std::clamp(0.5 * (std::erfc((-half_width - y) / s) - std::erfc((half_width - y) / s)), 0.0, 1.0);
}

std::optional<Intercept> InterceptPlanner::pick(const std::vector<Intercept>& c, InterceptRule rule,
                                                double after) const {
  const Intercept* best = nullptr;
  for (const Intercept& x : c) {
    if (!x.in_time || x.t_ball <= after) continue;
    if (!best) {
      best = &x;
      if (rule == InterceptRule::EarliestBall) break;  // candidates come in the ball's order
      continue;
    }
    if (x.t_ready < best->t_ready - 1e-9) best = &x;
  }
  if (!best) return std::nullopt;
  return *best;
}

std::optional<Intercept> InterceptPlanner::plan(std::span<const Threat> threats, const JointAngles& q_now,
                                                double t_now, InterceptRule rule, const JointAngles* w_now) {
  schedule_.clear();
  if (threats.empty()) {
    last_.reset();
    return std::nullopt;
  }
  // Soonest at the goal line first; beyond four, the rest wait for the next frame.
  std::vector<std::size_t> order(threats.size());
  std::iota(order.begin(), order.end(), 0);
  const auto crossing = [&](std::size_t i) {
    return threats[i].path.timeAtX(0.0).value_or(threats[i].path.t0 + threats[i].path.stopAfter());
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return crossing(a) < crossing(b); });
  if (order.size() > kMaxScheduled) order.resize(kMaxScheduled);

  std::vector<std::vector<Intercept>> first_candidates(threats.size());
  for (std::size_t i : order) {
    const bool committed = last_ && last_->ball_id == threats[i].id;
    const std::optional<double> margin =
        committed ? std::optional<double>(0.0) : std::nullopt;
    first_candidates[i] = candidates(threats[i], q_now, t_now, margin, w_now);
  }

  std::optional<Intercept> best_first;
  std::vector<ScheduledBall> best_schedule;
  double best_saves = 0.0;
  std::vector<std::size_t> perm = order;
  std::sort(perm.begin(), perm.end());
  do {
    JointAngles q = q_now;
    double t = t_now;
    double saves = 0.0;
    std::optional<Intercept> first;
    std::vector<ScheduledBall> sequence;
    for (std::size_t k = 0; k < perm.size(); ++k) {
      const std::size_t i = perm[k];
      const std::optional<Intercept> x =
          pick(k == 0 ? first_candidates[i] : candidates(threats[i], q, t), rule, t);
      if (!x) continue;
      // A floor so that a ball met counts, however unlikely it is to score.
      saves += std::max(threats[i].on_target, 1e-6);
      if (!first) first = x;
      sequence.push_back(ScheduledBall{x->ball_id, x->t_ball, true});
      q = x->q_goal;
      t = x->t_ball + kContactClear;
    }
    // Saves within 1e-9 are a tie (a sum in another order).
    if (saves > best_saves + 1e-9 ||
        (std::abs(saves - best_saves) <= 1e-9 && saves > 0.0 && first->t_ball < best_first->t_ball)) {
      best_saves = saves;
      best_first = first;
      best_schedule = std::move(sequence);
    }
  } while (perm.size() > 1 && std::next_permutation(perm.begin(), perm.end()));

  std::optional<Intercept> chosen = best_first;
  if (!chosen) {
    // Nothing in time: the least late point of the ball that arrives first.
    for (const Intercept& x : first_candidates[order.front()])
      if (!chosen || x.slack() > chosen->slack()) chosen = x;
    // Nothing in reach any more (the ball is at the paddle, or its path now ends short
    // of the arm): stay where the last plan put the paddle rather than swing through it.
    if (!chosen && last_ &&
        std::any_of(threats.begin(), threats.end(), [&](const Threat& th) { return th.id == last_->ball_id; }))
      chosen = last_;
  } else if (last_ && last_->ball_id == chosen->ball_id) {
    // Hold the point the arm is going to while it is still in time.
    const auto it = std::find_if(threats.begin(), threats.end(), [&](const Threat& th) { return th.id == chosen->ball_id; });
    const std::vector<Intercept>& c = first_candidates[static_cast<std::size_t>(it - threats.begin())];
    const Intercept* held = nullptr;
    const double near = std::max(3.0 * config_.intercept.sample_step, 0.03);
    for (const Intercept& x : c) {
      const double d = (x.p_ball - last_->p_ball).norm();
      if (d <= near && (!held || d < (held->p_ball - last_->p_ball).norm())) held = &x;
    }
    if (held && held->in_time && !(chosen->t_ball < held->t_ball - config_.intercept.hold_time)) chosen = *held;
  }
  last_ = chosen;
  if (chosen) {
    // The held point may differ from the permutation's first; the order stands.
    if (!best_schedule.empty() && best_schedule.front().ball_id == chosen->ball_id) {
      schedule_ = std::move(best_schedule);
      schedule_.front().t_ball = chosen->t_ball;
    } else {
      schedule_ = {ScheduledBall{chosen->ball_id, chosen->t_ball, chosen->in_time}};
    }
  }
  return chosen;
}

} // namespace gk
