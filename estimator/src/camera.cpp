#include "ssf/estimator/camera.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/LU>

namespace ssf {
namespace {

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::size_t expectedCoefficientCount(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone: return 0;
    case DistortionModel::kRadialTangential: return 4;
    case DistortionModel::kEquidistant: return 4;
  }
  return 0;
}

bool isFinite(double x) { return std::isfinite(x); }

// Radial-tangential (OpenCV / Kalibr "radtan"), with r2 = x^2 + y^2:
//   xd = x (1 + k1 r2 + k2 r2^2) + 2 p1 x y + p2 (r2 + 2 x^2)
//   yd = y (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 y^2) + 2 p2 x y
Eigen::Vector2d distortRadtan(const std::vector<double>& c, const Eigen::Vector2d& xn, Eigen::Matrix2d* J) {
  const double k1 = c[0], k2 = c[1], p1 = c[2], p2 = c[3];
  const double x = xn.x(), y = xn.y();
  const double x2 = x * x, y2 = y * y, xy = x * y, r2 = x2 + y2;
  const double radial = 1.0 + r2 * (k1 + k2 * r2);
  if (J != nullptr) {
    // d(radial)/dx = 2 x (k1 + 2 k2 r2), likewise for y.
    const double dradial = 2.0 * (k1 + 2.0 * k2 * r2);
    (*J)(0, 0) = radial + x2 * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = xy * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 0) = xy * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 1) = radial + y2 * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return {x * radial + 2.0 * p1 * xy + p2 * (r2 + 2.0 * x2), y * radial + p1 * (r2 + 2.0 * y2) + 2.0 * p2 * xy};
}

// theta_d(theta) = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8) and its derivative.
double equidistantPolynomial(const std::vector<double>& c, double theta, double* derivative) {
  const double t2 = theta * theta;
  if (derivative != nullptr) {
    *derivative = 1.0 + t2 * (3.0 * c[0] + t2 * (5.0 * c[1] + t2 * (7.0 * c[2] + t2 * 9.0 * c[3])));
  }
  return theta * (1.0 + t2 * (c[0] + t2 * (c[1] + t2 * (c[2] + t2 * c[3]))));
}

// Equidistant (Kannala-Brandt, Kalibr "equidistant" = OpenCV fisheye), with r = |xn|, theta = atan(r):
//   xd = s(r) xn,  s(r) = theta_d(theta) / r   (s -> 1 as r -> 0)
//   J  = s I + (s'(r) / r) xn xn^T
Eigen::Vector2d distortEquidistant(const std::vector<double>& c, const Eigen::Vector2d& xn, Eigen::Matrix2d* J) {
  const double r2 = xn.squaredNorm();
  const double r = std::sqrt(r2);
  double s = 0.0;
  double ds_over_r = 0.0;
  if (r < 1e-7) {
    // Series: s = 1 + (k1 - 1/3) r^2 + O(r^4); the O(r^4) term is below 1e-28 here.
    s = 1.0 + (c[0] - 1.0 / 3.0) * r2;
    ds_over_r = 2.0 * (c[0] - 1.0 / 3.0);
  } else {
    const double theta = std::atan(r);
    double dtheta_d = 0.0;
    const double theta_d = equidistantPolynomial(c, theta, &dtheta_d);
    s = theta_d / r;
    // s'(r) = (theta_d'(theta) dtheta/dr - s) / r with dtheta/dr = 1 / (1 + r^2).
    ds_over_r = (dtheta_d / (1.0 + r2) - s) / r2;
  }
  if (J != nullptr) *J = s * Eigen::Matrix2d::Identity() + ds_over_r * xn * xn.transpose();
  return s * xn;
}

