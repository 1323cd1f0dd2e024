#include "ssf/estimator/msckf_update.h"

#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Jacobi>
#include <Eigen/QR>

#include "ssf/core/chi_square.h"
#include "ssf/core/so3.h"

namespace ssf {

bool projectPoint(const SE3& T_W_B, const SE3& T_B_C, const Eigen::Vector3d& p_W, Eigen::Vector2d* xy,
                  ProjectionJacobians* jacobians) {
  const Eigen::Matrix3d R_W_B = T_W_B.rotationMatrix();
  const Eigen::Matrix3d R_B_C = T_B_C.rotationMatrix();
  const Eigen::Vector3d p_B = R_W_B.transpose() * (p_W - T_W_B.translation());
  const Eigen::Vector3d p_C = R_B_C.transpose() * (p_B - T_B_C.translation());
  if (!(p_C.z() > 1e-6)) return false;
  if (xy) *xy = p_C.head<2>() / p_C.z();
  if (jacobians) {
    const double iz = 1.0 / p_C.z();
    Eigen::Matrix<double, 2, 3> dproj;
    dproj << iz, 0.0, -p_C.x() * iz * iz, 0.0, iz, -p_C.y() * iz * iz;
    const Eigen::Matrix3d R_C_W = R_B_C.transpose() * R_W_B.transpose();
    jacobians->d_theta_clone = dproj * R_B_C.transpose() * so3::hat(p_B);
    jacobians->d_p_clone = -dproj * R_C_W;
    jacobians->d_point = dproj * R_C_W;
    jacobians->d_theta_extrinsic = dproj * so3::hat(p_C);
    jacobians->d_p_extrinsic = -dproj * R_B_C.transpose();
  }
  return true;
}

bool featureJacobian(const MsckfState& state, const FeatureTrack& track, const Eigen::Vector3d& p_W,
                     bool first_estimate, FeatureJacobian* out) {
  // Clones observing the feature (observations of marginalized clones are ignored).
  std::vector<std::pair<std::size_t, Eigen::Vector2d>> views;
  for (std::size_t i = 0; i < state.clones.size(); ++i) {
    const auto it = track.observations.find(state.clones[i].t_cam_ns);
    if (it != track.observations.end()) views.emplace_back(i, it->second);
  }
  if (views.size() < 2) return false;
  const int rows = 2 * static_cast<int>(views.size());
  out->r.resize(rows);
  out->H_x = Eigen::MatrixXd::Zero(rows, state.dim());
  out->H_f.resize(rows, 3);
  const int e = state.extrinsicIndex();
  for (std::size_t k = 0; k < views.size(); ++k) {
    const PoseClone& clone = state.clones[views[k].first];
    Eigen::Vector2d predicted;
    if (!projectPoint(SE3(clone.q_W_B, clone.p_W_B), state.T_B_C, p_W, &predicted)) return false;
    ProjectionJacobians J;
    const SE3 T_lin = first_estimate ? SE3(clone.q_W_B_fej, clone.p_W_B_fej) : SE3(clone.q_W_B, clone.p_W_B);
    if (!projectPoint(T_lin, state.T_B_C, p_W, nullptr, &J)) return false;
    const int row = 2 * static_cast<int>(k);
    const int c = state.cloneIndex(views[k].first);
    out->r.segment<2>(row) = views[k].second - predicted;
    out->H_x.block<2, 3>(row, c) = J.d_theta_clone;
    out->H_x.block<2, 3>(row, c + 3) = J.d_p_clone;
    if (e >= 0) {
      out->H_x.block<2, 3>(row, e) = J.d_theta_extrinsic;
      out->H_x.block<2, 3>(row, e + 3) = J.d_p_extrinsic;
    }
    out->H_f.block<2, 3>(row, 0) = J.d_point;
  }
  return true;
}

void projectLeftNullspace(Eigen::MatrixXd& H_f, Eigen::MatrixXd& H_x, Eigen::VectorXd& r) {
  const Eigen::Index rows = H_f.rows();
  const Eigen::Index cols = H_f.cols();
  // Zero H_f below its diagonal, bottom up, one column at a time; each rotation is
  // orthogonal, so the rows below the first `cols` are N^T (.) with N^T H_f = 0.
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = rows - 1; i > j; --i) {
      Eigen::JacobiRotation<double> G;
      G.makeGivens(H_f(i - 1, j), H_f(i, j));
      H_f.applyOnTheLeft(i - 1, i, G.adjoint());
      H_x.applyOnTheLeft(i - 1, i, G.adjoint());
      r.applyOnTheLeft(i - 1, i, G.adjoint());
    }
  }
  const Eigen::Index kept = rows - cols;
  H_x = H_x.bottomRows(kept).eval();
  r = r.tail(kept).eval();
}

double mahalanobisDistance(const Eigen::MatrixXd& H, const Eigen::VectorXd& r, const Eigen::MatrixXd& P, double sigma2) {
  Eigen::MatrixXd S = H * P * H.transpose();
  S.diagonal().array() += sigma2;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return r.dot(llt.solve(r));
}

double ChiSquareGate::threshold(int dof) {
  if (dof < 1) return 0.0;
  while (static_cast<int>(table_.size()) < dof) table_.push_back(chiSquareQuantile(confidence_, static_cast<int>(table_.size()) + 1));
  return table_[dof - 1];
}

void compressMeasurement(Eigen::MatrixXd& H, Eigen::VectorXd& r) {
  if (H.rows() <= H.cols()) return;
  const Eigen::Index n = H.cols();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(H);
  r.applyOnTheLeft(qr.householderQ().transpose());
  H = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  r = r.head(n).eval();
}

bool ekfUpdate(MsckfState& state, const Eigen::MatrixXd& H, const Eigen::VectorXd& r, double sigma2) {
  return ekfUpdate(state, H, r, Eigen::MatrixXd(sigma2 * Eigen::MatrixXd::Identity(H.rows(), H.rows())));
}

bool ekfUpdate(MsckfState& state, const Eigen::MatrixXd& H, const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  if (H.rows() == 0) return true;
  const Eigen::MatrixXd PHt = state.P * H.transpose();
  Eigen::MatrixXd S = H * PHt;
  S += R;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
  const Eigen::VectorXd dx = K * r;
  // P - K S K^T = P - K (P H^T)^T, symmetrized (cheaper than Joseph's form at equal accuracy here).
  state.P.noalias() -= K * PHt.transpose();
  state.P = 0.5 * (state.P + state.P.transpose()).eval();
  state.correct(dx);
  return true;
}

}  // namespace ssf
