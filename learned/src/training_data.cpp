#include "training_data.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "preprocessing.h"
#include "ssf/datasets/dataset.h"
#include "ssf/degradations/image_degradations.h"
#include "ssf/degradations/imu_degradations.h"
#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"

namespace ssf::learned {
namespace {

/// Ground-truth pose at t (linear translation, SLERP); nullopt outside its span.
std::optional<SE3> groundTruthAt(const std::vector<GroundTruthState>& gt, TimestampNs t) {
  if (gt.empty() || t < gt.front().t_ns || t > gt.back().t_ns) return std::nullopt;
  const auto after = std::lower_bound(gt.begin(), gt.end(), t,
                                      [](const GroundTruthState& s, TimestampNs x) { return s.t_ns < x; });
  if (after->t_ns == t) return after->T_W_B;
  const auto before = after - 1;
  const double alpha = static_cast<double>(t - before->t_ns) / static_cast<double>(after->t_ns - before->t_ns);
  return SE3::interpolateDecoupled(before->T_W_B, after->T_W_B, alpha);
}

std::array<float, 2> rmsStep(const std::vector<std::optional<std::array<float, 6>>>& targets) {
  double sq_t = 0.0, sq_r = 0.0;
  std::size_t n = 0;
  for (const auto& target : targets) {
    if (!target) continue;
    for (int c = 0; c < 3; ++c) {
      sq_t += static_cast<double>((*target)[c]) * (*target)[c];
      sq_r += static_cast<double>((*target)[3 + c]) * (*target)[3 + c];
    }
    n += 3;
  }
  if (n == 0) return {1.0F, 1.0F};
  constexpr double kMinT = 1e-3, kMinR = 0.01 * M_PI / 180.0;
  return {static_cast<float>(std::max(kMinT, std::sqrt(sq_t / n))),
          static_cast<float>(std::max(kMinR, std::sqrt(sq_r / n)))};
}

bool touchesImage(const FrameLabel& label) {
  return label.has(DegradationKind::kOcclusion) || label.has(DegradationKind::kBlurNoise) ||
         label.has(DegradationKind::kMissingImage);
}

}  // namespace

TrainingSequence::TrainingSequence(const std::filesystem::path& path, const NetworkConfig& network, int max_frames)
    : network_(network), frame_(network.frame, SE3(), SE3()) {
  sequence_ = readDataset(path);
  name_ = sequence_.name.empty() ? path.filename().string() : sequence_.name;
  if (sequence_.cameras.empty()) throw InputError(path.string(), 0, "", "training data needs a camera");
  if (sequence_.imu.empty()) throw InputError(path.string(), 0, "", "training data needs IMU samples");
  if (sequence_.ground_truth.empty()) throw InputError(path.string(), 0, "", "training data needs ground truth");
  CameraStream& camera = sequence_.cameras.front();
  if (max_frames > 0 && camera.frames.size() > static_cast<std::size_t>(max_frames)) camera.frames.resize(max_frames);
  const TimestampNs td = camera.calibration.time_offset_ns;
  frame_ = NetworkFrame(network.frame, camera.calibration.T_B_C, sequence_.imu_calibration.T_B_I);
  images_.reserve(camera.frames.size());
  for (std::size_t k = 0; k < camera.frames.size(); ++k) {
    const cv::Mat raw = camera.loadImage(k, network.visual.color);
    if (k == 0) {
      source_width_ = raw.cols;
      source_height_ = raw.rows;
    }
    images_.push_back(toNetworkImage(raw, network.visual));
    t_imu_ns_.push_back(camera.frames[k].t_ns + td);
  }
  targets_.resize(images_.size());
  std::optional<SE3> previous = images_.empty() ? std::nullopt : groundTruthAt(sequence_.ground_truth, t_imu_ns_[0]);
  for (std::size_t k = 1; k < images_.size(); ++k) {
    const std::optional<SE3> current = groundTruthAt(sequence_.ground_truth, t_imu_ns_[k]);
    if (previous && current) targets_[k] = frame_.targetOf(previous->inverse() * *current);
    previous = current;
  }
  step_scale_ = rmsStep(targets_);
  loss_scale_ = step_scale_;
}

std::size_t TrainingSequence::validPairCount() const {
  return static_cast<std::size_t>(std::count_if(targets_.begin(), targets_.end(), [](const auto& t) { return t.has_value(); }));
}

std::vector<std::size_t> TrainingSequence::subsequenceStarts(int length, int stride) const {
  std::vector<std::size_t> starts;
  for (std::size_t k0 = 0; k0 + length < images_.size(); k0 += stride) {
    bool covered = true;
    for (int i = 1; i <= length && covered; ++i) covered = targets_[k0 + i].has_value();
    if (covered) starts.push_back(k0);
  }
  return starts;
}

std::unique_ptr<DegradedSequence> TrainingSequence::degradedView(const DegradationConfig& config) const {
  return std::make_unique<DegradedSequence>(sequence_, config);
}

cv::Mat TrainingSequence::imageAt(std::size_t k, const DegradedSequence* view, bool* missing) const {
  *missing = false;
  if (!view) return images_[k];
  const FrameLabel& label = view->labels()[k];
  if (!touchesImage(label)) return images_[k];
  if (label.has(DegradationKind::kMissingImage)) {
    *missing = true;
    return cv::Mat::zeros(images_[k].size(), images_[k].type());
  }
  // Applied at the network size; label pixel sizes refer to the source size and are scaled.
  return degradeImage(images_[k], label, view->config().seed, 0, source_width_, source_height_);
}

std::vector<float> TrainingSequence::imuWindow(std::size_t k, const DegradedSequence* view, bool* missing) const {
  *missing = view && view->labels()[k].has(DegradationKind::kMissingImu);
  const std::vector<ImuSample>& imu = view ? view->degraded().imu : sequence_.imu;
  std::vector<ImuSample> window;
  if (!*missing) {
    const SampleRange range = samplesInWindow(imu, t_imu_ns_[k - 1], t_imu_ns_[k]);
    window.assign(imu.begin() + static_cast<std::ptrdiff_t>(range.begin),
                  imu.begin() + static_cast<std::ptrdiff_t>(range.end));
  }
  std::vector<float> resampled =
      resampleImuWindow(window, t_imu_ns_[k - 1], t_imu_ns_[k], network_.inertial.window_samples);
  frame_.imuWindowToNetwork(resampled, kImuChannels);
  return resampled;
}

void TrainingSequence::appendSubsequence(std::size_t k0, int length, const DegradedSequence* view, bool mirror,
                                         Batch& batch) const {
  // A new buffer when flipping: flipping into a header of the cached image would flip the cache.
  auto frameAt = [&](std::size_t k, bool* missing) {
    cv::Mat image = imageAt(k, view, missing);
    if (!mirror) return image;
    cv::Mat flipped;
    cv::flip(image, flipped, 1);
    return flipped;
  };
  bool previous_missing = false;
  cv::Mat previous = frameAt(k0, &previous_missing);
  for (int i = 1; i <= length; ++i) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    bool current_missing = false;
    cv::Mat current = frameAt(k, &current_missing);
    // Channel-planar: all channels of the previous frame, then of the current one.
    for (const cv::Mat* frame : {&previous, &current}) {
      std::vector<cv::Mat> planes;
      cv::split(*frame, planes);
      for (const cv::Mat& plane : planes) {
        const cv::Mat continuous = plane.isContinuous() ? plane : plane.clone();
        batch.images.insert(batch.images.end(), continuous.datastart, continuous.dataend);
      }
    }
    bool imu_missing = false;
    std::vector<float> imu = imuWindow(k, view, &imu_missing);
    if (mirror) frame_.mirror().mirrorImuWindow(imu, kImuChannels);
    batch.imu.insert(batch.imu.end(), imu.begin(), imu.end());
    const std::array<float, 6> target = mirror ? frame_.mirror().mirrorTarget(*targets_[k]) : *targets_[k];
    batch.targets.insert(batch.targets.end(), target.begin(), target.end());
    batch.step_scale.insert(batch.step_scale.end(), loss_scale_.begin(), loss_scale_.end());
    batch.image_missing.push_back(previous_missing || current_missing);
    batch.imu_missing.push_back(imu_missing);
    previous = current;
    previous_missing = current_missing;
  }
}

