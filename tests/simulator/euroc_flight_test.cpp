// Rendering along a real EuRoC flight: the real IMU and ground truth come out byte for
// byte, frames are stamped inside the ground-truth span, the room never comes within
// 0.5 m of the flight, and what a frame shows is where the ground-truth pose says it must
// be (box faces seen at the depth their projection predicts; a pose 3 deg off fails).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/so3.h"
#include "ssf/simulator/real_motion.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

namespace fs = std::filesystem;

const char* kFlight = "euroc/V1_02_medium_imu_gt";
const char* kCamera = "euroc/V1_01_easy_excerpt/mav0/cam0/sensor.yaml";

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

EurocFlightOptions smallOptions() {
  EurocFlightOptions o;
  o.camera = readCameraSensorYaml(test::sharedDataDir() / kCamera);
  o.width = 188;
  o.height = 120;
  o.render.supersampling = 1;
  return o;
}

/// The test's own pose at t: GT rows bracketing t, SLERP + linear, times T_BS.
SE3 expectedCameraPose(const Sequence& real, const SE3& T_B_C, TimestampNs t) {
  std::size_t k = 1;
  while (real.ground_truth[k].t_ns < t) ++k;
  const GroundTruthState& a = real.ground_truth[k - 1];
  const GroundTruthState& b = real.ground_truth[k];
  const double alpha = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Eigen::Quaterniond q = a.T_W_B.rotation().slerp(alpha, b.T_W_B.rotation());
  const Eigen::Vector3d p = (1.0 - alpha) * a.T_W_B.translation() + alpha * b.T_W_B.translation();
  return SE3(q, p) * T_B_C;
}

struct LandmarkCheck {
  int candidates = 0;  ///< box-face centres inside the image that the exact ray from the camera reaches
  int matched = 0;     ///< the rendered depth at their projected pixel is theirs
  void add(const LandmarkCheck& o) {
    candidates += o.candidates;
    matched += o.matched;
  }
};

/// Box-face centres visible from T_W_C (World::intersect along the exact ray from the
/// camera centre reaches them: no camera model involved), projected through the camera
/// model, compared with the depth the renderer sees from T_W_C_render at that pixel.
LandmarkCheck checkLandmarks(const World& world, const Renderer& renderer, const SE3& T_W_C,
                             const SE3& T_W_C_render) {
  const cv::Mat depth = renderer.renderDepth(T_W_C_render);
  const CameraModel& camera = renderer.camera();
  const SE3 T_C_W = T_W_C.inverse();
  LandmarkCheck check;
  for (const Box& box : world.boxes()) {
    for (int axis = 0; axis < 3; ++axis) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      if (box.half_extents(a1) < 0.1 || box.half_extents(a2) < 0.1) continue;  // thin edges alias
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d n = sign * box.R_W_box.col(axis);
        const Eigen::Vector3d p_W = box.center + box.half_extents(axis) * n;
        const Eigen::Vector3d to_camera = T_W_C.translation() - p_W;
        if (n.dot(to_camera) < 0.3 * to_camera.norm()) continue;  // back-facing or grazing
        const Eigen::Vector3d p_C = T_C_W * p_W;
        if (p_C.z() < 0.3) continue;
        const auto uv = camera.project(p_C);
        if (!uv || !camera.isInside(*uv, 3.0)) continue;
        const double range = to_camera.norm();
        const auto hit = world.intersect(T_W_C.translation(), -to_camera / range, range + 1.0);
        if (!hit || std::abs(hit->distance - range) > 1e-6 * range + 1e-6) continue;  // hidden
        const double d = depth.at<double>(static_cast<int>(std::lround(uv->y())), static_cast<int>(std::lround(uv->x())));
        ++check.candidates;
        if (std::abs(d - p_C.z()) < 0.01 * p_C.z() + 0.01) ++check.matched;
      }
    }
  }
  return check;
}

