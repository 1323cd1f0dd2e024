// SO(3): exp/log, Jacobians and interpolation against independent references
// (Eigen::AngleAxisd, numeric differences, closed-form identities).
#include "ssf/core/so3.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "numeric_diff.h"

namespace ssf {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d randomAxis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

/// Uniform random rotation (normalized 4-D Gaussian).
Eigen::Quaterniond randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

/// Random rotation vectors with angles uniform in [lo, hi].
std::vector<Eigen::Vector3d> randomRotationVectors(int count, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(lo, hi);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) out.push_back(angle(rng) * randomAxis(rng));
  return out;
}

Eigen::Matrix3d angleAxis(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
}

TEST(So3, HatIsCrossProductAndVeeInvertsIt) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    SSF_EXPECT_MATRIX_NEAR(so3::hat(a) * b, a.cross(b), 1e-14);
    SSF_EXPECT_MATRIX_NEAR(so3::hat(a).transpose(), -so3::hat(a), 0.0);
    SSF_EXPECT_MATRIX_NEAR(so3::vee(so3::hat(a)), a, 0.0);
  }
}

TEST(So3, ExpMatchesEigenAngleAxis) {
  // Angles up to 2 pi: exp is defined for any rotation vector.
  for (const Eigen::Vector3d& phi : randomRotationVectors(200, 0.0, 2.0 * kPi, 2)) {
    SSF_EXPECT_MATRIX_NEAR(so3::exp(phi), angleAxis(phi), 1e-14);
  }
}

TEST(So3, ExpQuatHasNonNegativeScalarAndMatchesAngleAxis) {
  for (const Eigen::Vector3d& phi : randomRotationVectors(200, 0.0, 2.0 * kPi, 3)) {
    const Eigen::Quaterniond q = so3::expQuat(phi);
    EXPECT_GE(q.w(), 0.0) << "angle " << phi.norm();
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    SSF_EXPECT_MATRIX_NEAR(q.toRotationMatrix(), angleAxis(phi), 1e-14);
  }
}

TEST(So3, LogInvertsExpForRandomVectors) {
  for (const Eigen::Vector3d& phi : randomRotationVectors(500, 0.0, kPi - 1e-3, 4)) {
    SSF_EXPECT_MATRIX_NEAR(so3::log(so3::exp(phi)), phi, 1e-12);
    SSF_EXPECT_MATRIX_NEAR(so3::log(so3::expQuat(phi)), phi, 1e-12);
  }
}

TEST(So3, ExpOfLogIsIdentityOnRandomRotations) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q(randomQuaternion(rng));
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d phi = so3::log(R);
    EXPECT_LE(phi.norm(), kPi + 1e-15);
    SSF_EXPECT_MATRIX_NEAR(so3::exp(phi), R, 1e-14);
  }
}

TEST(So3, RoundTripNearZeroIsRelativelyAccurate) {
  std::mt19937 rng(6);
  for (double theta : {1e-12, 1e-10, 1e-8, 3e-6, 9.9e-6, 1e-5, 1.01e-5, 1e-4}) {
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d phi = theta * randomAxis(rng);
      // Relative tolerance: tiny angles must not be swamped by absolute rounding.
      SSF_EXPECT_MATRIX_NEAR(so3::log(so3::exp(phi)), phi, 1e-10 * theta);
      SSF_EXPECT_MATRIX_NEAR(so3::log(so3::expQuat(phi)), phi, 1e-12 * theta);
      // Exp(phi) = I + [phi]x + O(theta^2).
      SSF_EXPECT_MATRIX_NEAR(so3::exp(phi), angleAxis(phi), 1e-15);
    }
  }
  SSF_EXPECT_MATRIX_NEAR(so3::log(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero(), 0.0);
  SSF_EXPECT_MATRIX_NEAR(so3::exp(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity(), 0.0);
}

TEST(So3, RoundTripNearPi) {
  std::mt19937 rng(7);
  for (double eps : {1e-3, 1e-5, 1e-7, 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d phi = (kPi - eps) * randomAxis(rng);
      SSF_EXPECT_MATRIX_NEAR(so3::log(so3::exp(phi)), phi, 1e-12);
      SSF_EXPECT_MATRIX_NEAR(so3::log(so3::expQuat(phi)), phi, 1e-12);
    }
  }
}

TEST(So3, LogAtExactlyPiGivesAnglePiWithEitherAxisSign) {
  std::mt19937 rng(8);
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                       Eigen::Vector3d(1, 1, 0).normalized(), Eigen::Vector3d(-1, 2, 3).normalized()};
  for (int i = 0; i < 20; ++i) axes.push_back(randomAxis(rng));
  for (const Eigen::Vector3d& a : axes) {
    // Rotation by pi about a: R = 2 a a^T - I, built without exp.
    const Eigen::Matrix3d R = 2.0 * a * a.transpose() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d phi = so3::log(R);
    EXPECT_NEAR(phi.norm(), kPi, 1e-12);
    EXPECT_NEAR(std::abs(phi.normalized().dot(a)), 1.0, 1e-12);
    SSF_EXPECT_MATRIX_NEAR(so3::exp(phi), R, 1e-12);  // compare rotations, not vectors
    const Eigen::Vector3d phi_q = so3::log(so3::expQuat(kPi * a));
    EXPECT_NEAR(phi_q.norm(), kPi, 1e-12);
    SSF_EXPECT_MATRIX_NEAR(so3::exp(phi_q), R, 1e-12);
  }
}

