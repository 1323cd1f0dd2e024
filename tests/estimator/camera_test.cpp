// Camera models against OpenCV (an independent implementation of the same models),
// analytic Jacobians against numeric differences, and inverse/forward round trips.
#include "ssf/estimator/camera.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "numeric_diff.h"

namespace ssf {
namespace {

/// Real EuRoC MAV cam0 calibration (sensor.yaml of the EuRoC sequences).
CameraIntrinsics eurocCam0() {
  CameraIntrinsics k;
  k.width = 752;
  k.height = 480;
  k.fx = 458.654;
  k.fy = 457.296;
  k.cx = 367.215;
  k.cy = 248.375;
  k.distortion = DistortionModel::kRadialTangential;
  k.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return k;
}

/// A wide-angle equidistant camera (about 150 deg across the diagonal).
CameraIntrinsics fisheyeCamera() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 300.5;
  k.fy = 299.8;
  k.cx = 321.3;
  k.cy = 238.7;
  k.distortion = DistortionModel::kEquidistant;
  k.coeffs = {-0.013, 0.021, -0.018, 0.006};
  return k;
}

CameraIntrinsics pinholeCamera() {
  CameraIntrinsics k = eurocCam0();
  k.distortion = DistortionModel::kNone;
  k.coeffs.clear();
  return k;
}

std::vector<CameraIntrinsics> allCameras() { return {eurocCam0(), fisheyeCamera(), pinholeCamera()}; }

/// Pixel grid over the whole image, edges and corners included.
std::vector<Eigen::Vector2d> pixelGrid(const CameraIntrinsics& k, int steps) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      out.emplace_back(-0.5 + k.width * i / double(steps), -0.5 + k.height * j / double(steps));
    }
  }
  return out;
}

/// Random points in front of the camera whose normalized coordinates stay within |x| <= max_x, |y| <= max_y.
std::vector<Eigen::Vector3d> randomPoints(int count, double max_x, double max_y, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-max_x, max_x), uy(-max_y, max_y), depth(0.3, 30.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    const double z = depth(rng);
    out.emplace_back(ux(rng) * z, uy(rng) * z, z);
  }
  return out;
}

