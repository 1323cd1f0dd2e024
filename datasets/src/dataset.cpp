#include "ssf/datasets/dataset.h"

#include <string>
#include <vector>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/kitti_raw.h"
#include "ssf/core/input_error.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {
/// Every camera folder image_00 .. image_03 the drive has.
std::vector<int> kittiCamerasPresent(const fs::path& drive) {
  std::vector<int> cameras;
  for (int i = 0; i < 4; ++i) {
    std::error_code ec;
    if (fs::is_directory(drive / ("image_0" + std::to_string(i)), ec)) cameras.push_back(i);
  }
  return cameras;
}
}  // namespace

std::string toString(DatasetKind kind) {
  switch (kind) {
    case DatasetKind::kEurocAsl: return "EuRoC ASL";
    case DatasetKind::kKittiRaw: return "KITTI raw";
  }
  return "unknown";
}

std::optional<DatasetKind> detectDataset(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return std::nullopt;
  if (fs::is_directory(path / "mav0", ec) || fs::is_directory(path / "imu0", ec)) return DatasetKind::kEurocAsl;
  if (fs::is_directory(path / "oxts", ec) && !kittiCamerasPresent(path).empty()) return DatasetKind::kKittiRaw;
  return std::nullopt;
}

Sequence readDataset(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string(), 0, "", "no such file or folder");
  const auto kind = detectDataset(path);
  if (!kind) {
    throw InputError(path.string(), 0, "",
                     "not a known dataset layout: expected EuRoC ASL (mav0/ with imu0/, cam0/, "
                     "state_groundtruth_estimate0/) or a KITTI raw drive (oxts/, image_00/ .. image_03/)");
  }
  switch (*kind) {
    case DatasetKind::kEurocAsl: return readEurocAsl(path);
    case DatasetKind::kKittiRaw: {
      KittiRawOptions options;
      options.cameras = kittiCamerasPresent(path);
      return readKittiRaw(path, options);
    }
  }
  throw InputError(path.string(), 0, "", "unhandled dataset layout");
}

}  // namespace ssf
