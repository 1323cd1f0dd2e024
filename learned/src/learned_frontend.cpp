// LearnedFrontend: the network behind RelativePoseSource (see learned_frontend.h).
#include "ssf/learned/learned_frontend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include <opencv2/core/mat.hpp>
#include <torch/torch.h>

#include "checkpoint.h"
#include "network.h"
#include "preprocessing.h"
#include "ssf/estimator/so3.h"

namespace ssf::learned {
namespace {

cv::Mat imageView(const Image& image) {
  if (image.empty()) return {};
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data),
                 image.stride);
}

/// [1, C, H, W] uint8 planes of an 8-bit image.
torch::Tensor planes(const cv::Mat& image) {
  const torch::Tensor hwc =
      torch::from_blob(image.data, {image.rows, image.cols, image.channels()},
                       {static_cast<int64_t>(image.step[0]), image.channels(), 1}, torch::kUInt8);
  return hwc.permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32);
}

class LearnedFrontend final : public RelativePoseSource {
 public:
  LearnedFrontend(LoadedModel model, const LearnedFrontendOptions& options)
      : model_(std::move(model)), options_(options) {
    torch::set_num_threads(std::max(1, options.threads));
    if (!options.deterministic_masks) torch::manual_seed(options.seed);
    model_.net->eval();
  }

  std::string name() const override { return "learned-" + toString(model_.config.network.fusion.variant); }

  void feedImu(const ImuSample& sample) override { imu_.push_back(sample); }

  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    const auto start = std::chrono::steady_clock::now();
    const NetworkConfig& network = model_.config.network;
    const TimestampNs t_imu = frame.t_ns + options_.time_offset_ns;
    const bool image_missing = frame.image.empty();
    cv::Mat image = toNetworkImage(imageView(frame.image), network.visual);
    if (!previous_) {
      remember(frame, t_imu, std::move(image), image_missing);
      return std::nullopt;
    }
    std::vector<ImuSample> window;
    for (const ImuSample& s : imu_) {
      if (s.t_ns > previous_t_imu_ && s.t_ns <= t_imu) window.push_back(s);
    }
    const bool imu_missing = window.empty();
    std::vector<float> imu = resampleImuWindow(window, previous_t_imu_, t_imu, network.inertial.window_samples);

    torch::NoGradGuard no_grad;
    const torch::Tensor pair = torch::cat({planes(*previous_), planes(image)}, 1);
    const torch::Tensor imu_tensor =
        torch::from_blob(imu.data(), {1, network.inertial.window_samples, kImuChannels}, torch::kFloat32);
    const MaskMode mode = options_.deterministic_masks ? MaskMode::kDeterministic : MaskMode::kStochastic;
    auto [fused, mask] = model_.net->encodePairs(pair, imu_tensor, network.fusion.temperature_end, mode);
    torch::Tensor pose, logvar;
    const bool carry = !network.regressor.bidirectional && network.regressor.streaming == "carry";
    if (carry) {
      auto [p, lv, state] = model_.net->regress(fused.unsqueeze(1), state_);
      state_ = state;
      pose = p[0][0];
      logvar = lv[0][0];
    } else {
      window_.push_back(fused);
      while (static_cast<int>(window_.size()) > network.regressor.window) window_.pop_front();
      const torch::Tensor sequence = torch::cat(std::vector<torch::Tensor>(window_.begin(), window_.end()), 0);
      auto [p, lv, state] = model_.net->regress(sequence.unsqueeze(0));
      pose = p[0][p.size(1) - 1];
      logvar = lv[0][lv.size(1) - 1];
    }
    const torch::Tensor physical = model_.net->denormalizePose(pose).to(torch::kFloat64);
    const torch::Tensor variance =
        (torch::exp(logvar.clamp(-30.0, 30.0)) * model_.net->targetStd().pow(2)).to(torch::kFloat64);
    const auto* v = physical.data_ptr<double>();
    const auto* var = variance.data_ptr<double>();

    RelativePoseMeasurement m;
    m.t_prev_ns = previous_t_cam_;
    m.t_curr_ns = frame.t_ns;
    m.index = frame.index;
    m.T_prev_curr = SE3(so3::expQuat(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
    for (int i = 0; i < 6; ++i) m.variance[i] = var[i];
    m.has_predicted_variance = true;
    const int visual = model_.net->visualSize();
    m.visual_selection = mask.narrow(1, 0, visual).mean().item<double>();
    m.inertial_selection = network.hasInertial() ? mask.narrow(1, visual, mask.size(1) - visual).mean().item<double>()
                                                 : std::numeric_limits<double>::quiet_NaN();
    m.image_missing = image_missing || previous_missing_;
    m.imu_missing = imu_missing;
    remember(frame, t_imu, std::move(image), image_missing);
    m.inference_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return m;
  }

  void reset() override {
    previous_.reset();
    state_.reset();
    window_.clear();
  }

 private:
  void remember(const FrameInput& frame, TimestampNs t_imu, cv::Mat image, bool missing) {
    previous_ = std::move(image);
    previous_missing_ = missing;
    previous_t_cam_ = frame.t_ns;
    previous_t_imu_ = t_imu;
    // Samples at or before this frame belong to windows already used.
    imu_.erase(std::remove_if(imu_.begin(), imu_.end(), [t_imu](const ImuSample& s) { return s.t_ns <= t_imu; }),
               imu_.end());
  }

  LoadedModel model_;
  LearnedFrontendOptions options_;
  std::vector<ImuSample> imu_;
  std::optional<cv::Mat> previous_;
  bool previous_missing_ = false;
  TimestampNs previous_t_cam_ = 0;
  TimestampNs previous_t_imu_ = 0;
  std::optional<LstmState> state_;
  std::deque<torch::Tensor> window_;
};

}  // namespace

std::unique_ptr<RelativePoseSource> loadLearnedFrontend(const std::filesystem::path& model_file,
                                                        const LearnedFrontendOptions& options) {
  return std::make_unique<LearnedFrontend>(loadModel(model_file), options);
}

ModelInfo describeModel(const std::filesystem::path& model_file) {
  const LoadedModel model = loadModel(model_file);
  ModelInfo info;
  info.format_version = model.format_version;
  info.config = model.config;
  info.parameter_count = model.parameter_count;
  return info;
}

}  // namespace ssf::learned
