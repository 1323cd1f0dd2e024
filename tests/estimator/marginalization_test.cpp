// Marginalization: the prior's Jacobian against numeric differentiation through the
// pose manifold; on a linear-Gaussian toy problem the reduced problem (prior + the
// remaining factors) gives the full problem's estimates of the kept variables to 1e-9,
// also after two marginalizations in a row; rank-deficient information keeps its rank;
// on a nonlinear IMU pose chain (poses, speeds, biases) the reduced solution matches the
// full one exactly when linearized at the optimum (the sliding-window case) and to a
// stated tolerance when linearized 5 cm / 3° away from it.
#include <memory>
#include <random>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/optimizer/imu_factor.h"
#include "ssf/estimator/optimizer/marginalization.h"
#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {
namespace {

using Vec3 = Eigen::Vector3d;

// r = Σ_k A_k x_k - b over Euclidean blocks.
class LinearCost final : public ceres::CostFunction {
 public:
  LinearCost(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd b) : A_(std::move(A)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, b_.size());
    r = -b_;
    for (std::size_t k = 0; k < A_.size(); ++k) {
      r += A_[k] * Eigen::Map<const Eigen::VectorXd>(x[k], A_[k].cols());
      if (jacobians && jacobians[k]) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[k], A_[k].rows(),
                                                                                              A_[k].cols());
        J = A_[k];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd b_;
};

struct Factor {
  std::shared_ptr<ceres::CostFunction> cost;
  std::vector<double*> blocks;
  bool touches(const std::vector<double*>& any) const {
    for (double* b : blocks)
      for (double* a : any)
        if (a == b) return true;
    return false;
  }
};

ceres::Problem::Options borrowedCosts() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

ceres::Solver::Options tightSolver() {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-20;
  options.gradient_tolerance = 1e-20;
  options.parameter_tolerance = 1e-20;
  options.num_threads = 1;
  return options;
}

// ------------------------------------------------------------------------------------------
// The prior's own Jacobian.

TEST(MarginalizationPrior, JacobianMatchesNumericThroughThePoseManifold) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  LinearPrior prior;
  double pose[7], other[9];
  Eigen::Matrix<double, 7, 1> pose0;
  pose0 << 1.0, -2.0, 0.5, so3::expQuat(Vec3(0.3, -0.4, 1.0)).coeffs();
  Eigen::VectorXd other0 = Eigen::VectorXd::NullaryExpr(9, [&] { return n01(rng); });
  prior.blocks = {pose, other};
  prior.ambient_sizes = {7, 9};
  prior.tangent_sizes = {6, 9};
  prior.is_pose = {true, false};
  prior.x0 = {pose0, other0};
  prior.J = Eigen::MatrixXd::NullaryExpr(15, 15, [&] { return n01(rng); });
  prior.r0 = Eigen::VectorXd::NullaryExpr(15, [&] { return n01(rng); });
  const MarginalizationPrior cost(prior);

  // Evaluate away from x0 (0.3 rad) so the J_r⁻¹ of the rotation difference matters.
  Eigen::Matrix<double, 6, 1> d0;
  d0 << 0.1, 0.2, -0.1, 0.2, -0.15, 0.2;
  PoseManifold manifold;
  manifold.Plus(pose0.data(), d0.data(), pose);
  Eigen::Map<Eigen::VectorXd>(other, 9) = other0 + Eigen::VectorXd::Constant(9, 0.3);

  Eigen::Matrix<double, 15, 7, Eigen::RowMajor> J_pose;
  Eigen::Matrix<double, 15, 9, Eigen::RowMajor> J_other;
  double* jac[] = {J_pose.data(), J_other.data()};
  const double* params[] = {pose, other};
  Eigen::VectorXd r(15);
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
  // At x0 the residual is r0.
  const double* at_x0[] = {pose0.data(), other0.data()};
  Eigen::VectorXd r_at_x0(15);
  cost.Evaluate(at_x0, r_at_x0.data(), nullptr);
  SSF_EXPECT_MATRIX_NEAR(r_at_x0, prior.r0, 1e-12);

