// Rendering along a real KITTI drive (05, the paper's test drive): the fitted spline
// follows the real poses (< 5 cm and < 0.1 deg RMS), the noise-free IMU synthesized from
// it integrates back onto it (< 1 cm over every 10 s window), and the street world keeps
// the road clear. Also a fit to a known motion, which runs without the shared data.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/core/so3.h"
#include "ssf/simulator/random.h"
#include "ssf/simulator/real_motion.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 57.29577951308232;

KittiDriveOptions kittiOptions() {
  KittiDriveOptions o;
  o.camera = readCameraSensorYaml(fs::path(SSF_SOURCE_DIR) / "config" / "simulator" / "kitti_cam0.yaml");
  o.width = 160;
  o.height = 48;
  o.render.supersampling = 1;
  return o;
}

KittiPoses kitti05() {
  const fs::path dir = test::sharedDataDir() / "kitti_odometry_poses";
  return readKittiPoses(dir / "05.txt", dir / "times_05.txt");
}

/// Largest position error of the noise-free IMU integrated (RK4, the estimators'
/// propagate()) from the spline state over windows [t, t + window] starting every
/// `window` seconds.
double worstWindowDrift(const SplineTrajectory& spline, double window_s, double rate_hz, int* windows) {
  ImuNoise noise;
  noise.rate_hz = rate_hz;
  const TimestampNs step = secondsToNs(1.0 / rate_hz);
  double worst = 0.0;
  *windows = 0;
  for (double t0 = spline.startTime(); t0 + window_s <= spline.endTime(); t0 += window_s) {
    std::vector<ImuSample> samples;
    const TimestampNs n0 = secondsToNs(t0);
    for (TimestampNs t = n0; t <= n0 + secondsToNs(window_s); t += step) {
      ImuSample s = idealImuReading(spline, nsToSeconds(t));
      s.t_ns = t;
      samples.push_back(s);
    }
    const KinematicState k0 = spline.evaluate(t0);
    ImuState state;
    state.t_ns = n0;
    state.q_W_B = k0.T_W_B.rotation();
    state.p_W_B = k0.T_W_B.translation();
    state.v_W = k0.v_W;
    const ImuState end = propagate(state, samples, samples.back().t_ns, noise);
    const Eigen::Vector3d truth = spline.evaluate(nsToSeconds(samples.back().t_ns)).T_W_B.translation();
    worst = std::max(worst, (end.p_W_B - truth).norm());
    ++*windows;
  }
  return worst;
}

TEST(SplineFit, RecoversAKnownMotionFromNoisySamples) {
  // A car on a 60 m circle at 10 m/s with a gentle pitch oscillation, sampled at 10 Hz
  // with 1 cm / 5e-4 rad noise per axis: the fit is closer to the truth than the samples
  // are (the smoothing removes noise), and its velocity and body rate match the analytic ones.
  const double radius = 60.0, speed = 10.0, w = speed / radius;
  auto truth = [&](double t) {
    const double yaw = w * t;
    const double pitch = 0.01 * std::sin(0.5 * t);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
    return SE3(q, Eigen::Vector3d(radius * std::cos(yaw), radius * std::sin(yaw), 1.0));
  };
  Random rng(7);
  std::vector<double> t_s;
  std::vector<SE3> noisy, exact;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.1 * i + 0.003 * std::sin(i);  // slightly irregular, as KITTI's times
    t_s.push_back(t);
    exact.push_back(truth(t));
    const Eigen::Vector3d dp(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d dr(rng.normal(), rng.normal(), rng.normal());
    noisy.push_back(SE3(exact.back().rotation() * so3::expQuat(5e-4 * dr), exact.back().translation() + 0.01 * dp));
  }
  SplineFitOptions fit;  // weights = the noise put in
  fit.position_sigma_m = 0.01;
  fit.rotation_sigma_rad = 5e-4;
  fit.angular_jerk_sigma_radps3 = 1.0;
  const SplineTrajectory spline = fitSplineToPoses(t_s, noisy, fit);
  const SplineFitResiduals vs_truth = splineResiduals(spline, t_s, exact);
  const SplineFitResiduals noise = splineResiduals(spline, t_s, noisy);
  std::printf("known motion: fit vs truth %.2f cm / %.2e rad RMS, vs the noisy samples %.2f cm / %.2e rad RMS\n",
              100.0 * vs_truth.position_rms_m, vs_truth.rotation_rms_rad, 100.0 * noise.position_rms_m,
              noise.rotation_rms_rad);
  EXPECT_LT(vs_truth.position_rms_m, 0.6 * 0.01 * std::sqrt(3.0));
  EXPECT_LT(vs_truth.rotation_rms_rad, 0.75 * 5e-4 * std::sqrt(3.0));
  double worst_v = 0.0, worst_w = 0.0;
  for (double t = 1.0; t < 29.0; t += 0.05) {
    const KinematicState s = spline.evaluate(t);
    const Eigen::Vector3d v_true = speed * Eigen::Vector3d(-std::sin(w * t), std::cos(w * t), 0.0);
    worst_v = std::max(worst_v, (s.v_W - v_true).norm());
    worst_w = std::max(worst_w, std::abs(s.omega_B.norm() - std::hypot(w, 0.005 * std::cos(0.5 * t))));
  }
  EXPECT_LT(worst_v, 0.1);   // m/s
  EXPECT_LT(worst_w, 0.01);  // rad/s
  EXPECT_THROW(fitSplineToPoses({0.0, 0.0}, {SE3(), SE3()}, SplineFitOptions{}), std::invalid_argument);
}

