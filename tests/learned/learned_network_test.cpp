// The selective-fusion network: shapes, gradients (through the Gumbel straight-through
// path too), mask ranges, determinism, overfitting, checkpoints, streaming inference.
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "checkpoint.h"
#include "learned_test_support.h"
#include "mirror_augmentation.h"
#include "network.h"
#include "network_frame.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"
#include "ssf/learned/learned_frontend.h"
#include "training_data.h"

namespace ssf::learned {
namespace {

const FusionVariant kVariants[] = {FusionVariant::kVisionOnly, FusionVariant::kDirect, FusionVariant::kSoft,
                                   FusionVariant::kHard};

struct Inputs {
  torch::Tensor images, imu;
};

Inputs randomInputs(const NetworkConfig& n, int64_t b, int64_t l) {
  return {torch::randint(0, 256, {b, l, 2 * n.imageChannels(), n.visual.image_height, n.visual.image_width})
              .to(torch::kFloat32),
          torch::randn({b, l, n.inertial.window_samples, 7})};
}

class LearnedNetwork : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(3);
    torch::set_num_threads(1);
  }
};

TEST_F(LearnedNetwork, ShapesEndToEnd) {
  for (FusionVariant v : kVariants) {
    const NetworkConfig n = test::tinyNetwork(v);
    SelectiveFusionNet net(n);
    const Inputs in = randomInputs(n, 2, 3);
    const Prediction p = net->forward(in.images, in.imu, 1.0, MaskMode::kStochastic);
    const int64_t d = 16 + (v == FusionVariant::kVisionOnly ? 0 : 16);
    EXPECT_EQ(p.pose.sizes(), torch::IntArrayRef({2, 3, 6})) << toString(v);
    EXPECT_EQ(p.logvar.sizes(), torch::IntArrayRef({2, 3, 6}));
    EXPECT_EQ(p.mask.sizes(), torch::IntArrayRef({2, 3, d}));
  }
  // The encoder's pyramid (for a flow decoder): strides 2..64, FlowNetS widths x 1/16.
  FlowNetSEncoder encoder(test::tinyNetwork(FusionVariant::kSoft).visual);
  const auto levels = encoder->pyramid(torch::zeros({1, 2, 64, 128}));
  ASSERT_EQ(levels.size(), 6u);
  const int64_t channels[] = {4, 8, 16, 32, 32, 64};
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const int64_t stride = int64_t{2} << i;
    EXPECT_EQ(levels[i].sizes(), torch::IntArrayRef({1, channels[i], 64 / stride, 128 / stride})) << i;
  }
}

TEST_F(LearnedNetwork, GradientsReachEveryParameter) {
  for (FusionVariant v : kVariants) {
    const NetworkConfig n = test::tinyNetwork(v);
    SelectiveFusionNet net(n);
    net->train();
    const Inputs in = randomInputs(n, 2, 3);
    const Prediction p = net->forward(in.images, in.imu, 0.7, MaskMode::kStochastic);
    (p.pose.pow(2).sum() + p.logvar.sum()).backward();
    for (const auto& param : net->named_parameters()) {
      ASSERT_TRUE(param.value().grad().defined()) << toString(v) << " " << param.key();
      EXPECT_GT(param.value().grad().abs().sum().item<double>(), 0.0) << toString(v) << " " << param.key();
    }
  }
}

TEST_F(LearnedNetwork, GumbelStraightThroughIsOneHotForwardAndSoftBackward) {
  const torch::Tensor logits = torch::randn({50, 2}, torch::requires_grad());
  const torch::Tensor sample = gumbelSoftmaxStraightThrough(logits, 0.5);
  EXPECT_TRUE(torch::equal(sample.sum(-1), torch::ones({50})));
  EXPECT_TRUE(torch::equal((sample == 0) | (sample == 1), torch::ones({50, 2}, torch::kBool)));
  (sample.select(-1, 0) * torch::arange(50)).sum().backward();
  EXPECT_GT(logits.grad().abs().sum().item<double>(), 0.0);
}

