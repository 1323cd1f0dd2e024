#pragma once
// Pinhole camera with optional radial-tangential (OpenCV/Kalibr "radtan": k1 k2 p1 p2)
// or equidistant (Kannala-Brandt / Kalibr "equidistant": k1..k4) distortion.
//
// Frames: p_C is a point in the camera frame (x right, y down, z forward).
// Pixels: (u, v) with the centre of the top-left pixel at (0, 0), as OpenCV.
// "Normalized" coordinates are (x/z, y/z) before distortion.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ssf {

enum class DistortionModel { kNone, kRadialTangential, kEquidistant };

/// "none" | "radtan" | "equidistant" (Kalibr names; "radial-tangential" also accepted).
std::optional<DistortionModel> distortionModelFromString(const std::string& name);
std::string toString(DistortionModel model);

struct CameraIntrinsics {
  int width = 0;                    ///< [px]
  int height = 0;                   ///< [px]
  double fx = 0, fy = 0;            ///< focal lengths [px]
  double cx = 0, cy = 0;            ///< principal point [px]
  DistortionModel distortion = DistortionModel::kNone;
  std::vector<double> coeffs;       ///< radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4; none: empty

  /// Same camera at another resolution (intrinsics scaled; distortion unchanged):
  /// fx' = fx s_x, cx' = (cx + 0.5) s_x - 0.5 with s_x = new_width / width (y likewise).
  /// Throws std::invalid_argument for non-positive sizes.
  CameraIntrinsics scaled(int new_width, int new_height) const;
};

class CameraModel {
 public:
  /// Throws std::invalid_argument when the coefficient count does not match the model,
  /// or the size, focal lengths (must be > 0) or principal point are not valid.
  explicit CameraModel(CameraIntrinsics intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  /// Point in camera frame -> pixel. Returns nullopt for points with z <= 1e-9.
  /// J (optional) receives d(uv)/d(p_C), 2x3.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_C,
                                         Eigen::Matrix<double, 2, 3>* J = nullptr) const;

  /// Pixel -> bearing with z = 1 (undistorted normalized coordinates, 1).
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv) const;

  /// Normalized undistorted -> normalized distorted; J (optional) is the 2x2 Jacobian.
  Eigen::Vector2d distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J = nullptr) const;
  /// Inverse of distort (Gauss-Newton on distort; exact to ~1e-12 inside the image).
  /// Equidistant: valid for incidence angles below 90 deg (the bearing has z = 1).
  Eigen::Vector2d undistort(const Eigen::Vector2d& xd) const;

  /// Distorted pixel -> pixel of the ideal (undistorted) pinhole with the same fx, fy, cx, cy.
  Eigen::Vector2d undistortPixel(const Eigen::Vector2d& uv) const;

  /// True when uv lies on the image area [-0.5, w-0.5) x [-0.5, h-0.5) (pixel centres at
  /// integers) shrunk by border_px on every side.
  bool isInside(const Eigen::Vector2d& uv, double border_px = 0.0) const;

 private:
  CameraIntrinsics intrinsics_;
};

}  // namespace ssf
