// Flow pretraining of the visual encoder (issue 8 item 3): the FlowNetS decoder's
// shapes, the multi-scale EPE loss against hand-computed values, flow resizing, a
// pretraining round that lowers the EPE, and the encoder file (round trip into the
// network, mismatches and corruption as InputError).
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "checkpoint.h"
#include "encoder_checkpoint.h"
#include "flow_data.h"
#include "flow_decoder.h"
#include "flow_loss.h"
#include "learned_test_support.h"
#include "network.h"
#include "ssf/core/input_error.h"
#include "ssf/learned/flow_pretraining.h"
#include "ssf/simulator/flow_ground_truth.h"
#include "ssf/simulator/simulation.h"

namespace ssf::learned {
namespace {

class LearnedFlow : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(3);
    torch::set_num_threads(1);
  }
};

/// One second of the MAV profile at 128x64 with exact flow (mav0/flow0), written once.
std::filesystem::path tinyFlowSequence(std::uint64_t seed) {
  const std::filesystem::path dir = ssf::test::makeTempDir("learned_flow") / "mav";
  simulator::SimulationConfig config = simulator::defaultSimulationConfig(simulator::MotionProfile::kMav);
  config.seed = seed;
  config.duration_s = 1.0;
  config.camera.width = 128;
  config.camera.height = 64;
  const simulator::Simulation simulation(config);
  simulator::writeSimulation(simulation, dir);
  simulator::writeFlowSequence(simulation, dir / "mav0" / "flow0");
  return dir;
}

TEST_F(LearnedFlow, DecoderPredictsFlowAtStrides4To64) {
  for (const double multiplier : {1.0 / 16.0, 0.25}) {
    VisualEncoderConfig visual = test::tinyNetwork(FusionVariant::kVisionOnly).visual;
    visual.channel_multiplier = multiplier;
    visual.image_width = 256;
    visual.image_height = 128;
    FlowNetSEncoder encoder(visual);
    FlowNetSDecoder decoder(encoder->channels(), multiplier);
    const auto flows = decoder->forward(encoder->pyramid(torch::zeros({3, 2, 128, 256})));
    ASSERT_EQ(flows.size(), 5u);
    for (std::size_t l = 0; l < flows.size(); ++l) {
      const int64_t stride = int64_t{4} << l;  // flow2 .. flow6
      EXPECT_EQ(flows[l].sizes(), torch::IntArrayRef({3, 2, 128 / stride, 256 / stride})) << "flow" << l + 2;
    }
  }
}

TEST_F(LearnedFlow, MultiscaleEpeMatchesHandComputedValues) {
  // Target [px] on a 2x2 image; pixel (1, 1) is unknown and its flow must not count.
  const torch::Tensor target = torch::tensor({20.f, 0.f, 60.f, 100.f,   // u, rows (0,0) (0,1) / (1,0) (1,1)
                                              0.f, 40.f, 80.f, 100.f})  // v
                                   .view({1, 2, 2, 2});
  const torch::Tensor known = torch::tensor({1.f, 1.f, 1.f, 0.f}).view({1, 1, 2, 2});
  // Full scale (flow / 20): errors 0, |(0, 2)| = 2, |(3, 4)| = 5 -> mean over 3 known = 7/3.
  const torch::Tensor fine = torch::tensor({1.f, 0.f, 0.f, 9.f, 0.f, 0.f, 0.f, 9.f}).view({1, 2, 2, 2});
  // 1x1: known mean ((20 + 0 + 60) / 3, (0 + 40 + 80) / 3) / 20 = (4/3, 2), weight 3/4;
  // prediction off by (0.3, 0.4) -> EPE 0.5.
  const torch::Tensor coarse = torch::tensor({4.f / 3.f + 0.3f, 2.4f}).view({1, 2, 1, 1});
  const torch::Tensor loss = multiscaleEpeLoss({fine, coarse}, target, known, {0.32, 0.08});
  EXPECT_NEAR(loss.item<double>(), 0.32 * 7.0 / 3.0 + 0.08 * 0.5, 1e-6);

  const auto [flow_1x1, weight_1x1] = downsampleFlow(target * known, known, 2);
  EXPECT_NEAR(flow_1x1[0][0][0][0].item<double>(), 80.0 / 3.0, 1e-5);
  EXPECT_NEAR(flow_1x1[0][1][0][0].item<double>(), 40.0, 1e-5);
  EXPECT_NEAR(weight_1x1.item<double>(), 0.75, 1e-7);

  // Full-resolution EPE [px]: the fine prediction * 20 against the target: 0, 40, 100.
  const auto [sum, count] = epeSum(fullResolutionFlow(fine, 2, 2), target, known);
  EXPECT_NEAR(sum, 140.0, 1e-4);
  EXPECT_DOUBLE_EQ(count, 3.0);
}

