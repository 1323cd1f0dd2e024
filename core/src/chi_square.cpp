#include "ssf/core/chi_square.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssf {
namespace {

// Regularized lower incomplete gamma P(a, x).
double regularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = e^{-x} x^a / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return std::exp(log_prefactor) * sum;
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefactor) * h;
}

}  // namespace

double chiSquareCdf(double x, int dof) { return regularizedGammaP(0.5 * dof, 0.5 * x); }

double chiSquareQuantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0) || dof < 1) return std::numeric_limits<double>::quiet_NaN();
  const double k = dof;
  // Wilson-Hilferty start, then Newton on the CDF kept inside a bracket.
  const double z = std::sqrt(2.0) * [&] {
    // Inverse error function by Newton from a rough start.
    const double y = 2.0 * p - 1.0;
    double w = 0.0;
    for (int i = 0; i < 60; ++i) {
      const double f = std::erf(w) - y;
      w -= f / (2.0 / std::sqrt(M_PI) * std::exp(-w * w));
      w = std::clamp(w, -6.0, 6.0);
    }
    return w;
  }();
  const double c = 2.0 / (9.0 * k);
  double x = std::max(1e-8, k * std::pow(1.0 - c + z * std::sqrt(c), 3));
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i) {
    const double f = chiSquareCdf(x, dof) - p;
    if (f < 0.0) lo = x; else hi = x;
    if (std::abs(f) < 1e-14) break;
    const double log_pdf = (0.5 * k - 1.0) * std::log(x) - 0.5 * x - 0.5 * k * std::log(2.0) - std::lgamma(0.5 * k);
    double next = x - f / std::exp(log_pdf);
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
    if (std::abs(next - x) < 1e-12 * x) { x = next; break; }
    x = next;
  }
  return x;
}

}  // namespace ssf
