// ImuFactor: zero residual at states built from the deltas, the analytic Jacobians of
// every block against central differences through the manifold Plus at random states,
// and the whitening (cost = rᵀ Σ⁻¹ r).
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/optimizer/imu_factor.h"
#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {
namespace {

using Vec3 = Eigen::Vector3d;
using Residual = Eigen::Matrix<double, kPreintegrationDim, 1>;
using Pose = Eigen::Matrix<double, kPoseSize, 1>;
using SpeedBias = Eigen::Matrix<double, kSpeedBiasSize, 1>;

struct Fixture {
  std::shared_ptr<ImuPreintegration> pre;
  Pose pose_i, pose_j;
  SpeedBias sb_i, sb_j;
};

Pose makePose(const Vec3& p, const Eigen::Quaterniond& q) {
  Pose x;
  x << p, q.coeffs();
  return x;
}

// Preintegrates 0.5 s of random readings and builds states j that satisfy the deltas
// (perturbed by `perturbation` so the residual is not zero, bg_i off the linearization point).
Fixture makeFixture(std::mt19937& rng, double perturbation) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto randn = [&] { return Vec3(n01(rng), n01(rng), n01(rng)); };
  Fixture f;
  const Vec3 bg_lin = 0.01 * randn(), ba_lin = 0.1 * randn();
  f.pre = std::make_shared<ImuPreintegration>(bg_lin, ba_lin, ImuNoise{});
  for (int k = 0; k < 100; ++k) f.pre->integrate(0.005, 0.8 * randn(), Vec3(0, 0, 9.81) + 2.0 * randn());

  const Vec3 p_i = 3.0 * randn(), v_i = randn();
  const Eigen::Quaterniond q_i = so3::expQuat(1.5 * randn());
  const Vec3 bg_i = bg_lin + 0.005 * randn(), ba_i = ba_lin + 0.05 * randn();
  const double T = f.pre->deltaTime();
  const Eigen::Matrix3d R_i = q_i.toRotationMatrix();
  const Eigen::Quaterniond q_j = q_i * f.pre->correctedDeltaRotation(bg_i) * so3::expQuat(perturbation * randn());
  const Vec3 v_j = v_i + kGravityW * T + R_i * f.pre->correctedDeltaVelocity(bg_i, ba_i) + perturbation * randn();
  const Vec3 p_j = p_i + v_i * T + 0.5 * kGravityW * T * T + R_i * f.pre->correctedDeltaPosition(bg_i, ba_i) +
                   perturbation * randn();
  f.pose_i = makePose(p_i, q_i);
  f.pose_j = makePose(p_j, q_j);
  f.sb_i << v_i, bg_i, ba_i;
  f.sb_j << v_j, bg_i + 0.1 * perturbation * randn(), ba_i + 0.1 * perturbation * randn();
  return f;
}

TEST(ImuFactor, ResidualVanishesAtStatesBuiltFromTheDeltas) {
  std::mt19937 rng(1);
  const Fixture f = makeFixture(rng, 0.0);
  const ImuFactor factor(f.pre);
  const Residual r = factor.rawResidual(f.pose_i.data(), f.sb_i.data(), f.pose_j.data(), f.sb_j.data());
  EXPECT_LT(r.norm(), 1e-12) << r.transpose();
}

TEST(ImuFactor, WhitenedResidualHasTheMahalanobisNorm) {
  std::mt19937 rng(2);
  const Fixture f = makeFixture(rng, 0.01);
  const ImuFactor factor(f.pre);
  const double* params[] = {f.pose_i.data(), f.sb_i.data(), f.pose_j.data(), f.sb_j.data()};
  Residual whitened;
  ASSERT_TRUE(factor.Evaluate(params, whitened.data(), nullptr));
  const Residual raw = factor.rawResidual(f.pose_i.data(), f.sb_i.data(), f.pose_j.data(), f.sb_j.data());
  const double mahalanobis = raw.dot(f.pre->covariance().ldlt().solve(raw));
  EXPECT_NEAR(whitened.squaredNorm() / mahalanobis, 1.0, 1e-6);
}

// Evaluate's whitened residual at the blocks with block `b` moved by δ (⊞ for poses).
Residual evaluateMoved(const ImuFactor& factor, const Fixture& f, int b, const Eigen::VectorXd& delta) {
  Pose pose_i = f.pose_i, pose_j = f.pose_j;
  SpeedBias sb_i = f.sb_i, sb_j = f.sb_j;
  const PoseManifold manifold;
  if (b == 0) manifold.Plus(f.pose_i.data(), delta.data(), pose_i.data());
  if (b == 1) sb_i += delta;
  if (b == 2) manifold.Plus(f.pose_j.data(), delta.data(), pose_j.data());
  if (b == 3) sb_j += delta;
  const double* params[] = {pose_i.data(), sb_i.data(), pose_j.data(), sb_j.data()};
  Residual r;
  factor.Evaluate(params, r.data(), nullptr);
  return r;
}

TEST(ImuFactor, AnalyticJacobiansMatchNumericOnTheManifold) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    const Fixture f = makeFixture(rng, 0.1);  // ~6°, 10 cm, 10 cm/s off: a non-trivial residual
    const ImuFactor factor(f.pre);
    const double* params[] = {f.pose_i.data(), f.sb_i.data(), f.pose_j.data(), f.sb_j.data()};
    Eigen::Matrix<double, 15, 7, Eigen::RowMajor> J_pose_i, J_pose_j;
    Eigen::Matrix<double, 15, 9, Eigen::RowMajor> J_sb_i, J_sb_j;
    double* jacobians[] = {J_pose_i.data(), J_sb_i.data(), J_pose_j.data(), J_sb_j.data()};
    Residual r;
    ASSERT_TRUE(factor.Evaluate(params, r.data(), jacobians));
    EXPECT_TRUE(J_pose_i.col(6).isZero() && J_pose_j.col(6).isZero());

    const auto check = [&](int b, const Eigen::MatrixXd& analytic_tangent) {
      SCOPED_TRACE(b);
      const int n = static_cast<int>(analytic_tangent.cols());
      Eigen::MatrixXd numeric(15, n);
      const double h = 1e-6;
      for (int c = 0; c < n; ++c) {
        Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
        d(c) = h;
        numeric.col(c) = (evaluateMoved(factor, f, b, d) - evaluateMoved(factor, f, b, -d)) / (2 * h);
      }
      // Whitened entries reach ~1e5 (1/σ); central differences are good to ~1e-8 of that.
      const double scale = numeric.cwiseAbs().maxCoeff();
      SSF_EXPECT_MATRIX_NEAR(analytic_tangent, numeric, 1e-6 * scale);
    };
    check(0, J_pose_i.leftCols<6>());
    check(1, J_sb_i);
    check(2, J_pose_j.leftCols<6>());
    check(3, J_sb_j);
  }
}

TEST(ImuFactor, RejectsAnEmptyPreintegration) {
  EXPECT_THROW(ImuFactor(nullptr), std::invalid_argument);
  EXPECT_THROW(ImuFactor(std::make_shared<ImuPreintegration>(Vec3::Zero(), Vec3::Zero(), ImuNoise{})),
               std::invalid_argument);
}

}  // namespace
}  // namespace ssf::optimizer
