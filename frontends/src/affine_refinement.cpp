#include "ssf/frontends/affine_refinement.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace ssf {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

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

// Scratch space reused across calls (the tracker calls this for every track of every
// frame; allocating it each time cost a tenth of the refinement).
struct Workspace {
  std::vector<double> grid;  // anchor samples on the (side + 2)^2 grid around anchor_uv
  std::vector<double> T;     // the template
  std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>> sd;  // steepest-descent images
  std::vector<double> diff;  // image minus template, per iteration
};

Workspace& workspace(int side) {
  thread_local Workspace w;
  const std::size_t n = static_cast<std::size_t>(side) * side, m = static_cast<std::size_t>(side + 2) * (side + 2);
  w.grid.resize(m);
  w.T.resize(n);
  w.sd.resize(n);
  w.diff.resize(n);
  return w;
}

/// Samples the anchor once per grid point: every pixel's value and its four neighbours of
/// the central differences come from the same grid (the corners are never needed). The
/// coordinates are formed as anchor_uv + offset, offset = pixel +- 1, as the stencil would.
bool sampleTemplateGrid(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, int h, std::vector<double>& grid) {
  const int g = 2 * h + 3;
  for (int j = 0; j < g; ++j) {
    for (int i = 0; i < g; ++i) {
      const bool corner = (i == 0 || i == g - 1) && (j == 0 || j == g - 1);
      if (corner) continue;
      if (!sample(anchor, anchor_uv.x() + (i - h - 1), anchor_uv.y() + (j - h - 1), &grid[j * g + i])) return false;
    }
  }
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
  const int g = side + 2;
  Workspace& w = workspace(side);
  if (!sampleTemplateGrid(anchor, anchor_uv, h, w.grid)) return out;
  // Template and its gradient (central differences of the bilinear samples). H is
  // symmetric: only its lower triangle is accumulated, the part LDLT reads.
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (int j = 0, k = 0; j < side; ++j) {
    const double* row = &w.grid[(j + 1) * g + 1];
    for (int i = 0; i < side; ++i, ++k) {
      const double rx = i - h, ry = j - h;
      const double gx = 0.5 * (row[i + 1] - row[i - 1]), gy = 0.5 * (row[i + g] - row[i - g]);
      w.T[static_cast<std::size_t>(k)] = row[i];
      // Warp increment q = r + D r + delta, parameters (D11, D21, D12, D22, delta_x, delta_y).
      Vector6d& s = w.sd[static_cast<std::size_t>(k)];
      s << gx * rx, gy * rx, gx * ry, gy * ry, gx, gy;
      for (int c = 0; c < 6; ++c) {
        for (int r = c; r < 6; ++r) H(r, c) += s(r) * s(c);
      }
    }
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(H);
  if (solver.info() != Eigen::Success) return out;

  Eigen::Vector2d centre = guess.centre;
  Eigen::Matrix2d A = guess.A;
  bool converged = false;
  double sum2 = 0.0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Vector6d b = Vector6d::Zero();
    sum2 = 0.0;
    // Brightness offset between the patches removed (mean difference).
    double mean = 0.0;
    for (int j = 0, k = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i, ++k) {
        const Eigen::Vector2d q = centre + A * Eigen::Vector2d(i - h, j - h);
        double v;
        if (!sample(image, q.x(), q.y(), &v)) return out;
        w.diff[static_cast<std::size_t>(k)] = v - w.T[static_cast<std::size_t>(k)];
        mean += w.diff[static_cast<std::size_t>(k)];
      }
    }
    mean /= n;
    for (int k = 0; k < n; ++k) {
      const double e = w.diff[static_cast<std::size_t>(k)] - mean;
      b.noalias() += w.sd[static_cast<std::size_t>(k)] * e;
      sum2 += e * e;
    }
    const Vector6d p = solver.solve(b);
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