  Eigen::Matrix<double, 7, 1> base;
  base << Eigen::Map<Eigen::Matrix<double, 7, 1>>(pose);
  const auto f_pose = [&](const Eigen::Matrix<double, 6, 1>& d) {
    double moved[7];
    manifold.Plus(base.data(), d.data(), moved);
    const double* p[] = {moved, other};
    Eigen::Matrix<double, 15, 1> out;
    cost.Evaluate(p, out.data(), nullptr);
    return out;
  };
  const auto numeric = test::centralDifference<15, 6>(f_pose, Eigen::Matrix<double, 6, 1>::Zero(), 1e-6);
  SSF_EXPECT_MATRIX_NEAR(J_pose.leftCols<6>(), numeric, 1e-8);
  EXPECT_TRUE(J_pose.col(6).isZero());
  SSF_EXPECT_MATRIX_NEAR(J_other, prior.J.rightCols<9>(), 0.0);
}

// ------------------------------------------------------------------------------------------
// Linear-Gaussian toy: 6 blocks of dimension 2 and 3 with random linear factors.

struct LinearToy {
  std::vector<Eigen::VectorXd> x;  // storage of every block
  std::vector<Factor> factors;

  explicit LinearToy(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    const std::vector<int> dims = {2, 3, 2, 3, 2, 2};
    for (int d : dims) x.push_back(Eigen::VectorXd::NullaryExpr(d, [&] { return n01(rng); }));
    const auto add = [&](std::vector<int> ids, int rows) {
      std::vector<Eigen::MatrixXd> A;
      std::vector<double*> blocks;
      for (int id : ids) {
        A.push_back(Eigen::MatrixXd::NullaryExpr(rows, dims[id], [&] { return n01(rng); }));
        blocks.push_back(x[id].data());
      }
      const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(rows, [&] { return n01(rng); });
      factors.push_back(Factor{std::make_shared<LinearCost>(A, b), blocks});
    };
    add({0}, 2);            // prior on x0
    for (int k = 0; k + 1 < 6; ++k) add({k, k + 1}, 3);  // chain
    add({0, 3}, 2);         // loop: marginalizing x0 fills in x1-x3
    add({1, 2, 4}, 4);      // a three-block factor
    add({5}, 1);            // a weak measurement
  }

  // Solves the problem made of `factors` plus an optional prior; returns the values.
  std::vector<Eigen::VectorXd> solve(const std::vector<const Factor*>& use, const MarginalizationPrior* prior) {
    ceres::Problem problem(borrowedCosts());
    for (const Factor* f : use) problem.AddResidualBlock(f->cost.get(), nullptr, f->blocks);
    if (prior) problem.AddResidualBlock(const_cast<MarginalizationPrior*>(prior), nullptr, prior->parameterBlocks());
    ceres::Solver::Summary summary;
    ceres::Solve(tightSolver(), &problem, &summary);
    EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
    return x;
  }
};

std::vector<const Factor*> select(const std::vector<Factor>& factors, const std::vector<double*>& blocks,
                                  bool touching) {
  std::vector<const Factor*> out;
  for (const Factor& f : factors)
    if (f.touches(blocks) == touching) out.push_back(&f);
  return out;
}

TEST(Marginalization, LinearToyReducedProblemReproducesTheFullSolution) {
  LinearToy toy(17);
  const std::vector<Eigen::VectorXd> start = toy.x;
  std::vector<const Factor*> all;
  for (const Factor& f : toy.factors) all.push_back(&f);
  const auto full = toy.solve(all, nullptr);

  // Linearize at an arbitrary point (the start): the problem is linear, so any point is exact.
  toy.x = start;
  const std::vector<double*> drop = {toy.x[0].data()};
  Marginalizer marginalizer;
  for (const Factor* f : select(toy.factors, drop, true)) marginalizer.addResidualBlock(f->cost.get(), nullptr, f->blocks);
  const LinearPrior linear = marginalizer.marginalize(drop);
  ASSERT_EQ(linear.blocks.size(), 2u);  // x1 (chain) and x3 (loop)
  // 7 rows (prior 2, chain 3, loop 2) minus x0's 2 dims: rank 5 over the 6 kept dims.
  EXPECT_EQ(linear.r0.size(), 5);
  const MarginalizationPrior prior(linear);
  const auto reduced = toy.solve(select(toy.factors, drop, false), &prior);
  for (int k = 1; k < 6; ++k) SSF_EXPECT_MATRIX_NEAR(reduced[k], full[k], 1e-9);

  // Second marginalization (x1), with the first prior among its residuals.
  toy.x = start;
  const std::vector<double*> drop1 = {toy.x[1].data()};
  Marginalizer second;
  second.addResidualBlock(&prior, nullptr, prior.parameterBlocks());
  for (const Factor* f : select(toy.factors, drop1, true))
    if (!f->touches(drop)) second.addResidualBlock(f->cost.get(), nullptr, f->blocks);
  const MarginalizationPrior prior2(second.marginalize(drop1));
  std::vector<const Factor*> rest;
  for (const Factor& f : toy.factors)
    if (!f.touches({toy.x[0].data(), toy.x[1].data()})) rest.push_back(&f);
  const auto reduced2 = toy.solve(rest, &prior2);
  for (int k = 2; k < 6; ++k) SSF_EXPECT_MATRIX_NEAR(reduced2[k], full[k], 1e-9);
}

