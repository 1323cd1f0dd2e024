// NeuralOdometry integrates relative poses exactly: a replaying source (a real
// RelativePoseSource, no network) hands it known T_{B(k-1) B(k)}.
#include <deque>
#include <memory>

#include <gtest/gtest.h>

#include "ssf/estimator/neural_odometry.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

/// Replays a list of relative poses, one per frame after the first; counts IMU samples.
class ReplaySource final : public RelativePoseSource {
 public:
  explicit ReplaySource(std::deque<SE3> poses) : poses_(std::move(poses)) {}
  std::string name() const override { return "replay"; }
  void feedImu(const ImuSample&) override { ++imu_samples; }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    if (!has_previous_ || poses_.empty()) {
      has_previous_ = true;
      previous_t_ = frame.t_ns;
      return std::nullopt;
    }
    RelativePoseMeasurement m;
    m.t_prev_ns = previous_t_;
    m.t_curr_ns = frame.t_ns;
    m.index = frame.index;
    m.T_prev_curr = poses_.front();
    m.visual_selection = 0.75;
    m.inertial_selection = 0.25;
    poses_.pop_front();
    previous_t_ = frame.t_ns;
    return m;
  }
  void reset() override { has_previous_ = false; }

  int imu_samples = 0;

 private:
  std::deque<SE3> poses_;
  bool has_previous_ = false;
  TimestampNs previous_t_ = 0;
};

FrameInput frameAt(std::size_t k) {
  FrameInput f;
  f.t_ns = static_cast<TimestampNs>(k) * 50'000'000;
  f.index = k;
  return f;
}

std::deque<SE3> knownMotion() {
  std::deque<SE3> poses;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d phi(0.01 * k, -0.02, 0.03 * std::sin(k));
    poses.emplace_back(so3::expQuat(phi), Eigen::Vector3d(0.5, 0.1 * k, -0.05));
  }
  return poses;
}

TEST(NeuralOdometry, IntegratesRelativePosesFromTheGivenState) {
  const std::deque<SE3> motion = knownMotion();
  auto source = std::make_shared<ReplaySource>(motion);
  NeuralOdometry odometry(source);
  ImuState start;
  start.q_W_B = so3::expQuat(Eigen::Vector3d(0.1, 0.2, 0.3));
  start.p_W_B = Eigen::Vector3d(1, 2, 3);
  odometry.initializeFromState(start);
  for (std::size_t k = 0; k <= motion.size(); ++k) odometry.feedFrame(frameAt(k));

  ASSERT_EQ(odometry.trajectory().size(), motion.size() + 1);
  // Independent product, left to right: T_W_B(k) = T_W_B(0) * T_01 * ... * T_{k-1,k}.
  Eigen::Matrix4d expected = start.pose().matrix();
  EXPECT_TRUE(odometry.trajectory()[0].T_W_B.matrix().isApprox(expected, 1e-12));
  for (std::size_t k = 1; k <= motion.size(); ++k) {
    expected = expected * motion[k - 1].matrix();
    EXPECT_LT((odometry.trajectory()[k].T_W_B.matrix() - expected).cwiseAbs().maxCoeff(), 1e-10) << k;
    EXPECT_EQ(odometry.trajectory()[k].t_ns, frameAt(k).t_ns);
  }
  EXPECT_TRUE(odometry.diagnostics().initialized_from_ground_truth);
  EXPECT_EQ(odometry.measurements().size(), motion.size());
  EXPECT_DOUBLE_EQ(odometry.diagnostics().counters.at("mean_visual_selection"), 0.75);
  EXPECT_DOUBLE_EQ(odometry.diagnostics().counters.at("mean_inertial_selection"), 0.25);
  // Velocity: the last step's displacement over its duration.
  const Eigen::Vector3d step = odometry.trajectory().back().T_W_B.translation() -
                               odometry.trajectory()[motion.size() - 1].T_W_B.translation();
  EXPECT_TRUE(odometry.currentState()->v_W.isApprox(step / 0.05, 1e-9));
}

TEST(NeuralOdometry, FirstPoseIsLevelledByGravity) {
  auto source = std::make_shared<ReplaySource>(knownMotion());
  NeuralOdometry odometry(source);
  // A body at rest, rolled and pitched: the accelerometer reads R_W_B^T (0, 0, 9.81).
  const Eigen::Matrix3d R_W_B = so3::exp(Eigen::Vector3d(0.2, -0.15, 0.0));
  for (int i = 0; i < 100; ++i) {
    ImuSample s;
    s.t_ns = static_cast<TimestampNs>(i) * 5'000'000 - 500'000'000;
    s.accel = R_W_B.transpose() * Eigen::Vector3d(0, 0, 9.81);
    odometry.feedImu(s);
  }
  EXPECT_EQ(source->imu_samples, 100);  // forwarded to the source
  odometry.feedFrame(frameAt(0));
  ASSERT_EQ(odometry.trajectory().size(), 1u);
  const Eigen::Matrix3d R = odometry.trajectory()[0].T_W_B.rotationMatrix();
  // Gravity direction recovered: the estimated body z axis in W matches the true one.
  EXPECT_LT((R * R_W_B.transpose() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  EXPECT_NEAR((R.transpose() * Eigen::Vector3d::UnitZ() - R_W_B.transpose() * Eigen::Vector3d::UnitZ()).norm(), 0.0,
              1e-9);
  EXPECT_TRUE(odometry.trajectory()[0].T_W_B.translation().isZero());
  EXPECT_FALSE(odometry.diagnostics().initialized_from_ground_truth);
}

TEST(NeuralOdometry, FrameWithoutMeasurementHoldsThePoseAndCountsAFailure) {
  auto source = std::make_shared<ReplaySource>(knownMotion());
  NeuralOdometry odometry(source);
  odometry.feedFrame(frameAt(0));
  odometry.feedFrame(frameAt(1));
  source->reset();  // the next frame yields nothing
  odometry.feedFrame(frameAt(2));
  ASSERT_EQ(odometry.trajectory().size(), 3u);
  EXPECT_TRUE(odometry.trajectory()[2].T_W_B.matrix().isApprox(odometry.trajectory()[1].T_W_B.matrix()));
  EXPECT_EQ(odometry.diagnostics().failures.size(), 1u);
}

}  // namespace
}  // namespace ssf
