// Preintegrated deltas against ground-truth deltas on the real EuRoC V1_02_medium
// flight (real ADIS16448 IMU at 200 Hz, ground truth at 200 Hz with biases).
//
// For windows [t_i, t_j] of 0.5, 1 and 2 s starting every 2.5 s, the IMU is
// preintegrated with the ground-truth biases at t_i, and compared with
//   ΔR_gt = R_iᵀ R_j,  Δv_gt = R_iᵀ (v_j - v_i - g Δt),  Δp_gt = R_iᵀ (p_j - p_i - v_i Δt - ½ g Δt²).
// Tolerance, per component c: |e_c| ≤ 4 √(Σ_cc + σ_gt,c²) + Δg terms, where Σ is the
// preintegrated covariance (white noise and bias walk over the window) and σ_gt the
// ground truth's own error on that delta. The ground truth is itself an estimate (EuRoC's
// fit of this IMU to Vicon), and on these windows its error dominates (e/σ_imu has an
// RMS of 5-12). Its model, from what this data shows:
//  - relative rotation: σ = 0.1° per axis (README: GT vs gyro integration 0.1–0.5°);
//  - attitude (tilt) at i: σ = 0.2° per axis, entering Δv_gt and Δp_gt through
//    [R_iᵀ(v_j - v_i - gΔt)]x and [R_iᵀ(p_j - …)]x (≈ gΔt and ½gΔt² per radian). Measured:
//    the velocity error per second has a body-frame spread of 0.03 m/s² per axis
//    (= 0.18° of tilt times g) and a constant world-frame part of 0.018 m/s² horizontal
//    (the Vicon z axis 0.1° off gravity), both growing linearly with Δt;
//  - velocity: 0.01 m/s per end (GT velocity vs the derivative of GT position: 6.7 mm/s RMS);
//  - position: 1 mm per end, and σ_v Δt through v_i;
//  - gravity in the GT world frame: off by the 0.018 m/s² horizontal part above and by
//    0.004 m/s² in magnitude (kGravityW uses 9.81, Zurich's is 9.8066): |δg| = 0.02 m/s²,
//    a deterministic Δt·|δg| in Δv and ½Δt²·|δg| in Δp added to the bound.
// 4σ over 9 components x ~100 windows: a false alarm rate of ~6e-5 per check.
// A second test compares with RK4 propagation (imu_propagation.h, independent code and
// scheme) on the same readings, where only the integration schemes differ.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/datasets/dataset.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/core/so3.h"
#include "test_data.h"

namespace ssf::optimizer {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct WindowStats {
  int windows = 0;
  int checks_failed = 0;
  double max_ratio[3] = {0, 0, 0};     // max |e| / bound per (rot, vel, pos)
  double rms_normalized[3] = {0, 0, 0};  // RMS of e/σ_imu per component group
  double max_abs[3] = {0, 0, 0};
};

TEST(ImuPreintegrationRealData, EurocV102DeltasMatchGroundTruth) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt/mav0/imu0/data.csv");
  const Sequence seq = readDataset(test::sharedDataDir() / "euroc/V1_02_medium_imu_gt");
  ASSERT_GT(seq.ground_truth.size(), 10000u);
  const auto& gt = seq.ground_truth;
  const ImuNoise noise = seq.imu_calibration.noise;

  const double sigma_gt_dtheta = 0.1 * kDeg, sigma_gt_tilt = 0.2 * kDeg, sigma_gt_v = 0.01, sigma_gt_p = 0.001;
  const double gravity_error = 0.02;  // [m/s^2]

