#pragma once
// Central-difference Jacobians for checking analytic ones in tests.
#include <Eigen/Core>

namespace ssf::test {

/// d f / d x at x by central differences with step h: column j = (f(x + h e_j) - f(x - h e_j)) / 2h.
template <int Rows, int Cols, typename F>
Eigen::Matrix<double, Rows, Cols> centralDifference(F&& f, const Eigen::Matrix<double, Cols, 1>& x, double h) {
  Eigen::Matrix<double, Rows, Cols> J;
  for (int j = 0; j < Cols; ++j) {
    Eigen::Matrix<double, Cols, 1> plus = x, minus = x;
    plus(j) += h;
    minus(j) -= h;
    J.col(j) = (f(plus) - f(minus)) / (2.0 * h);
  }
  return J;
}

/// Per-entry comparison with a tolerance; reports the entry and both values on failure.
#define SSF_EXPECT_MATRIX_NEAR(actual, expected, tol)                                          \
  do {                                                                                         \
    const auto ssf_a_ = (actual).eval(); /* evaluated: an expression would dangle */           \
    const auto ssf_e_ = (expected).eval();                                                     \
    ASSERT_EQ(ssf_a_.rows(), ssf_e_.rows());                                                   \
    ASSERT_EQ(ssf_a_.cols(), ssf_e_.cols());                                                   \
    for (Eigen::Index ssf_r_ = 0; ssf_r_ < ssf_a_.rows(); ++ssf_r_)                            \
      for (Eigen::Index ssf_c_ = 0; ssf_c_ < ssf_a_.cols(); ++ssf_c_)                          \
        EXPECT_NEAR(ssf_a_(ssf_r_, ssf_c_), ssf_e_(ssf_r_, ssf_c_), (tol))                     \
            << "entry (" << ssf_r_ << "," << ssf_c_ << ")";                                    \
  } while (0)

}  // namespace ssf::test
