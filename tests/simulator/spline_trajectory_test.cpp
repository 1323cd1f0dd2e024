// Uniform B-spline trajectory: blending matrices against the textbook cubic, analytic
// derivatives against numeric differences, continuity across knots, and the fit error.
#include <cmath>

#include <gtest/gtest.h>

#include "ssf/core/so3.h"
#include "ssf/simulator/spline_trajectory.h"

namespace ssf::simulator {
namespace {

SplineTrajectory wigglySpline() {
  auto reference = [](double t) {
    const Eigen::Vector3d p(2.0 * std::sin(0.7 * t), std::cos(1.3 * t) - 0.5 * t, 0.3 * std::sin(2.1 * t));
    const Eigen::Vector3d phi(0.4 * std::sin(0.9 * t), 0.3 * std::cos(1.1 * t), 1.5 * std::sin(0.5 * t));
    return SE3(so3::expQuat(phi), p);
  };
  return SplineTrajectory::fitFromSamples(reference, 0.0, 6.0, 0.1);
}

TEST(SplineTrajectory, CubicBlendingMatrixMatchesTextbook) {
  Eigen::Matrix4d expected;  // rows: control point, columns: power of u (1/6 scale)
  expected << 1, -3, 3, -1, 4, 0, -6, 3, 1, 3, 3, -3, 0, 0, 0, 1;
  expected /= 6.0;
  const Eigen::MatrixXd m = uniformBSplineBlendingMatrix(4);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(m(r, c), expected(r, c), 1e-14) << r << "," << c;
  }
  const Eigen::MatrixXd cumulative = cumulativeBlendingMatrix(4);
  EXPECT_NEAR(cumulative(0, 0), 1.0, 1e-14);
  EXPECT_NEAR(cumulative(1, 0), 5.0 / 6.0, 1e-14);
  EXPECT_NEAR(cumulative(3, 3), 1.0 / 6.0, 1e-14);
}

TEST(SplineTrajectory, QuinticBasisIsAPartitionOfUnity) {
  const Eigen::MatrixXd m = uniformBSplineBlendingMatrix(6);
  for (double u : {0.0, 0.25, 0.5, 0.9}) {
    Eigen::VectorXd U(6);
    for (int n = 0; n < 6; ++n) U(n) = std::pow(u, n);
    const Eigen::VectorXd w = m * U;
    EXPECT_NEAR(w.sum(), 1.0, 1e-13);
    EXPECT_GE(w.minCoeff(), -1e-15);
  }
  // At u = 0 the quintic weights are (1, 26, 66, 26, 1, 0) / 120.
  EXPECT_NEAR(m(0, 0), 1.0 / 120.0, 1e-15);
  EXPECT_NEAR(m(2, 0), 66.0 / 120.0, 1e-15);
  EXPECT_NEAR(m(5, 0), 0.0, 1e-15);
}

TEST(SplineTrajectory, AnalyticDerivativesMatchNumericDifferences) {
  const SplineTrajectory spline = wigglySpline();
  const double h = 1e-5;
  for (double t : {0.31, 1.0, 2.55, 4.0, 5.93}) {
    const KinematicState s = spline.evaluate(t);
    const KinematicState sp = spline.evaluate(t + h);
    const KinematicState sm = spline.evaluate(t - h);
    const Eigen::Vector3d v_num = (sp.T_W_B.translation() - sm.T_W_B.translation()) / (2 * h);
    const Eigen::Vector3d a_num = (sp.v_W - sm.v_W) / (2 * h);
    const Eigen::Vector3d w_num =
        so3::log(sm.T_W_B.rotation().conjugate() * sp.T_W_B.rotation()) / (2 * h);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.v_W(i), v_num(i), 1e-6) << "t=" << t;
      EXPECT_NEAR(s.a_W(i), a_num(i), 1e-5) << "t=" << t;
      EXPECT_NEAR(s.omega_B(i), w_num(i), 1e-6) << "t=" << t;
    }
  }
}

TEST(SplineTrajectory, AccelerationAndRateAreContinuousAcrossKnots) {
  const SplineTrajectory spline = wigglySpline();
  for (double knot : {1.0, 2.0, 3.3}) {
    const KinematicState before = spline.evaluate(knot - 1e-9);
    const KinematicState after = spline.evaluate(knot + 1e-9);
    EXPECT_LT((before.a_W - after.a_W).norm(), 1e-6);
    EXPECT_LT((before.omega_B - after.omega_B).norm(), 1e-6);
  }
}

TEST(SplineTrajectory, FollowsTheSampledReference) {
  const SplineTrajectory spline = wigglySpline();
  for (double t = 0.0; t <= 6.0; t += 0.37) {
    const KinematicState s = spline.evaluate(t);
    const Eigen::Vector3d p(2.0 * std::sin(0.7 * t), std::cos(1.3 * t) - 0.5 * t, 0.3 * std::sin(2.1 * t));
    // B-splines smooth their control points: the quintic one by ~dt^2/4 |p''| (here <= 6 mm).
    EXPECT_LT((s.T_W_B.translation() - p).norm(), 7e-3) << "t=" << t;
  }
  EXPECT_THROW(spline.evaluate(6.5), std::out_of_range);
  EXPECT_THROW(spline.evaluate(-0.1), std::out_of_range);
}

}  // namespace
}  // namespace ssf::simulator
