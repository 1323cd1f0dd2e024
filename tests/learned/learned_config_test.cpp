// Torch-free parts of learned/: YAML config, IMU resampling, training samples.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "learned_test_support.h"
#include "learning_rate_schedule.h"
#include "preprocessing.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"
#include "training_data.h"

namespace ssf::learned {
namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(SSF_SOURCE_DIR) / "config" / "network";

TEST(LearnedConfig, ShippedConfigsParseAndRoundTrip) {
  for (const char* name : {"default.yaml", "paper.yaml"}) {
    const LearnedConfig config = loadLearnedConfig(kConfigDir / name);
    EXPECT_EQ(toYaml(parseLearnedConfig(toYaml(config), "round trip")), toYaml(config)) << name;
  }
  const LearnedConfig paper = loadLearnedConfig(kConfigDir / "paper.yaml");
  EXPECT_EQ(paper.network.visual.image_width, 512);
  EXPECT_DOUBLE_EQ(paper.network.visual.channel_multiplier, 1.0);
  EXPECT_EQ(paper.network.regressor.hidden_size, 512);
  // One recipe for every variant: the camera frame, the per-sequence loss scale, mirroring.
  const LearnedConfig shipped = loadLearnedConfig(kConfigDir / "default.yaml");
  EXPECT_EQ(shipped.network.regressor.bidirectional, false);
  EXPECT_EQ(shipped.network.frame, "camera");
  EXPECT_EQ(shipped.training.loss_scale, "global");
  EXPECT_EQ(shipped.training.mirror_probability, 0.5);
  // A model file written before the key existed was trained in the body frame.
  EXPECT_EQ(parseLearnedConfig("network:\n  visual:\n    color: false\n", "old model").network.frame, "body");
}

TEST(LearnedConfig, BaseFileSuppliesWhatAFileLeavesOut) {
  const LearnedConfig base = loadLearnedConfig(kConfigDir / "default.yaml");
  const std::filesystem::path dir = ssf::test::makeTempDir("learned_base");
  std::ofstream(dir / "vo.yaml") << "base: " << (kConfigDir / "default.yaml").string()
                                 << "\nnetwork:\n  fusion:\n    variant: vo\ntraining:\n  kappa: 4.0\n";
  const LearnedConfig vo = loadLearnedConfig(dir / "vo.yaml");
  EXPECT_EQ(vo.network.fusion.variant, FusionVariant::kVisionOnly);
  EXPECT_EQ(vo.training.kappa, 4.0);
  // Everything else is default.yaml's: put the two differences back and the YAML matches.
  LearnedConfig restored = vo;
  restored.network.fusion.variant = base.network.fusion.variant;
  restored.training.kappa = base.training.kappa;
  EXPECT_EQ(toYaml(restored), toYaml(base));

  std::ofstream(dir / "a.yaml") << "base: b.yaml\ntraining:\n  epochs: 3\n";
  std::ofstream(dir / "b.yaml") << "base: a.yaml\n";
  try {
    loadLearnedConfig(dir / "a.yaml");
    FAIL() << "a cycle of base files must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "c.yaml") << "base: missing.yaml\n";
  EXPECT_THROW(loadLearnedConfig(dir / "c.yaml"), InputError);
  EXPECT_THROW(parseLearnedConfig("base: default.yaml\n", "text"), InputError);
}

TEST(LearnedConfig, BadValuesNameFileLineAndKey) {
  try {
    parseLearnedConfig("network:\n  visual:\n    image_widht: 128\n", "x.yaml");
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "network.visual.image_widht");
  }
  try {
    parseLearnedConfig("network:\n  fusion:\n    variant: medium\n", "x.yaml");
    FAIL() << "bad variant accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "network.fusion.variant");
  }
  EXPECT_THROW(parseLearnedConfig("training:\n  kappa: -1\n", "x.yaml"), InputError);
  EXPECT_THROW(parseLearnedConfig("network:\n  visual:\n    image_width: 100\n", "x.yaml"), InputError);
  EXPECT_THROW(parseLearnedConfig("training:\n  epochs: many\n", "x.yaml"), InputError);
  try {
    parseLearnedConfig("training:\n  lr_schedule: cosine\n  learning_rate: 0.001\n  learning_rate_final: 0.01\n",
                       "x.yaml");
    FAIL() << "a cosine schedule that rises was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "training.learning_rate_final");
  }
}

TEST(LearningRateSchedule, CosineRunsFromTheStartRateToTheFinalRate) {
  TrainingConfig t;
  t.learning_rate = 1e-3;
  t.learning_rate_final = 1e-5;
  t.lr_schedule = "constant";
  EXPECT_DOUBLE_EQ(learningRateAt(t, 0, 101), 1e-3);
  EXPECT_DOUBLE_EQ(learningRateAt(t, 100, 101), 1e-3);
  t.lr_schedule = "cosine";
  EXPECT_DOUBLE_EQ(learningRateAt(t, 0, 101), 1e-3);
  EXPECT_DOUBLE_EQ(learningRateAt(t, 100, 101), 1e-5);
  // Half way: cos(pi/2) = 0, the mean of the two rates; a quarter: (1 + cos(pi/4)) / 2.
  EXPECT_NEAR(learningRateAt(t, 50, 101), 0.5 * (1e-3 + 1e-5), 1e-15);
  EXPECT_NEAR(learningRateAt(t, 25, 101), 1e-5 + (1e-3 - 1e-5) * 0.5 * (1.0 + std::sqrt(0.5)), 1e-15);
  // Monotone, and past the end it stays at the final rate.
  for (std::size_t k = 1; k < 101; ++k) EXPECT_LE(learningRateAt(t, k, 101), learningRateAt(t, k - 1, 101));
  EXPECT_DOUBLE_EQ(learningRateAt(t, 500, 101), 1e-5);
}

TEST(ImuResampling, InterpolatesLinearlyAtEvenlySpacedTimes) {
  // gyro x = t [s], accel z = 2 t, samples every 10 ms over (0, 100 ms].
  std::vector<ImuSample> samples;
  for (int i = 0; i <= 12; ++i) {
    ImuSample s;
    s.t_ns = i * 10'000'000LL;
    s.gyro.x() = i * 0.01;
    s.accel.z() = 2 * i * 0.01;
    samples.push_back(s);
  }
  const std::vector<float> w = resampleImuWindow(samples, 0, 100'000'000, 4);
  ASSERT_EQ(w.size(), 4u * kImuChannels);
  for (int i = 0; i < 4; ++i) {
    const double t = 0.025 * (i + 1);  // 25, 50, 75, 100 ms
    EXPECT_NEAR(w[i * kImuChannels + 0], t, 1e-6);
    EXPECT_NEAR(w[i * kImuChannels + 5], 2 * t, 1e-6);
    EXPECT_NEAR(w[i * kImuChannels + 6], 0.1, 1e-7);  // window length channel
  }
  // The sample at t = 0 lies outside (0, 100 ms]: before the first inside sample
  // (10 ms) the value is held, not extrapolated.
  const std::vector<float> early = resampleImuWindow(samples, 0, 20'000'000, 4);
  EXPECT_NEAR(early[0], 0.01, 1e-6);
  EXPECT_NEAR(early[kImuChannels], 0.01, 1e-6);
  EXPECT_NEAR(early[3 * kImuChannels], 0.02, 1e-6);
  // Missing window: zeros at the configured count, length kept.
  const std::vector<float> missing = resampleImuWindow({}, 0, 50'000'000, 3);
  ASSERT_EQ(missing.size(), 3u * kImuChannels);
  EXPECT_FLOAT_EQ(missing[0], 0.0f);
  EXPECT_NEAR(missing[6], 0.05, 1e-7);
}

TEST(TrainingData, TargetsAreGroundTruthRelativePosesInThePreviousBodyFrame) {
  const NetworkConfig network = test::tinyNetwork(FusionVariant::kSoft);
  const TrainingSequence sequence(test::tinySequence(), network);
  const Sequence raw = readDataset(test::tinySequence());
  ASSERT_EQ(sequence.frameCount(), raw.cameras[0].frames.size());
  Batch batch;
  batch.length = 3;
  sequence.appendSubsequence(5, 3, nullptr, false, batch);
  batch.batch = 1;
  ASSERT_EQ(batch.images.size(), 3u * 2 * 64 * 128);
  ASSERT_EQ(batch.imu.size(), 3u * 5 * kImuChannels);
  // Independent reference: ground-truth states stamped exactly at the frame times (IMU clock).
  const TimestampNs td = raw.cameras[0].calibration.time_offset_ns;
  auto gtAt = [&](TimestampNs t) -> std::optional<SE3> {
    for (const auto& s : raw.ground_truth) if (s.t_ns == t) return s.T_W_B;
    return std::nullopt;
  };
  int checked = 0;
  for (int i = 0; i < 3; ++i) {
    const auto a = gtAt(raw.cameras[0].frames[5 + i].t_ns + td);
    const auto b = gtAt(raw.cameras[0].frames[6 + i].t_ns + td);
    if (!a || !b) continue;
    const SE3 T = a->inverse() * *b;
    const Eigen::Vector3d r = so3::log(T.rotation());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(batch.targets[i * 6 + c], T.translation()[c], 1e-6);
      EXPECT_NEAR(batch.targets[i * 6 + 3 + c], r[c], 1e-6);
    }
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no ground truth at frame times to compare with";
  // The current frame of pair i is the previous frame of pair i + 1.
  const std::size_t plane = 64 * 128;
  EXPECT_TRUE(std::equal(batch.images.begin() + plane, batch.images.begin() + 2 * plane,
                         batch.images.begin() + 2 * plane));
}

TEST(TrainingData, DegradedViewFlagsMissingInputsWithZeros) {
  const NetworkConfig network = test::tinyNetwork(FusionVariant::kSoft);
  const TrainingSequence sequence(test::tinySequence(), network);
  DegradationConfig config = degradationPreset("none");
  config.missing_image.event.probability = 1.0;
  config.missing_imu.event.probability = 1.0;
  const auto view = sequence.degradedView(config);
  Batch batch;
  batch.length = 2;
  sequence.appendSubsequence(3, 2, view.get(), false, batch);
  EXPECT_TRUE(batch.image_missing[0] && batch.imu_missing[0]);
  EXPECT_TRUE(std::all_of(batch.images.begin(), batch.images.end(), [](std::uint8_t v) { return v == 0; }));
  for (std::size_t i = 0; i < batch.imu.size(); ++i) {
    if (i % kImuChannels != 6) {
      EXPECT_EQ(batch.imu[i], 0.0f);
    }
  }
}

}  // namespace
}  // namespace ssf::learned