TEST_F(LearnedFlow, NetworkFlowAveragesKnownPixelsAndScalesToTheNewSize) {
  // 4x4 source -> 2x2: u and v halve. Top-left block: one unknown pixel, the others
  // (4, 2), (8, 2), (0, 2) -> mean (4, 2) -> (2, 1). Top-right: three unknown -> NaN.
  cv::Mat flow(4, 4, CV_32FC2, cv::Vec2f(6.f, -2.f));
  flow.at<cv::Vec2f>(0, 0) = cv::Vec2f(1e10f, 1e10f);
  flow.at<cv::Vec2f>(0, 1) = cv::Vec2f(4.f, 2.f);
  flow.at<cv::Vec2f>(1, 0) = cv::Vec2f(8.f, 2.f);
  flow.at<cv::Vec2f>(1, 1) = cv::Vec2f(0.f, 2.f);
  for (const auto& [y, x] : {std::pair{0, 2}, std::pair{0, 3}, std::pair{1, 3}}) {
    flow.at<cv::Vec2f>(y, x) = cv::Vec2f(std::nanf(""), std::nanf(""));
  }
  VisualEncoderConfig visual;
  visual.image_width = 2;
  visual.image_height = 2;
  const cv::Mat small = toNetworkFlow(flow, visual);
  ASSERT_EQ(small.size(), cv::Size(2, 2));
  EXPECT_NEAR(small.at<cv::Vec2f>(0, 0)[0], 2.f, 1e-5);
  EXPECT_NEAR(small.at<cv::Vec2f>(0, 0)[1], 1.f, 1e-5);
  EXPECT_TRUE(std::isnan(small.at<cv::Vec2f>(0, 1)[0]));
  EXPECT_NEAR(small.at<cv::Vec2f>(1, 1)[0], 3.f, 1e-5);
  EXPECT_NEAR(small.at<cv::Vec2f>(1, 1)[1], -1.f, 1e-5);
}