  for (double window_s : {0.5, 1.0, 2.0}) {
    WindowStats stats;
    const TimestampNs window_ns = secondsToNs(window_s);
    std::size_t i = 0;
    while (true) {
      // Next start 2.5 s after the previous, with IMU on both sides.
      const TimestampNs t_start = gt[i].t_ns;
      std::size_t j = i;
      while (j < gt.size() && gt[j].t_ns < t_start + window_ns) ++j;
      if (j >= gt.size() || gt[j].t_ns > seq.imu.back().t_ns) break;
      const GroundTruthState& a = gt[i];
      const GroundTruthState& b = gt[j];
      if (a.t_ns >= seq.imu.front().t_ns) {
        ImuPreintegration pre(*a.gyro_bias, *a.accel_bias, noise);
        integrateRange(pre, seq.imu, a.t_ns, b.t_ns);
        const double T = pre.deltaTime();
        const Eigen::Matrix3d R_i_T = a.T_W_B.rotationMatrix().transpose();
        const Eigen::Quaterniond dR_gt = a.T_W_B.rotation().conjugate() * b.T_W_B.rotation();
        const Eigen::Vector3d dv_gt = R_i_T * (*b.v_W - *a.v_W - kGravityW * T);
        const Eigen::Vector3d dp_gt =
            R_i_T * (b.T_W_B.translation() - a.T_W_B.translation() - *a.v_W * T - 0.5 * kGravityW * T * T);
        Eigen::Matrix<double, 9, 1> e;
        e << so3::log(pre.deltaRotation().conjugate() * dR_gt), dv_gt - pre.deltaVelocity(),
            dp_gt - pre.deltaPosition();
        const auto& P = pre.covariance();
        // Ground-truth error variance per component (see the header comment).
        const Eigen::Matrix3d J_v_tilt = so3::hat(R_i_T * (*b.v_W - *a.v_W - kGravityW * T));
        const Eigen::Matrix3d J_p_tilt =
            so3::hat(R_i_T * (b.T_W_B.translation() - a.T_W_B.translation() - *a.v_W * T - 0.5 * kGravityW * T * T));
        const double tilt_var = sigma_gt_tilt * sigma_gt_tilt;
        for (int c = 0; c < 9; ++c) {
          const int group = c / 3, axis = c % 3;
          double gt_var = 0.0, extra = 0.0;
          if (group == 0) gt_var = sigma_gt_dtheta * sigma_gt_dtheta;
          if (group == 1) {
            gt_var = 2 * sigma_gt_v * sigma_gt_v + J_v_tilt.row(axis).squaredNorm() * tilt_var;
            extra = gravity_error * T;
          }
          if (group == 2) {
            gt_var = 2 * sigma_gt_p * sigma_gt_p + std::pow(sigma_gt_v * T, 2) + J_p_tilt.row(axis).squaredNorm() * tilt_var;
            extra = 0.5 * gravity_error * T * T;
          }
          const double bound = 4.0 * std::sqrt(P(c, c) + gt_var) + extra;
          stats.max_ratio[group] = std::max(stats.max_ratio[group], std::abs(e(c)) / bound);
          stats.max_abs[group] = std::max(stats.max_abs[group], std::abs(e(c)));
          stats.rms_normalized[group] += e(c) * e(c) / P(c, c);
          if (std::abs(e(c)) > bound) {
            ++stats.checks_failed;
            ADD_FAILURE() << "window " << window_s << " s at t = " << nsToSeconds(a.t_ns - gt.front().t_ns)
                          << " s, component " << c << ": |e| = " << std::abs(e(c)) << " > bound " << bound;
          }
        }
        ++stats.windows;
      }
      // Advance 2.5 s.
      while (i < gt.size() && gt[i].t_ns < t_start + secondsToNs(2.5)) ++i;
      if (i >= gt.size()) break;
    }
    for (double& r : stats.rms_normalized) r = std::sqrt(r / (3.0 * stats.windows));
    std::printf(
        "window %.1f s: %d windows; max |e|: rot %.3f deg, vel %.4f m/s, pos %.4f m; max |e|/bound: %.2f %.2f %.2f; "
        "RMS e/sigma_imu: %.1f %.1f %.1f\n",
        window_s, stats.windows, stats.max_abs[0] / kDeg, stats.max_abs[1], stats.max_abs[2], stats.max_ratio[0],
        stats.max_ratio[1], stats.max_ratio[2], stats.rms_normalized[0], stats.rms_normalized[1],
        stats.rms_normalized[2]);
    EXPECT_GE(stats.windows, 25);
    EXPECT_EQ(stats.checks_failed, 0);
  }
}

// Same real readings through RK4 propagation of the full state (imu_propagation.h):
// the two integrators differ by O(dt²) scheme terms only, far below the white noise.
// Bound: every component within 5% of its preintegrated σ (measured: under 1%).
TEST(ImuPreintegrationRealData, EurocV102AgreesWithRk4Propagation) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt/mav0/imu0/data.csv");
  const Sequence seq = readDataset(test::sharedDataDir() / "euroc/V1_02_medium_imu_gt");
  const auto& gt = seq.ground_truth;
  double max_normalized = 0.0;
  int windows = 0;
  for (std::size_t i = 400; i + 400 < gt.size(); i += 1000) {
    const GroundTruthState& a = gt[i];
    const TimestampNs t_end = a.t_ns + secondsToNs(2.0);
    ImuState start;
    start.t_ns = a.t_ns;
    start.q_W_B = a.T_W_B.rotation();
    start.p_W_B = a.T_W_B.translation();
    start.v_W = *a.v_W;
    start.gyro_bias = *a.gyro_bias;
    start.accel_bias = *a.accel_bias;
    const ImuState end = propagate(start, seq.imu, t_end, seq.imu_calibration.noise);
    ImuPreintegration pre(*a.gyro_bias, *a.accel_bias, seq.imu_calibration.noise);
    integrateRange(pre, seq.imu, a.t_ns, t_end);
    const double T = pre.deltaTime();
    const Eigen::Matrix3d R_i_T = start.q_W_B.toRotationMatrix().transpose();
    Eigen::Matrix<double, 9, 1> e;
    e << so3::log(pre.deltaRotation().conjugate() * (start.q_W_B.conjugate() * end.q_W_B)),
        R_i_T * (end.v_W - start.v_W - kGravityW * T) - pre.deltaVelocity(),
        R_i_T * (end.p_W_B - start.p_W_B - start.v_W * T - 0.5 * kGravityW * T * T) - pre.deltaPosition();
    for (int c = 0; c < 9; ++c) {
      const double normalized = std::abs(e(c)) / std::sqrt(pre.covariance()(c, c));
      max_normalized = std::max(max_normalized, normalized);
      EXPECT_LT(normalized, 0.05) << "t = " << nsToSeconds(a.t_ns - gt.front().t_ns) << " s, component " << c
                                  << ": |e| = " << std::abs(e(c));
    }
    ++windows;
  }
  std::printf("RK4 vs preintegration over %d windows of 2 s: max |e|/sigma = %.4f\n", windows, max_normalized);
  EXPECT_GE(windows, 10);
}

}  // namespace
}  // namespace ssf::optimizer
