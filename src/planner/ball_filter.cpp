#include "gk/planner/ball_filter.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gk {
namespace {

constexpr double kStill = 1e-6; // m/s: below this the ball has no direction to slow along

using Mat5 = BallFilter::Covariance;

constexpr double kNisCap = 9.21; // chi-square(2) 99 % point

} // namespace

BallFilter BallFilter::fromTwo(const FilterConfig& config, double t1, const Vec2& p1, const Mat2& R1, double t2,
                               const Vec2& p2, const Mat2& R2, std::optional<double> decel_prior) {
  const double dt = t2 - t1;
  if (!(dt > 0.0))
    throw std::invalid_argument("BallFilter: detections at " + std::to_string(t1) + " s and " + std::to_string(t2) +
                                " s do not give a velocity");
  State x;
  x << p2, (p2 - p1) / dt, decel_prior.value_or(config.decel_prior);
  Mat5 P = Mat5::Zero();
  P.topLeftCorner<2, 2>() = R2;
  P.block<2, 2>(0, 2) = R2 / dt;
  P.block<2, 2>(2, 0) = R2 / dt;
  P.block<2, 2>(2, 2) = (R1 + R2) / (dt * dt);
  P(4, 4) = config.decel_prior_sigma * config.decel_prior_sigma;
  return BallFilter(config, t2, x, P);
}

BallFilter::BallFilter(const FilterConfig& config, double t, const State& x, const Covariance& P)
    : config_(config), t_(t), models_(config.manoeuvre_accel_noise > 0.0 ? 2U : 1U), x_(x), P_(P) {
  for (std::size_t m = 0; m < models_; ++m) {
    xm_[m] = x;
    Pm_[m] = P;
  }
  // A ball just seen is as likely to be leaving a hand or a slide as rolling.
  mu_ = models_ == 2 ? std::array<double, kMaxModels>{0.5, 0.5} : std::array<double, kMaxModels>{1.0, 0.0};
}

void BallFilter::combine() {
  if (models_ == 1) {
    x_ = xm_[0];
    P_ = Pm_[0];
    return;
  }
  x_ = mu_[0] * xm_[0] + mu_[1] * xm_[1];
  P_.setZero();
  for (std::size_t m = 0; m < models_; ++m) {
    const State d = xm_[m] - x_;
    P_ += mu_[m] * (Pm_[m] + d * d.transpose());
  }
}

BallFilter::State BallFilter::propagate(const State& x, double dt, Covariance* F) {
  const Vec2 p = x.head<2>();
  const Vec2 v = x.segment<2>(2);
  const double a = std::max(0.0, x(4));
  const double s = v.norm();
  State out = x;
  Mat5 J = Mat5::Identity();
  if (s < kStill) {
    out.head<2>() = p + v * dt;
    J.block<2, 2>(0, 2) = Mat2::Identity() * dt;
  } else if (dt > 0.0 && a * dt >= s) {
    // It stops inside the step: s^2 / 2a further on, at rest. The velocity rows keep the
    // identity rather than the true derivative (zero): a stop predicted from an uncertain
    // speed is itself uncertain, and a collapsed velocity covariance would gate out the
    // detections of a ball that in fact rolls on.
    const Vec2 u = v / s;
    out.head<2>() = p + v * (s / (2.0 * a));
    out.segment<2>(2).setZero();
    J.block<2, 2>(0, 2) = (s / (2.0 * a)) * (Mat2::Identity() + u * u.transpose());
    J.block<2, 1>(0, 4) = -v * s / (2.0 * a * a);
  } else {
    const Vec2 u = v / s;
    const Mat2 du_dv = (Mat2::Identity() - u * u.transpose()) / s;
    out.head<2>() = p + v * dt - 0.5 * a * dt * dt * u;
    out.segment<2>(2) = v - a * dt * u;
    J.block<2, 2>(0, 2) = Mat2::Identity() * dt - 0.5 * a * dt * dt * du_dv;
    J.block<2, 2>(2, 2) = Mat2::Identity() - a * dt * du_dv;
    // A negative a is clamped to 0 above; its derivative is the same one-sided.
    J.block<2, 1>(0, 4) = -0.5 * dt * dt * u;
    J.block<2, 1>(2, 4) = -dt * u;
  }
  if (F) *F = J;
  return out;
}

