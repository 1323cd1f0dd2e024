#include "ssf/simulator/spline_trajectory.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ssf/core/so3.h"

namespace ssf::simulator {
namespace {

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double result = 1.0;
  for (int i = 1; i <= k; ++i) result = result * (n - k + i) / i;
  return result;
}

double factorial(int n) {
  double result = 1.0;
  for (int i = 2; i <= n; ++i) result *= i;
  return result;
}

/// [1, u, u^2, ...] and its first two derivatives with respect to u.
void powerBasis(int order, double u, Eigen::VectorXd* U, Eigen::VectorXd* dU, Eigen::VectorXd* ddU) {
  U->setZero(order);
  dU->setZero(order);
  ddU->setZero(order);
  for (int n = 0; n < order; ++n) {
    (*U)(n) = std::pow(u, n);
    if (n >= 1) (*dU)(n) = n * std::pow(u, n - 1);
    if (n >= 2) (*ddU)(n) = n * (n - 1) * std::pow(u, n - 2);
  }
}

const Eigen::MatrixXd& positionBlending() {
  static const Eigen::MatrixXd m = uniformBSplineBlendingMatrix(SplineTrajectory::kPositionOrder);
  return m;
}
const Eigen::MatrixXd& rotationBlending() {
  static const Eigen::MatrixXd m = cumulativeBlendingMatrix(SplineTrajectory::kRotationOrder);
  return m;
}

}  // namespace

Eigen::MatrixXd uniformBSplineBlendingMatrix(int order) {
  const int k = order;
  Eigen::MatrixXd m(k, k);
  for (int s = 0; s < k; ++s) {
    for (int n = 0; n < k; ++n) {
      double sum = 0.0;
      for (int l = s; l < k; ++l) {
        const double sign = ((l - s) % 2 == 0) ? 1.0 : -1.0;
        const int power = k - 1 - n;
        const double base = k - 1 - l;
        sum += sign * binomial(k, l - s) * (power == 0 ? 1.0 : std::pow(base, power));
      }
      m(s, n) = binomial(k - 1, n) / factorial(k - 1) * sum;
    }
  }
  return m;
}

Eigen::MatrixXd cumulativeBlendingMatrix(int order) {
  const Eigen::MatrixXd m = uniformBSplineBlendingMatrix(order);
  Eigen::MatrixXd c = m;
  for (int s = order - 2; s >= 0; --s) c.row(s) += c.row(s + 1);
  return c;
}

SplineTrajectory::SplineTrajectory(double t_start, double t_end, double knot_spacing_s,
                                   std::vector<Eigen::Vector3d> positions, std::vector<Eigen::Quaterniond> rotations)
    : t_start_(t_start), t_end_(t_end), dt_(knot_spacing_s), positions_(std::move(positions)),
      rotations_(std::move(rotations)) {
  if (!(dt_ > 0.0) || !(t_end_ >= t_start_)) {
    throw std::invalid_argument("SplineTrajectory: need knot spacing > 0 and t_end >= t_start");
  }
  const auto segments = static_cast<std::size_t>(std::floor((t_end_ - t_start_) / dt_)) + 1;
  if (positions_.size() < segments + kPositionOrder - 1 || rotations_.size() < segments + kRotationOrder - 1) {
    std::ostringstream msg;
    msg << "SplineTrajectory: " << segments << " segments need " << segments + kPositionOrder - 1
        << " positions and " << segments + kRotationOrder - 1 << " rotations, got " << positions_.size() << " and "
        << rotations_.size();
    throw std::invalid_argument(msg.str());
  }
  rotation_deltas_.assign(rotations_.size(), Eigen::Vector3d::Zero());
  for (std::size_t j = 1; j < rotations_.size(); ++j) {
    rotation_deltas_[j] = so3::log(rotations_[j - 1].conjugate() * rotations_[j]);
  }
}

SplineTrajectory SplineTrajectory::fitFromSamples(const PoseFunction& reference, double t_start, double t_end,
                                                  double knot_spacing_s) {
  if (!(knot_spacing_s > 0.0)) throw std::invalid_argument("SplineTrajectory: knot spacing must be > 0");
  const auto segments = static_cast<std::size_t>(std::floor((t_end - t_start) / knot_spacing_s)) + 1;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> rotations;
  constexpr int kPositionOffset = (kPositionOrder - 2) / 2;
  constexpr int kRotationOffset = (kRotationOrder - 2) / 2;
  for (std::size_t j = 0; j < segments + kPositionOrder - 1; ++j) {
    const double t = t_start + (static_cast<double>(j) - kPositionOffset) * knot_spacing_s;
    positions.push_back(reference(t).translation());
  }
  for (std::size_t j = 0; j < segments + kRotationOrder - 1; ++j) {
    const double t = t_start + (static_cast<double>(j) - kRotationOffset) * knot_spacing_s;
    Eigen::Quaterniond q = reference(t).rotation();
    if (!rotations.empty() && rotations.back().dot(q) < 0.0) q.coeffs() *= -1.0;  // shortest arc
    rotations.push_back(q);
  }
  return SplineTrajectory(t_start, t_end, knot_spacing_s, std::move(positions), std::move(rotations));
}

KinematicState SplineTrajectory::evaluate(double t_s) const {
  if (!(t_s >= t_start_ - 1e-9 && t_s <= t_end_ + 1e-9)) {
    std::ostringstream msg;
    msg << "SplineTrajectory::evaluate: t = " << t_s << " s outside [" << t_start_ << ", " << t_end_ << "]";
    throw std::out_of_range(msg.str());
  }
  const double x = std::max(0.0, (t_s - t_start_) / dt_);
  auto segment = static_cast<std::size_t>(std::floor(x));
  const std::size_t last_segment = positions_.size() - kPositionOrder;
  if (segment > last_segment) segment = last_segment;
  const double u = x - static_cast<double>(segment);

  KinematicState state;
  Eigen::VectorXd U, dU, ddU;
  powerBasis(kPositionOrder, u, &U, &dU, &ddU);
  const Eigen::VectorXd w = positionBlending() * U;
  const Eigen::VectorXd dw = positionBlending() * dU / dt_;
  const Eigen::VectorXd ddw = positionBlending() * ddU / (dt_ * dt_);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int s = 0; s < kPositionOrder; ++s) {
    const Eigen::Vector3d& c = positions_[segment + s];
    p += w(s) * c;
    state.v_W += dw(s) * c;
    state.a_W += ddw(s) * c;
  }

  powerBasis(kRotationOrder, u, &U, &dU, &ddU);
  const Eigen::VectorXd b = rotationBlending() * U;
  const Eigen::VectorXd db = rotationBlending() * dU / dt_;
  Eigen::Matrix3d R = rotations_[segment].toRotationMatrix();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (int j = 1; j < kRotationOrder; ++j) {
    const Eigen::Vector3d& d = rotation_deltas_[segment + j];
    const Eigen::Matrix3d A = so3::exp(b(j) * d);
    R = R * A;
    omega = A.transpose() * omega + db(j) * d;
  }
  state.T_W_B = SE3(R, p);
  state.omega_B = omega;
  return state;
}

}  // namespace ssf::simulator
