// Exact flow against closed forms: a camera translating in front of a fronto-parallel
// plane (du = -fx tx / Z, dv = -fy ty / Z; forward motion by the pinhole formula), a pure
// rotation (depth-independent, the homography K R K^-1), occlusion behind a box in front
// of a wall (the hidden band worked out from the two depths), and a distorted camera
// whose flow must land on the same world point seen from frame 2. Plus the .flo format.
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"
#include "ssf/simulator/flow_ground_truth.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/simulation_config.h"
#include "ssf/simulator/world.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

CameraIntrinsics pinhole256x128() {
  CameraIntrinsics k;
  k.width = 256;
  k.height = 128;
  k.fx = 150.0;
  k.fy = 140.0;
  k.cx = 127.5;
  k.cy = 63.5;
  return k;
}

/// Camera at the origin looking along world +x (C x -> W -y, C y -> W -z, C z -> W x).
SE3 lookingAlongX(const Eigen::Vector3d& p_W = Eigen::Vector3d::Zero()) {
  Eigen::Matrix3d R_W_C;
  R_W_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(R_W_C, p_W);
}

/// A wall x = distance facing the camera (and, when `box`, a box whose front face is the
/// plane x = 3 spanning |y| <= 0.5, |z| <= 0.5).
struct WallScene {
  explicit WallScene(double wall_distance, bool box, const CameraIntrinsics& k = pinhole256x128()) : camera(k) {
    const int m = world.addMaterial(Material{});
    world.addPlane({-Eigen::Vector3d::UnitX(), -wall_distance, m});
    if (box) {
      Box b;
      b.center = Eigen::Vector3d(3.25, 0.0, 0.0);
      b.half_extents = Eigen::Vector3d(0.25, 0.5, 0.5);
      b.side_material = b.top_material = m;
      world.addBox(b);
    }
    world.finalize();
    RenderOptions options;
    options.supersampling = 1;
    renderer = std::make_unique<Renderer>(world, camera, options);
  }
  World world;
  CameraModel camera;
  std::unique_ptr<Renderer> renderer;
};

TEST(FlowGroundTruth, LateralTranslationInFrontOfAPlaneIsFTOverZ) {
  const double Z = 5.0;
  const WallScene scene(Z, false);
  const Eigen::Vector3d t_C(0.25, -0.1, 0.0);  // camera 2 = camera 1 moved in its own x, y
  const SE3 T_W_C1 = lookingAlongX();
  const SE3 T_W_C2 = T_W_C1 * SE3(Eigen::Matrix3d::Identity(), t_C);
  const FlowField f = renderFlow(*scene.renderer, T_W_C1, T_W_C2);
  const double du = -150.0 * 0.25 / Z;  // -7.5 px
  const double dv = -140.0 * -0.1 / Z;  // +2.8 px
  std::size_t valid = 0, out_of_view = 0, expected_out = 0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 256; ++x) {
      const cv::Vec2f flow = f.flow.at<cv::Vec2f>(y, x);
      ASSERT_NEAR(flow[0], du, 2e-5) << x << "," << y;
      ASSERT_NEAR(flow[1], dv, 2e-5) << x << "," << y;
      const bool outside = x + du < -0.5 || y + dv >= 127.5;
      expected_out += outside;
      const auto s = static_cast<FlowStatus>(f.status.at<std::uint8_t>(y, x));
      EXPECT_EQ(s, outside ? FlowStatus::kOutOfView : FlowStatus::kValid) << x << "," << y;
      valid += s == FlowStatus::kValid;
      out_of_view += s == FlowStatus::kOutOfView;
    }
  }
  // Columns 0..6 (u - 7.5 < -0.5) and rows 125..127 (v + 2.8 >= 127.5) leave the image.
  EXPECT_EQ(expected_out, 7u * 128u + 3u * 256u - 7u * 3u);
  EXPECT_EQ(out_of_view, expected_out);
  EXPECT_EQ(valid, 256u * 128u - expected_out);
}

TEST(FlowGroundTruth, ForwardMotionMatchesThePinholeFormula) {
  const double Z = 6.0, tz = 1.5, tx = 0.2;
  const WallScene scene(Z, false);
  const SE3 T_W_C1 = lookingAlongX();
  const SE3 T_W_C2 = T_W_C1 * SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(tx, 0.0, tz));
  const FlowField f = renderFlow(*scene.renderer, T_W_C1, T_W_C2);
  for (int y = 0; y < 128; y += 7) {
    for (int x = 0; x < 256; x += 5) {
      const double X = (x - 127.5) * Z / 150.0, Y = (y - 63.5) * Z / 140.0;
      const double u2 = 150.0 * (X - tx) / (Z - tz) + 127.5, v2 = 140.0 * Y / (Z - tz) + 63.5;
      const cv::Vec2f flow = f.flow.at<cv::Vec2f>(y, x);
      EXPECT_NEAR(flow[0], u2 - x, 1e-4);
      EXPECT_NEAR(flow[1], v2 - y, 1e-4);
    }
  }
}

