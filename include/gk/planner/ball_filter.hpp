#pragma once
/// The extended Kalman filter of one rolling ball (frame W, SI units): state
/// x = [px, py, vx, vy, a], the ball decelerating at a >= 0 along its velocity (RollingBall),
/// measurements the detected centre's ground-plane position with the detection's covariance.
/// Two motion models share that state in an interacting multiple model (Blom and
/// Bar-Shalom 1988): the rolling one (filter.accel_noise, decel_noise) and a manoeuvring
/// one (filter.manoeuvre_*) for a ball still sliding, hit, bounced or spun. Each keeps
/// its own estimate; their probabilities follow how well each predicted the detections,
/// so the filter is as smooth as the roll allows and as quick as a hit demands.
#include <array>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "gk/planner/ball_model.hpp"
#include "gk/planner/config.hpp"

namespace gk {

using Mat2 = Eigen::Matrix2d;

class BallFilter {
public:
  using State = Eigen::Matrix<double, 5, 1>;
  using Covariance = Eigen::Matrix<double, 5, 5>;

  /// Starts from two detections (t1 < t2, seconds; positions in metres, covariances in m^2):
  /// position the second, velocity their difference over dt with the covariance that
  /// follows from theirs, deceleration the configured prior. The report's filter failed
  /// for want of such a start; a guess of zero speed with a small covariance never recovers.
  /// `decel_prior` (m/s^2) replaces config.decel_prior when given (a prior learnt from
  /// the balls before). Throws std::invalid_argument unless t2 > t1.
  static BallFilter fromTwo(const FilterConfig& config, double t1, const Vec2& p1, const Mat2& R1, double t2,
                            const Vec2& p2, const Mat2& R2, std::optional<double> decel_prior = std::nullopt);

  /// Starts from a given state and covariance at time t (seconds).
  BallFilter(const FilterConfig& config, double t, const State& x, const Covariance& P);

  /// Moves the estimate to time t (seconds); an earlier t runs the model backwards (a late
  /// frame from a second camera), with process noise for the time crossed either way.
  void predict(double t);
  /// Squared Mahalanobis distance of a measurement at the current time.
  double mahalanobis2(const Vec2& z, const Mat2& R) const;
  /// Folds in a measurement z (metres) with covariance R (m^2) at the current time.
  void update(const Vec2& z, const Mat2& R);

  double time() const { return t_; }          ///< Seconds, the time the estimate holds for.
  /// The combined estimate (the models' mixture moments).
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  /// m/s^2 and (m/s^2)^2: the rolling model's own deceleration and its variance, what the
  /// ball tells of the surface (the mixture's includes the manoeuvring model's wide one).
  double rollingDecel() const { return xm_[0](4); }
  double rollingDecelVariance() const { return Pm_[0](4, 4); }
  /// Probability of the manoeuvring model (0 with filter.manoeuvre_accel_noise = 0).
  double manoeuvreProbability() const { return models_ == 2 ? mu_[1] : 0.0; }
  /// Squared Mahalanobis distance of the velocity from rest, v' P_vv^-1 v: how surely the
  /// ball moves (about 2 for a ball at rest, a chi-square with 2 dof; infinite for a
  /// velocity known exactly and not zero).
  double speedChi2() const;
  Vec2 position() const { return x_.head<2>(); }   ///< Metres.
  Vec2 velocity() const { return x_.segment<2>(2); } ///< m/s.
  double decel() const { return x_(4); }           ///< m/s^2.
  /// The estimate as a path to predict along.
  RollingBall ball() const { return {t_, position(), velocity(), std::max(0.0, decel())}; }

  /// The motion model over dt seconds (either sign) and its Jacobian (except in the step in
  /// which the ball stops, where the velocity rows stay the identity); exposed for tests.
  static State propagate(const State& x, double dt, Covariance* F);

private:
  static constexpr std::size_t kMaxModels = 2;
  /// Recomputes x_, P_ from the models.
  void combine();

  FilterConfig config_;
  double t_ = 0.0;
  std::size_t models_ = 1;
  std::array<State, kMaxModels> xm_{};
  std::array<Covariance, kMaxModels> Pm_{};
  std::array<double, kMaxModels> mu_{1.0, 0.0};
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
};

} // namespace gk
