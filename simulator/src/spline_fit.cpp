#include "ssf/simulator/spline_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "ssf/core/so3.h"

namespace ssf::simulator {
namespace {

constexpr int kPosOrder = SplineTrajectory::kPositionOrder;
constexpr int kRotOrder = SplineTrajectory::kRotationOrder;

/// Segment index and blending weights of time t (the layout SplineTrajectory::evaluate uses).
struct SegmentWeights {
  int segment = 0;
  Eigen::VectorXd weights;
};

SegmentWeights weightsAt(double t, double t_start, double dt, int segments, const Eigen::MatrixXd& blending) {
  const double x = std::max(0.0, (t - t_start) / dt);
  SegmentWeights w;
  w.segment = std::min(static_cast<int>(std::floor(x)), segments - 1);
  const double u = x - w.segment;
  Eigen::VectorXd U(blending.cols());
  for (int n = 0; n < U.size(); ++n) U(n) = std::pow(u, n);
  w.weights = blending * U;
  return w;
}

// Quaternion helpers on w-first arrays (ceres/rotation.h convention); Eigen's parameter
// blocks are x, y, z, w.
template <typename T>
void toWFirst(const T* xyzw, T* wxyz) {
  wxyz[0] = xyzw[3];
  wxyz[1] = xyzw[0];
  wxyz[2] = xyzw[1];
  wxyz[3] = xyzw[2];
}
template <typename T>
void conjugate(const T* q, T* out) {
  out[0] = q[0];
  out[1] = -q[1];
  out[2] = -q[2];
  out[3] = -q[3];
}
/// Log(a^-1 b) for w-first unit quaternions.
template <typename T>
void relativeLog(const T* a, const T* b, T* phi) {
  T ac[4], r[4];
  conjugate(a, ac);
  ceres::QuaternionProduct(ac, b, r);
  ceres::QuaternionToAngleAxis(r, phi);
}
template <typename T>
void normalized(const T* xyzw, T* wxyz) {
  toWFirst(xyzw, wxyz);
  const T n = ceres::sqrt(wxyz[0] * wxyz[0] + wxyz[1] * wxyz[1] + wxyz[2] * wxyz[2] + wxyz[3] * wxyz[3]);
  for (int k = 0; k < 4; ++k) wxyz[k] /= n;
}

struct PositionSample {
  PositionSample(const Eigen::VectorXd& w, const Eigen::Vector3d& p, double sigma) : w_(w), p_(p), inv_sigma_(1.0 / sigma) {}
  template <typename T>
  bool operator()(const T* c0, const T* c1, const T* c2, const T* c3, const T* c4, const T* c5, T* r) const {
    const T* c[kPosOrder] = {c0, c1, c2, c3, c4, c5};
    for (int a = 0; a < 3; ++a) {
      T sum = T(-p_(a));
      for (int s = 0; s < kPosOrder; ++s) sum += w_(s) * c[s][a];
      r[a] = sum * inv_sigma_;
    }
    return true;
  }
  Eigen::VectorXd w_;
  Eigen::Vector3d p_;
  double inv_sigma_;
};

struct JerkPrior {
  explicit JerkPrior(double scale) : scale_(scale) {}
  template <typename T>
  bool operator()(const T* c0, const T* c1, const T* c2, const T* c3, T* r) const {
    for (int a = 0; a < 3; ++a) r[a] = (c3[a] - 3.0 * c2[a] + 3.0 * c1[a] - c0[a]) * scale_;
    return true;
  }
  double scale_;
};

struct RotationSample {
  RotationSample(const Eigen::VectorXd& b, const Eigen::Quaterniond& q, double sigma) : b_(b), inv_sigma_(1.0 / sigma) {
    target_[0] = q.w();
    target_[1] = q.x();
    target_[2] = q.y();
    target_[3] = q.z();
  }
  template <typename T>
  bool operator()(const T* q0, const T* q1, const T* q2, const T* q3, T* r) const {
    T q[kRotOrder][4];
    normalized(q0, q[0]);
    normalized(q1, q[1]);
    normalized(q2, q[2]);
    normalized(q3, q[3]);
    T R[4] = {q[0][0], q[0][1], q[0][2], q[0][3]};
    for (int j = 1; j < kRotOrder; ++j) {
      T d[3], scaled[3], A[4], next[4];
      relativeLog(q[j - 1], q[j], d);
      for (int a = 0; a < 3; ++a) scaled[a] = b_(j) * d[a];
      ceres::AngleAxisToQuaternion(scaled, A);
      ceres::QuaternionProduct(R, A, next);
      for (int k = 0; k < 4; ++k) R[k] = next[k];
    }
    T target[4] = {T(target_[0]), T(target_[1]), T(target_[2]), T(target_[3])};
    T err[3];
    relativeLog(R, target, err);
    for (int a = 0; a < 3; ++a) r[a] = err[a] * inv_sigma_;
    return true;
  }
  Eigen::VectorXd b_;
  double target_[4];
  double inv_sigma_;
};

/// Second difference of the rotation increments d_j = Log(R_{j-1}^T R_j): about the
/// angular jerk times dt^3 (the increments are compared as vectors, fine for small ones).
struct AngularJerkPrior {
  explicit AngularJerkPrior(double scale) : scale_(scale) {}
  template <typename T>
  bool operator()(const T* q0, const T* q1, const T* q2, const T* q3, T* r) const {
    T a[4], b[4], c[4], e[4], d0[3], d1[3], d2[3];
    normalized(q0, a);
    normalized(q1, b);
    normalized(q2, c);
    normalized(q3, e);
    relativeLog(a, b, d0);
    relativeLog(b, c, d1);
    relativeLog(c, e, d2);
    for (int k = 0; k < 3; ++k) r[k] = (d2[k] - 2.0 * d1[k] + d0[k]) * scale_;
    return true;
  }
  double scale_;
};

/// Pose at time t by linear interpolation of the samples (clamped beyond the ends).
SE3 interpolateSamples(const std::vector<double>& t_s, const std::vector<SE3>& poses, double t) {
  if (t <= t_s.front()) return poses.front();
  if (t >= t_s.back()) return poses.back();
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const auto i = static_cast<std::size_t>(it - t_s.begin());
  const double alpha = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
  return SE3::interpolateDecoupled(poses[i - 1], poses[i], alpha);
}

ceres::Solver::Options solverOptions(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = max_iterations;
  o.num_threads = 1;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace

SplineTrajectory fitSplineToPoses(const std::vector<double>& t_s, const std::vector<SE3>& T_W_B,
                                  const SplineFitOptions& options) {
  if (t_s.size() < 2 || t_s.size() != T_W_B.size()) {
    throw std::invalid_argument("fitSplineToPoses: need >= 2 samples and as many times as poses");
  }
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    if (!(t_s[i] > t_s[i - 1])) throw std::invalid_argument("fitSplineToPoses: times must increase strictly");
  }
  if (!(options.knot_spacing_s > 0.0) || !(options.position_sigma_m > 0.0) || !(options.rotation_sigma_rad > 0.0) ||
      !(options.jerk_sigma_mps3 > 0.0) || !(options.angular_jerk_sigma_radps3 > 0.0)) {
    throw std::invalid_argument("fitSplineToPoses: knot spacing and every sigma must be > 0");
  }
  const double t0 = t_s.front(), t1 = t_s.back(), dt = options.knot_spacing_s;
  const int segments = static_cast<int>(std::floor((t1 - t0) / dt)) + 1;
  // Initialization as fitFromSamples does it: control points sampled from the
  // interpolated poses at their centre times.
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> rotations;
  for (int j = 0; j < segments + kPosOrder - 1; ++j) {
    positions.push_back(interpolateSamples(t_s, T_W_B, t0 + (j - (kPosOrder - 2) / 2) * dt).translation());
  }
  for (int j = 0; j < segments + kRotOrder - 1; ++j) {
    Eigen::Quaterniond q = interpolateSamples(t_s, T_W_B, t0 + (j - (kRotOrder - 2) / 2) * dt).rotation();
    if (!rotations.empty() && rotations.back().dot(q) < 0.0) q.coeffs() *= -1.0;
    rotations.push_back(q);
  }
  const Eigen::MatrixXd pos_blending = uniformBSplineBlendingMatrix(kPosOrder);
  const Eigen::MatrixXd rot_blending = cumulativeBlendingMatrix(kRotOrder);

  {  // Position: linear least squares.
    ceres::Problem problem;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      const SegmentWeights w = weightsAt(t_s[i], t0, dt, segments, pos_blending);
      auto* cost = new ceres::AutoDiffCostFunction<PositionSample, 3, 3, 3, 3, 3, 3, 3>(
          new PositionSample(w.weights, T_W_B[i].translation(), options.position_sigma_m));
      std::vector<double*> blocks;
      for (int s = 0; s < kPosOrder; ++s) blocks.push_back(positions[static_cast<std::size_t>(w.segment + s)].data());
      problem.AddResidualBlock(cost, nullptr, blocks);
    }
    const double jerk_scale = 1.0 / (dt * dt * dt * options.jerk_sigma_mps3);
    for (std::size_t j = 3; j < positions.size(); ++j) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<JerkPrior, 3, 3, 3, 3, 3>(new JerkPrior(jerk_scale)),
                               nullptr, positions[j - 3].data(), positions[j - 2].data(), positions[j - 1].data(),
                               positions[j].data());
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(5), &problem, &summary);
  }
  {  // Rotation: nonlinear least squares on the unit quaternions.
    ceres::Problem problem;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      const SegmentWeights w = weightsAt(t_s[i], t0, dt, segments, rot_blending);
      auto* cost = new ceres::AutoDiffCostFunction<RotationSample, 3, 4, 4, 4, 4>(
          new RotationSample(w.weights, T_W_B[i].rotation(), options.rotation_sigma_rad));
      std::vector<double*> blocks;
      for (int s = 0; s < kRotOrder; ++s) {
        blocks.push_back(rotations[static_cast<std::size_t>(w.segment + s)].coeffs().data());
      }
      problem.AddResidualBlock(cost, nullptr, blocks);
    }
    const double jerk_scale = 1.0 / (dt * dt * dt * options.angular_jerk_sigma_radps3);
    for (std::size_t j = 3; j < rotations.size(); ++j) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<AngularJerkPrior, 3, 4, 4, 4, 4>(new AngularJerkPrior(jerk_scale)), nullptr,
          rotations[j - 3].coeffs().data(), rotations[j - 2].coeffs().data(), rotations[j - 1].coeffs().data(),
          rotations[j].coeffs().data());
    }
    for (auto& q : rotations) problem.SetManifold(q.coeffs().data(), new ceres::EigenQuaternionManifold);
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(options.max_iterations), &problem, &summary);
    for (auto& q : rotations) q.normalize();
  }
  return SplineTrajectory(t0, t1, dt, std::move(positions), std::move(rotations));
}

SplineFitResiduals splineResiduals(const SplineTrajectory& spline, const std::vector<double>& t_s,
                                   const std::vector<SE3>& T_W_X, const SE3& T_B_X) {
  SplineFitResiduals r;
  double sp = 0.0, sr = 0.0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const SE3 fit = spline.evaluate(t_s[i]).T_W_B * T_B_X;
    const double dp = (fit.translation() - T_W_X[i].translation()).norm();
    const double dr = so3::angle(fit.rotation().conjugate() * T_W_X[i].rotation());
    sp += dp * dp;
    sr += dr * dr;
    r.position_max_m = std::max(r.position_max_m, dp);
    r.rotation_max_rad = std::max(r.rotation_max_rad, dr);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, t_s.size()));
  r.position_rms_m = std::sqrt(sp / n);
  r.rotation_rms_rad = std::sqrt(sr / n);
  return r;
}

}  // namespace ssf::simulator