void BallFilter::predict(double t) {
  const double dt = t - t_;
  if (dt == 0.0) return;
  const double h = std::abs(dt);
  if (models_ == 2) {
    // Mixing: each model starts the step from the estimates weighted by the chance that
    // the ball was in each model and moved to this one, a Markov chain with mean stay
    // model_switch_time either way.
    const double p = 1.0 - std::exp(-h / config_.model_switch_time);
    const double pi[2][2] = {{1.0 - p, p}, {p, 1.0 - p}};
    std::array<double, kMaxModels> c{};
    for (std::size_t j = 0; j < 2; ++j) c[j] = pi[0][j] * mu_[0] + pi[1][j] * mu_[1];
    std::array<State, kMaxModels> x0;
    std::array<Covariance, kMaxModels> P0;
    for (std::size_t j = 0; j < 2; ++j) {
      const double w0 = c[j] > 0.0 ? pi[0][j] * mu_[0] / c[j] : 0.5;
      const double w1 = 1.0 - w0;
      x0[j] = w0 * xm_[0] + w1 * xm_[1];
      const State d0 = xm_[0] - x0[j];
      const State d1 = xm_[1] - x0[j];
      P0[j] = w0 * (Pm_[0] + d0 * d0.transpose()) + w1 * (Pm_[1] + d1 * d1.transpose());
    }
    xm_ = x0;
    Pm_ = P0;
    mu_ = c;
  }
  for (std::size_t m = 0; m < models_; ++m) {
    Mat5 F;
    xm_[m] = propagate(xm_[m], dt, &F);
    // Noise for the time crossed either way; backwards the position-velocity correlation
    // of the noise changes sign (dt^2 / 2 with dt < 0 is positive, dt^3 / 3 is not: use |dt|^3).
    const double q = m == 0 ? config_.accel_noise : config_.manoeuvre_accel_noise;
    const double qa = m == 0 ? config_.decel_noise : config_.manoeuvre_decel_noise;
    Mat5 Q = Mat5::Zero();
    Q.topLeftCorner<2, 2>() = Mat2::Identity() * (q * h * h * h / 3.0);
    Q.block<2, 2>(0, 2) = Mat2::Identity() * (q * dt * h / 2.0);
    Q.block<2, 2>(2, 0) = Mat2::Identity() * (q * dt * h / 2.0);
    Q.block<2, 2>(2, 2) = Mat2::Identity() * (q * h);
    Q(4, 4) = qa * h;
    Pm_[m] = F * Pm_[m] * F.transpose() + Q;
  }
  combine();
  t_ = t;
}

double BallFilter::speedChi2() const {
  const Vec2 v = velocity();
  const Mat2 P_vv = P_.block<2, 2>(2, 2);
  if (v.squaredNorm() == 0.0) return 0.0;
  // A covariance that is not positive definite (it cannot be after the Joseph-form updates,
  // but a hand-made state can) is read as a velocity known exactly.
  const Eigen::LDLT<Mat2> ldlt(P_vv);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return std::numeric_limits<double>::infinity();
  return v.dot(ldlt.solve(v));
}

double BallFilter::mahalanobis2(const Vec2& z, const Mat2& R) const {
  const Vec2 nu = z - position();
  const Mat2 S = P_.topLeftCorner<2, 2>() + R;
  return nu.dot(S.ldlt().solve(nu));
}

void BallFilter::update(const Vec2& z, const Mat2& R) {
  Eigen::Matrix<double, 2, 5> H = Eigen::Matrix<double, 2, 5>::Zero();
  H.leftCols<2>().setIdentity();
  std::array<double, kMaxModels> log_like{};
  for (std::size_t m = 0; m < models_; ++m) {
    State& x = xm_[m];
    Covariance& P = Pm_[m];
    const Vec2 nu = z - x.head<2>();
    const Mat2 S = P.topLeftCorner<2, 2>() + R;
    const Mat2 S_inv = S.inverse();
    // The NIS capped at its 99 % point (9.21 for 2 dof): one outlying detection (mixed
    // depth at an edge, a blur-shifted centre) is unlikely under both models alike and
    // must not hand the ball to the manoeuvring one; a run of them still does.
    log_like[m] = -0.5 * std::min(nu.dot(S_inv * nu), kNisCap) - 0.5 * std::log(std::max(S.determinant(), 1e-300));
    // K = P H^T S^-1 with H = [I 0 0].
    const Eigen::Matrix<double, 5, 2> K = P.leftCols<2>() * S_inv;
    x += K * nu;
    // Joseph form: keeps P symmetric and positive definite through rounding.
    const Mat5 IKH = Mat5::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * R * K.transpose();
    // Deceleration is friction: it never pushes a ball along.
    if (x(4) < 0.0) x(4) = 0.0;
  }
  if (models_ == 2) {
    // Bayes on the models, in logs: a far detection's likelihoods underflow.
    const double top = std::max(log_like[0], log_like[1]);
    double w0 = mu_[0] * std::exp(log_like[0] - top);
    double w1 = mu_[1] * std::exp(log_like[1] - top);
    // Neither model may die out: the chain must be able to switch back at the next step.
    const double sum = w0 + w1;
    w0 = std::clamp(w0 / sum, 1e-6, 1.0 - 1e-6);
    w1 = 1.0 - w0;
    mu_ = {w0, w1};
  }
  combine();
}

} // namespace gk