TEST(FlowGroundTruth, RotationOnlyFlowIsDepthIndependentAndTheHomography) {
  const CameraModel camera(pinhole256x128());
  const SE3 T_W_C1 = lookingAlongX(Eigen::Vector3d(1.0, 2.0, 1.5));
  const Eigen::Matrix3d R_C1_C2 = so3::exp(Eigen::Vector3d(0.02, -0.035, 0.05));
  const SE3 T_W_C2 = T_W_C1 * SE3(R_C1_C2, Eigen::Vector3d::Zero());
  cv::Mat near(128, 256, CV_64F, cv::Scalar(2.0));
  cv::Mat random(128, 256, CV_64F);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> depth(0.5, 80.0);
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 256; ++x) random.at<double>(y, x) = depth(rng);
  }
  const FlowField a = computeFlow(camera, near, T_W_C1, T_W_C2, cv::Mat());
  const FlowField b = computeFlow(camera, random, T_W_C1, T_W_C2, cv::Mat());
  Eigen::Matrix3d K;
  K << 150.0, 0.0, 127.5, 0.0, 140.0, 63.5, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d H = K * R_C1_C2.transpose() * K.inverse();  // x2 ~ K R_C2_C1 K^-1 x1
  double worst = 0.0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 256; ++x) {
      const Eigen::Vector3d h = H * Eigen::Vector3d(x, y, 1.0);
      const cv::Vec2f fa = a.flow.at<cv::Vec2f>(y, x), fb = b.flow.at<cv::Vec2f>(y, x);
      worst = std::max({worst, std::abs(fa[0] - (h.x() / h.z() - x)), std::abs(fa[1] - (h.y() / h.z() - y)),
                        static_cast<double>(std::abs(fa[0] - fb[0])), static_cast<double>(std::abs(fa[1] - fb[1]))});
      EXPECT_EQ(a.status.at<std::uint8_t>(y, x), b.status.at<std::uint8_t>(y, x));
    }
  }
  EXPECT_LT(worst, 1e-4);  // float storage of flows up to ~10 px
}

TEST(FlowGroundTruth, OccludedBandBehindABoxIsFlagged) {
  const WallScene scene(8.0, true);
  const SE3 T_W_C1 = lookingAlongX();
  const SE3 T_W_C2 = T_W_C1 * SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.0, 0.0));
  const FlowField f = renderFlow(*scene.renderer, T_W_C1, T_W_C2);
  // Box front face x = 3: columns |X| <= 0.5 -> u in [127.5 - 25, 127.5 + 25], rows v in
  // [63.5 - 23.33, 63.5 + 23.33]. It shifts by -fx 0.3 / 3 = -15 px, the wall by -5.625 px.
  const double box_u0 = 127.5 - 25.0, box_u1 = 127.5 + 25.0, box_v0 = 63.5 - 140.0 / 6.0, box_v1 = 63.5 + 140.0 / 6.0;
  const double shift_box = -15.0, shift_wall = -150.0 * 0.3 / 8.0;
  std::size_t occluded = 0, expected = 0, disagree_far_from_edges = 0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 256; ++x) {
      const bool on_box = x >= box_u0 && x <= box_u1 && y >= box_v0 && y <= box_v1;
      const double u2 = x + (on_box ? shift_box : shift_wall);
      const bool hidden = !on_box && u2 >= box_u0 + shift_box && u2 <= box_u1 + shift_box && y >= box_v0 && y <= box_v1;
      const auto s = static_cast<FlowStatus>(f.status.at<std::uint8_t>(y, x));
      expected += hidden;
      occluded += s == FlowStatus::kOccluded;
      if (on_box) {
        EXPECT_NE(s, FlowStatus::kOccluded) << "box pixel " << x << "," << y;
        EXPECT_NEAR(f.flow.at<cv::Vec2f>(y, x)[0], shift_box, 1e-4);
      }
      // Away (> 1.5 px) from every edge of the hidden band and of the box, status is exact.
      const bool near_edge = std::abs(u2 - (box_u0 + shift_box)) < 1.5 || std::abs(u2 - (box_u1 + shift_box)) < 1.5 ||
                             std::abs(y - box_v0) < 1.5 || std::abs(y - box_v1) < 1.5 ||
                             std::abs(x - box_u0) < 1.5 || std::abs(x - box_u1) < 1.5;
      if (!near_edge && u2 >= -0.5 && (s == FlowStatus::kOccluded) != hidden) ++disagree_far_from_edges;
    }
  }
  // Band: wall columns u with u - 5.625 in [87.5, 137.5] and u < 102.5: 9 columns x 47 rows.
  EXPECT_GT(expected, 350u);
  EXPECT_EQ(disagree_far_from_edges, 0u);
  EXPECT_NEAR(static_cast<double>(occluded), static_cast<double>(expected), 2.0 * 47 + 2.0 * 10);
}