cv::Mat cameraMatrix(const CameraIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

std::vector<cv::Point3d> toCv(const std::vector<Eigen::Vector3d>& points) {
  std::vector<cv::Point3d> out;
  for (const auto& p : points) out.emplace_back(p.x(), p.y(), p.z());
  return out;
}

TEST(Camera, DistortionModelNames) {
  EXPECT_EQ(distortionModelFromString("none"), DistortionModel::kNone);
  EXPECT_EQ(distortionModelFromString("radtan"), DistortionModel::kRadialTangential);
  EXPECT_EQ(distortionModelFromString("radial-tangential"), DistortionModel::kRadialTangential);
  EXPECT_EQ(distortionModelFromString("equidistant"), DistortionModel::kEquidistant);
  EXPECT_EQ(distortionModelFromString("RadTan"), DistortionModel::kRadialTangential);
  EXPECT_EQ(distortionModelFromString("fov"), std::nullopt);
  EXPECT_EQ(distortionModelFromString(""), std::nullopt);
  for (DistortionModel m : {DistortionModel::kNone, DistortionModel::kRadialTangential, DistortionModel::kEquidistant}) {
    EXPECT_EQ(distortionModelFromString(toString(m)), m);
  }
  EXPECT_EQ(toString(DistortionModel::kRadialTangential), "radtan");
}

TEST(Camera, ConstructorRejectsInvalidIntrinsics) {
  EXPECT_NO_THROW(CameraModel{eurocCam0()});
  EXPECT_NO_THROW(CameraModel{fisheyeCamera()});
  EXPECT_NO_THROW(CameraModel{pinholeCamera()});

  const auto expectThrowMentioning = [](const CameraIntrinsics& k, const std::string& word) {
    try {
      CameraModel model(k);
      ADD_FAILURE() << "no exception; expected one mentioning '" << word << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  CameraIntrinsics k = eurocCam0();
  k.coeffs.push_back(0.001);  // 5 coefficients: OpenCV's k3 is not part of Kalibr radtan
  expectThrowMentioning(k, "coefficients");
  k = fisheyeCamera();
  k.coeffs.pop_back();
  expectThrowMentioning(k, "coefficients");
  k = pinholeCamera();
  k.coeffs = {0.1};
  expectThrowMentioning(k, "coefficients");
  k = eurocCam0();
  k.fx = 0.0;
  expectThrowMentioning(k, "focal");
  k = eurocCam0();
  k.fy = -1.0;
  expectThrowMentioning(k, "focal");
  k = eurocCam0();
  k.width = 0;
  expectThrowMentioning(k, "size");
  k = eurocCam0();
  k.cy = std::nan("");
  expectThrowMentioning(k, "principal");
  k = eurocCam0();
  k.coeffs[1] = std::numeric_limits<double>::infinity();
  expectThrowMentioning(k, "finite");
}

TEST(Camera, RadtanProjectionMatchesOpenCv) {
  const CameraIntrinsics k = eurocCam0();
  const CameraModel camera(k);
  // Normalized coordinates beyond the image corners (|x| up to 1.0 in a 0.8-wide half image).
  const std::vector<Eigen::Vector3d> points = randomPoints(500, 1.0, 0.7, 31);
  std::vector<cv::Point2d> reference;
  const cv::Mat dist = (cv::Mat_<double>(1, 4) << k.coeffs[0], k.coeffs[1], k.coeffs[2], k.coeffs[3]);
  cv::projectPoints(toCv(points), cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(k), dist, reference);
  ASSERT_EQ(reference.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto uv = camera.project(points[i]);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), reference[i].x, 1e-9) << "point " << i;
    EXPECT_NEAR(uv->y(), reference[i].y, 1e-9) << "point " << i;
  }
}

TEST(Camera, EquidistantProjectionMatchesOpenCvFisheye) {
  const CameraIntrinsics k = fisheyeCamera();
  const CameraModel camera(k);
  // Up to 72 deg off axis (tan = 3), plus points very close to the optical axis.
  std::vector<Eigen::Vector3d> points = randomPoints(500, 3.0, 3.0, 32);
  for (double r : {0.0, 1e-12, 1e-9, 1e-7, 1e-6}) points.emplace_back(r, -0.5 * r, 1.0);
  std::vector<cv::Point2d> reference;
  const cv::Vec4d dist(k.coeffs[0], k.coeffs[1], k.coeffs[2], k.coeffs[3]);
  cv::fisheye::projectPoints(toCv(points), reference, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(k), dist);
  ASSERT_EQ(reference.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto uv = camera.project(points[i]);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), reference[i].x, 1e-9) << "point " << i;
    EXPECT_NEAR(uv->y(), reference[i].y, 1e-9) << "point " << i;
  }
}

TEST(Camera, PinholeProjectionIsKTimesNormalized) {
  const CameraModel camera(pinholeCamera());
  const auto uv = camera.project({0.2, -0.1, 2.0});
  ASSERT_TRUE(uv.has_value());
  // u = 458.654 * 0.1 + 367.215 = 413.0804;  v = 457.296 * -0.05 + 248.375 = 225.5102.
  EXPECT_NEAR(uv->x(), 413.0804, 1e-12);
  EXPECT_NEAR(uv->y(), 225.5102, 1e-12);
}

TEST(Camera, ProjectRejectsPointsBehindTheCamera) {
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    EXPECT_FALSE(camera.project({0.1, 0.1, 0.0}).has_value());
    EXPECT_FALSE(camera.project({0.1, 0.1, -1.0}).has_value());
    EXPECT_FALSE(camera.project({0.0, 0.0, 1e-10}).has_value());
    EXPECT_TRUE(camera.project({0.0, 0.0, 1e-6}).has_value());
  }
}

TEST(Camera, UnprojectThenProjectReturnsThePixelAcrossTheImage) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> depth(0.2, 50.0);
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (const Eigen::Vector2d& uv : pixelGrid(k, 40)) {
      const Eigen::Vector3d bearing = camera.unproject(uv);
      EXPECT_DOUBLE_EQ(bearing.z(), 1.0);
      const auto back = camera.project(depth(rng) * bearing);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x(), uv.x(), 1e-8) << toString(k.distortion) << " at " << uv.transpose();
      EXPECT_NEAR(back->y(), uv.y(), 1e-8) << toString(k.distortion) << " at " << uv.transpose();
    }
  }
}