// Two blocks tied only by a relative factor: the marginal of x1 after dropping x0 has no
// information (the relative factor is absorbed by x0). A prior on x0 alone gives a
// full-rank prior on x1 through the relative factor; an absolute offset is unobservable.
TEST(Marginalization, EigenvalueCutoffKeepsTheRankOfTheInformation) {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3), x1 = Eigen::VectorXd::Ones(3), x2 = Eigen::VectorXd::Zero(3);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
  LinearCost relative01({-I, I}, Eigen::VectorXd::Ones(3));
  Eigen::MatrixXd A(2, 3);
  A << 1, 0, 0, 0, 1, 0;  // observes only x and y of x0 - x2
  LinearCost partial({A, -A}, Eigen::VectorXd::Zero(2));
  Marginalizer m;
  m.addResidualBlock(&relative01, nullptr, {x0.data(), x1.data()});
  m.addResidualBlock(&partial, nullptr, {x0.data(), x2.data()});
  const LinearPrior p = m.marginalize({x0.data()});
  ASSERT_EQ(p.blocks.size(), 2u);
  // Kept (x1, x2): 6 dims; the information is x1 - x2 in x and y only: rank 2.
  EXPECT_EQ(p.r0.size(), 2);
  EXPECT_EQ(p.J.rows(), 2);
  EXPECT_EQ(p.J.cols(), 6);
  EXPECT_THROW(m.marginalize({x0.data() + 1}), std::invalid_argument);
  EXPECT_THROW(m.marginalize({x0.data(), x0.data()}), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// Nonlinear: a chain of 5 IMU keyframes 0.5 s apart (real preintegration of noisy
// readings), noisy position fixes on every pose, and a prior on the first state.

class PositionFactor final : public ceres::SizedCostFunction<3, kPoseSize> {
 public:
  PositionFactor(const Vec3& measured, double sigma) : measured_(measured), sigma_(sigma) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    Eigen::Map<Vec3> r(residuals);
    r = (Eigen::Map<const Vec3>(x[0]) - measured_) / sigma_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jacobians[0]);
      J.setZero();
      J.leftCols<3>() = Eigen::Matrix3d::Identity() / sigma_;
    }
    return true;
  }

 private:
  Vec3 measured_;
  double sigma_;
};

struct ImuChain {
  static constexpr int kFrames = 5;
  std::vector<Eigen::Matrix<double, 7, 1>> pose, pose_true;
  std::vector<Eigen::Matrix<double, 9, 1>> sb, sb_true;
  std::vector<Factor> factors;
  std::vector<std::shared_ptr<ImuPreintegration>> preintegrations;
  PoseManifold manifold;

