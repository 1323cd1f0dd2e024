#pragma once
// Runs the MSCKF over a FeatureSimulation and collects errors and consistency
// statistics (shared by the MSCKF tests and the benchmark).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "feature_simulation.h"
#include "ssf/estimator/msckf_filter.h"

namespace ssf::test {

/// Filter options matching the simulated sensors.
inline MsckfOptions simulationFilterOptions(const FeatureSimulation& sim) {
  MsckfOptions options;
  options.imu_noise = sim.options().imu_noise;
  options.T_B_C = sim.T_B_C();
  options.focal_length_px = sim.options().focal_px;
  options.pixel_noise_px = sim.options().pixel_noise_px;
  return options;
}

struct SimRunResult {
  std::vector<double> pose_nees;     ///< per processed frame, 6-dof [dtheta, dp]
  std::vector<double> position_error_m;
  double final_position_error_m = 0.0;
  double final_yaw_error_rad = 0.0;
  double distance_m = 0.0;
  std::size_t failures = 0;
  bool finite = true;
  int features_used = 0;
  int features_rejected = 0;
  MsckfState final_state;
  double meanNees() const {
    double sum = 0.0;
    for (double n : pose_nees) sum += n;
    return pose_nees.empty() ? 0.0 : sum / static_cast<double>(pose_nees.size());
  }
};

/// Starts from the true state perturbed by a draw from the initial covariance
/// (seed `init_seed`), so that NEES statistics are meaningful.
inline SimRunResult runMsckfOnSimulation(const FeatureSimulation& sim, const MsckfOptions& options,
                                         std::uint64_t init_seed, MsckfFilter* filter_out = nullptr) {
  MsckfFilter local(options);
  MsckfFilter& filter = filter_out ? *filter_out : local;
  const ImuState truth0 = sim.trueState(0);
  const MsckfState prior(truth0, options);
  std::mt19937_64 rng(init_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  ImuErrorVector w;
  for (int i = 0; i < kImuErrorDim; ++i) w(i) = normal(rng);
  const Eigen::MatrixXd L = prior.P.topLeftCorner(kImuErrorDim, kImuErrorDim).llt().matrixL();
  filter.initialize(boxPlus(truth0, L * w));

  SimRunResult result;
  const auto& imu = sim.imu();
  std::size_t next_imu = 0;
  for (const SimFrame& frame : sim.frames()) {
    // Every sample up to the frame plus some margin for the estimated td.
    while (next_imu < imu.size() && imu[next_imu].t_ns <= frame.t_ns + 50'000'000) filter.feedImu(imu[next_imu++]);
    const MsckfFrameReport report = filter.feedFrame(frame.t_ns, frame.observations, frame.missing);
    result.features_used += report.features_used;
    result.features_rejected += report.features_rejected_gate;
    if (!report.processed) continue;
    const MsckfState& state = filter.state();
    const ImuState truth = sim.trueState(state.imu.t_ns);
    if (!state.P.allFinite() || !state.imu.p_W_B.allFinite() || !state.imu.q_W_B.coeffs().allFinite()) {
      result.finite = false;
      break;
    }
    const ImuErrorVector e = boxMinus(truth, state.imu);
    const Eigen::Matrix<double, 6, 1> e6 = e.head<6>();
    const Eigen::Matrix<double, 6, 6> P6 = state.P.topLeftCorner<6, 6>();
    result.pose_nees.push_back(e6.dot(P6.ldlt().solve(e6)));
    result.position_error_m.push_back(e.segment<3>(ImuErrorIndex::kPosition).norm());
    const Eigen::Matrix3d dR = truth.q_W_B.toRotationMatrix() * state.imu.q_W_B.toRotationMatrix().transpose();
    result.final_yaw_error_rad = std::atan2(dR(1, 0), dR(0, 0));
  }
  result.final_position_error_m = result.position_error_m.empty() ? 0.0 : result.position_error_m.back();
  result.distance_m = FeatureSimulation::distance(0.0, nsToSeconds(sim.frames().back().t_ns));
  result.failures = filter.failures().size();
  result.final_state = filter.state();
  return result;
}

}  // namespace ssf::test
