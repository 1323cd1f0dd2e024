// The sliding window's own factors: the SE(3) right Jacobian, the learned relative-pose
// residual (with and without the translation-bias state), the Gauss-Markov link and the inverse-depth reprojection residual. Every analytic Jacobian is
// compared entry by entry with central differences taken *through the manifold*
// (PoseManifold::Plus), i.e. the tangent Jacobian Ceres actually uses.
#include <random>

#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/optimizer/gauss_markov_factor.h"
#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/estimator/optimizer/relative_pose_factor.h"
#include "ssf/estimator/optimizer/reprojection_factor.h"
#include "ssf/estimator/optimizer/se3_jacobian.h"

namespace ssf::optimizer {
namespace {

using PoseBlock = Eigen::Matrix<double, kPoseSize, 1>;

PoseBlock toBlock(const SE3& T) {
  PoseBlock x;
  x.head<3>() = T.translation();
  x.tail<4>() = T.rotation().coeffs();
  return x;
}

SE3 randomPose(std::mt19937_64& rng, double translation_scale, double angle_scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d t(n(rng), n(rng), n(rng));
  const Eigen::Vector3d phi(n(rng), n(rng), n(rng));
  return SE3(so3::expQuat(angle_scale * phi), translation_scale * t);
}

PoseBlock plus(const PoseBlock& x, const Vector6d& delta) {
  PoseBlock out;
  PoseManifold().Plus(x.data(), delta.data(), out.data());
  return out;
}

TEST(Se3Jacobian, RightJacobianInverseLinearizesLogOfRightPerturbation) {
  std::mt19937_64 rng(3);
  for (double angle : {0.0, 1e-4, 5e-3, 0.3, 1.2, 2.5}) {
    Vector6d xi;
    xi << 0.7, -0.4, 1.1, 0.0, 0.0, 0.0;
    if (angle > 0.0) xi.tail<3>() = angle * Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
    const SE3 T = SE3::exp(xi);
    const auto f = [&](const Vector6d& d) { return Vector6d((T * SE3::exp(d)).log()); };
    const Matrix6d numeric = test::centralDifference<6, 6>(f, Vector6d::Zero(), 1e-6);
    SSF_EXPECT_MATRIX_NEAR(se3RightJacobianInverse(xi), numeric, 1e-7);
    SSF_EXPECT_MATRIX_NEAR(se3RightJacobian(xi) * se3RightJacobianInverse(xi), Matrix6d::Identity(), 1e-10);
    // Exp(xi + d) ~= Exp(xi) Exp(Jr d): the definition of Jr itself.
    const auto g = [&](const Vector6d& d) { return Vector6d((T.inverse() * SE3::exp(xi + d)).log()); };
    SSF_EXPECT_MATRIX_NEAR(se3RightJacobian(xi), (test::centralDifference<6, 6>(g, Vector6d::Zero(), 1e-6)), 1e-7);
  }
}

TEST(RelativePoseFactor, ZeroResidualAtTheMeasurementAndWhitening) {
  std::mt19937_64 rng(5);
  const SE3 T_W_i = randomPose(rng, 3.0, 1.0);
  const SE3 T_i_j = randomPose(rng, 0.2, 0.1);
  Vector6d variance;
  variance << 1e-4, 4e-4, 1e-4, 1e-6, 1e-6, 4e-6;
  const RelativePoseFactor factor(T_i_j, RelativePoseFactor::sqrtInformationFromVariance(variance));
  const PoseBlock xi = toBlock(T_W_i), xj = toBlock(T_W_i * T_i_j);
  const double* params[] = {xi.data(), xj.data()};
  Vector6d r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // A 1 cm error along y of the error's own frame (sigma 2 cm) whitens to exactly 0.5.
  const SE3 off = T_i_j * SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0.01, 0));
  const PoseBlock xj_off = toBlock(T_W_i * off);
  const double* params_off[] = {xi.data(), xj_off.data()};
  ASSERT_TRUE(factor.Evaluate(params_off, r.data(), nullptr));
  EXPECT_NEAR(r.norm(), 0.5, 1e-6);
}