TEST(FlowGroundTruth, DistortedFlowLandsOnTheSameWorldPoint) {
  CameraIntrinsics k = pinhole256x128();
  k.distortion = DistortionModel::kRadialTangential;
  k.coeffs = {-0.28, 0.07, 2e-4, -1e-4};
  const WallScene scene(7.0, true, k);
  const SE3 T_W_C1 = lookingAlongX();
  const SE3 T_W_C2 = T_W_C1 * SE3(so3::exp(Eigen::Vector3d(0.01, 0.03, -0.02)), Eigen::Vector3d(0.2, -0.05, 0.4));
  const FlowField f = renderFlow(*scene.renderer, T_W_C1, T_W_C2);
  const cv::Mat depth1 = scene.renderer->renderDepth(T_W_C1);
  std::size_t checked = 0;
  for (int y = 2; y < 128; y += 9) {
    for (int x = 2; x < 256; x += 11) {
      if (f.status.at<std::uint8_t>(y, x) != static_cast<std::uint8_t>(FlowStatus::kValid)) continue;
      const Eigen::Vector3d p_W = T_W_C1 * (depth1.at<double>(y, x) * scene.camera.unproject(Eigen::Vector2d(x, y)));
      const cv::Vec2f flow = f.flow.at<cv::Vec2f>(y, x);
      // Cast the ray of frame 2 through the flowed pixel: it must hit that very point.
      const Eigen::Vector2d uv2(x + flow[0], y + flow[1]);
      const Eigen::Vector3d dir = (T_W_C2.rotationMatrix() * scene.camera.unproject(uv2)).normalized();
      const auto hit = scene.world.intersect(T_W_C2.translation(), dir, 100.0);
      ASSERT_TRUE(hit);
      const Eigen::Vector3d q_W = T_W_C2.translation() + hit->distance * dir;
      EXPECT_LT((q_W - p_W).norm(), 2e-4 * hit->distance) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 150u);
}

TEST(FlowGroundTruth, RenderedFrame2WarpedByTheFlowMatchesFrame1) {
  // End to end on a car-profile world: I1(x) ~ I2(x + flow(x)) on valid pixels, up to
  // sensor noise (0.8 DN per image) and texture resampling; without the flow the two differ.
  SimulationConfig config = defaultSimulationConfig(MotionProfile::kCar);
  config.duration_s = 0.5;
  config.camera.width = 256;
  config.camera.height = 128;
  const Simulation simulation(config);
  for (std::size_t i : {std::size_t{1}, std::size_t{3}}) {
    const FlowField f = renderFlow(simulation.renderer(), simulation.cameraPose(i - 1), simulation.cameraPose(i));
    cv::Mat I1, I2;
    simulation.renderFrame(i - 1).convertTo(I1, CV_32F);
    simulation.renderFrame(i).convertTo(I2, CV_32F);
    cv::Mat map(f.flow.size(), CV_32FC2);
    for (int y = 0; y < map.rows; ++y) {
      for (int x = 0; x < map.cols; ++x) {
        const cv::Vec2f d = f.flow.at<cv::Vec2f>(y, x);
        map.at<cv::Vec2f>(y, x) = std::isfinite(d[0]) ? cv::Vec2f(x + d[0], y + d[1]) : cv::Vec2f(x, y);
      }
    }
    cv::Mat warped;
    cv::remap(I2, warped, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const cv::Mat valid = f.validMask();
    const double with_flow = cv::mean(cv::abs(I1 - warped), valid)[0];
    const double without = cv::mean(cv::abs(I1 - I2), valid)[0];
    std::cout << "pair " << i << ": mean |I1 - I2(x + flow)| " << with_flow << " DN, without flow " << without
              << " DN, valid " << f.fraction(FlowStatus::kValid) << "\n";
    EXPECT_GT(f.fraction(FlowStatus::kValid), 0.4);
    EXPECT_LT(with_flow, 3.0) << "pair " << i;
    EXPECT_LT(with_flow, 0.35 * without) << "pair " << i << ": without flow " << without;
  }
}

TEST(FlowGroundTruth, SkyAndBehindCameraHaveNoFlow) {
  const CameraModel camera(pinhole256x128());
  cv::Mat depth(128, 256, CV_32F, cv::Scalar(1.0f));
  depth.at<float>(5, 6) = 0.0f;  // sky
  const SE3 T_W_C1;
  const SE3 T_W_C2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 2.0));  // 2 m forward: all behind
  const FlowField f = computeFlow(camera, depth, T_W_C1, T_W_C2, cv::Mat());
  EXPECT_EQ(f.status.at<std::uint8_t>(5, 6), static_cast<std::uint8_t>(FlowStatus::kNoSurface));
  EXPECT_EQ(f.status.at<std::uint8_t>(7, 8), static_cast<std::uint8_t>(FlowStatus::kOutOfView));
  EXPECT_TRUE(std::isnan(f.flow.at<cv::Vec2f>(7, 8)[0]));
  EXPECT_NEAR(f.fraction(FlowStatus::kOutOfView), 1.0 - 1.0 / (128 * 256), 1e-12);
  EXPECT_THROW(computeFlow(camera, cv::Mat(10, 10, CV_64F), T_W_C1, T_W_C2, cv::Mat()), std::invalid_argument);
}

