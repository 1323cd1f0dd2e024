// SE(3): exp/log against the 4x4 matrix exponential, composition and inverse against
// homogeneous matrix products, the adjoint identity, re-orthonormalization, interpolation.
#include "ssf/core/se3.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "numeric_diff.h"

namespace ssf {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d randomAxis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Vector3d randomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

/// Twist with a rotation angle in [lo, hi] and translation entries in [-2, 2].
Vector6d randomTwist(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> angle(lo, hi);
  Vector6d xi;
  xi << randomVector(rng, 2.0), angle(rng) * randomAxis(rng);
  return xi;
}

SE3 randomPose(std::mt19937& rng) { return SE3::exp(randomTwist(rng, 0.0, kPi)); }

/// 4x4 twist matrix [hat(phi) rho; 0 0].
Eigen::Matrix4d twistMatrix(const Vector6d& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = so3::hat(xi.tail<3>());
  m.topRightCorner<3, 1>() = xi.head<3>();
  return m;
}

TEST(Se3, ExpMatchesMatrixExponential) {
  std::mt19937 rng(21);
  for (int i = 0; i < 200; ++i) {
    const Vector6d xi = randomTwist(rng, 0.0, 2.0 * kPi);
    const Eigen::Matrix4d reference = twistMatrix(xi).exp();  // Eigen's Pade-based expm
    SSF_EXPECT_MATRIX_NEAR(SE3::exp(xi).matrix(), reference, 1e-12);
  }
}

TEST(Se3, LogInvertsExpForRandomTwists) {
  std::mt19937 rng(22);
  for (int i = 0; i < 300; ++i) {
    const Vector6d xi = randomTwist(rng, 0.0, kPi - 1e-3);
    SSF_EXPECT_MATRIX_NEAR(SE3::exp(xi).log(), xi, 1e-11);
  }
}

TEST(Se3, RoundTripNearZeroRotation) {
  std::mt19937 rng(23);
  for (double theta : {0.0, 1e-12, 1e-9, 1e-6, 9e-6, 1.1e-5, 1e-4, 1e-3}) {
    for (int i = 0; i < 10; ++i) {
      Vector6d xi;
      xi << randomVector(rng, 2.0), theta * randomAxis(rng);
      const Vector6d back = SE3::exp(xi).log();
      SSF_EXPECT_MATRIX_NEAR(back.head<3>(), xi.head<3>(), 1e-14);
      SSF_EXPECT_MATRIX_NEAR(back.tail<3>(), xi.tail<3>(), 1e-12 * theta + 1e-300);
      // Tiny angles: t = Jl(phi) rho = rho + phi x rho / 2 + O(theta^2 |rho|), |rho| <= 2 sqrt(3).
      const Eigen::Vector3d t_expected = xi.head<3>() + 0.5 * xi.tail<3>().cross(xi.head<3>());
      SSF_EXPECT_MATRIX_NEAR(SE3::exp(xi).translation(), t_expected, theta * theta + 1e-15);
    }
  }
}

TEST(Se3, RoundTripNearPiRotation) {
  std::mt19937 rng(24);
  for (double eps : {1e-3, 1e-6, 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      Vector6d xi;
      xi << randomVector(rng, 2.0), (kPi - eps) * randomAxis(rng);
      SSF_EXPECT_MATRIX_NEAR(SE3::exp(xi).log(), xi, 1e-10);
    }
  }
  // Exactly pi: the axis sign is free, so compare transforms.
  for (int i = 0; i < 20; ++i) {
    Vector6d xi;
    xi << randomVector(rng, 2.0), kPi * randomAxis(rng);
    const SE3 T = SE3::exp(xi);
    const Vector6d back = T.log();
    EXPECT_NEAR(back.tail<3>().norm(), kPi, 1e-12);
    SSF_EXPECT_MATRIX_NEAR(SE3::exp(back).matrix(), T.matrix(), 1e-12);
  }
}

TEST(Se3, CompositionActionAndInverseMatchHomogeneousMatrices) {
  std::mt19937 rng(25);
  for (int i = 0; i < 100; ++i) {
    const SE3 A = randomPose(rng), B = randomPose(rng);
    const Eigen::Vector3d p = randomVector(rng, 5.0);
    SSF_EXPECT_MATRIX_NEAR((A * B).matrix(), A.matrix() * B.matrix(), 1e-13);
    SSF_EXPECT_MATRIX_NEAR(A * p, (A.matrix() * p.homogeneous()).head<3>(), 1e-13);
    SSF_EXPECT_MATRIX_NEAR(A.inverse().matrix(), A.matrix().inverse(), 1e-13);
    SSF_EXPECT_MATRIX_NEAR((A * A.inverse()).matrix(), Eigen::Matrix4d::Identity(), 1e-14);
    SSF_EXPECT_MATRIX_NEAR(A.matrix3x4(), A.matrix().topRows<3>(), 0.0);
    EXPECT_EQ(A.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
  }
}

TEST(Se3, AdjointSatisfiesConjugationIdentity) {
  std::mt19937 rng(26);
  for (int i = 0; i < 100; ++i) {
    const SE3 T = randomPose(rng);
    const Vector6d xi = randomTwist(rng, 0.0, 2.0);
    const Matrix6d Ad = T.adjoint();
    // Group form: T Exp(xi) T^-1 = Exp(Ad xi).
    SSF_EXPECT_MATRIX_NEAR((T * SE3::exp(xi) * T.inverse()).matrix(), SE3::exp(Ad * xi).matrix(), 1e-12);
    // Algebra form: T hat(xi) T^-1 = hat(Ad xi).
    SSF_EXPECT_MATRIX_NEAR(T.matrix() * twistMatrix(xi) * T.matrix().inverse(), twistMatrix(Ad * xi), 1e-12);
    // Ad of an inverse is the inverse of Ad.
    SSF_EXPECT_MATRIX_NEAR(T.inverse().adjoint() * Ad, Matrix6d::Identity(), 1e-13);
  }
}

TEST(Se3, FromMatrixReorthonormalizes) {
  std::mt19937 rng(27);
  for (int i = 0; i < 50; ++i) {
    const SE3 T = randomPose(rng);
    // M = R P with P symmetric positive definite: the nearest rotation to M is R (polar decomposition).
    Eigen::Matrix3d A;
    A << randomVector(rng, 1.0), randomVector(rng, 1.0), randomVector(rng, 1.0);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() + 0.01 * (A + A.transpose());
    Eigen::Matrix4d M = T.matrix();
    M.topLeftCorner<3, 3>() = T.rotationMatrix() * P;
    const SE3 fixed = SE3::fromMatrix(M);
    const Eigen::Matrix3d R = fixed.rotationMatrix();
    SSF_EXPECT_MATRIX_NEAR(R * R.transpose(), Eigen::Matrix3d::Identity(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    SSF_EXPECT_MATRIX_NEAR(R, T.rotationMatrix(), 1e-12);
    SSF_EXPECT_MATRIX_NEAR(fixed.translation(), T.translation(), 0.0);
    const SE3 fixed34 = SE3::fromMatrix3x4(M.topRows<3>());
    SSF_EXPECT_MATRIX_NEAR(fixed34.matrix(), fixed.matrix(), 1e-14);
  }
}

TEST(Se3, InterpolateHitsEndpointsAndSplitsTheGeodesicInHalves) {
  std::mt19937 rng(28);
  for (int i = 0; i < 50; ++i) {
    const SE3 a = randomPose(rng);
    const SE3 b = a * SE3::exp(randomTwist(rng, 0.0, kPi - 1e-2));
    SSF_EXPECT_MATRIX_NEAR(SE3::interpolate(a, b, 0.0).matrix(), a.matrix(), 1e-14);
    SSF_EXPECT_MATRIX_NEAR(SE3::interpolate(a, b, 1.0).matrix(), b.matrix(), 1e-11);
    // The midpoint m splits the geodesic into two equal steps: a^-1 m = m^-1 b.
    const SE3 m = SE3::interpolate(a, b, 0.5);
    SSF_EXPECT_MATRIX_NEAR((a.inverse() * m).matrix(), (m.inverse() * b).matrix(), 1e-11);
  }
}

TEST(Se3, InterpolateDecoupledMidpoint) {
  std::mt19937 rng(29);
  for (int i = 0; i < 50; ++i) {
    const SE3 a = randomPose(rng);
    const Eigen::Vector3d phi = (kPi - 1e-2) * std::uniform_real_distribution<double>(0, 1)(rng) * randomAxis(rng);
    const SE3 b(a.rotation() * Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized())),
                randomVector(rng, 5.0));
    const SE3 m = SE3::interpolateDecoupled(a, b, 0.5);
    SSF_EXPECT_MATRIX_NEAR(m.translation(), 0.5 * (a.translation() + b.translation()), 1e-14);
    const Eigen::Matrix3d half =
        a.rotationMatrix() * Eigen::AngleAxisd(0.5 * phi.norm(), phi.normalized()).toRotationMatrix();
    SSF_EXPECT_MATRIX_NEAR(m.rotationMatrix(), half, 1e-12);
    SSF_EXPECT_MATRIX_NEAR(SE3::interpolateDecoupled(a, b, 0.0).matrix(), a.matrix(), 1e-14);
    SSF_EXPECT_MATRIX_NEAR(SE3::interpolateDecoupled(a, b, 1.0).matrix(), b.matrix(), 1e-12);
  }
}

TEST(Se3, ConstructorsAgree) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d t(1, -2, 3);
  Eigen::Quaterniond q_scaled = q;
  q_scaled.coeffs() *= 2.0;  // normalized by the constructor
  SSF_EXPECT_MATRIX_NEAR(SE3(q_scaled, t).matrix(), SE3(q.toRotationMatrix(), t).matrix(), 1e-15);
  SSF_EXPECT_MATRIX_NEAR(SE3().matrix(), Eigen::Matrix4d::Identity(), 0.0);
  // p_A = T_AB p_B = R p_B + t.
  SSF_EXPECT_MATRIX_NEAR(SE3(q, t) * Eigen::Vector3d(1, 0, 0), q.toRotationMatrix().col(0) + t, 1e-15);
}

}  // namespace
}  // namespace ssf