TEST_F(LearnedNetwork, SoftMasksInUnitIntervalHardMasksBinary) {
  {
    SelectiveFusionNet net(test::tinyNetwork(FusionVariant::kSoft));
    const Inputs in = randomInputs(net->config(), 4, 3);
    const torch::Tensor mask = net->forward(in.images, in.imu, 1.0, MaskMode::kStochastic).mask;
    EXPECT_GE(mask.min().item<double>(), 0.0);
    EXPECT_LE(mask.max().item<double>(), 1.0);
    EXPECT_GT((mask.max() - mask.min()).item<double>(), 1e-3);  // not a constant
  }
  SelectiveFusionNet net(test::tinyNetwork(FusionVariant::kHard));
  const Inputs in = randomInputs(net->config(), 4, 3);
  for (MaskMode mode : {MaskMode::kStochastic, MaskMode::kDeterministic}) {
    const torch::Tensor mask = net->forward(in.images, in.imu, 0.5, mode).mask;
    EXPECT_TRUE(torch::equal((mask == 0) | (mask == 1), torch::ones_like(mask, torch::kBool)));
    const double kept = mask.mean().item<double>();
    EXPECT_GT(kept, 0.0);
    EXPECT_LT(kept, 1.0);
  }
}

TEST_F(LearnedNetwork, TestTimeHardMasksAreDeterministic) {
  SelectiveFusionNet net(test::tinyNetwork(FusionVariant::kHard));
  net->eval();
  const Inputs in = randomInputs(net->config(), 2, 4);
  torch::NoGradGuard no_grad;
  torch::manual_seed(10);
  const Prediction a = net->forward(in.images, in.imu, 0.5, MaskMode::kDeterministic);
  torch::manual_seed(11);
  const Prediction b = net->forward(in.images, in.imu, 0.5, MaskMode::kDeterministic);
  EXPECT_TRUE(torch::equal(a.mask, b.mask));
  EXPECT_TRUE(torch::equal(a.pose, b.pose));
  // The stochastic mode really draws noise (so the comparison above could fail).
  const Prediction c = net->forward(in.images, in.imu, 0.5, MaskMode::kStochastic);
  const Prediction d = net->forward(in.images, in.imu, 0.5, MaskMode::kStochastic);
  EXPECT_FALSE(torch::equal(c.mask, d.mask));
}

TEST_F(LearnedNetwork, OverfittingATinySequenceLowersTheLossTenfold) {
  // Wider than tinyNetwork so 8 pairs can be memorized in a few hundred steps.
  NetworkConfig n = test::tinyNetwork(FusionVariant::kDirect);
  n.visual.feature_size = 32;
  n.inertial.fc_size = 32;
  n.inertial.hidden_size = 32;
  n.regressor.hidden_size = 64;
  n.regressor.layers = 1;
  std::vector<std::unique_ptr<TrainingSequence>> sequences;
  sequences.push_back(std::make_unique<TrainingSequence>(test::tinySequence(), n));
  const Normalization norm = computeNormalization(sequences);
  SelectiveFusionNet net(n);
  auto vec = [](const auto& a) { return torch::tensor(std::vector<float>(a.begin(), a.end())); };
  net->setNormalization(vec(norm.imu_mean), vec(norm.imu_std), vec(norm.target_mean), vec(norm.target_std));
  Batch batch;
  batch.length = 4;
  for (std::size_t k0 : {10u, 25u}) {
    sequences[0]->appendSubsequence(k0, 4, nullptr, false, batch);
    ++batch.batch;
  }
  const torch::Tensor images =
      torch::from_blob(batch.images.data(), {2, 4, 2, 64, 128}, torch::kUInt8).to(torch::kFloat32);
  const torch::Tensor imu = torch::from_blob(batch.imu.data(), {2, 4, 5, 7}, torch::kFloat32).clone();
  const torch::Tensor targets =
      net->normalizeTargets(torch::from_blob(batch.targets.data(), {2, 4, 6}, torch::kFloat32).clone());
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-2));
  net->train();
  auto loss = [&] { return (net->forward(images, imu, 1.0, MaskMode::kStochastic).pose - targets).pow(2).mean(); };
  const double initial = loss().item<double>();
  double final_loss = initial;
  for (int step = 0; step < 500 && final_loss > initial / 20; ++step) {
    adam.zero_grad();
    const torch::Tensor l = loss();
    l.backward();
    torch::nn::utils::clip_grad_norm_(net->parameters(), 5.0);
    adam.step();
    final_loss = l.item<double>();
  }
  EXPECT_LT(final_loss, initial / 10.0) << "initial " << initial;
}

