// Whole sequences: same seed -> byte-identical ASL folder (read back unchanged by the
// EuRoC reader), different seed -> different world; documented profile ranges hold.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/core/so3.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/simulation.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

namespace fs = std::filesystem;

/// FNV-1a over every file's relative path and bytes, in sorted path order.
std::uint64_t hashFolder(const fs::path& root) {
  std::map<std::string, fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).generic_string()] = entry.path();
  }
  std::uint64_t h = 1469598103934665603ULL;
  auto feed = [&](const std::string& bytes) {
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  };
  for (const auto& [name, path] : files) {
    feed(name);
    std::ifstream in(path, std::ios::binary);
    std::stringstream content;
    content << in.rdbuf();
    feed(content.str());
  }
  return h;
}

SimulationConfig smallConfig(MotionProfile profile, std::uint64_t seed) {
  SimulationConfig c = defaultSimulationConfig(profile);
  c.seed = seed;
  c.duration_s = 0.5;
  c.camera.width = 64;
  c.camera.height = 48;
  c.camera.time_offset_ns = 4'000'000;
  c.imu.gyro_bias_initial_std = 0.01;
  return c;
}

TEST(Simulation, SameSeedGivesByteIdenticalFolderAndTheReaderReadsItBack) {
  const fs::path dir = ssf::test::makeTempDir("sim_determinism");
  const Simulation a(smallConfig(MotionProfile::kMav, 11));
  const Simulation b(smallConfig(MotionProfile::kMav, 11));
  const Simulation c(smallConfig(MotionProfile::kMav, 12));
  std::size_t last_done = 0, calls = 0;
  writeSimulation(a, dir / "a", [&](std::size_t done, std::size_t total) {
    last_done = done;
    ++calls;
    EXPECT_EQ(total, a.frameCount());
  });
  writeSimulation(b, dir / "b");
  writeSimulation(c, dir / "c");
  EXPECT_EQ(last_done, a.frameCount());
  EXPECT_GE(calls, 1u);
  EXPECT_EQ(hashFolder(dir / "a"), hashFolder(dir / "b"));
  EXPECT_NE(hashFolder(dir / "a"), hashFolder(dir / "c"));

  const Sequence read = readEurocAsl(dir / "a");
  const Sequence& written = a.sequence();
  ASSERT_EQ(read.imu.size(), written.imu.size());
  ASSERT_EQ(read.ground_truth.size(), written.ground_truth.size());
  ASSERT_EQ(read.cameras.size(), 1u);
  ASSERT_EQ(read.cameras[0].frames.size(), a.frameCount());
  EXPECT_EQ(a.frameCount(), 10u);  // 0.5 s at 20 Hz, minus the frame the offset pushes out
  for (std::size_t k = 0; k < read.imu.size(); k += 17) {
    EXPECT_EQ(read.imu[k].t_ns, written.imu[k].t_ns);
    EXPECT_EQ(read.imu[k].gyro, written.imu[k].gyro);
    EXPECT_EQ(read.imu[k].accel, written.imu[k].accel);
    ASSERT_TRUE(read.ground_truth[k].v_W && read.ground_truth[k].gyro_bias);
    EXPECT_EQ(*read.ground_truth[k].v_W, *written.ground_truth[k].v_W);
    EXPECT_EQ(*read.ground_truth[k].gyro_bias, *written.ground_truth[k].gyro_bias);
    EXPECT_LT((read.ground_truth[k].T_W_B.translation() - written.ground_truth[k].T_W_B.translation()).norm(), 1e-12);
  }
  EXPECT_EQ(read.cameras[0].calibration.time_offset_ns, 4'000'000);
  EXPECT_LT((read.cameras[0].calibration.T_B_C.translation() - written.cameras[0].calibration.T_B_C.translation())
                .norm(),
            1e-12);
  // The PNG on disk is the rendered frame.
  const cv::Mat image = read.cameras[0].loadImage(3);
  EXPECT_EQ(cv::norm(image, a.renderFrame(3), cv::NORM_INF), 0.0);
}

