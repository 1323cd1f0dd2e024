// The learned relative-pose update of the MSCKF (msckf-learned): analytic Jacobians
// against central differences, the residual's invariance to a global translation and
// yaw (no information along the unobservable directions), gating, and on the
// feature-level simulation a source replaying ground truth with known noise makes a
// weakly observed filter clearly more accurate.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "msckf_sim_run.h"
#include "numeric_diff.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/msckf_relative_pose_update.h"
#include "ssf/estimator/runner.h"

namespace ssf {
namespace {

using Vector12d = Eigen::Matrix<double, 12, 1>;

SE3 randomPose(std::mt19937_64& rng, double rotation_rad, double translation_m) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d phi(n(rng), n(rng), n(rng));
  const Eigen::Vector3d t(n(rng), n(rng), n(rng));
  return SE3(so3::expQuat(rotation_rad * phi), translation_m * t);
}

// [theta_i, p_i, theta_j, p_j] perturbation of the two poses, as msckf_state.h defines it.
void perturb(const SE3& Ti, const SE3& Tj, const Vector12d& d, SE3* Ti_out, SE3* Tj_out) {
  *Ti_out = SE3(Ti.rotation() * so3::expQuat(d.segment<3>(0)), Ti.translation() + d.segment<3>(3));
  *Tj_out = SE3(Tj.rotation() * so3::expQuat(d.segment<3>(6)), Tj.translation() + d.segment<3>(9));
}

TEST(MsckfRelativePose, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 Ti = randomPose(rng, 1.0, 5.0);
    const SE3 Tj = Ti * randomPose(rng, 0.2, 0.5);
    // A measurement away from the truth, so the residual (and Jr^-1) is not trivial.
    const SE3 meas = (Ti.inverse() * Tj) * randomPose(rng, 0.05, 0.05);
    const RelativePoseJacobian J = relativePoseJacobian(Ti, Tj, Ti, Tj, meas);
    const auto f = [&](const Vector12d& d) {
      SE3 a, b;
      perturb(Ti, Tj, d, &a, &b);
      return Vector6d(relativePoseJacobian(a, b, a, b, meas).r);
    };
    const Eigen::Matrix<double, 6, 12> numeric = test::centralDifference<6, 12>(f, Vector12d::Zero(), 1e-6);
    SSF_EXPECT_MATRIX_NEAR(J.d_prev, numeric.leftCols<6>(), 1e-7);
    SSF_EXPECT_MATRIX_NEAR(J.d_curr, numeric.rightCols<6>(), 1e-7);
  }
}

TEST(MsckfRelativePose, ResidualIsZeroAtTheTruthAndHandDerived) {
  const SE3 Ti(so3::expQuat(Eigen::Vector3d(0.0, 0.0, M_PI / 2)), Eigen::Vector3d(1.0, 2.0, 3.0));
  const SE3 Tj(so3::expQuat(Eigen::Vector3d(0.0, 0.0, M_PI / 2 + 0.1)), Eigen::Vector3d(1.0, 3.0, 3.0));
  // Body i faces world +y: moving +1 m along world y is +1 m along body x.
  const SE3 truth(so3::expQuat(Eigen::Vector3d(0.0, 0.0, 0.1)), Eigen::Vector3d(1.0, 0.0, 0.0));
  SSF_EXPECT_MATRIX_NEAR(relativePoseJacobian(Ti, Tj, Ti, Tj, truth).r, Vector6d::Zero(), 1e-12);
  // A measurement 0.2 m short along x and 0.03 rad less yaw: rho = R_m^T (0.2, 0, 0), phi = (0, 0, 0.03).
  const SE3 meas(so3::expQuat(Eigen::Vector3d(0.0, 0.0, 0.07)), Eigen::Vector3d(0.8, 0.0, 0.0));
  const Vector6d r = relativePoseJacobian(Ti, Tj, Ti, Tj, meas).r;
  EXPECT_NEAR(r(0), 0.2 * std::cos(0.07), 1e-12);
  EXPECT_NEAR(r(1), -0.2 * std::sin(0.07), 1e-12);
  EXPECT_NEAR(r(5), 0.03, 1e-12);
}