TEST(FlowGroundTruth, FloRoundTripAndUnknownFlows) {
  cv::Mat flow(3, 4, CV_32FC2);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) flow.at<cv::Vec2f>(y, x) = cv::Vec2f(0.25f * x - 1.0f, -0.5f * y);
  }
  flow.at<cv::Vec2f>(1, 2) = cv::Vec2f(std::nanf(""), std::nanf(""));
  const std::filesystem::path dir = test::makeTempDir("flo");
  writeFlo(flow, dir / "a.flo");
  EXPECT_EQ(std::filesystem::file_size(dir / "a.flo"), 12u + 3u * 4u * 8u);
  const cv::Mat back = readFlo(dir / "a.flo");
  ASSERT_EQ(back.rows, 3);
  ASSERT_EQ(back.cols, 4);
  EXPECT_EQ(back.at<cv::Vec2f>(2, 3), flow.at<cv::Vec2f>(2, 3));
  EXPECT_EQ(back.at<cv::Vec2f>(1, 2)[0], 1e10f);
  // The header as Middlebury's reader expects it: "PIEH", then width 4, height 3.
  std::ifstream in(dir / "a.flo", std::ios::binary);
  char header[12];
  in.read(header, 12);
  EXPECT_EQ(std::string(header, 4), "PIEH");
  EXPECT_EQ(header[4], 4);
  EXPECT_EQ(header[8], 3);
  // Truncated file and wrong magic are input errors.
  std::filesystem::resize_file(dir / "a.flo", 40);
  EXPECT_THROW(readFlo(dir / "a.flo"), InputError);
  std::ofstream(dir / "b.flo", std::ios::binary) << "not a flow file at all";
  EXPECT_THROW(readFlo(dir / "b.flo"), InputError);
}

TEST(FlowGroundTruth, SequenceFolderHasOneFlowPerPair) {
  SimulationConfig config = defaultSimulationConfig(MotionProfile::kCar);
  config.duration_s = 0.35;
  config.camera.width = 64;
  config.camera.height = 32;
  config.render.supersampling = 1;
  const Simulation simulation(config);
  const std::filesystem::path out = test::makeTempDir("flow_sequence") / "flow0";
  writeFlowSequence(simulation, out);
  const auto& frames = simulation.sequence().cameras.front().frames;
  ASSERT_GE(frames.size(), 3u);
  std::ifstream index(out / "data.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(index, line);
  EXPECT_EQ(line, "#t_prev_ns,t_curr_ns,flow,valid,valid_fraction,occluded_fraction");
  while (std::getline(index, line)) ++rows;
  EXPECT_EQ(rows, frames.size() - 1);
  const std::string name = std::to_string(frames[0].t_ns) + "_" + std::to_string(frames[1].t_ns);
  const cv::Mat flow = readFlo(out / "flow" / (name + ".flo"));
  const cv::Mat mask = cv::imread((out / "valid" / (name + ".png")).string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(flow.cols, 64);
  EXPECT_EQ(mask.rows, 32);
  // The same pair computed directly gives the same flow.
  const FlowField direct = renderFlow(simulation.renderer(), simulation.cameraPose(0), simulation.cameraPose(1));
  EXPECT_EQ(cv::countNonZero(mask), cv::countNonZero(direct.validMask()));
  const cv::Vec2f a = flow.at<cv::Vec2f>(20, 30), b = direct.flow.at<cv::Vec2f>(20, 30);
  if (std::isfinite(b[0])) {
    EXPECT_EQ(a, b);
  }
}

}  // namespace
}  // namespace ssf::simulator
