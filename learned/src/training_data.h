#pragma once
// Training samples from EuRoC ASL folders (torch-free): frame pairs (k-1, k) with the
// resampled IMU window between them and the target from ground truth, the motion
// between the two frames' rig poses in the network's frame (network_frame.h:
// translation in the previous camera or body frame, rotation vector). Clean images
// are decoded and resized to the network input once and kept in memory; degradations
// (degraded_sequence.h) are applied on the fly to draw augmented subsequences.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/sequence.h"
#include "ssf/degradations/degraded_sequence.h"
#include "ssf/learned/network_config.h"
#include "network_frame.h"

namespace ssf::learned {

/// Per-channel statistics the network normalizes with (stored in every model file).
struct Normalization {
  std::array<float, 7> imu_mean{};     ///< gyro, accel, window length
  std::array<float, 7> imu_std{1, 1, 1, 1, 1, 1, 1};
  std::array<float, 6> target_mean{};  ///< t (m), r (rad)
  std::array<float, 6> target_std{1, 1, 1, 1, 1, 1};
};

/// A batch laid out as the network wants it, before normalization: B subsequences
/// of L pairs. images: B*L*2C*H*W bytes (previous frame's channels first), imu:
/// B*L*N*7, targets: B*L*6, flags: B*L.
struct Batch {
  int batch = 0;
  int length = 0;
  std::vector<std::uint8_t> images;
  std::vector<float> imu;
  std::vector<float> targets;
  std::vector<float> step_scale;  ///< B*L*2: each pair's loss scale, translation [m] and rotation [rad] (lossScale())
  std::vector<std::uint8_t> image_missing;
  std::vector<std::uint8_t> imu_missing;
};

/// One ASL sequence prepared for training.
class TrainingSequence {
 public:
  /// Reads `path` (readDataset), resizes every cam0 image to the network input and
  /// computes the targets. Throws InputError when the folder has no camera, IMU or
  /// ground truth covering the frames.
  TrainingSequence(const std::filesystem::path& path, const NetworkConfig& network, int max_frames = 0);

  const std::string& name() const { return name_; }
  std::size_t frameCount() const { return images_.size(); }
  /// RMS per component of the sequence's targets: translation [m] and rotation [rad]
  /// (floored at 1 mm and 0.01 deg so a resting sequence cannot weigh without bound).
  std::array<float, 2> stepScale() const { return step_scale_; }
  /// Pairs with a target (what the statistics and stepScale() average over).
  std::size_t validPairCount() const;
  /// What the batches carry as the loss scale: stepScale() unless set (the trainer floors it).
  std::array<float, 2> lossScale() const { return loss_scale_; }
  void setLossScale(const std::array<float, 2>& scale) { loss_scale_ = scale; }
  /// First frames k0 of subsequences (k0, .., k0 + length) that ground truth covers.
  std::vector<std::size_t> subsequenceStarts(int length, int stride) const;

  /// A degraded view of this sequence for one augmentation draw (seeded).
  std::unique_ptr<DegradedSequence> degradedView(const DegradationConfig& config) const;

  /// Appends pairs k0+1 .. k0+length (pair k = frames k-1, k) to `batch`, degraded
  /// through `view` when given, left-right mirrored (mirror_augmentation.h) when `mirror`.
  void appendSubsequence(std::size_t k0, int length, const DegradedSequence* view, bool mirror,
                         Batch& batch) const;

  /// Resampled IMU windows and targets of every valid pair, for the statistics.
  void accumulateStatistics(std::vector<double>& imu_sum, std::vector<double>& imu_sq, double& imu_n,
                            std::vector<double>& target_sum, std::vector<double>& target_sq, double& target_n) const;

 private:
  cv::Mat imageAt(std::size_t k, const DegradedSequence* view, bool* missing) const;
  std::vector<float> imuWindow(std::size_t k, const DegradedSequence* view, bool* missing) const;

  NetworkConfig network_;
  std::string name_;
  Sequence sequence_;                     ///< clean; images listed, not loaded
  std::vector<cv::Mat> images_;           ///< clean images at the network size
  std::vector<TimestampNs> t_imu_ns_;     ///< frame times on the IMU clock (t_cam + td)
  std::vector<std::optional<std::array<float, 6>>> targets_;  ///< pair k -> target (k = 0: none)
  int source_width_ = 0;
  int source_height_ = 0;
  NetworkFrame frame_;                    ///< from network.frame and cam0's extrinsic
  std::array<float, 2> step_scale_{1.0F, 1.0F};
  std::array<float, 2> loss_scale_{1.0F, 1.0F};
};

/// Statistics over every valid pair of `sequences` (clean); std floored so a constant
/// channel (one IMU rate) normalizes to 0 instead of dividing by zero.
Normalization computeNormalization(const std::vector<std::unique_ptr<TrainingSequence>>& sequences);

}  // namespace ssf::learned