// A global translation t and a rotation alpha about world z move both clones by
// (dtheta_k = R_k^T e_z alpha, dp_k = t + [e_z]x p_k alpha): H must not see it.
TEST(MsckfRelativePose, NoInformationAlongGlobalTranslationAndYaw) {
  std::mt19937_64 rng(9);
  const SE3 Ti = randomPose(rng, 1.0, 5.0);
  const SE3 Tj = Ti * randomPose(rng, 0.2, 0.5);
  const RelativePoseJacobian J = relativePoseJacobian(Ti, Tj, Ti, Tj, Ti.inverse() * Tj);
  Eigen::Matrix<double, 12, 4> N = Eigen::Matrix<double, 12, 4>::Zero();
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  N.block<3, 3>(3, 0).setIdentity();
  N.block<3, 3>(9, 0).setIdentity();
  N.block<3, 1>(0, 3) = Ti.rotationMatrix().transpose() * ez;
  N.block<3, 1>(3, 3) = so3::hat(ez) * Ti.translation();
  N.block<3, 1>(6, 3) = Tj.rotationMatrix().transpose() * ez;
  N.block<3, 1>(9, 3) = so3::hat(ez) * Tj.translation();
  Eigen::Matrix<double, 6, 12> H;
  H << J.d_prev, J.d_curr;
  SSF_EXPECT_MATRIX_NEAR(H * N, (Eigen::Matrix<double, 6, 4>::Zero()), 1e-12);
}

// Replays the true relative body motion between consecutive frames with Gaussian
// noise of a known standard deviation (its variance reported as the measurement's).
class GroundTruthRelativePoses final : public RelativePoseSource {
 public:
  GroundTruthRelativePoses(const test::FeatureSimulation& sim, double sigma_t_m, double sigma_r_rad, std::uint64_t seed)
      : sim_(sim), sigma_t_(sigma_t_m), sigma_r_(sigma_r_rad), rng_(seed) {}
  std::string name() const override { return "ground-truth-replay"; }
  void feedImu(const ImuSample&) override {}
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    const bool have_previous = has_previous_;
    const TimestampNs previous = previous_t_ns_;
    has_previous_ = true;
    previous_t_ns_ = frame.t_ns;
    if (!have_previous) return std::nullopt;
    const double td = nsToSeconds(sim_.options().time_offset_ns);
    const SE3 T_prev = sim_.trueState(previous + secondsToNs(td)).pose();
    const SE3 T_curr = sim_.trueState(frame.t_ns + secondsToNs(td)).pose();
    Vector6d noise;
    for (int i = 0; i < 6; ++i) noise(i) = normal_(rng_) * (i < 3 ? sigma_t_ : sigma_r_);
    RelativePoseMeasurement m;
    m.t_prev_ns = previous;
    m.t_curr_ns = frame.t_ns;
    m.index = frame.index;
    const SE3 truth = T_prev.inverse() * T_curr;
    m.T_prev_curr = SE3(truth.rotation() * so3::expQuat(noise.tail<3>()), truth.translation() + noise.head<3>());
    m.variance << Eigen::Vector3d::Constant(sigma_t_ * sigma_t_), Eigen::Vector3d::Constant(sigma_r_ * sigma_r_);
    m.has_predicted_variance = true;
    ++produced_;
    return m;
  }
  void reset() override { has_previous_ = false; }
  int produced() const { return produced_; }

 private:
  const test::FeatureSimulation& sim_;
  double sigma_t_, sigma_r_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool has_previous_ = false;
  TimestampNs previous_t_ns_ = 0;
  int produced_ = 0;
};

struct EstimatorRun {
  double rmse_m = 0.0;
  double final_error_m = 0.0;
  std::string name;
  EstimatorDiagnostics diagnostics;
};

EstimatorRun runEstimatorOnSimulation(const test::FeatureSimulation& sim, std::shared_ptr<RelativePoseSource> source) {
  MsckfEstimatorOptions options;
  options.filter = test::simulationFilterOptions(sim);
  // A weak filter on purpose: it starts with the static-init uncertainty even though it is
  // handed the true state, so the visual updates alone leave it drifting.
  options.filter.known_state_initial_std = options.filter.initial_std;
  MsckfEstimator estimator(options, [&](const FrameInput& frame) { return sim.frames()[frame.index].observations; },
                           std::move(source));
  RunnerInput input;
  input.imu = sim.imu();
  for (std::size_t i = 0; i < sim.frames().size(); ++i) input.frames.push_back({sim.frames()[i].t_ns, i, !sim.frames()[i].missing});
  static const std::uint8_t pixel = 0;
  input.load_image = [](const FrameSlot&) {
    Image image;
    image.width = image.height = 1;
    image.stride = 1;
    image.data = &pixel;
    return image;
  };
  input.ground_truth_state = [&](TimestampNs t) { return std::optional<ImuState>(sim.trueState(t)); };
  RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  const RunResult result = runEstimator(estimator, input, runner_options);
  EstimatorRun run;
  double sum = 0.0;
  for (const StampedPose& pose : result.trajectory) {
    const double e = (sim.trueState(pose.t_ns).p_W_B - pose.T_W_B.translation()).norm();
    sum += e * e;
    run.final_error_m = e;
  }
  run.rmse_m = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, result.trajectory.size())));
  run.diagnostics = result.diagnostics;
  run.name = estimator.name();
  return run;
}