TEST(EurocFlight, KeepsRealImuAndGroundTruthByteForByte) {
  SSF_REQUIRE_SHARED_DATA(kFlight);
  SSF_REQUIRE_SHARED_DATA(kCamera);
  EurocFlightOptions options = smallOptions();
  options.max_frames = 3;
  const EurocFlightSimulation simulation(test::sharedDataDir() / kFlight, options);
  const fs::path out = test::makeTempDir("euroc_flight") / "asl";
  writeEurocFlightSimulation(simulation, out);
  const fs::path in = test::sharedDataDir() / kFlight / "mav0";
  for (const char* file : {"imu0/data.csv", "imu0/sensor.yaml", "state_groundtruth_estimate0/data.csv"}) {
    const std::string a = readBytes(in / file), b = readBytes(out / "mav0" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs (" << a.size() << " vs " << b.size() << " bytes)";
  }
  const Sequence written = readEurocAsl(out);
  ASSERT_EQ(written.cameras.size(), 1u);
  ASSERT_EQ(written.cameras[0].frames.size(), 3u);
  EXPECT_EQ(written.cameras[0].calibration.intrinsics.width, 188);
  EXPECT_TRUE(written.cameras[0].calibration.T_B_C.matrix().isApprox(options.camera.T_B_C.matrix(), 1e-12));
  EXPECT_EQ(written.cameras[0].calibration.intrinsics.distortion, DistortionModel::kRadialTangential);
  // Pixels on disk are the frame rendered at the test's own interpolated pose.
  const Sequence real = readEurocAsl(test::sharedDataDir() / kFlight);
  for (std::size_t i = 0; i < 3; ++i) {
    const TimestampNs t = written.cameras[0].frames[i].t_ns;
    EXPECT_GE(t, real.ground_truth.front().t_ns);
    EXPECT_LE(t, real.ground_truth.back().t_ns);
    const SE3 T_W_C = expectedCameraPose(real, options.camera.T_B_C, t);
    EXPECT_LT((T_W_C.translation() - simulation.cameraPose(i).translation()).norm(), 1e-9);
    const cv::Mat disk = written.cameras[0].loadImage(i);
    const cv::Mat again = simulation.renderer().render(
        T_W_C, nsToSeconds(t - real.ground_truth.front().t_ns), i, false);
    EXPECT_EQ(cv::norm(disk, again, cv::NORM_INF), 0.0) << "frame " << i;
    cv::Scalar mean, stddev;
    cv::meanStdDev(disk, mean, stddev);
    EXPECT_GT(stddev[0], 10.0) << "frame " << i << " is nearly blank";
  }
}

TEST(EurocFlight, RoomEnclosesTheFlightWithClearance) {
  SSF_REQUIRE_SHARED_DATA(kFlight);
  SSF_REQUIRE_SHARED_DATA(kCamera);
  const EurocFlightSimulation simulation(test::sharedDataDir() / kFlight, smallOptions());
  const double clearance = simulation.minClearance();
  std::printf("V1_02 room: %zu boxes, %zu cylinders, clearance to the flight %.3f m, %zu frames at 20 Hz\n",
              simulation.world().boxes().size(), simulation.world().cylinders().size(), clearance,
              simulation.frameCount());
  EXPECT_GE(clearance, 0.5);
  EXPECT_GT(simulation.world().boxes().size(), 40u);
  // Frames every 50 ms over the ground-truth span (83.5 s -> ~1670).
  const auto& gt = simulation.sequence().ground_truth;
  const double span = nsToSeconds(gt.back().t_ns - gt.front().t_ns);
  EXPECT_NEAR(static_cast<double>(simulation.frameCount()), std::floor(span * 20.0) + 1.0, 1.0);
  // Every ray from every frame centre hits the room: the flight is enclosed.
  for (std::size_t i = 0; i < simulation.frameCount(); i += 50) {
    const SE3 T_W_C = simulation.cameraPose(i);
    const Eigen::Vector3d directions[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const Eigen::Vector3d& dir : directions) {
      EXPECT_TRUE(simulation.world().intersect(T_W_C.translation(), dir, 100.0).has_value()) << "frame " << i;
    }
  }
}

TEST(EurocFlight, LandmarksProjectWhereTheGroundTruthPoseSays) {
  SSF_REQUIRE_SHARED_DATA(kFlight);
  SSF_REQUIRE_SHARED_DATA(kCamera);
  const EurocFlightSimulation simulation(test::sharedDataDir() / kFlight, smallOptions());
  const Sequence real = readEurocAsl(test::sharedDataDir() / kFlight);
  const SE3 T_B_C = readCameraSensorYaml(test::sharedDataDir() / kCamera).T_B_C;
  LandmarkCheck total, rotated, late;
  for (std::size_t i : {100u, 400u, 700u, 1000u, 1300u, 1600u}) {
    ASSERT_LT(i, simulation.frameCount());
    const SE3 T_W_C = expectedCameraPose(real, T_B_C, simulation.sequence().cameras[0].frames[i].t_ns);
    total.add(checkLandmarks(simulation.world(), simulation.renderer(), T_W_C, simulation.cameraPose(i)));
    // Negative controls, so this check can fail: the frame rendered 3 deg off, or at the
    // pose of 0.1 s later (a timing error of two frames).
    const SE3 off = simulation.cameraPose(i) * SE3(so3::expQuat(Eigen::Vector3d(0.0, 0.0524, 0.0)), Eigen::Vector3d::Zero());
    rotated.add(checkLandmarks(simulation.world(), simulation.renderer(), T_W_C, off));
    late.add(checkLandmarks(simulation.world(), simulation.renderer(), T_W_C, simulation.cameraPose(i + 2)));
  }
  std::printf("landmarks: %d visible box-face centres, %d at their predicted pixel and depth; rendered 3 deg off: %d, "
              "0.1 s late: %d\n",
              total.candidates, total.matched, rotated.matched, late.matched);
  ASSERT_GE(total.candidates, 20);
  EXPECT_GE(total.matched, 0.95 * total.candidates);
  EXPECT_LT(rotated.matched, 0.5 * total.matched);
  EXPECT_LT(late.matched, 0.5 * total.matched);
}

TEST(EurocFlight, ShippedCameraConfigIsTheRealCalibration) {
  SSF_REQUIRE_SHARED_DATA(kCamera);
  const CameraCalibration real = readCameraSensorYaml(test::sharedDataDir() / kCamera);
  const CameraCalibration shipped =
      readCameraSensorYaml(fs::path(SSF_SOURCE_DIR) / "config" / "simulator" / "euroc_cam0.yaml");
  EXPECT_TRUE(real.T_B_C.matrix().isApprox(shipped.T_B_C.matrix(), 1e-15));
  EXPECT_EQ(real.intrinsics.fx, shipped.intrinsics.fx);
  EXPECT_EQ(real.intrinsics.coeffs, shipped.intrinsics.coeffs);
}

}  // namespace
}  // namespace ssf::simulator