TEST(Camera, ProjectThenUnprojectReturnsTheBearing) {
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (const Eigen::Vector3d& p : randomPoints(200, 0.9, 0.6, 34)) {
      const auto uv = camera.project(p);
      ASSERT_TRUE(uv.has_value());
      SSF_EXPECT_MATRIX_NEAR(camera.unproject(*uv), p / p.z(), 1e-11);
    }
  }
}

TEST(Camera, UndistortInvertsDistortAcrossTheImage) {
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (const Eigen::Vector2d& uv : pixelGrid(k, 60)) {
      // Distorted normalized coordinates of this pixel; undistort then distort again.
      const Eigen::Vector2d xd((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy);
      const Eigen::Vector2d xn = camera.undistort(xd);
      SSF_EXPECT_MATRIX_NEAR(camera.distort(xn), xd, 1e-12);
    }
    for (const Eigen::Vector3d& p : randomPoints(300, 0.9, 0.6, 35)) {
      const Eigen::Vector2d xn = p.head<2>() / p.z();
      SSF_EXPECT_MATRIX_NEAR(camera.undistort(camera.distort(xn)), xn, 1e-12);
    }
  }
}

TEST(Camera, UndistortStaysFiniteFarOutsideTheImage) {
  // Far outside the calibrated range (radtan stops being monotonic, equidistant passes 90 deg)
  // the inverse has no exact solution; it must still return a finite best effort.
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (double r : {2.0, 3.0, 5.0, 50.0}) {
      const Eigen::Vector2d xn = camera.undistort({0.6 * r, -0.8 * r});
      EXPECT_TRUE(xn.allFinite()) << toString(k.distortion) << " r = " << r;
    }
  }
}

TEST(Camera, RadtanUndistortPixelMatchesOpenCv) {
  const CameraIntrinsics k = eurocCam0();
  const CameraModel camera(k);
  std::vector<cv::Point2d> pixels;
  for (const Eigen::Vector2d& uv : pixelGrid(k, 20)) pixels.emplace_back(uv.x(), uv.y());
  const cv::Mat K = cameraMatrix(k);
  const cv::Mat dist = (cv::Mat_<double>(1, 4) << k.coeffs[0], k.coeffs[1], k.coeffs[2], k.coeffs[3]);
  std::vector<cv::Point2d> reference;
  // OpenCV's fixed-point iteration, run long enough to converge (contraction ~0.4 at the corners).
  cv::undistortPoints(pixels, reference, K, dist, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT, 200, 0.0));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d ideal = camera.undistortPixel({pixels[i].x, pixels[i].y});
    EXPECT_NEAR(ideal.x(), reference[i].x, 1e-7) << "pixel " << i;
    EXPECT_NEAR(ideal.y(), reference[i].y, 1e-7) << "pixel " << i;
  }
}

TEST(Camera, UndistortPixelIsTheIdealPinholeProjection) {
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    CameraIntrinsics ideal_k = k;
    ideal_k.distortion = DistortionModel::kNone;
    ideal_k.coeffs.clear();
    const CameraModel ideal(ideal_k);
    for (const Eigen::Vector3d& p : randomPoints(100, 0.9, 0.6, 36)) {
      SSF_EXPECT_MATRIX_NEAR(camera.undistortPixel(*camera.project(p)), *ideal.project(p), 1e-8);
    }
  }
}

