#include "gk/planner/ball_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gk {
namespace {

constexpr double kStill = 1e-6; // m/s: below this the ball has no direction to slow along

using Mat5 = BallFilter::Covariance;

} // namespace

BallFilter BallFilter::fromTwo(const FilterConfig& config, double t1, const Vec2& p1, const Mat2& R1, double t2,
                               const Vec2& p2, const Mat2& R2) {
  const double dt = t2 - t1;
  if (!(dt > 0.0))
    throw std::invalid_argument("BallFilter: detections at " + std::to_string(t1) + " s and " + std::to_string(t2) +
                                " s do not give a velocity");
  State x;
  x << p2, (p2 - p1) / dt, config.decel_prior;
  Mat5 P = Mat5::Zero();
  P.topLeftCorner<2, 2>() = R2;
  P.block<2, 2>(0, 2) = R2 / dt;
  P.block<2, 2>(2, 0) = R2 / dt;
  P.block<2, 2>(2, 2) = (R1 + R2) / (dt * dt);
  P(4, 4) = config.decel_prior_sigma * config.decel_prior_sigma;
  return BallFilter(config, t2, x, P);
}

BallFilter::BallFilter(const FilterConfig& config, double t, const State& x, const Covariance& P)
    : config_(config), t_(t), x_(x), P_(P) {}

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
  Mat5 F;
  x_ = propagate(x_, dt, &F);
  // Noise for the time crossed either way; backwards the position-velocity correlation
  // of the noise changes sign (dt^2 / 2 with dt < 0 is positive, dt^3 / 3 is not: use |dt|^3).
  const double h = std::abs(dt);
  const double q = config_.accel_noise;
  Mat5 Q = Mat5::Zero();
  Q.topLeftCorner<2, 2>() = Mat2::Identity() * (q * h * h * h / 3.0);
  Q.block<2, 2>(0, 2) = Mat2::Identity() * (q * dt * h / 2.0);
  Q.block<2, 2>(2, 0) = Mat2::Identity() * (q * dt * h / 2.0);
  Q.block<2, 2>(2, 2) = Mat2::Identity() * (q * h);
  Q(4, 4) = config_.decel_noise * h;
  P_ = F * P_ * F.transpose() + Q;
  t_ = t;
}

double BallFilter::mahalanobis2(const Vec2& z, const Mat2& R) const {
  const Vec2 nu = z - position();
  const Mat2 S = P_.topLeftCorner<2, 2>() + R;
  return nu.dot(S.ldlt().solve(nu));
}

void BallFilter::update(const Vec2& z, const Mat2& R) {
  const Vec2 nu = z - position();
  const Mat2 S = P_.topLeftCorner<2, 2>() + R;
  // K = P H^T S^-1 with H = [I 0 0].
  const Eigen::Matrix<double, 5, 2> K = P_.leftCols<2>() * S.inverse();
  x_ += K * nu;
  // Joseph form: keeps P symmetric and positive definite through rounding.
  Eigen::Matrix<double, 2, 5> H = Eigen::Matrix<double, 2, 5>::Zero();
  H.leftCols<2>().setIdentity();
  const Mat5 IKH = Mat5::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  // Deceleration is friction: it never pushes a ball along.
  if (x_(4) < 0.0) x_(4) = 0.0;
}

} // namespace gk