  // `start_error` scales the start's departure from the truth (the same random draws).
  explicit ImuChain(double start_error = 0.05) : pose(kFrames), pose_true(kFrames), sb(kFrames), sb_true(kFrames) {
    std::mt19937 rng(23);
    std::normal_distribution<double> n01(0.0, 1.0);
    const auto randn = [&] { return Vec3(n01(rng), n01(rng), n01(rng)); };
    const ImuNoise noise;
    const double dt = 0.005;
    // Truth: integrate noise-free readings exactly like the preintegrator does.
    Eigen::Quaterniond q = so3::expQuat(Vec3(0.1, -0.05, 0.7));
    Vec3 p(1, 2, 3), v(0.5, -0.3, 0.1);
    const Vec3 bg(0.003, -0.002, 0.001), ba(0.05, -0.03, 0.02);
    for (int k = 0; k < kFrames; ++k) {
      pose_true[k] << p, q.coeffs();
      sb_true[k] << v, bg, ba;
      if (k + 1 == kFrames) break;
      auto pre = std::make_shared<ImuPreintegration>(Vec3::Zero(), Vec3::Zero(), noise);
      auto truth = std::make_shared<ImuPreintegration>(bg, ba, noise);
      for (int s = 0; s < 100; ++s) {
        const double t = (k * 100 + s) * dt;
        const Vec3 w(0.6 * std::sin(1.1 * t), 0.5 * std::cos(0.7 * t), 0.8 * std::sin(0.5 * t + 1));
        const Vec3 a(1.5 * std::cos(0.9 * t), 1.0 * std::sin(1.3 * t), 9.81 + 0.8 * std::sin(0.6 * t));
        truth->integrate(dt, w + bg, a + ba);
        pre->integrate(dt, w + bg + noise.gyroNoiseStd(dt) * randn(), a + ba + noise.accelNoiseStd(dt) * randn());
      }
      const double T = truth->deltaTime();
      const Eigen::Matrix3d R = q.toRotationMatrix();
      p = p + v * T + 0.5 * kGravityW * T * T + R * truth->deltaPosition();
      v = v + kGravityW * T + R * truth->deltaVelocity();
      q = (q * truth->deltaRotation()).normalized();
      preintegrations.push_back(pre);
    }
    // Start: truth perturbed by start_error [m, rad, m/s] per axis (default 5 cm, 3°, 5 cm/s).
    for (int k = 0; k < kFrames; ++k) {
      Eigen::Matrix<double, 6, 1> d;
      d << start_error * randn(), start_error * randn();
      manifold.Plus(pose_true[k].data(), d.data(), pose[k].data());
      sb[k] = sb_true[k];
      sb[k].head<3>() += start_error * randn();
      sb[k].tail<6>().setZero();
    }
    for (int k = 0; k + 1 < kFrames; ++k)
      factors.push_back(Factor{std::make_shared<ImuFactor>(preintegrations[k]),
                               {pose[k].data(), sb[k].data(), pose[k + 1].data(), sb[k + 1].data()}});
    for (int k = 0; k < kFrames; ++k)
      factors.push_back(Factor{std::make_shared<PositionFactor>(pose_true[k].head<3>() + 0.02 * randn(), 0.02),
                               {pose[k].data()}});
    // Prior on state 0: 2 cm / 1° on the pose, 5 cm/s, bias σ 0.01 rad/s and 0.1 m/s^2.
    LinearPrior p0;
    p0.blocks = {pose[0].data(), sb[0].data()};
    p0.ambient_sizes = {7, 9};
    p0.tangent_sizes = {6, 9};
    p0.is_pose = {true, false};
    Eigen::Matrix<double, 7, 1> pose0_meas;
    Eigen::Matrix<double, 6, 1> d;
    d << 0.02 * randn(), 0.017 * randn();
    manifold.Plus(pose_true[0].data(), d.data(), pose0_meas.data());
    Eigen::VectorXd sb0_meas = sb_true[0];
    sb0_meas.head<3>() += 0.05 * randn();
    sb0_meas.tail<6>().setZero();
    p0.x0 = {pose0_meas, sb0_meas};
    Eigen::VectorXd sigma(15);
    sigma << Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Constant(0.017), Eigen::Vector3d::Constant(0.05),
        Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.1);
    p0.J = sigma.cwiseInverse().asDiagonal();
    p0.r0 = Eigen::VectorXd::Zero(15);
    factors.push_back(Factor{std::make_shared<MarginalizationPrior>(p0), {pose[0].data(), sb[0].data()}});
  }

  void solve(const std::vector<const Factor*>& use, const MarginalizationPrior* prior) {
    ceres::Problem problem(borrowedCosts());
    for (const Factor* f : use) problem.AddResidualBlock(f->cost.get(), nullptr, f->blocks);
    if (prior) problem.AddResidualBlock(const_cast<MarginalizationPrior*>(prior), nullptr, prior->parameterBlocks());
    for (auto& x : pose)
      if (problem.HasParameterBlock(x.data())) problem.SetManifold(x.data(), &manifold);
    ceres::Solver::Options options = tightSolver();
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-14;
    options.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    EXPECT_EQ(summary.termination_type, ceres::CONVERGENCE) << summary.BriefReport();
  }

  LinearPrior marginalizeFirst() {
    const std::vector<double*> drop = {pose[0].data(), sb[0].data()};
    Marginalizer m;
    for (auto& x : pose) m.setPoseBlock(x.data());
    for (const Factor* f : select(factors, drop, true)) m.addResidualBlock(f->cost.get(), nullptr, f->blocks);
    return m.marginalize(drop);
  }

  // Largest position [m] and rotation [rad] and speed-bias difference from `other`, states 1..4.
  Eigen::Vector3d maxDifference(const ImuChain& other) const {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int k = 1; k < kFrames; ++k) {
      Eigen::Matrix<double, 6, 1> d;
      manifold.Minus(pose[k].data(), other.pose[k].data(), d.data());
      out(0) = std::max(out(0), d.head<3>().norm());
      out(1) = std::max(out(1), d.tail<3>().norm());
      out(2) = std::max(out(2), (sb[k] - other.sb[k]).cwiseAbs().maxCoeff());
    }
    return out;
  }
};