TEST_F(LearnedFlow, TrainingOnAShiftedTexturePairLowersTheEpe) {
  // A random texture shifted 3 px right and 1 px down: exact flow (3, 1) wherever the
  // source pixel stays inside the image.
  const VisualEncoderConfig visual = test::tinyNetwork(FusionVariant::kVisionOnly).visual;
  const int64_t h = visual.image_height, w = visual.image_width;
  const torch::Tensor texture = torch::rand({1, 1, h + 8, w + 8});
  const torch::Tensor first = texture.slice(2, 4, 4 + h).slice(3, 4, 4 + w);
  const torch::Tensor second = texture.slice(2, 3, 3 + h).slice(3, 1, 1 + w);
  const torch::Tensor images = torch::cat({first, second}, 1) - 0.5;
  torch::Tensor target = torch::zeros({1, 2, h, w});
  target.select(1, 0).fill_(3.0);
  target.select(1, 1).fill_(1.0);
  const torch::Tensor known = torch::ones({1, 1, h, w});
  FlowNetSEncoder encoder(visual);
  FlowNetSDecoder decoder(encoder->channels(), visual.channel_multiplier);
  std::vector<torch::Tensor> parameters = encoder->parameters();
  for (const auto& p : decoder->parameters()) parameters.push_back(p);
  torch::optim::Adam optimizer(parameters, torch::optim::AdamOptions(1e-3));
  auto epe = [&] {
    torch::NoGradGuard no_grad;
    const auto flows = decoder->forward(encoder->pyramid(images));
    const auto [sum, count] = epeSum(fullResolutionFlow(flows.front(), h, w), target, known);
    return sum / count;
  };
  const double before = epe();
  for (int step = 0; step < 60; ++step) {
    optimizer.zero_grad();
    const torch::Tensor loss = multiscaleEpeLoss(decoder->forward(encoder->pyramid(images)), target, known);
    loss.backward();
    optimizer.step();
  }
  const double after = epe();
  EXPECT_LT(after, 0.3 * before) << "before " << before << " px, after " << after << " px";
}

TEST_F(LearnedFlow, PretrainingOnSimulatedFlowWritesAnEncoderThatLowersTheEpe) {
  // Validation on the training folder: 19 pairs teach fitting, not generalization.
  const std::filesystem::path train = tinyFlowSequence(11);
  const FlowSequence sequence(train, test::tinyNetwork(FusionVariant::kVisionOnly).visual);
  EXPECT_GE(sequence.pairCount(), 19u);  // 1 s at 20 Hz
  {
    // Mirroring: images flipped left-right, flow flipped with u negated, and the cached
    // pair (and pair 1, which shares frame 1) left as it was.
    FlowBatch plain, mirrored, again, next_before, next_after;
    sequence.appendPair(1, false, next_before);
    sequence.appendPair(0, false, plain);
    sequence.appendPair(0, true, mirrored);
    sequence.appendPair(0, false, again);
    sequence.appendPair(1, false, next_after);
    EXPECT_EQ(plain.images, again.images);
    EXPECT_EQ(plain.flow, again.flow);
    EXPECT_EQ(next_before.images, next_after.images);
    const int w = 128, h = 64;
    int mismatches = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int p = y * w + x, q = y * w + (w - 1 - x);
        mismatches += mirrored.images[p] != plain.images[q];
        mismatches += mirrored.images[w * h + p] != plain.images[w * h + q];
        mismatches += mirrored.flow[p] != -plain.flow[q];
        mismatches += mirrored.flow[w * h + p] != plain.flow[w * h + q];
        mismatches += mirrored.known[p] != plain.known[q];
      }
    }
    EXPECT_EQ(mismatches, 0);
  }

  FlowPretrainRequest request;
  request.config.network = test::tinyNetwork(FusionVariant::kVisionOnly);
  request.config.training.epochs = 8;
  request.config.training.threads = 1;
  request.config.training.learning_rate = 2e-3;
  request.train_data = {train};
  request.val_data = {train};
  request.output = ssf::test::makeTempDir("learned_flow_out") / "encoder.pt";
  request.batch_pairs = 4;
  const FlowPretrainResult result = pretrainEncoderOnFlow(request);
  ASSERT_EQ(result.history.size(), 8u);
  EXPECT_EQ(result.train_pairs, sequence.pairCount());
  EXPECT_GT(result.val_zero_flow_epe_px, 0.1);
  EXPECT_LT(result.history.back().train_epe_px, result.history.front().train_epe_px);
  EXPECT_LT(result.best_val_epe_px, 0.8 * result.val_zero_flow_epe_px);
  EXPECT_TRUE(std::filesystem::exists(request.output));
  std::ifstream curve(result.curve_csv);
  std::string header;
  std::getline(curve, header);
  EXPECT_EQ(header, flowCurveCsvHeader());
  const PretrainedEncoder pretrained = loadEncoderFile(request.output);
  EXPECT_EQ(pretrained.tensors.size(), 18u);  // nine convs, weight + bias
  EXPECT_NE(pretrained.summary.find("validation EPE"), std::string::npos);
}

