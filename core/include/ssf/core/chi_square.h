#pragma once
// Chi-square distribution without Boost: the regularized lower incomplete gamma
// function (series for x < a + 1, continued fraction otherwise) and its inverse by
// safeguarded Newton iteration. Used for the MSCKF's per-feature gate and for
// consistency (NEES) bands in tests.
namespace ssf {

/// P(X <= x) for X ~ chi-square with `dof` degrees of freedom (dof >= 1).
double chiSquareCdf(double x, int dof);

/// The p-quantile (0 < p < 1) of the chi-square distribution with `dof` degrees of freedom;
/// accurate to about 1e-10 relative.
double chiSquareQuantile(double p, int dof);

}  // namespace ssf
