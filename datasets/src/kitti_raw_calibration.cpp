// KITTI raw calibration files ("key: numbers" lines) and the camera-IMU chain.
#include <cmath>
#include <map>
#include <string>

#include <Eigen/LU>

#include "ssf/datasets/csv_reader.h"
#include "ssf/datasets/kitti_raw.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

namespace fs = std::filesystem;

constexpr double kRotationTolerance = 1e-3;  // max |R^T R - I|; KITTI prints 7 digits
// Physical ranges: a rig spans metres and a lens has a focal length of pixels, not
// 1e-300 or 1e300 (which would also overflow the compositions below).
constexpr double kMaxTranslation = 1e3;         // [m] any extrinsic translation entry
constexpr double kMinFocal = 1.0, kMaxFocal = 1e6;  // [px]
constexpr double kMaxPrincipalPoint = 1e6;      // [px]
constexpr double kMaxProjectionOffset = 1e9;    // [px m] P_rect(:,3) = K t

struct CalibEntry {
  std::int64_t line = 0;
  std::vector<double> values;
};

// The values of the wanted keys (name -> number of values). Other keys (calib_time,
// corner_dist, delta_f, ...) are skipped unparsed; a wanted key that is missing,
// repeated or has the wrong count is an error.
class CalibFile {
 public:
  CalibFile(const fs::path& path, const std::map<std::string, std::size_t>& wanted) : path_(path.string()) {
    CsvReader reader(path_, CsvReader::Separator::kWhitespace);
    while (reader.next()) {
      const std::string_view head = reader.text(0);
      if (head.size() < 2 || head.back() != ':') reader.fail("key", "expected 'name:' at the start of the line");
      const std::string key(head.substr(0, head.size() - 1));
      const auto it = wanted.find(key);
      if (it == wanted.end()) continue;
      if (entries_.count(key)) reader.fail(key, "repeated key");
      if (reader.fieldCount() != it->second + 1) {
        reader.fail(key, "expected " + std::to_string(it->second) + " values, found " +
                             std::to_string(reader.fieldCount() - 1));
      }
      CalibEntry entry;
      entry.line = reader.lineNumber();
      for (std::size_t i = 1; i <= it->second; ++i) {
        entry.values.push_back(reader.number(i, key + "[" + std::to_string(i - 1) + "]"));
      }
      entries_.emplace(key, std::move(entry));
    }
    for (const auto& [key, count] : wanted) {
      if (!entries_.count(key)) throw InputError(path_, 0, key, "missing key (" + std::to_string(count) + " values)");
    }
  }

  const CalibEntry& entry(const std::string& key) const { return entries_.at(key); }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(path_, entry(key).line, key, problem);
  }

  Eigen::Matrix3d rotation(const std::string& key) const {
    const auto& v = entry(key).values;
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(error <= kRotationTolerance) || R.determinant() <= 0.0) {
      fail(key, "not a rotation matrix (max |R^T R - I| = " + std::to_string(error) +
                    ", det = " + std::to_string(R.determinant()) + ")");
    }
    return R;
  }

  // A translation [m], each entry within kMaxTranslation.
  Eigen::Vector3d translation(const std::string& key) const {
    const auto& v = entry(key).values;
    const Eigen::Vector3d t(v[0], v[1], v[2]);
    if (!(t.cwiseAbs().maxCoeff() <= kMaxTranslation)) fail(key, "translation beyond +-1000 m");
    return t;
  }

  // "1.392000e+03 5.120000e+02": a positive whole width and height.
  Eigen::Vector2i imageSize(const std::string& key) const {
    const auto& v = entry(key).values;
    Eigen::Vector2i size;
    for (int i = 0; i < 2; ++i) {
      if (!(v[i] >= 1.0 && v[i] <= 100000.0) || v[i] != std::floor(v[i])) {
        fail(key, "image size must be a positive whole number of pixels");
      }
      size[i] = static_cast<int>(v[i]);
    }
    return size;
  }

  // K or the left 3x3 of P: [fx s cx; 0 fy cy; 0 0 1] with focal lengths in pixels.
  void requireIntrinsic(const std::string& key, const Eigen::Matrix3d& K) const {
    if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
      fail(key, "not a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
    }
    const auto in = [](double x, double lo, double hi) { return x >= lo && x <= hi; };
    if (!in(K(0, 0), kMinFocal, kMaxFocal) || !in(K(1, 1), kMinFocal, kMaxFocal) ||
        !in(std::abs(K(0, 1)), 0.0, kMaxFocal)) {
      fail(key, "focal lengths must lie in [1, 1e6] px (and |skew| <= 1e6)");
    }
    if (!in(std::abs(K(0, 2)), 0.0, kMaxPrincipalPoint) || !in(std::abs(K(1, 2)), 0.0, kMaxPrincipalPoint)) {
      fail(key, "principal point beyond +-1e6 px");
    }
  }

  // P_rect_0i(:,3) = K t: bounded so that t = K^-1 P(:,3) stays a plausible baseline.
  void requireProjectionOffset(const std::string& key, const Eigen::Vector3d& offset) const {
    if (!(offset.cwiseAbs().maxCoeff() <= kMaxProjectionOffset)) fail(key, "fourth column beyond +-1e9");
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, CalibEntry> entries_;
};