TEST(KittiDrive, Drive05SplineResidualAndImuIntegration) {
  SSF_REQUIRE_SHARED_DATA("kitti_odometry_poses/05.txt");
  const KittiPoses poses = kitti05();
  ASSERT_EQ(poses.t_s.size(), 2761u);
  const KittiDriveSimulation simulation(poses, kittiOptions());
  const SplineFitResiduals r = simulation.residuals();
  std::printf("KITTI 05 spline vs the 2761 cam0 poses: position RMS %.2f cm (max %.2f cm), rotation RMS %.4f deg "
              "(max %.4f deg)\n",
              100.0 * r.position_rms_m, 100.0 * r.position_max_m, kRadToDeg * r.rotation_rms_rad,
              kRadToDeg * r.rotation_max_rad);
  EXPECT_LT(r.position_rms_m, 0.05);
  EXPECT_LT(r.rotation_rms_rad * kRadToDeg, 0.1);

  double a_max = 0.0, w_max = 0.0;
  for (double t = simulation.spline().startTime(); t <= simulation.spline().endTime(); t += 0.01) {
    const KinematicState k = simulation.spline().evaluate(t);
    a_max = std::max(a_max, k.a_W.norm());
    w_max = std::max(w_max, k.omega_B.norm());
  }
  std::printf("KITTI 05 spline: max |a| %.2f m/s^2, max |omega| %.3f rad/s\n", a_max, w_max);
  EXPECT_LT(a_max, 8.0);  // a car, not a jittering fit
  EXPECT_LT(w_max, 1.5);

  int windows = 0;
  const double drift = worstWindowDrift(simulation.spline(), 10.0, 100.0, &windows);
  std::printf("KITTI 05 noise-free 100 Hz IMU integrated over %d windows of 10 s: worst position error %.3f mm\n",
              windows, 1000.0 * drift);
  EXPECT_GE(windows, 28);
  EXPECT_LT(drift, 0.01);

  // The written IMU is the spline's: 100 Hz over the drive, gravity-aligned W (a car at
  // rest or cruising feels about +9.81 along its body z).
  const auto& imu = simulation.sequence().imu;
  EXPECT_NEAR(static_cast<double>(imu.size()), 100.0 * (poses.t_s.back() - poses.t_s.front()), 2.0);
  double mean_az = 0.0;
  for (const auto& s : imu) mean_az += s.accel.z() / static_cast<double>(imu.size());
  EXPECT_NEAR(mean_az, 9.81, 0.2);
}

TEST(KittiDrive, Drive05StreetKeepsTheRoadClear) {
  SSF_REQUIRE_SHARED_DATA("kitti_odometry_poses/05.txt");
  const KittiDriveOptions options = kittiOptions();
  const KittiDriveSimulation simulation(kitti05(), options);
  const World& world = simulation.world();
  std::vector<Eigen::Vector3d> route;
  for (const SE3& T : simulation.cameraPosesW()) route.push_back(T.translation());
  std::size_t tall_boxes = 0;
  double closest = 1e9;
  for (const Box& b : world.boxes()) {
    if (b.half_extents.z() < 0.5) continue;  // road, markings and sidewalk slabs
    ++tall_boxes;
    for (const auto& p : route) {
      closest = std::min(closest, distanceToBox(b, Eigen::Vector3d(p.x(), p.y(), b.center.z())));
    }
  }
  for (const Cylinder& c : world.cylinders()) {
    for (const auto& p : route) {
      closest = std::min(closest, distanceToCylinder(c, Eigen::Vector3d(p.x(), p.y(), 0.5 * (c.z_min + c.z_max))));
    }
  }
  std::printf("KITTI 05 street: %zu boxes (%zu buildings and cars), %zu cylinders; closest to the route %.2f m\n",
              world.boxes().size(), tall_boxes, world.cylinders().size(), closest);
  EXPECT_GT(tall_boxes, 300u);
  EXPECT_GE(closest, options.street.road_half_width_m);
  // The camera sees the road below and something beside it: a rendered frame has texture.
  const cv::Mat frame = simulation.renderFrame(100);
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame, mean, stddev);
  EXPECT_GT(stddev[0], 10.0);
  const cv::Mat depth = simulation.renderer().renderDepth(simulation.cameraPose(100));
  const double road_depth = depth.at<double>(depth.rows - 1, depth.cols / 2);
  EXPECT_GT(road_depth, 1.0);  // the bottom row sees the road a few metres ahead
  EXPECT_LT(road_depth, 15.0);
}

TEST(KittiDrive, WritesAShortDriveAsAsl) {
  SSF_REQUIRE_SHARED_DATA("kitti_odometry_poses/05.txt");
  KittiDriveOptions options = kittiOptions();
  options.max_frames = 4;
  const KittiDriveSimulation simulation(kitti05(), options);
  const fs::path out = test::makeTempDir("kitti_drive") / "asl";
  writeKittiDriveSimulation(simulation, out);
  const Sequence s = readEurocAsl(out);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].frames.size(), 4u);
  EXPECT_EQ(s.cameras[0].calibration.intrinsics.width, 160);
  EXPECT_NEAR(s.cameras[0].calibration.intrinsics.fx, 718.856 * 160.0 / 1241.0, 1e-9);
  EXPECT_GE(s.imu.size(), 30u);
  EXPECT_EQ(s.imu.size(), s.ground_truth.size());
  EXPECT_LE(s.cameras[0].frames.back().t_ns, s.imu.back().t_ns + 10'000'000);
}

}  // namespace
}  // namespace ssf::simulator
