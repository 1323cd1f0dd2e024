// World ray queries against hand-computed intersections; rendered geometry against the
// camera model's projection (checkerboard corners found by OpenCV's cornerSubPix, with
// and without distortion); ground-truth landmarks against the depth buffer.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "ssf/simulator/renderer.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/simulation_config.h"
#include "ssf/simulator/texture.h"
#include "ssf/simulator/world.h"

namespace ssf::simulator {
namespace {

TEST(World, RayHitsPlaneBoxAndCylinderWhereExpected) {
  World world;
  const int m = world.addMaterial(Material{});
  world.addPlane({Eigen::Vector3d::UnitZ(), 0.0, m});
  Box box;
  box.center = Eigen::Vector3d(5.0, 0.0, 1.0);
  box.half_extents = Eigen::Vector3d(0.5, 1.0, 1.0);
  box.side_material = box.top_material = m;
  world.addBox(box);
  world.addCylinder({Eigen::Vector2d(0.0, 4.0), 0.5, 0.0, 2.0, m});
  world.finalize();

  // Along +x at z = 1: the box face x = 4.5, 4.5 m away, normal -x.
  auto hit = world.intersect(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitX(), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4.5, 1e-12);
  EXPECT_NEAR(hit->normal_W.x(), -1.0, 1e-12);
  EXPECT_EQ(hit->primitive.kind, PrimitiveKind::kBox);
  // Along +y at z = 1: the cylinder side at y = 3.5.
  hit = world.intersect(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitY(), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 3.5, 1e-12);
  EXPECT_EQ(hit->primitive.kind, PrimitiveKind::kCylinder);
  // Down at 45 degrees from z = 2 towards -x: the ground at 2 sqrt(2).
  hit = world.intersect(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(-1, 0, -1).normalized(), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(hit->primitive.kind, PrimitiveKind::kPlane);
  // Straight up: nothing (the plane is one-sided).
  EXPECT_FALSE(world.intersect(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitZ(), 100.0));
  // Occlusion: from behind the box along -x the nearer face wins (x = 5.5).
  hit = world.intersect(Eigen::Vector3d(10, 0, 1), -Eigen::Vector3d::UnitX(), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4.5, 1e-12);
  // Landmarks are the 8 box corners.
  const auto landmarks = world.landmarks();
  ASSERT_EQ(landmarks.size(), 8u);
  EXPECT_NEAR(landmarks[7].p_W.x(), 5.5, 1e-12);
  EXPECT_NEAR(landmarks[7].p_W.z(), 2.0, 1e-12);
}

/// A checkerboard wall 3 m in front of a camera at the origin, seen slightly obliquely.
struct CheckerScene {
  World world;
  Eigen::Vector3d origin_W{0.0, 0.0, 1.5};
  Eigen::Vector3d u_axis, v_axis;  // the wall's texture axes in W
  double square = 0.4;  // >= 12 px on screen, so one search window holds one corner
  CheckerScene() {
    Material checker;
    checker.kind = TextureKind::kChecker;
    checker.scale = square;
    const int m = world.addMaterial(checker);
    // A plane facing the camera (normal -x), tilted by 20 degrees about z.
    const Eigen::Vector3d n = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()) * -Eigen::Vector3d::UnitX();
    world.addPlane({n, n.dot(Eigen::Vector3d(3.0, 0.0, 0.0)), m});
    world.finalize();
    const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    u_axis = (helper - n * n.dot(helper)).normalized();  // as World::planeAxes
    v_axis = n.cross(u_axis);
  }
  /// The 3-D point of texture coordinates (u, v) on the plane.
  Eigen::Vector3d point(double u, double v) const {
    const Plane& p = world.planes()[0];
    return p.offset * p.normal + u * u_axis + v * v_axis;
  }
};

void expectCornersWhereProjected(const CameraIntrinsics& intrinsics, double tolerance_px) {
  CheckerScene scene;
  RenderOptions options;
  options.pixel_noise_std = 0.0;
  options.ambient = 1.0;
  options.diffuse = 0.0;
  const CameraModel camera(intrinsics);
  const Renderer renderer(scene.world, camera, options);
  Eigen::Matrix3d R_W_C;  // looking along +x
  R_W_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SE3 T_W_C(R_W_C, scene.origin_W);
  const cv::Mat image = renderer.render(T_W_C, 0.0, 0);

  int checked = 0;
  double worst = 0.0;
  for (int i = -20; i <= 20; ++i) {
    for (int j = -20; j <= 20; ++j) {
      const Eigen::Vector3d p_W = scene.point(i * scene.square, j * scene.square);
      const auto uv = camera.project(T_W_C.inverse() * p_W);
      if (!uv || !camera.isInside(*uv, 12.0)) continue;
      // Only corners whose squares span >= 10 px (strong distortion squeezes the rim).
      bool roomy = true;
      for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const auto nb = camera.project(T_W_C.inverse() * scene.point((i + di) * scene.square, (j + dj) * scene.square));
        roomy = roomy && nb && (*nb - *uv).norm() >= 10.0;
      }
      if (!roomy) continue;
      // Start 1.5 px off and let OpenCV find the saddle point.
      std::vector<cv::Point2f> corner{cv::Point2f(static_cast<float>(uv->x() + 1.2), static_cast<float>(uv->y() - 0.9))};
      cv::cornerSubPix(image, corner, cv::Size(4, 4), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
      const double error = std::hypot(corner[0].x - uv->x(), corner[0].y - uv->y());
      worst = std::max(worst, error);
      EXPECT_LT(error, tolerance_px) << "corner " << i << "," << j << " projected at " << uv->transpose();
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
  ::testing::Test::RecordProperty("worst_corner_error_px", std::to_string(worst));
}

TEST(Renderer, CheckerCornersLandWhereTheCameraModelProjectsThem) {
  CameraOptions options;
  options.width = 320;
  options.height = 240;
  expectCornersWhereProjected(cameraIntrinsics(options), 0.25);
}

TEST(Renderer, CheckerCornersLandWhereTheDistortedCameraModelProjectsThem) {
  CameraOptions options;
  options.width = 320;
  options.height = 240;
  options.distortion = DistortionModel::kRadialTangential;
  options.distortion_coeffs = {-0.28, 0.07, 0.0002, -0.0003};
  // Distortion bends the edges inside cornerSubPix's window, which assumes straight ones.
  expectCornersWhereProjected(cameraIntrinsics(options), 0.5);
}

TEST(Renderer, VisibleLandmarksAreOnTheDepthBuffer) {
  MavOptions mav;
  const Scenario scenario = generateMavScenario(mav, 4.0, 3);
  CameraOptions camera_options;
  camera_options.width = 160;
  camera_options.height = 120;
  const CameraModel camera(cameraIntrinsics(camera_options));
  const Renderer renderer(scenario.world, camera, RenderOptions{});
  int visible = 0;
  for (double t : {0.5, 2.0, 3.5}) {
    SE3 T_B_C = cameraExtrinsic(camera_options);
    const SE3 T_W_C = scenario.trajectory->evaluate(t).T_W_B * T_B_C;
    const cv::Mat depth = renderer.renderDepth(T_W_C);
    for (const Landmark& l : scenario.world.landmarks()) {
      const Eigen::Vector3d p_C = T_W_C.inverse() * l.p_W;
      const auto uv = camera.project(p_C);
      if (!uv || !camera.isInside(*uv, 3.0) || p_C.z() < 0.3) continue;
      // Visible: the ray through the landmark reaches it (not hidden by another surface).
      const Eigen::Vector3d dir = (l.p_W - T_W_C.translation()).normalized();
      const auto hit = scenario.world.intersect(T_W_C.translation(), dir, 100.0);
      if (!hit || hit->distance < (l.p_W - T_W_C.translation()).norm() - 1e-6) continue;
      ++visible;
      // One of the 4x4 pixels around the projection sees the landmark's surface at its
      // depth, within what three pixels span at that depth (at a corner the surfaces meet
      // and a thin sliver of the box may cover no pixel centre next to it).
      const int x0 = static_cast<int>(std::floor(uv->x())), y0 = static_cast<int>(std::floor(uv->y()));
      double best = 1e9;
      for (int dy = -1; dy <= 2; ++dy) {
        for (int dx = -1; dx <= 2; ++dx) {
          const double z = depth.at<double>(y0 + dy, x0 + dx);
          const Eigen::Vector3d q_C = z * camera.unproject(Eigen::Vector2d(x0 + dx, y0 + dy));
          best = std::min(best, (q_C - p_C).norm());
        }
      }
      const double pixel_size = p_C.z() / camera.intrinsics().fx;
      EXPECT_LT(best, 3.0 * pixel_size + 1e-3) << "landmark at " << l.p_W.transpose() << " t=" << t;
    }
  }
  EXPECT_GE(visible, 10);
}

TEST(Renderer, SupersampledImagesAreSmoothAndDeterministic) {
  CheckerScene scene;
  CameraOptions camera_options;
  camera_options.width = 96;
  camera_options.height = 64;
  const CameraModel camera(cameraIntrinsics(camera_options));
  RenderOptions options;
  Eigen::Matrix3d R_W_C;
  R_W_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SE3 T_W_C(R_W_C, scene.origin_W);
  const cv::Mat a = Renderer(scene.world, camera, options).render(T_W_C, 0.0, 5);
  const cv::Mat b = Renderer(scene.world, camera, options).render(T_W_C, 0.0, 5);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // Anti-aliasing: edge pixels take in-between values, not just black and white.
  options.pixel_noise_std = 0.0;
  const cv::Mat smooth = Renderer(scene.world, camera, options).render(T_W_C, 0.0, 5);
  int mid = 0;
  for (int y = 0; y < smooth.rows; ++y) {
    for (int x = 0; x < smooth.cols; ++x) mid += (smooth.at<uint8_t>(y, x) > 60 && smooth.at<uint8_t>(y, x) < 190);
  }
  EXPECT_GT(mid, smooth.rows * smooth.cols / 50);
}

}  // namespace
}  // namespace ssf::simulator
