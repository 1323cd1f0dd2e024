#include "ssf/degradations/degraded_sequence.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "ssf/datasets/image_view.h"
#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/image_degradations.h"
#include "ssf/degradations/imu_degradations.h"

namespace ssf {
namespace {

// Index of the reference frame nearest in time to t (times increasing, non-empty).
std::size_t nearestFrame(const std::vector<TimestampNs>& times, TimestampNs t) {
  const auto after = std::lower_bound(times.begin(), times.end(), t);
  if (after == times.begin()) return 0;
  if (after == times.end()) return times.size() - 1;
  const auto before = after - 1;
  return static_cast<std::size_t>((t - *before <= *after - t ? before : after) - times.begin());
}

}  // namespace

DegradedSequence::DegradedSequence(Sequence clean, DegradationConfig config)
    : clean_(std::move(clean)), config_(std::move(config)) {
  validateDegradationConfig(config_);
  PlanInput plan;
  TimestampNs td = 0;
  if (!clean_.cameras.empty()) {
    const CameraStream& cam0 = clean_.cameras.front();
    td = cam0.calibration.time_offset_ns;
    for (const FrameRef& frame : cam0.frames) plan.frame_times_ns.push_back(frame.t_ns);
    label_width_ = cam0.calibration.intrinsics.width;
    label_height_ = cam0.calibration.intrinsics.height;
    const bool image_kinds = config_.occlusion.event.probability > 0 || config_.blur_noise.event.probability > 0;
    if ((label_width_ <= 0 || label_height_ <= 0) && image_kinds && !cam0.frames.empty()) {
      const cv::Mat first = cam0.loadImage(0);
      label_width_ = first.cols;
      label_height_ = first.rows;
    }
  }
  plan.image_width = label_width_;
  plan.image_height = label_height_;
  labels_ = planDegradations(plan, config_);
  for (const TimestampNs t : plan.frame_times_ns) frame_times_imu_ns_.push_back(t + td);

  degraded_ = clean_;
  degraded_.imu = degradeImuStream(clean_.imu, frame_times_imu_ns_, labels_, config_.seed);
  clean_index_.resize(clean_.cameras.size());
  label_index_.resize(clean_.cameras.size());
  for (std::size_t c = 0; c < clean_.cameras.size(); ++c) {
    const auto& frames = clean_.cameras[c].frames;
    auto& kept = degraded_.cameras[c].frames;
    kept.clear();
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::size_t label = c == 0 ? i : nearestFrame(plan.frame_times_ns, frames[i].t_ns);
      label_index_[c].push_back(label);
      if (labels_.empty() || !labels_[label].has(DegradationKind::kMissingImage)) {
        kept.push_back(frames[i]);
        clean_index_[c].push_back(i);
      }
    }
  }
}

std::size_t DegradedSequence::cleanFrameIndex(std::size_t camera, std::size_t i) const {
  return clean_index_.at(camera).at(i);
}

std::size_t DegradedSequence::labelIndexOf(std::size_t camera, std::size_t clean_index) const {
  return label_index_.at(camera).at(clean_index);
}

cv::Mat DegradedSequence::loadImage(std::size_t camera, std::size_t i, bool color) const {
  return degradedPixels(camera, cleanFrameIndex(camera, i), color);
}

cv::Mat DegradedSequence::degradedPixels(std::size_t camera, std::size_t clean_index, bool color) const {
  const cv::Mat image = clean_.cameras.at(camera).loadImage(clean_index, color);
  if (labels_.empty()) return image;
  return degradeImage(image, labels_[labelIndexOf(camera, clean_index)], config_.seed, camera, label_width_,
                      label_height_);
}

NetworkFrameInput DegradedSequence::networkInput(std::size_t k, bool color) const {
  if (k >= labels_.size()) throw std::out_of_range("networkInput: frame " + std::to_string(k) + " out of range");
  const FrameLabel& label = labels_[k];
  NetworkFrameInput input;
  const cv::Mat image = clean_.cameras.front().loadImage(k, color);
  input.image_missing = label.has(DegradationKind::kMissingImage);
  input.image = input.image_missing
                    ? cv::Mat::zeros(image.size(), image.type())
                    : degradeImage(image, label, config_.seed, 0, label_width_, label_height_);
  if (k == 0) return input;  // no window before the first frame

  input.imu_missing = label.has(DegradationKind::kMissingImu);
  const auto& source = input.imu_missing ? clean_.imu : degraded_.imu;
  const SampleRange range = samplesInWindow(source, frame_times_imu_ns_[k - 1], frame_times_imu_ns_[k]);
  for (std::size_t i = range.begin; i < range.end; ++i) {
    ImuSample sample = source[i];
    if (input.imu_missing) {
      sample.gyro.setZero();
      sample.accel.setZero();
    }
    input.imu.push_back(sample);
  }
  return input;
}

}  // namespace ssf

namespace ssf {

RunnerInput DegradedSequence::runnerInput(std::size_t camera, bool color) const {
  RunnerInput input;
  input.imu = degraded_.imu;
  const auto& frames = clean_.cameras.at(camera).frames;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameSlot slot;
    slot.t_ns = frames[k].t_ns;
    slot.index = k;
    slot.present = kept < clean_index_[camera].size() && clean_index_[camera][kept] == k;
    kept += slot.present;
    input.frames.push_back(slot);
  }
  input.load_image = [this, camera, color](const FrameSlot& slot) {
    return imageFromMat(degradedPixels(camera, slot.index, color));
  };
  return input;
}

}  // namespace ssf