SE3 readRigid(const fs::path& path) {
  const CalibFile file(path, {{"R", 9}, {"T", 3}});
  return SE3(file.rotation("R"), file.translation("T"));
}

std::string cameraKey(const char* prefix, int i) { return std::string(prefix) + "0" + std::to_string(i); }

}  // namespace

KittiCalibration readKittiCalibration(const fs::path& calibration_dir) {
  KittiCalibration calibration;
  calibration.T_velo_imu = readRigid(calibration_dir / "calib_imu_to_velo.txt");
  calibration.T_cam0_velo = readRigid(calibration_dir / "calib_velo_to_cam.txt");

  std::map<std::string, std::size_t> wanted;
  for (int i = 0; i < 4; ++i) {
    wanted[cameraKey("S_", i)] = 2;
    wanted[cameraKey("K_", i)] = 9;
    wanted[cameraKey("D_", i)] = 5;
    wanted[cameraKey("R_", i)] = 9;
    wanted[cameraKey("T_", i)] = 3;
    wanted[cameraKey("S_rect_", i)] = 2;
    wanted[cameraKey("P_rect_", i)] = 12;
  }
  wanted["R_rect_00"] = 9;
  const CalibFile file(calibration_dir / "calib_cam_to_cam.txt", wanted);
  calibration.R_rect_00 = file.rotation("R_rect_00");
  for (int i = 0; i < 4; ++i) {
    KittiCalibration::Camera& camera = calibration.cameras[static_cast<std::size_t>(i)];
    camera.size = file.imageSize(cameraKey("S_", i));
    const auto& k = file.entry(cameraKey("K_", i)).values;
    camera.K << k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8];
    file.requireIntrinsic(cameraKey("K_", i), camera.K);
    const auto& d = file.entry(cameraKey("D_", i)).values;
    for (std::size_t j = 0; j < 5; ++j) camera.D[j] = d[j];
    camera.T_cami_cam0 = SE3(file.rotation(cameraKey("R_", i)), file.translation(cameraKey("T_", i)));
    camera.rect_size = file.imageSize(cameraKey("S_rect_", i));
    const auto& p = file.entry(cameraKey("P_rect_", i)).values;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) camera.P_rect(r, c) = p[static_cast<std::size_t>(4 * r + c)];
    }
    file.requireIntrinsic(cameraKey("P_rect_", i), camera.P_rect.leftCols<3>());
    file.requireProjectionOffset(cameraKey("P_rect_", i), camera.P_rect.col(3));
  }
  return calibration;
}

CameraCalibration kittiCameraCalibration(const KittiCalibration& calibration, int index, bool rectified) {
  if (index < 0 || index > 3) throw std::invalid_argument("KITTI camera index must be 0..3");
  const KittiCalibration::Camera& camera = calibration.cameras[static_cast<std::size_t>(index)];
  const SE3 T_cam0_imu = calibration.T_cam0_velo * calibration.T_velo_imu;
  CameraCalibration result;
  result.name = "image_0" + std::to_string(index);
  result.rate_hz = 10.0;
  CameraIntrinsics& intrinsics = result.intrinsics;
  if (rectified) {
    const Eigen::Matrix3d K = camera.P_rect.leftCols<3>();
    // P_rect_0i = K [I | t]: every rectified camera shares rectified camera 0's rotation.
    const Eigen::Vector3d t_rect_i_rect0 = K.inverse() * camera.P_rect.col(3);
    const SE3 T_rect_i_imu =
        SE3(Eigen::Quaterniond::Identity(), t_rect_i_rect0) * SE3(calibration.R_rect_00, Eigen::Vector3d::Zero()) *
        T_cam0_imu;
    result.T_B_C = T_rect_i_imu.inverse();
    intrinsics.width = camera.rect_size.x();
    intrinsics.height = camera.rect_size.y();
    intrinsics.fx = K(0, 0), intrinsics.fy = K(1, 1), intrinsics.cx = K(0, 2), intrinsics.cy = K(1, 2);
    intrinsics.distortion = DistortionModel::kNone;
    intrinsics.coeffs.clear();
  } else {
    result.T_B_C = (camera.T_cami_cam0 * T_cam0_imu).inverse();
    intrinsics.width = camera.size.x();
    intrinsics.height = camera.size.y();
    intrinsics.fx = camera.K(0, 0), intrinsics.fy = camera.K(1, 1);
    intrinsics.cx = camera.K(0, 2), intrinsics.cy = camera.K(1, 2);
    intrinsics.distortion = DistortionModel::kRadialTangential;
    intrinsics.coeffs = {camera.D[0], camera.D[1], camera.D[2], camera.D[3]};
  }
  return result;
}

}  // namespace ssf