TEST(RelativePoseFactor, AnalyticJacobiansMatchNumericThroughTheManifold) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_W_i = randomPose(rng, 5.0, 1.5);
    const SE3 T_i_j = randomPose(rng, 0.3, 0.2);
    // The measurement is off from the state so that the residual (and Jr⁻¹) is not trivial.
    const SE3 measured = T_i_j * randomPose(rng, 0.05, trial < 10 ? 0.05 : 0.5);
    Matrix6d S = Matrix6d::Identity();
    S.diagonal() << 10, 20, 5, 50, 40, 30;
    S(0, 4) = 3.0;  // an off-diagonal entry, as a full sqrt information has
    const RelativePoseFactor factor(measured, S);
    const PoseBlock xi = toBlock(T_W_i), xj = toBlock(T_W_i * T_i_j);

    Vector6d r;
    Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor> Ji, Jj;
    double* jac[] = {Ji.data(), Jj.data()};
    const double* params[] = {xi.data(), xj.data()};
    ASSERT_TRUE(factor.Evaluate(params, r.data(), jac));
    EXPECT_TRUE(Ji.col(6).isZero()) << "the 7th ambient column stays zero";
    EXPECT_TRUE(Jj.col(6).isZero());

    const auto residual_i = [&](const Vector6d& d) {
      const PoseBlock xp = plus(xi, d);
      const double* p[] = {xp.data(), xj.data()};
      Vector6d out;
      factor.Evaluate(p, out.data(), nullptr);
      return out;
    };
    const auto residual_j = [&](const Vector6d& d) {
      const PoseBlock xp = plus(xj, d);
      const double* p[] = {xi.data(), xp.data()};
      Vector6d out;
      factor.Evaluate(p, out.data(), nullptr);
      return out;
    };
    const Matrix6d Ni = test::centralDifference<6, 6>(residual_i, Vector6d::Zero(), 1e-7);
    const Matrix6d Nj = test::centralDifference<6, 6>(residual_j, Vector6d::Zero(), 1e-7);
    SSF_EXPECT_MATRIX_NEAR(Ji.leftCols<6>(), Ni, 1e-5 * (1.0 + Ni.cwiseAbs().maxCoeff()));
    SSF_EXPECT_MATRIX_NEAR(Jj.leftCols<6>(), Nj, 1e-5 * (1.0 + Nj.cwiseAbs().maxCoeff()));
  }
}

// The biased factor is the plain one with t_net − b as its measured translation.
TEST(BiasedRelativePoseFactor, MeasuresTheTranslationLessTheBias) {
  std::mt19937_64 rng(21);
  const SE3 T_W_i = randomPose(rng, 3.0, 1.0);
  const SE3 T_i_j = randomPose(rng, 0.2, 0.1);
  const Eigen::Vector3d bias(0.03, -0.01, 0.02);
  Vector6d variance;
  variance << 1e-4, 4e-4, 1e-4, 1e-6, 1e-6, 4e-6;
  const Matrix6d S = RelativePoseFactor::sqrtInformationFromVariance(variance);
  // The network measured the truth plus the bias: zero residual at the true poses.
  const BiasedRelativePoseFactor factor(SE3(T_i_j.rotation(), T_i_j.translation() + bias), S);
  const PoseBlock xi = toBlock(T_W_i), xj = toBlock(T_W_i * T_i_j);
  const double* params[] = {xi.data(), xj.data(), bias.data()};
  Vector6d r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // Any other bias: exactly the plain factor with the corrected measurement.
  const Eigen::Vector3d other(-0.02, 0.05, 0.01);
  const double* params_other[] = {xi.data(), xj.data(), other.data()};
  ASSERT_TRUE(factor.Evaluate(params_other, r.data(), nullptr));
  const RelativePoseFactor plain(SE3(T_i_j.rotation(), T_i_j.translation() + bias - other), S);
  Vector6d r_plain;
  ASSERT_TRUE(plain.Evaluate(params, r_plain.data(), nullptr));
  SSF_EXPECT_MATRIX_NEAR(r, r_plain, 1e-12);
  EXPECT_GT(r.norm(), 1.0);
  // A zero gain leaves that axis' bias out: y and z white, only x corrected.
  const BiasedRelativePoseFactor partial(SE3(T_i_j.rotation(), T_i_j.translation() + bias), S, Eigen::Vector3d(1, 0, 0));
  ASSERT_TRUE(partial.Evaluate(params_other, r.data(), nullptr));
  const RelativePoseFactor plain_partial(
      SE3(T_i_j.rotation(), T_i_j.translation() + bias - Eigen::Vector3d(other.x(), 0.0, 0.0)), S);
  ASSERT_TRUE(plain_partial.Evaluate(params, r_plain.data(), nullptr));
  SSF_EXPECT_MATRIX_NEAR(r, r_plain, 1e-12);
}

