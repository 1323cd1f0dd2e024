// Static initialization on the real EuRoC V1_01 excerpt, whose platform stands
// still for the first ~4.7 s: tilt and gyro bias against EuRoC's ground truth.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/datasets/csv_reader.h"
#include "ssf/core/so3.h"
#include "ssf/estimator/static_initializer.h"
#include "test_data.h"

namespace ssf {
namespace {

TEST(StaticInitializerRealData, EurocV101StillStartMatchesGroundTruth) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt/mav0/imu0/data.csv");
  const auto mav0 = test::sharedDataDir() / "euroc/V1_01_easy_excerpt/mav0";

  std::vector<ImuSample> samples;
  CsvReader imu((mav0 / "imu0/data.csv").string());
  while (imu.next()) {
    ImuSample s;
    s.t_ns = imu.int64(0, "timestamp");
    s.gyro = {imu.number(1, "w_x"), imu.number(2, "w_y"), imu.number(3, "w_z")};
    s.accel = {imu.number(4, "a_x"), imu.number(5, "a_y"), imu.number(6, "a_z")};
    if (!samples.empty() && nsToSeconds(s.t_ns - samples.front().t_ns) > 2.0) break;
    samples.push_back(s);
  }
  StaticInitOptions options;
  options.window_s = 1.9;
  const StaticInitResult init = initializeStatic(samples, options);
  ASSERT_TRUE(init.state) << init.reason;

  // Ground truth at (nearest to) the initialization time.
  CsvReader gt((mav0 / "state_groundtruth_estimate0/data.csv").string());
  Eigen::Quaterniond q_gt = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bg_gt = Eigen::Vector3d::Zero();
  TimestampNs best = -1;
  while (gt.next()) {
    const TimestampNs t = gt.int64(0, "timestamp");
    if (best >= 0 && std::llabs(t - init.state->t_ns) > std::llabs(best - init.state->t_ns)) break;
    best = t;
    q_gt = Eigen::Quaterniond(gt.number(4, "qw"), gt.number(5, "qx"), gt.number(6, "qy"), gt.number(7, "qz"));
    bg_gt = {gt.number(11, "bwx"), gt.number(12, "bwy"), gt.number(13, "bwz")};
  }
  // EuRoC's ground-truth world is gravity aligned: compare the up direction in
  // the body frame. An accelerometer bias of ~0.07 m/s^2 (the GT value) tilts the
  // estimate by ~0.4 deg, so allow 1 deg.
  const Eigen::Vector3d up_gt = q_gt.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_est = init.state->q_W_B.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_gt.dot(up_est))) * 180.0 / M_PI, 1.0);
  // 2 s of 200 Hz gyro noise (1.7e-4 rad/s/sqrt(Hz)) average to ~1e-4 rad/s.
  EXPECT_LT((init.state->gyro_bias - bg_gt).cwiseAbs().maxCoeff(), 2e-3)
      << "estimated " << init.state->gyro_bias.transpose() << " ground truth " << bg_gt.transpose();
}

}  // namespace
}  // namespace ssf