TEST(Simulation, FramesShowTheSceneAtCameraTimePlusOffset) {
  const Simulation sim(smallConfig(MotionProfile::kCar, 5));
  const auto& frames = sim.sequence().cameras[0].frames;
  const TimestampNs td = sim.sequence().cameras[0].calibration.time_offset_ns;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = nsToSeconds(frames[i].t_ns + td - sim.config().start_time_ns);
    EXPECT_DOUBLE_EQ(sim.frameTime(i), t);
    const SE3 expected = sim.scenario().trajectory->evaluate(t).T_W_B * sim.sequence().cameras[0].calibration.T_B_C;
    EXPECT_LT((sim.cameraPose(i).translation() - expected.translation()).norm(), 1e-12);
  }
  // The camera looks along body x.
  const Eigen::Vector3d forward_B = sim.sequence().cameras[0].calibration.T_B_C.rotation() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(forward_B.x(), 1.0, 1e-12);
}

struct Ranges {
  double speed_min = 1e9, speed_max = 0.0, rate_max = 0.0, tilt_max = 0.0, z_min = 1e9, z_max = -1e9;
  double heading_error_max = 0.0;  ///< body x against the velocity direction, where moving [rad]
  double speed_mean = 0.0;
};

Ranges measure(const KinematicTrajectory& trajectory) {
  Ranges r;
  int n = 0;
  for (double t = trajectory.startTime(); t <= trajectory.endTime(); t += 0.05, ++n) {
    const KinematicState s = trajectory.evaluate(t);
    const double speed = s.v_W.norm();
    r.speed_min = std::min(r.speed_min, speed);
    r.speed_max = std::max(r.speed_max, speed);
    r.speed_mean += speed;
    r.rate_max = std::max(r.rate_max, s.omega_B.norm());
    const Eigen::Vector3d up_B = s.T_W_B.rotation() * Eigen::Vector3d::UnitZ();
    r.tilt_max = std::max(r.tilt_max, std::acos(std::clamp(up_B.z(), -1.0, 1.0)));
    r.z_min = std::min(r.z_min, s.T_W_B.translation().z());
    r.z_max = std::max(r.z_max, s.T_W_B.translation().z());
    if (speed > 2.0) {
      const Eigen::Vector3d x_B = s.T_W_B.rotation() * Eigen::Vector3d::UnitX();
      const double angle = std::atan2(x_B.y(), x_B.x()) - std::atan2(s.v_W.y(), s.v_W.x());
      r.heading_error_max = std::max(r.heading_error_max, std::abs(std::remainder(angle, 2 * M_PI)));
    }
  }
  r.speed_mean /= n;
  return r;
}

TEST(Profiles, CarDrivesPlanarStreetsAtCarSpeeds) {
  const Scenario s = generateCarScenario(CarOptions{}, 120.0, 3);
  const Ranges r = measure(*s.trajectory);
  EXPECT_LE(r.speed_max, 15.0 * 1.02);
  EXPECT_GE(r.speed_mean, 5.0);
  EXPECT_LT(r.tilt_max, 3.0 * M_PI / 180.0);
  EXPECT_LT(r.z_max - r.z_min, 0.05);
  EXPECT_LT(r.heading_error_max, 2.0 * M_PI / 180.0);  // heading follows the velocity
  EXPECT_GT(r.rate_max, 0.2);                           // it does turn
}

TEST(Profiles, MavFliesAgileWithinItsLimits) {
  const Scenario s = generateMavScenario(MavOptions{}, 60.0, 3);
  const Ranges r = measure(*s.trajectory);
  EXPECT_LE(r.speed_max, 2.0 * 1.01);
  EXPECT_LE(r.rate_max, 1.5 * 1.01);
  EXPECT_GT(r.speed_max, 1.0);  // agile, not hovering
  EXPECT_GT(r.z_max - r.z_min, 0.5);
  EXPECT_GE(r.z_min, 0.8);
}

TEST(Profiles, HandheldWalksWithStepBob) {
  const Scenario s = generateHandheldScenario(HandheldOptions{}, 60.0, 3);
  const Ranges r = measure(*s.trajectory);
  EXPECT_GE(r.speed_mean, 0.95);
  EXPECT_LE(r.speed_mean, 1.55);
  EXPECT_LE(r.speed_max, 1.5 + 0.5);   // plus bob and sway
  EXPECT_GE(r.z_max - r.z_min, 0.03);  // step bob (2 x 2 cm)
  EXPECT_LE(r.z_max - r.z_min, 0.06);
  EXPECT_LT(r.tilt_max, 8.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace ssf::simulator
