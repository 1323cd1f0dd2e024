#include "ssf/frontends/affine_refinement.h"

#include <cmath>
#include <vector>

#include <Eigen/LU>

namespace ssf {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Bilinear sample of a CV_8UC1 image; false outside [0, w-1) x [0, h-1).
inline bool sample(const cv::Mat& image, double x, double y, double* value) {
  if (!(x >= 0.0 && y >= 0.0 && x < image.cols - 1 && y < image.rows - 1)) return false;
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const double ax = x - x0, ay = y - y0;
  const unsigned char* r0 = image.ptr<unsigned char>(y0) + x0;
  const unsigned char* r1 = r0 + image.step[0];
  *value = (1.0 - ay) * ((1.0 - ax) * r0[0] + ax * r0[1]) + ay * ((1.0 - ax) * r1[0] + ax * r1[1]);
  return true;
}

/// Samples the anchor once per grid point: every pixel's value and its four neighbours of
/// the central differences come from the same grid (the corners are never needed). The
/// coordinates are formed as anchor_uv + offset, offset = pixel +- 1, as the stencil would.
bool sampleTemplateGrid(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, int h, std::vector<double>& grid) {
  const int g = 2 * h + 3;
  grid.resize(static_cast<std::size_t>(g) * g);
  for (int j = 0; j < g; ++j) {
    for (int i = 0; i < g; ++i) {
      const bool corner = (i == 0 || i == g - 1) && (j == 0 || j == g - 1);
      if (corner) continue;
      if (!sample(anchor, anchor_uv.x() + (i - h - 1), anchor_uv.y() + (j - h - 1), &grid[j * g + i])) return false;
    }
  }
  return true;
}

/// Whether the whole warped window samples inside the image: the window's corners with a
/// margin far above the rounding of the per-pixel coordinates (the warp is affine, so the
/// other pixels lie between the corners).
bool windowInside(const cv::Mat& image, const Eigen::Vector2d& centre, const Eigen::Matrix2d& A, int h) {
  constexpr double kMargin = 1e-6;
  for (const double rx : {-h, h}) {
    for (const double ry : {-h, h}) {
      const Eigen::Vector2d q = centre + A * Eigen::Vector2d(rx, ry);
      if (!(q.x() >= kMargin && q.y() >= kMargin && q.x() < image.cols - 1 - kMargin && q.y() < image.rows - 1 - kMargin)) {
        return false;
      }
    }
  }
  return true;
}

/// Image minus template at the warped window (the brightness offset, their mean, removed
/// by the caller); false where the window leaves the image. kChecked: test every pixel
/// (windows near the border). `columns` is scratch for 2 (2 h + 1) values.
template <bool kChecked>
bool residuals(const AffineTemplate& patch, const cv::Mat& image, const Eigen::Vector2d& centre, const Eigen::Matrix2d& A,
               double* columns, double* diff, double* mean) {
  const int h = patch.half_window_px;
  const int side = 2 * h + 1;
  const double cx = centre.x(), cy = centre.y();
  // q = centre + A r: the column terms are the same in every row.
  double* column_x = columns;
  double* column_y = columns + side;
  for (int i = 0; i < side; ++i) {
    column_x[i] = A(0, 0) * (i - h);
    column_y[i] = A(1, 0) * (i - h);
  }
  const double* values = patch.values.data();
  const unsigned char* data = image.data;
  const std::size_t step = image.step[0];
  const double x_end = image.cols - 1, y_end = image.rows - 1;
  double sum = 0.0;
  for (int j = 0, k = 0; j < side; ++j) {
    const double row_x = A(0, 1) * (j - h), row_y = A(1, 1) * (j - h);
    for (int i = 0; i < side; ++i, ++k) {
      const double x = cx + (column_x[i] + row_x), y = cy + (column_y[i] + row_y);
      if (kChecked && !(x >= 0.0 && y >= 0.0 && x < x_end && y < y_end)) return false;
      const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
      const double ax = x - x0, ay = y - y0;
      const unsigned char* r0 = data + static_cast<std::size_t>(y0) * step + x0;
      const unsigned char* r1 = r0 + step;
      const double v = (1.0 - ay) * ((1.0 - ax) * r0[0] + ax * r0[1]) + ay * ((1.0 - ax) * r1[0] + ax * r1[1]);
      diff[k] = v - values[k];
      sum += diff[k];
    }
  }
  *mean = sum / (side * side);
  return true;
}

/// Steepest-descent images times the offset-free residuals, and their sum of squares.
/// The warp increment is q = r + D r + delta, parameters (D11, D21, D12, D22, delta_x, delta_y).
Vector6d descent(const AffineTemplate& patch, const double* diff, double mean, double* sum2) {
  const int h = patch.half_window_px;
  const int side = 2 * h + 1;
  const double* gradient = patch.gradient.data();
  Eigen::Vector2d b_rx = Eigen::Vector2d::Zero(), b_ry = Eigen::Vector2d::Zero(), b_1 = Eigen::Vector2d::Zero();
  double s2 = 0.0;
  for (int j = 0, k = 0; j < side; ++j) {
    const double ry = j - h;
    for (int i = 0; i < side; ++i, ++k) {
      const double rx = i - h;
      const Eigen::Map<const Eigen::Vector2d> g(gradient + 2 * k);
      const double e = diff[k] - mean;
      b_rx += (g * rx) * e;
      b_ry += (g * ry) * e;
      b_1 += g * e;
      s2 += e * e;
    }
  }
  *sum2 = s2;
  Vector6d b;
  b << b_rx, b_ry, b_1;
  return b;
}

}  // namespace

