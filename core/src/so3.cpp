#include "ssf/core/so3.h"

#include <cmath>

namespace ssf::so3 {
namespace {
// Below this angle the closed forms lose precision; Taylor series take over.
constexpr double kSmallAngle = 1e-5;
// The Jacobians' coefficients cancel more strongly (1 - cos, theta - sin), so their series
// run up to this angle; the terms kept leave a truncation error below 1e-18.
constexpr double kJacobianSeriesAngle = 1e-3;

// Jl(phi) = I + a W + b W^2 with W = hat(phi):
//   a = (1 - cos t) / t^2 = 1/2 - t^2/24 + t^4/720 - ...
//   b = (t - sin t) / t^3 = 1/6 - t^2/120 + t^4/5040 - ...
void leftJacobianCoefficients(double theta, double* a, double* b) {
  const double t2 = theta * theta;
  if (theta < kJacobianSeriesAngle) {
    *a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    *b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    return;
  }
  const double s_half = std::sin(0.5 * theta);
  *a = 2.0 * s_half * s_half / t2;  // 1 - cos t = 2 sin^2(t/2), without cancellation
  *b = (theta - std::sin(theta)) / (t2 * theta);
}
}  // namespace

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

Eigen::Quaterniond expQuat(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(theta/2)/theta with its Taylor series near zero.
  const double k = theta < kSmallAngle ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  Eigen::Quaterniond q(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // |phi| > pi: same rotation, w >= 0 as documented
  return q.normalized();
}

Eigen::Matrix3d exp(const Eigen::Vector3d& phi) { return expQuat(phi).toRotationMatrix(); }

Eigen::Vector3d log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // angle in [0, pi]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  // theta = 2 atan2(|v|, w) is accurate for every angle (unlike acos(w) near 0).
  const double theta = 2.0 * std::atan2(s, q.w());
  const double k = s < kSmallAngle ? 2.0 / q.w() * (1.0 - s * s / (3.0 * q.w() * q.w())) : theta / s;
  return k * v;
}

Eigen::Vector3d log(const Eigen::Matrix3d& R) { return log(Eigen::Quaterniond(R)); }

Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi) { return leftJacobian(-phi); }

Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi) { return leftJacobianInverse(-phi); }

Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& phi) {
  double a = 0.0, b = 0.0;
  leftJacobianCoefficients(phi.norm(), &a, &b);
  const Eigen::Matrix3d W = hat(phi);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

// Jl^-1(phi) = I - W/2 + k W^2 with k = (1 - (t/2) cot(t/2)) / t^2 = 1/12 + t^2/720 + t^4/30240 + ...
// (singular only at t = 2 pi).
Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double t2 = theta * theta;
  double k = 0.0;
  if (theta < kJacobianSeriesAngle) {
    k = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double half = 0.5 * theta;
    k = (1.0 - half * std::cos(half) / std::sin(half)) / t2;
  }
  const Eigen::Matrix3d W = hat(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W;
}

Eigen::Quaterniond interpolate(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b, double alpha) {
  const Eigen::Vector3d delta = log(q_a.conjugate() * q_b);
  return (q_a * expQuat(alpha * delta)).normalized();
}

double angle(const Eigen::Quaterniond& q) { return log(q).norm(); }

}  // namespace ssf::so3
