#pragma once
// One entry point for every dataset layout the readers know: the layout is
// recognised from the folder's contents, so tools take a path and nothing else.
#include <filesystem>
#include <optional>
#include <string>

#include "ssf/datasets/sequence.h"

namespace ssf {

enum class DatasetKind {
  kEurocAsl,  ///< mav0/{imu0,cam0,...} (the folder holding mav0/, or mav0 itself)
  kKittiRaw,  ///< a KITTI raw drive folder: oxts/ and image_00/ .. image_03/
};

std::string toString(DatasetKind kind);

/// The layout of `path`, or nullopt when it is none of the known ones.
std::optional<DatasetKind> detectDataset(const std::filesystem::path& path);

/// Reads `path` with the reader its layout calls for. Throws InputError naming the
/// path when it is no known layout, and the reader's errors otherwise.
Sequence readDataset(const std::filesystem::path& path);

}  // namespace ssf