// Equidistant inverse: solve theta_d(theta) = |xd| by Newton in one dimension, then
// xn = xd tan(theta) / |xd|. theta is kept below pi/2 (the model is used with z > 0 only).
Eigen::Vector2d undistortEquidistant(const std::vector<double>& c, const Eigen::Vector2d& xd) {
  const double theta_d = xd.norm();
  if (theta_d < 1e-12) return xd;  // s = 1 + O(theta_d^2) is exact in double precision here
  constexpr double kHalfPi = 1.57079632679489661923;
  constexpr double kMaxTheta = kHalfPi - 1e-9;
  double theta = std::min(theta_d, kMaxTheta);
  for (int iter = 0; iter < 50; ++iter) {
    double derivative = 0.0;
    const double residual = equidistantPolynomial(c, theta, &derivative) - theta_d;
    if (!(std::abs(derivative) > 1e-12)) break;
    const double step = residual / derivative;
    theta = std::clamp(theta - step, 0.0, kMaxTheta);
    if (std::abs(step) < 1e-15 * std::max(1.0, theta)) break;
  }
  return xd * (std::tan(theta) / theta_d);
}

// Radial-tangential inverse: Newton on distort(x) = xd (a square system, so Gauss-Newton
// is Newton), started at xd, halving the step whenever the residual would grow.
Eigen::Vector2d undistortRadtan(const std::vector<double>& c, const Eigen::Vector2d& xd) {
  Eigen::Vector2d x = xd;
  Eigen::Matrix2d J;
  Eigen::Vector2d residual = distortRadtan(c, x, &J) - xd;
  for (int iter = 0; iter < 50 && residual.norm() > 1e-16; ++iter) {
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-14)) break;
    Eigen::Vector2d step = J.inverse() * residual;
    Eigen::Matrix2d J_next;
    Eigen::Vector2d residual_next = distortRadtan(c, x - step, &J_next) - xd;
    for (int halving = 0; halving < 30 && residual_next.norm() > residual.norm(); ++halving) {
      step *= 0.5;
      residual_next = distortRadtan(c, x - step, &J_next) - xd;
    }
    if (residual_next.norm() > residual.norm()) break;  // no descent: x is as good as it gets
    x -= step;
    J = J_next;
    residual = residual_next;
    if (step.norm() < 1e-16 * std::max(1.0, x.norm())) break;
  }
  return x;
}

}  // namespace

std::optional<DistortionModel> distortionModelFromString(const std::string& name) {
  const std::string n = lowercase(name);
  if (n == "none") return DistortionModel::kNone;
  if (n == "radtan" || n == "radial-tangential") return DistortionModel::kRadialTangential;
  if (n == "equidistant") return DistortionModel::kEquidistant;
  return std::nullopt;
}

std::string toString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone: return "none";
    case DistortionModel::kRadialTangential: return "radtan";
    case DistortionModel::kEquidistant: return "equidistant";
  }
  return "unknown";
}

// Pixel centres sit at integers, so pixel edges sit at -0.5 and w - 0.5; scaling maps
// edges to edges: u' + 0.5 = s (u + 0.5), hence cx' = (cx + 0.5) s - 0.5 and fx' = s fx.
CameraIntrinsics CameraIntrinsics::scaled(int new_width, int new_height) const {
  if (width <= 0 || height <= 0 || new_width <= 0 || new_height <= 0) {
    std::ostringstream msg;
    msg << "CameraIntrinsics::scaled: sizes must be positive (from " << width << "x" << height << " to "
        << new_width << "x" << new_height << ")";
    throw std::invalid_argument(msg.str());
  }
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  CameraIntrinsics out = *this;
  out.width = new_width;
  out.height = new_height;
  out.fx = fx * sx;
  out.fy = fy * sy;
  out.cx = (cx + 0.5) * sx - 0.5;
  out.cy = (cy + 0.5) * sy - 0.5;
  return out;
}