void TrainingSequence::accumulateStatistics(std::vector<double>& imu_sum, std::vector<double>& imu_sq,
                                            double& imu_n, std::vector<double>& target_sum,
                                            std::vector<double>& target_sq, double& target_n) const {
  for (std::size_t k = 1; k < images_.size(); ++k) {
    if (!targets_[k]) continue;
    bool missing = false;
    const std::vector<float> imu = imuWindow(k, nullptr, &missing);
    for (std::size_t i = 0; i < imu.size(); ++i) {
      imu_sum[i % kImuChannels] += imu[i];
      imu_sq[i % kImuChannels] += static_cast<double>(imu[i]) * imu[i];
    }
    imu_n += static_cast<double>(imu.size() / kImuChannels);
    for (int c = 0; c < 6; ++c) {
      target_sum[c] += (*targets_[k])[c];
      target_sq[c] += static_cast<double>((*targets_[k])[c]) * (*targets_[k])[c];
    }
    target_n += 1.0;
  }
}

Normalization computeNormalization(const std::vector<std::unique_ptr<TrainingSequence>>& sequences) {
  std::vector<double> imu_sum(kImuChannels), imu_sq(kImuChannels), target_sum(6), target_sq(6);
  double imu_n = 0.0, target_n = 0.0;
  for (const auto& s : sequences) s->accumulateStatistics(imu_sum, imu_sq, imu_n, target_sum, target_sq, target_n);
  Normalization n;
  auto fill = [](const std::vector<double>& sum, const std::vector<double>& sq, double count, float* mean,
                 float* stddev, double floor) {
    for (std::size_t c = 0; c < sum.size(); ++c) {
      const double m = count > 0 ? sum[c] / count : 0.0;
      const double var = count > 0 ? std::max(0.0, sq[c] / count - m * m) : 1.0;
      mean[c] = static_cast<float>(m);
      stddev[c] = static_cast<float>(std::sqrt(var) > floor ? std::sqrt(var) : 1.0);
    }
  };
  fill(imu_sum, imu_sq, imu_n, n.imu_mean.data(), n.imu_std.data(), 1e-6);
  fill(target_sum, target_sq, target_n, n.target_mean.data(), n.target_std.data(), 1e-9);
  return n;
}

}  // namespace ssf::learned