TEST(BiasedRelativePoseFactor, AnalyticJacobiansMatchNumericThroughTheManifold) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_W_i = randomPose(rng, 5.0, 1.5);
    const SE3 T_i_j = randomPose(rng, 0.3, 0.2);
    const SE3 measured = T_i_j * randomPose(rng, 0.05, trial < 10 ? 0.05 : 0.5);
    const Eigen::Vector3d bias(n(rng), n(rng), n(rng));
    Matrix6d S = Matrix6d::Identity();
    S.diagonal() << 10, 20, 5, 50, 40, 30;
    S(0, 4) = 3.0;
    const BiasedRelativePoseFactor factor(measured, S, trial % 3 == 0 ? Eigen::Vector3d(1, 0, 1) : Eigen::Vector3d::Ones());
    const PoseBlock xi = toBlock(T_W_i), xj = toBlock(T_W_i * T_i_j);

    Vector6d r;
    Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor> Ji, Jj;
    Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Jb;
    double* jac[] = {Ji.data(), Jj.data(), Jb.data()};
    const double* params[] = {xi.data(), xj.data(), bias.data()};
    ASSERT_TRUE(factor.Evaluate(params, r.data(), jac));
    EXPECT_TRUE(Ji.col(6).isZero());
    EXPECT_TRUE(Jj.col(6).isZero());

    const auto evaluate = [&](const PoseBlock& a, const PoseBlock& b, const Eigen::Vector3d& c) {
      const double* p[] = {a.data(), b.data(), c.data()};
      Vector6d out;
      factor.Evaluate(p, out.data(), nullptr);
      return out;
    };
    const Matrix6d Ni = test::centralDifference<6, 6>(
        [&](const Vector6d& d) { return evaluate(plus(xi, d), xj, bias); }, Vector6d::Zero(), 1e-7);
    const Matrix6d Nj = test::centralDifference<6, 6>(
        [&](const Vector6d& d) { return evaluate(xi, plus(xj, d), bias); }, Vector6d::Zero(), 1e-7);
    const Eigen::Matrix<double, 6, 3> Nb = test::centralDifference<6, 3>(
        [&](const Eigen::Vector3d& d) { return evaluate(xi, xj, Eigen::Vector3d(bias + d)); }, Eigen::Vector3d::Zero(), 1e-7);
    SSF_EXPECT_MATRIX_NEAR(Ji.leftCols<6>(), Ni, 1e-5 * (1.0 + Ni.cwiseAbs().maxCoeff()));
    SSF_EXPECT_MATRIX_NEAR(Jj.leftCols<6>(), Nj, 1e-5 * (1.0 + Nj.cwiseAbs().maxCoeff()));
    SSF_EXPECT_MATRIX_NEAR(Jb, Nb, 1e-5 * (1.0 + Nb.cwiseAbs().maxCoeff()));
  }
}

