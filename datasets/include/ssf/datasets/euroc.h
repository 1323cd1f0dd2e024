#pragma once
// EuRoC ASL folder layout (mav0/cam0, mav0/cam1, mav0/imu0,
// mav0/state_groundtruth_estimate0), read lazily and written atomically.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/sequence.h"

namespace ssf {

/// `root` is the folder holding mav0/ (or mav0 itself). Reads every camera
/// present, imu0 and the ground truth when present. Images are listed, not loaded;
/// every listed image must exist. Throws InputError naming file, line and field.
Sequence readEurocAsl(const std::filesystem::path& root);

/// Pixels of camera `camera`, frame `frame` of the sequence being written.
using ImageSource = std::function<cv::Mat(std::size_t camera, std::size_t frame)>;
/// Called after each frame is written (done, total) so callers can show progress.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Writes `sequence` as an ASL folder at `out` (creates out/mav0/...): PNG images
/// named <t_ns>.png from `images`, data.csv and sensor.yaml per sensor, ground truth
/// with velocity and biases where known. Written under a temporary name and renamed,
/// so a failure leaves nothing half-written. `out` must not exist.
void writeEurocAsl(const Sequence& sequence, const std::filesystem::path& out, const ImageSource& images,
                   const ProgressCallback& progress = {});

/// Writes `states` in the layout of mav0/state_groundtruth_estimate0/data.csv (17
/// columns when every state has velocity and both biases, else the 8 pose columns),
/// atomically. An estimator's states written this way read back as ground truth or,
/// pose columns only, as an EuRoC CSV trajectory.
void writeStateCsv(const std::vector<GroundTruthState>& states, const std::filesystem::path& path);

}  // namespace ssf