// Few, noisy features: the visual-only filter drifts; relative poses of 1 cm / 0.1 deg
// per frame pair (20 Hz, about 6.5 cm of motion) must cut the error clearly.
TEST(MsckfRelativePose, GroundTruthReplayImprovesAWeakFilter) {
  test::FeatureSimOptions sim_options;
  sim_options.duration_s = 20.0;
  sim_options.seed = 21;
  sim_options.max_features = 12;
  sim_options.pixel_noise_px = 1.5;
  sim_options.missing_frames = {50, 51, 52};
  const test::FeatureSimulation sim(sim_options);
  const EstimatorRun plain = runEstimatorOnSimulation(sim, nullptr);
  auto source = std::make_shared<GroundTruthRelativePoses>(sim, 0.01, 0.1 * M_PI / 180.0, 4);
  const EstimatorRun learned = runEstimatorOnSimulation(sim, source);
  EXPECT_EQ(plain.name, "msckf");
  EXPECT_EQ(learned.name, "msckf-learned");
  EXPECT_GT(source->produced(), 0);
  EXPECT_TRUE(plain.diagnostics.failures.empty());
  EXPECT_TRUE(learned.diagnostics.failures.empty());
  const auto& c = learned.diagnostics.counters;
  // Every frame pair with both clones in the window; none around the missing frames.
  EXPECT_GT(c.at("relative_pose_applied"), 0.9 * static_cast<double>(sim.frames().size() - 8));
  EXPECT_LT(c.at("relative_pose_rejected_gate"), 0.1 * c.at("relative_pose_applied"));
  EXPECT_GE(c.at("relative_pose_skipped"), 3.0);
  std::printf("position RMSE: MSCKF %.3f m, MSCKF + relative poses %.3f m (%g applied)\n", plain.rmse_m, learned.rmse_m,
              c.at("relative_pose_applied"));
  EXPECT_LT(learned.rmse_m, 0.6 * plain.rmse_m) << "plain " << plain.rmse_m << " m, with relative poses " << learned.rmse_m << " m";
}

// A grossly wrong measurement (1 m off) fails the 6-dof gate and leaves the state alone.
TEST(MsckfRelativePose, GateRejectsAGrossOutlier) {
  test::FeatureSimOptions sim_options;
  sim_options.duration_s = 3.0;
  sim_options.seed = 5;
  const test::FeatureSimulation sim(sim_options);
  MsckfFilter filter(test::simulationFilterOptions(sim));
  filter.initialize(sim.trueState(0));
  std::size_t next = 0;
  for (std::size_t k = 0; k < 20; ++k) {
    const test::SimFrame& frame = sim.frames()[k];
    while (next < sim.imu().size() && sim.imu()[next].t_ns <= frame.t_ns + 50'000'000) filter.feedImu(sim.imu()[next++]);
    filter.feedFrame(frame.t_ns, frame.observations, frame.missing);
  }
  const MsckfState before = filter.state();
  const std::size_t n = before.clones.size();
  ASSERT_GE(n, 2u);
  RelativePoseMeasurement m;
  m.t_prev_ns = before.clones[n - 2].t_cam_ns;
  m.t_curr_ns = before.clones[n - 1].t_cam_ns;
  const SE3 truth = sim.trueState(m.t_prev_ns).pose().inverse() * sim.trueState(m.t_curr_ns).pose();
  m.T_prev_curr = SE3(truth.rotation(), truth.translation() + Eigen::Vector3d(1.0, 0.0, 0.0));
  m.variance << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(1e-6);
  EXPECT_EQ(filter.feedRelativePose(m).outcome, RelativePoseOutcome::kRejectedGate);
  EXPECT_EQ(filter.state().imu.p_W_B, before.imu.p_W_B);
  // The truth passes and moves the state; a frame pair without clones is skipped.
  m.T_prev_curr = truth;
  EXPECT_EQ(filter.feedRelativePose(m).outcome, RelativePoseOutcome::kApplied);
  m.t_prev_ns -= 1;
  EXPECT_EQ(filter.feedRelativePose(m).outcome, RelativePoseOutcome::kNoClones);
  m.t_prev_ns += 1;
  m.variance(2) = 0.0;
  EXPECT_EQ(filter.feedRelativePose(m).outcome, RelativePoseOutcome::kInvalid);
}

}  // namespace
}  // namespace ssf