LearnedConfig configFor(FusionVariant v) {
  LearnedConfig c;
  c.network = test::tinyNetwork(v);
  return c;
}

/// A net with non-trivial normalization, so the round trip covers the buffers.
SelectiveFusionNet randomNet(const LearnedConfig& config) {
  SelectiveFusionNet net(config.network);
  net->setNormalization(torch::rand({7}), torch::rand({7}) + 0.5, torch::rand({6}), torch::rand({6}) + 0.1);
  net->eval();
  return net;
}

TEST_F(LearnedNetwork, CheckpointRoundTripIsBitIdentical) {
  const auto dir = ssf::test::makeTempDir("learned_ckpt");
  for (FusionVariant v : kVariants) {
    const LearnedConfig config = configFor(v);
    SelectiveFusionNet net = randomNet(config);
    saveModel(dir / "m.pt", config, net);
    LoadedModel loaded = loadModel(dir / "m.pt");
    EXPECT_EQ(toYaml(loaded.config), toYaml(config));
    EXPECT_EQ(loaded.format_version, kModelFormatVersion);
    const Inputs in = randomInputs(config.network, 2, 3);
    torch::NoGradGuard no_grad;
    const Prediction a = net->forward(in.images, in.imu, 0.5, MaskMode::kDeterministic);
    const Prediction b = loaded.net->forward(in.images, in.imu, 0.5, MaskMode::kDeterministic);
    EXPECT_TRUE(torch::equal(a.pose, b.pose)) << toString(v);
    EXPECT_TRUE(torch::equal(a.logvar, b.logvar));
    EXPECT_TRUE(torch::equal(a.mask, b.mask));
    EXPECT_TRUE(torch::equal(net->denormalizePose(a.pose), loaded.net->denormalizePose(b.pose)));
  }
  const ModelInfo info = describeModel(dir / "m.pt");
  EXPECT_EQ(info.config.network.fusion.variant, FusionVariant::kHard);
  EXPECT_GT(info.parameter_count, 1000);
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

TEST_F(LearnedNetwork, CorruptedTruncatedOrMismatchedFilesAreInputErrors) {
  const auto dir = ssf::test::makeTempDir("learned_bad");
  const LearnedConfig config = configFor(FusionVariant::kSoft);
  SelectiveFusionNet net = randomNet(config);
  saveModel(dir / "good.pt", config, net);
  const std::string bytes = readBytes(dir / "good.pt");

  writeBytes(dir / "truncated.pt", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(loadModel(dir / "truncated.pt"), InputError);
  EXPECT_THROW(loadLearnedFrontend(dir / "truncated.pt"), InputError);

  // Flip bytes inside the largest tensor's payload (the middle of the file is weights).
  std::string flipped = bytes;
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 16; ++i) flipped[i] = static_cast<char>(~flipped[i]);
  writeBytes(dir / "flipped.pt", flipped);
  EXPECT_THROW(loadModel(dir / "flipped.pt"), InputError);

  writeBytes(dir / "garbage.pt", "not a model at all");
  EXPECT_THROW(loadModel(dir / "garbage.pt"), InputError);
  EXPECT_THROW(loadModel(dir / "absent.pt"), InputError);

  // Weights of one config under the header of another: shape mismatch, named.
  LearnedConfig other = config;
  other.network.regressor.hidden_size = 24;
  saveModel(dir / "mismatch.pt", other, net);
  try {
    loadModel(dir / "mismatch.pt");
    FAIL() << "mismatched file loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("regressor"), std::string::npos) << e.what();
  }
}

// In both network frames: a camera-frame model's streamed body motions, taken back to the
// camera frame, are the batch path's outputs (the training data's frame).
TEST_F(LearnedNetwork, StreamingFrontendMatchesTheBatchForwardAndFlagsMissingInputs) {
  for (const char* network_frame : {"body", "camera"}) {
  SCOPED_TRACE(network_frame);
  const auto dir = ssf::test::makeTempDir(std::string("learned_stream_") + network_frame);
  LearnedConfig config = configFor(FusionVariant::kHard);
  config.network.frame = network_frame;
  std::vector<std::unique_ptr<TrainingSequence>> sequences;
  sequences.push_back(std::make_unique<TrainingSequence>(test::tinySequence(), config.network));
  SelectiveFusionNet net = randomNet(config);
  saveModel(dir / "m.pt", config, net);

  const Sequence raw = readDataset(test::tinySequence());
  const CameraStream& cam = raw.cameras[0];
  LearnedFrontendOptions options;
  options.time_offset_ns = cam.calibration.time_offset_ns;
  options.T_B_C = cam.calibration.T_B_C;
  options.T_B_I = raw.imu_calibration.T_B_I;
  const NetworkFrame frame_of_network(network_frame, options.T_B_C, options.T_B_I);
  auto frontend = loadLearnedFrontend(dir / "m.pt", options);
  EXPECT_EQ(frontend->name(), "learned-hard");

  const int pairs = 6;
  std::vector<RelativePoseMeasurement> streamed;
  std::size_t next_imu = 0;
  for (int k = 0; k <= pairs; ++k) {
    const TimestampNs t_imu = cam.frames[k].t_ns + options.time_offset_ns;
    while (next_imu < raw.imu.size() && raw.imu[next_imu].t_ns <= t_imu) frontend->feedImu(raw.imu[next_imu++]);
    auto pixels = std::make_shared<cv::Mat>(cam.loadImage(k));
    FrameInput frame;
    frame.t_ns = cam.frames[k].t_ns;
    frame.index = k;
    frame.image = {pixels->cols, pixels->rows, 1, pixels->step[0], pixels->data, pixels};
    const auto m = frontend->feedFrame(frame);
    EXPECT_EQ(m.has_value(), k > 0);
    if (m) streamed.push_back(*m);
  }
  // Reference: the same pairs through the batch path (carried LSTM state == one sequence).
  Batch batch;
  batch.length = pairs;
  batch.batch = 1;
  sequences[0]->appendSubsequence(0, pairs, nullptr, false, batch);
  const auto& n = config.network;
  const torch::Tensor images =
      torch::from_blob(batch.images.data(), {1, pairs, 2, n.visual.image_height, n.visual.image_width}, torch::kUInt8)
          .to(torch::kFloat32);
  const torch::Tensor imu =
      torch::from_blob(batch.imu.data(), {1, pairs, n.inertial.window_samples, 7}, torch::kFloat32).clone();
  torch::NoGradGuard no_grad;
  const torch::Tensor pose =
      net->denormalizePose(net->forward(images, imu, 0.5, MaskMode::kDeterministic).pose).to(torch::kFloat64);
  for (int i = 0; i < pairs; ++i) {
    const std::array<float, 6> xi = frame_of_network.targetOf(streamed[i].T_prev_curr);
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(xi[c], pose[0][i][c].item<double>(), 1e-5) << i << " " << c;
    EXPECT_TRUE(streamed[i].has_predicted_variance);
    EXPECT_GT(streamed[i].variance.minCoeff(), 0.0);
    EXPECT_GE(streamed[i].visual_selection, 0.0);
    EXPECT_LE(streamed[i].inertial_selection, 1.0);
    EXPECT_FALSE(streamed[i].image_missing || streamed[i].imu_missing);
  }
  // A missing image and then a frame with no IMU since the last one.
  FrameInput missing;
  missing.t_ns = cam.frames[pairs + 1].t_ns;
  const auto m1 = frontend->feedFrame(missing);
  ASSERT_TRUE(m1);
  EXPECT_TRUE(m1->image_missing);
  FrameInput after;
  after.t_ns = cam.frames[pairs + 2].t_ns;
  auto pixels = std::make_shared<cv::Mat>(cam.loadImage(pairs + 2));
  after.image = {pixels->cols, pixels->rows, 1, pixels->step[0], pixels->data, pixels};
  const auto m2 = frontend->feedFrame(after);
  ASSERT_TRUE(m2);
  EXPECT_TRUE(m2->image_missing);  // the previous frame of the pair was missing
  EXPECT_TRUE(m2->imu_missing);    // no samples were fed for either window
  EXPECT_TRUE(m2->T_prev_curr.translation().allFinite());
  }
}

// A model trained with mirrored samples streams each pair beside its mirror and averages
// them, so the stream of the mirrored world gives exactly the mirrored answers. A random
// network is not equivariant by itself, which the run without averaging shows.
TEST_F(LearnedNetwork, MirrorAveragingIsExactlyMirrorEquivariant) {
  for (const char* network_frame : {"body", "camera"}) {
  SCOPED_TRACE(network_frame);
  const auto dir = ssf::test::makeTempDir(std::string("learned_mirror_") + network_frame);
  LearnedConfig config = configFor(FusionVariant::kSoft);
  config.network.frame = network_frame;
  config.training.mirror_probability = 0.5;
  SelectiveFusionNet net = randomNet(config);
  saveModel(dir / "m.pt", config, net);
  const Sequence raw = readDataset(test::tinySequence());
  const CameraStream& cam = raw.cameras[0];
  const MirrorAugmentation mirror(cam.calibration.T_B_C, raw.imu_calibration.T_B_I);

  auto run = [&](bool mirrored_world, std::optional<bool> averaging) {
    LearnedFrontendOptions options;
    options.time_offset_ns = cam.calibration.time_offset_ns;
    options.T_B_C = cam.calibration.T_B_C;
    options.T_B_I = raw.imu_calibration.T_B_I;
    options.mirror_averaging = averaging;
    auto frontend = loadLearnedFrontend(dir / "m.pt", options);
    std::vector<std::array<float, 6>> out;
    std::size_t next_imu = 0;
    for (int k = 0; k <= 5; ++k) {
      const TimestampNs t_imu = cam.frames[k].t_ns + options.time_offset_ns;
      for (; next_imu < raw.imu.size() && raw.imu[next_imu].t_ns <= t_imu; ++next_imu) {
        ImuSample sample = raw.imu[next_imu];
        if (mirrored_world) {
          std::vector<float> v = {float(sample.gyro.x()),  float(sample.gyro.y()),  float(sample.gyro.z()),
                                  float(sample.accel.x()), float(sample.accel.y()), float(sample.accel.z()), 0.f};
          mirror.mirrorImuWindow(v, 7);
          sample.gyro = Eigen::Vector3d(v[0], v[1], v[2]);
          sample.accel = Eigen::Vector3d(v[3], v[4], v[5]);
        }
        frontend->feedImu(sample);
      }
      auto pixels = std::make_shared<cv::Mat>(cam.loadImage(k));
      if (mirrored_world) cv::flip(cam.loadImage(k), *pixels, 1);
      FrameInput frame;
      frame.t_ns = cam.frames[k].t_ns;
      frame.index = k;
      frame.image = {pixels->cols, pixels->rows, 1, pixels->step[0], pixels->data, pixels};
      if (const auto m = frontend->feedFrame(frame)) {
        const Eigen::Vector3d t = m->T_prev_curr.translation(), r = so3::log(m->T_prev_curr.rotation());
        out.push_back({float(t.x()), float(t.y()), float(t.z()), float(r.x()), float(r.y()), float(r.z())});
      }
    }
    return out;
  };
  const auto world = run(false, std::nullopt), mirrored = run(true, std::nullopt);
  const auto world_plain = run(false, false), mirrored_plain = run(true, false);
  ASSERT_EQ(world.size(), 5u);
  double plain_asymmetry = 0.0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const std::array<float, 6> expected = mirror.mirrorTarget(world[i]);
    const std::array<float, 6> expected_plain = mirror.mirrorTarget(world_plain[i]);
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(mirrored[i][c], expected[c], 2e-5) << i << " " << c;
      plain_asymmetry = std::max(plain_asymmetry, double(std::abs(mirrored_plain[i][c] - expected_plain[c])));
    }
  }
  EXPECT_GT(plain_asymmetry, 1e-3);
  }
}

}  // namespace
}  // namespace ssf::learned
