// LearnedFrontend: the network behind RelativePoseSource (see learned_frontend.h).
#include "ssf/learned/learned_frontend.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>

#include <opencv2/core/mat.hpp>
#include <torch/torch.h>

#include "checkpoint.h"
#include "network.h"
#include "network_frame.h"
#include "preprocessing.h"
#include "torch_device.h"
#include "ssf/core/so3.h"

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
      : model_(std::move(model)),
        options_(options),
        frame_(model_.config.network.frame, options.T_B_C, options.T_B_I),
        mirror_averaging_(options.mirror_averaging.value_or(model_.config.training.mirror_probability > 0.0)),
        device_(torchDevice(options.device)) {
    torch::set_num_threads(std::max(1, options.threads));
    if (!options.deterministic_masks) torch::manual_seed(options.seed);
    model_.net->to(device_);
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
    frame_.imuWindowToNetwork(imu, kImuChannels);

    torch::NoGradGuard no_grad;
    torch::Tensor pair = torch::cat({planes(*previous_), planes(image)}, 1);
    torch::Tensor imu_tensor =
        torch::from_blob(imu.data(), {1, network.inertial.window_samples, kImuChannels}, torch::kFloat32);
    std::vector<float> imu_mirrored;
    if (mirror_averaging_) {  // row 1 of the batch: the mirrored stream
      imu_mirrored = imu;
      frame_.mirror().mirrorImuWindow(imu_mirrored, kImuChannels);
      pair = torch::cat({pair, pair.flip({3})}, 0);
      imu_tensor = torch::cat(
          {imu_tensor, torch::from_blob(imu_mirrored.data(), {1, network.inertial.window_samples, kImuChannels},
                                        torch::kFloat32)},
          0);
    }
    const MaskMode mode = options_.deterministic_masks ? MaskMode::kDeterministic : MaskMode::kStochastic;
    // Inputs go to the network's device; the LSTM state and the window stay there.
    auto [fused, mask] =
        model_.net->encodePairs(pair.to(device_), imu_tensor.to(device_), network.fusion.temperature_end, mode);
    mask = mask.to(torch::kCPU);
    torch::Tensor pose, logvar;
    const bool carry = !network.regressor.bidirectional && network.regressor.streaming == "carry";
    if (carry) {
      auto [p, lv, state] = model_.net->regress(fused.unsqueeze(1), state_);
      state_ = state;
      pose = p.select(1, 0);
      logvar = lv.select(1, 0);
    } else {
      window_.push_back(fused);
      while (static_cast<int>(window_.size()) > network.regressor.window) window_.pop_front();
      const torch::Tensor sequence = torch::stack(std::vector<torch::Tensor>(window_.begin(), window_.end()), 1);
      auto [p, lv, state] = model_.net->regress(sequence);
      pose = p.select(1, p.size(1) - 1);
      logvar = lv.select(1, lv.size(1) - 1);
    }
    // [B, 6] in physical units, B = 1 or 2 (mirror averaging).
    const torch::Tensor physical = model_.net->denormalizePose(pose).to(torch::kCPU, torch::kFloat64).contiguous();
    const torch::Tensor variances = (torch::exp(logvar.clamp(-30.0, 30.0)) * model_.net->targetStd().pow(2))
                                        .to(torch::kCPU, torch::kFloat64)
                                        .contiguous();
    std::array<double, 6> v{}, var{};
    for (int i = 0; i < 6; ++i) {
      v[i] = physical[0][i].item<double>();
      var[i] = variances[0][i].item<double>();
    }
    if (mirror_averaging_) averageWithMirrored(physical[1], variances[1], v, var);

    RelativePoseMeasurement m;
    m.t_prev_ns = previous_t_cam_;
    m.t_curr_ns = frame.t_ns;
    m.index = frame.index;
    m.T_prev_curr = frame_.bodyMotionOf(v);
    const std::array<double, 6> body_var = frame_.bodyVariancesOf(var);
    for (int i = 0; i < 6; ++i) m.variance[i] = body_var[i];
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

  /// v, var (network frame) := the mean of the stream's answer and the mirrored stream's answer mapped back
  /// (MirrorAugmentation::meanWithMirrored). The variance is the mean of the two, each mapped
  /// per axis through the reflection's squared entries: the two answers are strongly
  /// correlated, so their mean is not taken as tighter than either.
  void averageWithMirrored(const torch::Tensor& pose, const torch::Tensor& variance, std::array<double, 6>& v,
                           std::array<double, 6>& var) const {
    auto poseOf = [](const double* x) {
      return SE3(so3::expQuat(Eigen::Vector3d(x[3], x[4], x[5])), Eigen::Vector3d(x[0], x[1], x[2]));
    };
    std::array<double, 6> mirrored{};
    for (int i = 0; i < 6; ++i) mirrored[i] = pose[i].item<double>();
    const SE3 mean = frame_.mirror().meanWithMirrored(poseOf(v.data()), poseOf(mirrored.data()));
    const Eigen::Vector3d r = so3::log(mean.rotation());
    for (int i = 0; i < 3; ++i) {
      v[i] = mean.translation()[i];
      v[3 + i] = r[i];
    }
    const Eigen::Matrix3d squared = frame_.mirror().bodyReflection().cwiseAbs2();
    for (int block = 0; block < 6; block += 3) {
      const Eigen::Vector3d mirrored_var(variance[block].item<double>(), variance[block + 1].item<double>(),
                                         variance[block + 2].item<double>());
      const Eigen::Vector3d back_var = squared * mirrored_var;
      for (int i = 0; i < 3; ++i) var[block + i] = 0.5 * (var[block + i] + back_var[i]);
    }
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
  NetworkFrame frame_;  ///< network frame <-> body, and the mirror in the network frame
  bool mirror_averaging_ = false;
  torch::Device device_;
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