TEST(GaussMarkovFactor, ResidualAndJacobiansAreTheWhitenedInnovation) {
  const GaussMarkovFactor factor(0.9, Eigen::Vector3d(0.1, 0.2, 0.5));
  const Eigen::Vector3d b_i(1.0, -2.0, 0.5), b_j(1.0, 0.0, 0.0);
  const double* params[] = {b_i.data(), b_j.data()};
  Eigen::Vector3d r;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Ji, Jj;
  double* jac[] = {Ji.data(), Jj.data()};
  ASSERT_TRUE(factor.Evaluate(params, r.data(), jac));
  // (b_j − 0.9 b_i) / σ_η by hand: (0.1 / 0.1, 1.8 / 0.2, −0.45 / 0.5).
  SSF_EXPECT_MATRIX_NEAR(r, Eigen::Vector3d(1.0, 9.0, -0.9), 1e-12);
  SSF_EXPECT_MATRIX_NEAR(Ji, Eigen::Matrix3d(Eigen::Vector3d(-9.0, -4.5, -1.8).asDiagonal()), 1e-12);
  SSF_EXPECT_MATRIX_NEAR(Jj, Eigen::Matrix3d(Eigen::Vector3d(10.0, 5.0, 2.0).asDiagonal()), 1e-12);
  EXPECT_THROW(GaussMarkovFactor(1.0, Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(GaussMarkovFactor(0.5, Eigen::Vector3d(1.0, 0.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(GaussMarkovFactor::fromCorrelationTime(0.0, Eigen::Vector3d::Ones()), std::invalid_argument);
}

// A chain started at the stationary N(0, σ²) and linked by fromCorrelationTime factors is
// the stationary process: every b_k has variance σ², and b_0, b_k correlate by φ^k.
TEST(GaussMarkovFactor, ChainFromTheStationaryPriorStaysStationary) {
  const double tau = 7.0;
  const Eigen::Vector3d sigma(0.01, 0.02, 0.05);
  const int K = 12;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * (K + 1), 3 * (K + 1));
  H.topLeftCorner<3, 3>() = sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  const auto factor = GaussMarkovFactor::fromCorrelationTime(tau, sigma);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int k = 1; k <= K; ++k) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Ji, Jj;
    double* jac[] = {Ji.data(), Jj.data()};
    const double* params[] = {zero.data(), zero.data()};
    Eigen::Vector3d r;
    ASSERT_TRUE(factor->Evaluate(params, r.data(), jac));
    Eigen::Matrix<double, 3, 6> J;
    J << Ji, Jj;
    H.block<6, 6>(3 * (k - 1), 3 * (k - 1)) += J.transpose() * J;
  }
  const Eigen::MatrixXd P = H.inverse();
  const double phi = std::exp(-1.0 / tau);
  for (int k = 0; k <= K; ++k) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(P(3 * k + a, 3 * k + a), sigma[a] * sigma[a], 1e-9 * sigma[a] * sigma[a]) << "k " << k;
      EXPECT_NEAR(P(a, 3 * k + a), std::pow(phi, k) * sigma[a] * sigma[a], 1e-9 * sigma[a] * sigma[a]) << "k " << k;
    }
  }
}

TEST(InverseDepthReprojectionFactor, ZeroResidualForTheTrueLandmark) {
  std::mt19937_64 rng(17);
  const SE3 T_B_C(so3::expQuat(Eigen::Vector3d(1.2, -1.2, 1.2)), Eigen::Vector3d(0.05, 0.02, -0.01));
  const SE3 T_W_a = randomPose(rng, 2.0, 0.5), T_W_j = T_W_a * randomPose(rng, 0.3, 0.1);
  const Eigen::Vector3d p_Ca(0.4, -0.3, 3.0);
  const Eigen::Vector3d p_W = T_W_a * (T_B_C * p_Ca);
  const Eigen::Vector3d p_Cj = (T_W_j * T_B_C).inverse() * p_W;
  ASSERT_GT(p_Cj.z(), 0.5);
  const InverseDepthReprojectionFactor factor(p_Ca.head<2>() / p_Ca.z(), p_Cj.head<2>() / p_Cj.z(), T_B_C, 1.0 / 460.0);
  const PoseBlock xa = toBlock(T_W_a), xj = toBlock(T_W_j);
  const double rho = 1.0 / p_Ca.z();
  const double* params[] = {xa.data(), xj.data(), &rho};
  Eigen::Vector2d r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // 10 % more inverse depth moves the reprojection by a computable amount (in pixels, sigma = 1 px).
  const double rho_off = 1.1 * rho;
  const double* params_off[] = {xa.data(), xj.data(), &rho_off};
  ASSERT_TRUE(factor.Evaluate(params_off, r.data(), nullptr));
  const Eigen::Vector3d p_Cj_off = (T_W_j * T_B_C).inverse() * (T_W_a * (T_B_C * (p_Ca / 1.1)));
  EXPECT_NEAR((r / 460.0 - (p_Cj_off.head<2>() / p_Cj_off.z() - p_Cj.head<2>() / p_Cj.z())).norm(), 0.0, 1e-12);
  // Behind the camera: an invalid step, not a residual.
  const double rho_neg = -rho;
  const double* params_neg[] = {xa.data(), xj.data(), &rho_neg};
  EXPECT_FALSE(factor.Evaluate(params_neg, r.data(), nullptr));
}