AffineTemplate makeAffineTemplate(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, int half_window_px) {
  AffineTemplate patch;
  const int h = half_window_px;
  const int side = 2 * h + 1;
  const int g = side + 2;
  patch.half_window_px = h;
  thread_local std::vector<double> grid;
  if (!sampleTemplateGrid(anchor, anchor_uv, h, grid)) return patch;
  const std::size_t n = static_cast<std::size_t>(side) * side;
  patch.values.resize(n);
  patch.gradient.resize(2 * n);
  // Template and its gradient (central differences of the bilinear samples). H is
  // symmetric: only its lower triangle is accumulated, the part LDLT reads.
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (int j = 0, k = 0; j < side; ++j) {
    const double* row = &grid[static_cast<std::size_t>((j + 1) * g + 1)];
    for (int i = 0; i < side; ++i, ++k) {
      const double rx = i - h, ry = j - h;
      const double gx = 0.5 * (row[i + 1] - row[i - 1]), gy = 0.5 * (row[i + g] - row[i - g]);
      patch.values[static_cast<std::size_t>(k)] = row[i];
      patch.gradient[2 * static_cast<std::size_t>(k)] = gx;
      patch.gradient[2 * static_cast<std::size_t>(k) + 1] = gy;
      Vector6d s;
      s << gx * rx, gy * rx, gx * ry, gy * ry, gx, gy;
      for (int c = 0; c < 6; ++c) {
        for (int r = c; r < 6; ++r) H(r, c) += s(r) * s(c);
      }
    }
  }
  patch.hessian.compute(H);
  patch.ok = patch.hessian.info() == Eigen::Success;
  return patch;
}

AffinePatch refineAffinePatch(const AffineTemplate& patch, const cv::Mat& image, const AffinePatch& guess,
                              const AffineRefinementOptions& options) {
  AffinePatch out = guess;
  out.ok = false;
  if (!patch.ok || patch.half_window_px != options.half_window_px) return out;
  const int h = patch.half_window_px;
  thread_local std::vector<double> diff, columns;
  diff.resize(patch.values.size());
  columns.resize(2 * static_cast<std::size_t>(2 * h + 1));
  Eigen::Vector2d centre = guess.centre;
  Eigen::Matrix2d A = guess.A;
  bool converged = false;
  double sum2 = 0.0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    double mean = 0.0;
    const bool inside = windowInside(image, centre, A, h)
                            ? residuals<false>(patch, image, centre, A, columns.data(), diff.data(), &mean)
                            : residuals<true>(patch, image, centre, A, columns.data(), diff.data(), &mean);
    if (!inside) return out;
    const Vector6d p = patch.hessian.solve(descent(patch, diff.data(), mean, &sum2));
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
  out.rms_residual = std::sqrt(sum2 / static_cast<double>(patch.values.size()));
  out.ok = converged && (A - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() <= options.max_deformation;
  return out;
}

AffinePatch refineAffinePatch(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, const cv::Mat& image,
                              const AffinePatch& guess, const AffineRefinementOptions& options) {
  return refineAffinePatch(makeAffineTemplate(anchor, anchor_uv, options.half_window_px), image, guess, options);
}

}  // namespace ssf
