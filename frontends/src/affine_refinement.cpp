#include "ssf/frontends/affine_refinement.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace ssf {
namespace {

// Bilinear sample of a CV_8UC1 image; false outside [0, w-1) x [0, h-1).
bool sample(const cv::Mat& image, double x, double y, double* value) {
  if (!(x >= 0.0 && y >= 0.0 && x < image.cols - 1 && y < image.rows - 1)) return false;
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const double ax = x - x0, ay = y - y0;
  const unsigned char* r0 = image.ptr<unsigned char>(y0) + x0;
  const unsigned char* r1 = image.ptr<unsigned char>(y0 + 1) + x0;
  *value = (1.0 - ay) * ((1.0 - ax) * r0[0] + ax * r0[1]) + ay * ((1.0 - ax) * r1[0] + ax * r1[1]);
  return true;
}

}  // namespace

AffinePatch refineAffinePatch(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, const cv::Mat& image,
                              const AffinePatch& guess, const AffineRefinementOptions& options) {
  AffinePatch out = guess;
  out.ok = false;
  const int h = options.half_window_px;
  const int side = 2 * h + 1;
  const int n = side * side;
  // Template and its gradient (central differences of the bilinear samples).
  std::vector<double> T(static_cast<std::size_t>(n));
  std::vector<Eigen::Matrix<double, 6, 1>> sd(static_cast<std::size_t>(n));
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (int j = 0, k = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i, ++k) {
      const double rx = i - h, ry = j - h;
      const double x = anchor_uv.x() + rx, y = anchor_uv.y() + ry;
      double c, xm, xp, ym, yp;
      if (!sample(anchor, x, y, &c) || !sample(anchor, x - 1.0, y, &xm) || !sample(anchor, x + 1.0, y, &xp) ||
          !sample(anchor, x, y - 1.0, &ym) || !sample(anchor, x, y + 1.0, &yp)) {
        return out;
      }
      const double gx = 0.5 * (xp - xm), gy = 0.5 * (yp - ym);
      T[static_cast<std::size_t>(k)] = c;
      // Warp increment q = r + D r + delta, parameters (D11, D21, D12, D22, delta_x, delta_y).
      Eigen::Matrix<double, 6, 1>& s = sd[static_cast<std::size_t>(k)];
      s << gx * rx, gy * rx, gx * ry, gy * ry, gx, gy;
      H.noalias() += s * s.transpose();
    }
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(H);
  if (solver.info() != Eigen::Success) return out;

  Eigen::Vector2d centre = guess.centre;
  Eigen::Matrix2d A = guess.A;
  bool converged = false;
  double sum2 = 0.0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    sum2 = 0.0;
    // Brightness offset between the patches removed (mean difference).
    std::vector<double> diff(static_cast<std::size_t>(n));
    double mean = 0.0;
    for (int j = 0, k = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i, ++k) {
        const Eigen::Vector2d q = centre + A * Eigen::Vector2d(i - h, j - h);
        double v;
        if (!sample(image, q.x(), q.y(), &v)) return out;
        diff[static_cast<std::size_t>(k)] = v - T[static_cast<std::size_t>(k)];
        mean += diff[static_cast<std::size_t>(k)];
      }
    }
    mean /= n;
    for (int k = 0; k < n; ++k) {
      const double e = diff[static_cast<std::size_t>(k)] - mean;
      b.noalias() += sd[static_cast<std::size_t>(k)] * e;
      sum2 += e * e;
    }
    const Eigen::Matrix<double, 6, 1> p = solver.solve(b);
    // Inverse compositional update: W <- W o W(p)^-1, W(p): r -> (I + D) r + delta.
    Eigen::Matrix2d D;
    D << p(0), p(2), p(1), p(3);
    const Eigen::Matrix2d inverse = (Eigen::Matrix2d::Identity() + D).inverse();
    const Eigen::Matrix2d A_new = A * inverse;
    const Eigen::Vector2d centre_new = centre - A_new * p.tail<2>();
    const double step = (centre_new - centre).norm() + h * (A_new - A).cwiseAbs().maxCoeff();
    A = A_new;
    centre = centre_new;
    if (!A.allFinite() || !centre.allFinite()) return out;
    if (step < options.epsilon_px) {
      converged = true;
      break;
    }
  }
  out.centre = centre;
  out.A = A;
  out.rms_residual = std::sqrt(sum2 / n);
  out.ok = converged && (A - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() <= options.max_deformation;
  return out;
}

}  // namespace ssf