TEST(So3, LogOfQuaternionIgnoresSign) {
  std::vector<Eigen::Vector3d> phis = randomRotationVectors(100, 0.0, kPi - 1e-6, 9);
  for (const Eigen::Vector3d& phi : phis) {
    const Eigen::Quaterniond q = so3::expQuat(phi);
    const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    SSF_EXPECT_MATRIX_NEAR(so3::log(minus_q), so3::log(q), 1e-13);
    SSF_EXPECT_MATRIX_NEAR(so3::log(minus_q), phi, 1e-12);
    EXPECT_NEAR(so3::angle(minus_q), phi.norm(), 1e-12);
  }
  // Non-unit input is normalized first.
  const Eigen::Vector3d phi(0.3, -0.2, 0.1);
  Eigen::Quaterniond q = so3::expQuat(phi);
  q.coeffs() *= 3.0;
  SSF_EXPECT_MATRIX_NEAR(so3::log(q), phi, 1e-14);
}

// Angles that exercise every branch: tiny, around the series thresholds, moderate, large.
std::vector<Eigen::Vector3d> jacobianTestVectors() {
  std::vector<Eigen::Vector3d> out;
  std::mt19937 rng(10);
  for (double theta : {0.0, 1e-9, 1e-7, 9e-6, 1.1e-5, 1e-4, 9e-4, 1.1e-3, 1e-2, 0.3, 1.0, 2.0, 2.8}) {
    for (int i = 0; i < 4; ++i) out.push_back(theta * randomAxis(rng));
  }
  for (const Eigen::Vector3d& phi : randomRotationVectors(40, 0.0, 2.8, 11)) out.push_back(phi);
  return out;
}

// h = 1e-6: truncation O(h^2) ~ 1e-12, rounding ~ eps / h ~ 1e-10; tolerance 1e-8.
constexpr double kStep = 1e-6;
constexpr double kJacobianTol = 1e-8;

TEST(So3, RightJacobianMatchesNumericDifferences) {
  for (const Eigen::Vector3d& phi : jacobianTestVectors()) {
    const Eigen::Matrix3d R_inv = so3::exp(phi).transpose();
    // Exp(phi + d) = Exp(phi) Exp(Jr d)  =>  Jr = d/dd Log(Exp(phi)^T Exp(phi + d)).
    const auto f = [&](const Eigen::Vector3d& d) { return so3::log(Eigen::Matrix3d(R_inv * so3::exp(phi + d))); };
    const Eigen::Matrix3d numeric = test::centralDifference<3, 3>(f, Eigen::Vector3d::Zero(), kStep);
    SSF_EXPECT_MATRIX_NEAR(so3::rightJacobian(phi), numeric, kJacobianTol);
  }
}

TEST(So3, LeftJacobianMatchesNumericDifferences) {
  for (const Eigen::Vector3d& phi : jacobianTestVectors()) {
    const Eigen::Matrix3d R_inv = so3::exp(phi).transpose();
    // Exp(phi + d) = Exp(Jl d) Exp(phi)  =>  Jl = d/dd Log(Exp(phi + d) Exp(phi)^T).
    const auto f = [&](const Eigen::Vector3d& d) { return so3::log(Eigen::Matrix3d(so3::exp(phi + d) * R_inv)); };
    const Eigen::Matrix3d numeric = test::centralDifference<3, 3>(f, Eigen::Vector3d::Zero(), kStep);
    SSF_EXPECT_MATRIX_NEAR(so3::leftJacobian(phi), numeric, kJacobianTol);
  }
}