TEST(InverseDepthReprojectionFactor, AnalyticJacobiansMatchNumericThroughTheManifold) {
  std::mt19937_64 rng(23);
  const SE3 T_B_C(so3::expQuat(Eigen::Vector3d(1.2, -1.2, 1.2)), Eigen::Vector3d(0.05, 0.02, -0.01));
  std::normal_distribution<double> n(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 40 && checked < 20; ++trial) {
    const SE3 T_W_a = randomPose(rng, 3.0, 1.0), T_W_j = T_W_a * randomPose(rng, 0.4, 0.15);
    const Eigen::Vector3d p_Ca(0.5 * n(rng), 0.5 * n(rng), 2.0 + 3.0 * std::abs(n(rng)));
    const Eigen::Vector3d p_Cj = (T_W_j * T_B_C).inverse() * (T_W_a * (T_B_C * p_Ca));
    if (p_Cj.z() < 0.5) continue;
    ++checked;
    // Noisy observations so the residual is not zero.
    const Eigen::Vector2d xy_a = p_Ca.head<2>() / p_Ca.z() + 0.002 * Eigen::Vector2d(n(rng), n(rng));
    const Eigen::Vector2d xy_j = p_Cj.head<2>() / p_Cj.z() + 0.002 * Eigen::Vector2d(n(rng), n(rng));
    const InverseDepthReprojectionFactor factor(xy_a, xy_j, T_B_C, 0.002);
    const PoseBlock xa = toBlock(T_W_a), xj = toBlock(T_W_j);
    const double rho = 1.0 / p_Ca.z() * (1.0 + 0.05 * n(rng));

    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, kPoseSize, Eigen::RowMajor> Ja, Jj;
    Eigen::Vector2d Jrho;
    double* jac[] = {Ja.data(), Jj.data(), Jrho.data()};
    const double* params[] = {xa.data(), xj.data(), &rho};
    ASSERT_TRUE(factor.Evaluate(params, r.data(), jac));
    EXPECT_TRUE(Ja.col(6).isZero());
    EXPECT_TRUE(Jj.col(6).isZero());

    auto eval = [&](const PoseBlock& a, const PoseBlock& j, double inv_depth) {
      const double* p[] = {a.data(), j.data(), &inv_depth};
      Eigen::Vector2d out;
      factor.Evaluate(p, out.data(), nullptr);
      return out;
    };
    const auto Na = test::centralDifference<2, 6>([&](const Vector6d& d) { return eval(plus(xa, d), xj, rho); },
                                                  Vector6d::Zero(), 1e-7);
    const auto Nj = test::centralDifference<2, 6>([&](const Vector6d& d) { return eval(xa, plus(xj, d), rho); },
                                                  Vector6d::Zero(), 1e-7);
    const auto Nrho = test::centralDifference<2, 1>(
        [&](const Eigen::Matrix<double, 1, 1>& d) { return eval(xa, xj, rho + d(0)); }, Eigen::Matrix<double, 1, 1>::Zero(),
        1e-8);
    const double scale = 1.0 + std::max({Na.cwiseAbs().maxCoeff(), Nj.cwiseAbs().maxCoeff(), Nrho.cwiseAbs().maxCoeff()});
    SSF_EXPECT_MATRIX_NEAR(Ja.leftCols<6>(), Na, 1e-6 * scale);
    SSF_EXPECT_MATRIX_NEAR(Jj.leftCols<6>(), Nj, 1e-6 * scale);
    SSF_EXPECT_MATRIX_NEAR(Jrho, Nrho, 1e-6 * scale);
  }
  EXPECT_EQ(checked, 20);
}

}  // namespace
}  // namespace ssf::optimizer