CameraModel::CameraModel(CameraIntrinsics intrinsics) : intrinsics_(std::move(intrinsics)) {
  const CameraIntrinsics& k = intrinsics_;
  std::ostringstream problem;
  if (k.width <= 0 || k.height <= 0) {
    problem << "image size must be positive, got " << k.width << "x" << k.height;
  } else if (!(isFinite(k.fx) && isFinite(k.fy) && k.fx > 0.0 && k.fy > 0.0)) {
    problem << "focal lengths must be positive and finite, got fx=" << k.fx << " fy=" << k.fy;
  } else if (!(isFinite(k.cx) && isFinite(k.cy))) {
    problem << "principal point must be finite, got cx=" << k.cx << " cy=" << k.cy;
  } else if (k.coeffs.size() != expectedCoefficientCount(k.distortion)) {
    problem << "distortion model '" << toString(k.distortion) << "' takes "
            << expectedCoefficientCount(k.distortion) << " coefficients, got " << k.coeffs.size();
  } else if (!std::all_of(k.coeffs.begin(), k.coeffs.end(), isFinite)) {
    problem << "distortion coefficients must be finite";
  }
  if (!problem.str().empty()) throw std::invalid_argument("CameraModel: " + problem.str());
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const {
  switch (intrinsics_.distortion) {
    case DistortionModel::kRadialTangential: return distortRadtan(intrinsics_.coeffs, xn, J);
    case DistortionModel::kEquidistant: return distortEquidistant(intrinsics_.coeffs, xn, J);
    case DistortionModel::kNone: break;
  }
  if (J != nullptr) J->setIdentity();
  return xn;
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& xd) const {
  switch (intrinsics_.distortion) {
    case DistortionModel::kRadialTangential: return undistortRadtan(intrinsics_.coeffs, xd);
    case DistortionModel::kEquidistant: return undistortEquidistant(intrinsics_.coeffs, xd);
    case DistortionModel::kNone: break;
  }
  return xd;
}

// uv = K distort(xn), xn = (x/z, y/z);  J = diag(fx, fy) * J_distort * d(xn)/d(p_C) with
// d(xn)/d(p_C) = [1/z 0 -x/z^2; 0 1/z -y/z^2].
std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_C, Eigen::Matrix<double, 2, 3>* J) const {
  if (!(p_C.z() > 1e-9)) return std::nullopt;
  const double inv_z = 1.0 / p_C.z();
  const Eigen::Vector2d xn(p_C.x() * inv_z, p_C.y() * inv_z);
  Eigen::Matrix2d J_distort;
  const Eigen::Vector2d xd = distort(xn, J != nullptr ? &J_distort : nullptr);
  const CameraIntrinsics& k = intrinsics_;
  if (J != nullptr) {
    Eigen::Matrix<double, 2, 3> J_xn;
    J_xn << inv_z, 0.0, -xn.x() * inv_z, 0.0, inv_z, -xn.y() * inv_z;
    *J = Eigen::Vector2d(k.fx, k.fy).asDiagonal() * J_distort * J_xn;
  }
  return Eigen::Vector2d(k.fx * xd.x() + k.cx, k.fy * xd.y() + k.cy);
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& uv) const {
  const CameraIntrinsics& k = intrinsics_;
  const Eigen::Vector2d xd((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy);
  const Eigen::Vector2d xn = undistort(xd);
  return {xn.x(), xn.y(), 1.0};
}

Eigen::Vector2d CameraModel::undistortPixel(const Eigen::Vector2d& uv) const {
  const CameraIntrinsics& k = intrinsics_;
  const Eigen::Vector3d bearing = unproject(uv);
  return {k.fx * bearing.x() + k.cx, k.fy * bearing.y() + k.cy};
}

// The image covers [-0.5, w - 0.5) x [-0.5, h - 0.5) (pixel centres at integers).
bool CameraModel::isInside(const Eigen::Vector2d& uv, double border_px) const {
  const double lo = border_px - 0.5;
  return uv.x() >= lo && uv.y() >= lo && uv.x() < intrinsics_.width - 0.5 - border_px &&
         uv.y() < intrinsics_.height - 0.5 - border_px;
}

}  // namespace ssf
