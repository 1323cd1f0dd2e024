#pragma once
// A degraded view of a clean Sequence, computed on the fly: no copy of the images.
//
// How a missing measurement reaches each consumer:
//  - Estimators (MSCKF, sliding window), through runnerInput(): a missing image is a
//    frame slot with no pixels (FrameSlot::present = false, so FrameInput::image is
//    empty) — the estimator gets no image but still records a pose at that time, so
//    every frame of the clean sequence can be evaluated. A missing IMU window is a
//    *gap* in the IMU stream (the samples in (t_{k-1}, t_k] are gone), which the
//    estimator bridges as it would a real IMU dropout.
//  - The degraded Sequence (degraded(), and the folder `ssf degrade` writes): a missing
//    image is *no frame at all* — absent from cameras[c].frames and data.csv, exactly
//    as a frame a real driver dropped; labels.csv says which.
//  - The network needs a fixed-shape input for every frame pair, so networkInput(k)
//    feeds a missing image as an all-zero image of the frame's size and a missing
//    IMU window as zero gyro and accelerometer at the clean window's sample times,
//    each with a `missing` flag. Zeros were chosen over repeating the previous
//    frame or window because a repeat looks like "no motion" (a plausible reading
//    the network would trust), while zeros are out of distribution and let the
//    fusion mask learn to ignore the modality.
//
// Thread safety: every const method may be called from several threads at once;
// loadImage gives the same bytes whatever thread or order frames are loaded in.
#include <cstddef>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/sequence.h"
#include "ssf/estimator/runner.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/labels.h"

namespace ssf {

/// What the network is fed for frame k of the clean reference camera (window k-1 -> k).
struct NetworkFrameInput {
  cv::Mat image;                  ///< degraded image, or zeros of the clean size when missing
  bool image_missing = false;
  std::vector<ImuSample> imu;     ///< window (t_{k-1}, t_k]; zeros at the clean times when missing
  bool imu_missing = false;
};

class DegradedSequence {
 public:
  /// Plans every event (see degradation_plan.h) for the clean sequence. Image
  /// sizes come from cam0's intrinsics (or its first image when they are unset).
  /// Throws InputError for an invalid config or an unreadable first image.
  DegradedSequence(Sequence clean, DegradationConfig config);

  const Sequence& clean() const { return clean_; }
  /// Degraded IMU and frame lists. Its image paths are the clean files: load pixels
  /// through loadImage(), never degraded().cameras[c].loadImage().
  const Sequence& degraded() const { return degraded_; }
  /// One label per clean cam0 frame, in time order.
  const std::vector<FrameLabel>& labels() const { return labels_; }
  const DegradationConfig& config() const { return config_; }

  /// Degraded pixels of degraded().cameras[camera].frames[i] (8-bit, gray unless `color`).
  cv::Mat loadImage(std::size_t camera, std::size_t i, bool color = false) const;
  /// Index in clean().cameras[camera].frames of degraded frame i.
  std::size_t cleanFrameIndex(std::size_t camera, std::size_t i) const;
  /// Index into labels() that applies to clean frame `clean_index` of `camera`
  /// (cam0: itself; other cameras: the cam0 frame nearest in time).
  std::size_t labelIndexOf(std::size_t camera, std::size_t clean_index) const;

  /// The network's view of clean cam0 frame k (see the header comment).
  NetworkFrameInput networkInput(std::size_t k, bool color = false) const;

  /// Input for runEstimator(): the degraded IMU, one slot per clean frame of `camera`
  /// (missing ones with present = false) and a loader of degraded pixels. The loader
  /// refers to this object, which must outlive the returned input. ground_truth_state
  /// is left empty for the caller to fill.
  RunnerInput runnerInput(std::size_t camera = 0, bool color = false) const;

 private:
  cv::Mat degradedPixels(std::size_t camera, std::size_t clean_index, bool color) const;

  Sequence clean_;
  DegradationConfig config_;
  std::vector<FrameLabel> labels_;
  Sequence degraded_;
  int label_width_ = 0;
  int label_height_ = 0;
  std::vector<std::vector<std::size_t>> clean_index_;   ///< [camera][degraded i] -> clean index
  std::vector<std::vector<std::size_t>> label_index_;   ///< [camera][clean index] -> label index
  std::vector<TimestampNs> frame_times_imu_ns_;         ///< cam0 frame times on the IMU clock
};

}  // namespace ssf