TEST(Marginalization, NonlinearImuChainAtTheOptimumReproducesTheFullSolution) {
  ImuChain full;
  std::vector<const Factor*> all;
  for (const Factor& f : full.factors) all.push_back(&f);
  full.solve(all, nullptr);
  // Sanity: the full solution is near the truth (σ ~ 2 cm from the fixes).
  for (int k = 0; k < ImuChain::kFrames; ++k) EXPECT_LT((full.pose[k] - full.pose_true[k]).head<3>().norm(), 0.06);

  // Window case: marginalize state 0 at the current (optimal) estimate, then re-solve
  // the reduced problem from a perturbed start.
  ImuChain reduced;
  reduced.pose = full.pose;
  reduced.sb = full.sb;
  const MarginalizationPrior prior(reduced.marginalizeFirst());
  EXPECT_EQ(prior.prior().r0.size(), 15);  // pose_1 and speedbias_1: 6 + 9, full rank
  const std::vector<double*> drop = {reduced.pose[0].data(), reduced.sb[0].data()};
  for (int k = 1; k < ImuChain::kFrames; ++k) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Constant(0.03);
    const Eigen::Matrix<double, 7, 1> at = reduced.pose[k];
    reduced.manifold.Plus(at.data(), d.data(), reduced.pose[k].data());
    reduced.sb[k].head<3>() += Vec3::Constant(0.03);
  }
  reduced.solve(select(reduced.factors, drop, false), &prior);
  const Eigen::Vector3d diff = reduced.maxDifference(full);
  EXPECT_LT(diff(0), 1e-8);
  EXPECT_LT(diff(1), 1e-8);
  EXPECT_LT(diff(2), 1e-7);
}

// Linearized at the start, δ = 5 cm / 3° / 5 cm/s per axis from the truth (|δθ| ≈ 0.09 rad
// here): the prior's fixed Jacobian is wrong by O(δ), so the reduced optimum moves by
// O(δ²·curvature). The dominant curvature is gravity in Δp: |δθ|²·½ g Δt² ≈ 0.09²·1.23 m
// ≈ 1 cm. Asserted: under 2.5 cm / 0.5° / 0.05 (speed-bias), and second order: halving δ
// divides the difference by 3 to 5.
TEST(Marginalization, NonlinearImuChainAwayFromTheOptimumStaysClose) {
  ImuChain full;
  std::vector<const Factor*> all;
  for (const Factor& f : full.factors) all.push_back(&f);
  full.solve(all, nullptr);

  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (double start_error : {0.05, 0.025}) {
    ImuChain reduced(start_error);  // values at the perturbed start
    const MarginalizationPrior prior(reduced.marginalizeFirst());
    const std::vector<double*> drop = {reduced.pose[0].data(), reduced.sb[0].data()};
    reduced.solve(select(reduced.factors, drop, false), &prior);
    const Eigen::Vector3d diff = reduced.maxDifference(full);
    std::printf("linearized %.3f from the truth: max |dp| %.3g m, |dtheta| %.3g rad, |d speed-bias| %.3g\n",
                start_error, diff(0), diff(1), diff(2));
    if (start_error == 0.05) {
      EXPECT_LT(diff(0), 2.5e-2);
      EXPECT_LT(diff(1), 0.5 * M_PI / 180.0);
      EXPECT_LT(diff(2), 5e-2);
    } else {
      for (int c = 0; c < 3; ++c) {
        EXPECT_GT(previous(c) / diff(c), 3.0) << c;
        EXPECT_LT(previous(c) / diff(c), 5.0) << c;
      }
    }
    previous = diff;
  }
}

}  // namespace
}  // namespace ssf::optimizer