TEST(Camera, ProjectJacobianMatchesNumericDifferences) {
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (const Eigen::Vector3d& p : randomPoints(200, 1.0, 0.7, 37)) {
      Eigen::Matrix<double, 2, 3> J;
      ASSERT_TRUE(camera.project(p, &J).has_value());
      const auto f = [&](const Eigen::Vector3d& q) { return *camera.project(q); };
      // Entries up to fx / z ~ 1500 px/m; h = 1e-6 m gives rounding ~ 500 * 1e-16 / 1e-6 = 5e-8.
      const Eigen::Matrix<double, 2, 3> numeric = test::centralDifference<2, 3>(f, p, 1e-6);
      SSF_EXPECT_MATRIX_NEAR(J, numeric, 1e-7 * (1.0 + numeric.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(Camera, DistortJacobianMatchesNumericDifferences) {
  std::vector<Eigen::Vector2d> samples;
  for (const Eigen::Vector3d& p : randomPoints(200, 1.2, 1.0, 38)) samples.emplace_back(p.head<2>() / p.z());
  // Near the optical axis: exercises the series branch of the equidistant model.
  for (double r : {0.0, 1e-9, 5e-8, 1e-7, 2e-7, 1e-5}) samples.emplace_back(0.6 * r, -0.8 * r);
  for (const CameraIntrinsics& k : allCameras()) {
    const CameraModel camera(k);
    for (const Eigen::Vector2d& xn : samples) {
      Eigen::Matrix2d J;
      camera.distort(xn, &J);
      const auto f = [&](const Eigen::Vector2d& x) { return camera.distort(x); };
      SSF_EXPECT_MATRIX_NEAR(J, (test::centralDifference<2, 2>(f, xn, 1e-6)), 1e-9);
    }
  }
}

TEST(Camera, ScaledHalvesResolutionWithPixelCentreConvention) {
  const CameraIntrinsics k = eurocCam0();
  const CameraIntrinsics half = k.scaled(376, 240);
  EXPECT_EQ(half.width, 376);
  EXPECT_EQ(half.height, 240);
  // fx' = 458.654 / 2 = 229.327;  cx' = (367.215 + 0.5) / 2 - 0.5 = 183.3575.
  EXPECT_NEAR(half.fx, 229.327, 1e-12);
  EXPECT_NEAR(half.fy, 228.648, 1e-12);
  EXPECT_NEAR(half.cx, 183.3575, 1e-12);
  EXPECT_NEAR(half.cy, 123.9375, 1e-12);  // (248.375 + 0.5) / 2 - 0.5
  EXPECT_EQ(half.coeffs, k.coeffs);
  const CameraModel full_camera(k), half_camera(half);
  for (const Eigen::Vector3d& p : randomPoints(100, 0.9, 0.6, 39)) {
    const Eigen::Vector2d uv = *full_camera.project(p);
    const Eigen::Vector2d expected = (uv.array() + 0.5) / 2.0 - 0.5;
    SSF_EXPECT_MATRIX_NEAR(*half_camera.project(p), expected, 1e-9);
  }
  // The image edges map onto each other: the pixel edge -0.5 stays at -0.5, w - 0.5 goes to w' - 0.5.
  const Eigen::Vector3d corner_ray = full_camera.unproject({751.5, 479.5});
  SSF_EXPECT_MATRIX_NEAR(*half_camera.project(corner_ray), Eigen::Vector2d(375.5, 239.5), 1e-8);
  EXPECT_THROW(k.scaled(0, 240), std::invalid_argument);
  EXPECT_THROW(CameraIntrinsics{}.scaled(10, 10), std::invalid_argument);
}

TEST(Camera, IsInsideUsesPixelAreaAndBorder) {
  const CameraModel camera(eurocCam0());  // 752 x 480
  EXPECT_TRUE(camera.isInside({0.0, 0.0}));
  EXPECT_TRUE(camera.isInside({-0.5, -0.5}));
  EXPECT_FALSE(camera.isInside({-0.51, 10.0}));
  EXPECT_FALSE(camera.isInside({10.0, -0.51}));
  EXPECT_TRUE(camera.isInside({751.49, 479.49}));
  EXPECT_FALSE(camera.isInside({751.5, 100.0}));
  EXPECT_FALSE(camera.isInside({100.0, 479.5}));
  EXPECT_TRUE(camera.isInside({9.5, 9.5}, 10.0));
  EXPECT_FALSE(camera.isInside({9.4, 100.0}, 10.0));
  EXPECT_TRUE(camera.isInside({741.49, 469.49}, 10.0));
  EXPECT_FALSE(camera.isInside({741.5, 100.0}, 10.0));
  EXPECT_FALSE(camera.isInside({std::nan(""), 100.0}));
}

}  // namespace
}  // namespace ssf
