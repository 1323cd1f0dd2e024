#pragma once
// Optical-flow training pairs from ASL folders rendered with `ssf simulate --flow`
// (torch-free): consecutive cam0 frames (k-1, k) and the exact forward flow of
// mav0/flow0 (simulator/include/ssf/simulator/flow_ground_truth.h), both at the network
// input size. Images are resized as training and inference resize them
// (preprocessing.h); the flow is area-resized over its known pixels and its u and v
// scaled by the width and height ratios, so it stays in network-input pixels.
//
// Known flow: every pixel the .flo file defines (|flow| < 1e9), occluded and
// out-of-view pixels included (their flow is still the true motion, as in FlyingChairs);
// only sky is unknown.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/learned/network_config.h"

namespace ssf::learned {

/// N pairs laid out for the network: images N*2C*H*W bytes (previous frame first),
/// flow N*2*H*W [px] (u plane, v plane; 0 where unknown), known N*H*W (1 / 0).
struct FlowBatch {
  int count = 0;
  std::vector<std::uint8_t> images;
  std::vector<float> flow;
  std::vector<float> known;
};

class FlowSequence {
 public:
  /// Throws InputError when the folder has no cam0, no mav0/flow0/data.csv, a malformed
  /// row, a flow file that does not match the camera size, or a stamp without a frame.
  FlowSequence(const std::filesystem::path& path, const VisualEncoderConfig& visual);

  const std::string& name() const { return name_; }
  std::size_t pairCount() const { return flows_.size(); }
  /// Appends pair i, mirrored left-right when `mirror` (images flipped, u negated:
  /// still an exact flow field, so a free augmentation).
  void appendPair(std::size_t i, bool mirror, FlowBatch& batch) const;
  /// Mean |flow| over known pixels [px] and the known-pixel count (the zero-flow EPE).
  std::pair<double, double> flowMagnitudeSum() const;

 private:
  VisualEncoderConfig visual_;
  std::string name_;
  std::vector<cv::Mat> images_;                  ///< network-size frames (8-bit)
  std::vector<std::pair<std::size_t, std::size_t>> frames_;  ///< pair -> (previous, current) frame
  std::vector<cv::Mat> flows_;                   ///< CV_32FC2 network-size flow, NaN = unknown
};

/// Network-size flow from a source-size .flo field (unknown = |flow| >= 1e9 or NaN):
/// CV_32FC2 with NaN where unknown.
cv::Mat toNetworkFlow(const cv::Mat& flow, const VisualEncoderConfig& visual);

}  // namespace ssf::learned