TEST(So3, InverseJacobiansMatchNumericDifferences) {
  for (const Eigen::Vector3d& phi : jacobianTestVectors()) {
    const Eigen::Matrix3d R = so3::exp(phi);
    // Log(Exp(phi) Exp(d)) = phi + Jr^-1 d  and  Log(Exp(d) Exp(phi)) = phi + Jl^-1 d.
    const auto f_right = [&](const Eigen::Vector3d& d) { return so3::log(Eigen::Matrix3d(R * so3::exp(d))); };
    const auto f_left = [&](const Eigen::Vector3d& d) { return so3::log(Eigen::Matrix3d(so3::exp(d) * R)); };
    SSF_EXPECT_MATRIX_NEAR(so3::rightJacobianInverse(phi),
                           (test::centralDifference<3, 3>(f_right, Eigen::Vector3d::Zero(), kStep)), kJacobianTol);
    SSF_EXPECT_MATRIX_NEAR(so3::leftJacobianInverse(phi),
                           (test::centralDifference<3, 3>(f_left, Eigen::Vector3d::Zero(), kStep)), kJacobianTol);
  }
}

TEST(So3, JacobiansTimesInversesAreIdentityAndSatisfyIdentities) {
  // Tight tolerance: catches cancellation in the closed forms just above the series threshold.
  for (const Eigen::Vector3d& phi : jacobianTestVectors()) {
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    SSF_EXPECT_MATRIX_NEAR(so3::rightJacobian(phi) * so3::rightJacobianInverse(phi), I, 1e-13);
    SSF_EXPECT_MATRIX_NEAR(so3::leftJacobian(phi) * so3::leftJacobianInverse(phi), I, 1e-13);
    SSF_EXPECT_MATRIX_NEAR(so3::leftJacobian(phi), so3::rightJacobian(-phi), 1e-15);
    // Jl(phi) = Exp(phi) Jr(phi).
    SSF_EXPECT_MATRIX_NEAR(so3::leftJacobian(phi), so3::exp(phi) * so3::rightJacobian(phi), 1e-14);
  }
}

TEST(So3, InterpolateHitsEndpointsAndHalfAngleMidpoint) {
  std::mt19937 rng(12);
  for (const Eigen::Vector3d& phi : randomRotationVectors(50, 0.0, kPi - 1e-3, 13)) {
    const Eigen::Quaterniond q_a(randomQuaternion(rng));
    const Eigen::Quaterniond q_b = q_a * so3::expQuat(phi);
    SSF_EXPECT_MATRIX_NEAR(so3::interpolate(q_a, q_b, 0.0).toRotationMatrix(), q_a.toRotationMatrix(), 1e-14);
    SSF_EXPECT_MATRIX_NEAR(so3::interpolate(q_a, q_b, 1.0).toRotationMatrix(), q_b.toRotationMatrix(), 1e-12);
    const Eigen::Matrix3d half = q_a.toRotationMatrix() * angleAxis(0.5 * phi);
    SSF_EXPECT_MATRIX_NEAR(so3::interpolate(q_a, q_b, 0.5).toRotationMatrix(), half, 1e-12);
    // The other sign of q_b is the same rotation: the shortest arc is still taken.
    const Eigen::Quaterniond minus_q_b(-q_b.w(), -q_b.x(), -q_b.y(), -q_b.z());
    SSF_EXPECT_MATRIX_NEAR(so3::interpolate(q_a, minus_q_b, 0.5).toRotationMatrix(), half, 1e-12);
  }
}

TEST(So3, AngleOfKnownRotations) {
  EXPECT_NEAR(so3::angle(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()))), 0.7, 1e-15);
  EXPECT_NEAR(so3::angle(Eigen::Quaterniond(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()))), 0.7, 1e-15);
  // 1.5 pi about z is 0.5 pi about -z.
  EXPECT_NEAR(so3::angle(Eigen::Quaterniond(Eigen::AngleAxisd(1.5 * kPi, Eigen::Vector3d::UnitZ()))), 0.5 * kPi,
              1e-14);
}

}  // namespace
}  // namespace ssf