TEST_F(LearnedFlow, PretrainedEncoderLoadsIntoTheNetworkExactly) {
  const NetworkConfig network = test::tinyNetwork(FusionVariant::kVisionOnly);
  LearnedConfig config;
  config.network = network;
  FlowNetSEncoder encoder(network.visual);
  const std::filesystem::path file = ssf::test::makeTempDir("learned_encoder") / "encoder.pt";
  saveEncoder(file, config, encoder, "test");

  SelectiveFusionNet net(network);
  const torch::Tensor fc_before = net->named_parameters()["visual.fc.weight"].clone();
  initializeVisualEncoder(net, loadEncoderFile(file), file.string());
  auto params = net->named_parameters();
  std::size_t compared = 0;
  for (const auto& p : encoder->named_parameters()) {
    if (p.key().rfind("conv", 0) != 0) continue;
    EXPECT_TRUE(torch::equal(params["visual." + p.key()], p.value())) << p.key();
    ++compared;
  }
  EXPECT_EQ(compared, 18u);
  // The FC is not pretrained (the flow decoder never sees it): left as initialized.
  EXPECT_TRUE(torch::equal(params["visual.fc.weight"], fc_before));

  // Into a bare encoder too.
  FlowNetSEncoder other(network.visual);
  initializeEncoder(other, network.visual, loadEncoderFile(file), file.string());
  EXPECT_TRUE(torch::equal(other->named_parameters()["conv6.weight"], encoder->named_parameters()["conv6.weight"]));
}

TEST_F(LearnedFlow, MismatchedForeignOrCorruptedEncoderFilesAreInputErrors) {
  LearnedConfig config;
  config.network = test::tinyNetwork(FusionVariant::kVisionOnly);
  config.network.visual.channel_multiplier = 1.0 / 8.0;  // twice the widths of the network below
  FlowNetSEncoder wide(config.network.visual);
  const std::filesystem::path dir = ssf::test::makeTempDir("learned_encoder_bad");
  const std::filesystem::path file = dir / "wide.pt";
  saveEncoder(file, config, wide, "wide");

  SelectiveFusionNet net(test::tinyNetwork(FusionVariant::kVisionOnly));
  try {
    initializeVisualEncoder(net, loadEncoderFile(file), file.string());
    FAIL() << "a wider encoder must not load";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.field(), "conv1.weight");
    EXPECT_NE(e.problem().find("[8, 2, 7, 7]"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("[4, 2, 7, 7]"), std::string::npos) << e.what();
  }

  // A selective-fusion model is not an encoder file.
  LearnedConfig model_config;
  model_config.network = test::tinyNetwork(FusionVariant::kVisionOnly);
  const std::filesystem::path model = dir / "model.pt";
  saveModel(model, model_config, net);
  try {
    loadEncoderFile(model);
    FAIL() << "a model file must not load as an encoder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "format");
  }
  EXPECT_THROW(loadEncoderFile(dir / "missing.pt"), InputError);

  // Flipped bytes (the checksum) and a truncated file (the archive).
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&dir](const std::string& name, const std::string& content) {
    std::ofstream out(dir / name, std::ios::binary);
    out << content;
    return dir / name;
  };
  // The middle of the file is the largest tensor's payload (conv6).
  std::string flipped = bytes;
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 16; ++i) flipped[i] = static_cast<char>(~flipped[i]);
  EXPECT_THROW(loadEncoderFile(write("flipped.pt", flipped)), InputError);
  EXPECT_THROW(loadEncoderFile(write("truncated.pt", bytes.substr(0, bytes.size() / 2))), InputError);
}

}  // namespace
}  // namespace ssf::learned
