#include "ssf/estimator/so3.h"

#include <cmath>

namespace ssf::so3 {
namespace {
// Below this angle the closed forms lose precision; Taylor series take over.
constexpr double kSmallAngle = 1e-5;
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
  const double theta = phi.norm();
  const Eigen::Matrix3d W = hat(phi);
  if (theta < kSmallAngle) {
    return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  }
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W + (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = hat(phi);
  if (theta < kSmallAngle) {
    return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  }
  const double t2 = theta * theta;
  const double half = 0.5 * theta;
  // (1/theta^2) (1 - (theta/2) cot(theta/2)); singular only at theta = 2 pi.
  const double k = (1.0 - half * std::cos(half) / std::sin(half)) / t2;
  return Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W;
}

Eigen::Quaterniond interpolate(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b, double alpha) {
  const Eigen::Vector3d delta = log(q_a.conjugate() * q_b);
  return (q_a * expQuat(alpha * delta)).normalized();
}

double angle(const Eigen::Quaterniond& q) { return log(q).norm(); }

}  // namespace ssf::so3
