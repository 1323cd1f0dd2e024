// The on-the-fly view: missing frames gone, estimator and network views of missing
// data, identical bytes and labels whatever the thread count, seeds that matter.
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ssf/degradations/degraded_sequence.h"
#include "ssf/degradations/imu_degradations.h"
#include "test_data.h"
#include "test_images.h"

namespace ssf {
namespace {

constexpr TimestampNs kT0 = 2'000'000'000'000;

// A small stereo sequence (two cameras, same times) with PNGs on disk.
Sequence smallSequence(std::size_t frames, TimestampNs td = 0) {
  const auto dir = test::makeTempDir("degraded_sequence");
  Sequence seq;
  seq.name = "synthetic";
  seq.root = dir.string();
  for (std::size_t c = 0; c < 2; ++c) {
    CameraStream cam;
    cam.calibration.name = "cam" + std::to_string(c);
    cam.calibration.intrinsics.width = c == 0 ? 128 : 64;
    cam.calibration.intrinsics.height = c == 0 ? 64 : 32;
    cam.calibration.time_offset_ns = td;
    for (std::size_t k = 0; k < frames; ++k) {
      FrameRef f;
      f.t_ns = kT0 + 100'000'000 + static_cast<TimestampNs>(k) * 50'000'000;
      f.image_path = (dir / (cam.calibration.name + "_" + std::to_string(k) + ".png")).string();
      cv::imwrite(f.image_path, test::texturedImage(cam.calibration.intrinsics.width, cam.calibration.intrinsics.height,
                                                    10, 245, 1000 * c + k));
      cam.frames.push_back(f);
    }
    seq.cameras.push_back(cam);
  }
  seq.imu = test::syntheticImu(kT0, 0.2 + 0.05 * static_cast<double>(frames), true);
  return seq;
}

std::string labelsText(const std::vector<FrameLabel>& labels) {
  const auto path = test::makeTempDir("labels_text") / "labels.csv";
  writeLabelsCsv(labels, path);
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::uint8_t>> allImageBytes(const DegradedSequence& d, std::size_t camera,
                                                     unsigned threads) {
  const std::size_t n = d.degraded().cameras[camera].frames.size();
  std::vector<std::vector<std::uint8_t>> bytes(n);
  auto work = [&](unsigned t) {
    // Each thread takes every threads-th frame, from the end, so the load order differs.
    for (std::size_t j = n; j-- > 0;) {
      if (j % threads != t) continue;
      const cv::Mat image = d.loadImage(camera, j);
      bytes[j].assign(image.datastart, image.dataend);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
  for (auto& th : pool) th.join();
  return bytes;
}

TEST(DegradedSequence, MissingImageRemovesExactlyThatFrameInEveryCamera) {
  DegradationConfig config;
  config.seed = 4;
  config.missing_image.event.probability = 0.2;
  const Sequence clean = smallSequence(60);
  const DegradedSequence d(clean, config);
  ASSERT_EQ(d.labels().size(), 60u);
  for (std::size_t c = 0; c < 2; ++c) {
    std::vector<TimestampNs> expected;
    for (std::size_t k = 0; k < 60; ++k) {
      if (!d.labels()[k].has(DegradationKind::kMissingImage)) expected.push_back(clean.cameras[c].frames[k].t_ns);
    }
    ASSERT_EQ(d.degraded().cameras[c].frames.size(), expected.size());
    EXPECT_LT(expected.size(), 57u);  // some frames are gone
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(d.degraded().cameras[c].frames[i].t_ns, expected[i]);
      const std::size_t k = d.cleanFrameIndex(c, i);
      EXPECT_EQ(clean.cameras[c].frames[k].t_ns, expected[i]);
      // No other kind is on: kept pixels are the clean pixels.
      EXPECT_EQ(cv::countNonZero(d.loadImage(c, i) != clean.cameras[c].loadImage(k)), 0);
    }
  }
  // The IMU is untouched by image kinds.
  ASSERT_EQ(d.degraded().imu.size(), clean.imu.size());
  EXPECT_EQ(d.degraded().imu.back().gyro, clean.imu.back().gyro);
}

TEST(DegradedSequence, NetworkSeesZerosAndFlagsWhereEstimatorsSeeNothing) {
  DegradationConfig config;
  config.seed = 6;
  config.missing_image.event.probability = 0.3;
  config.missing_imu.event.probability = 0.3;
  const TimestampNs td = 1'000'000;
  const Sequence clean = smallSequence(40, td);
  const DegradedSequence d(clean, config);
  int missing_images = 0, missing_imu = 0;
  for (std::size_t k = 1; k < 40; ++k) {
    const FrameLabel& label = d.labels()[k];
    const NetworkFrameInput input = d.networkInput(k);
    const TimestampNs start = clean.cameras[0].frames[k - 1].t_ns + td, end = clean.cameras[0].frames[k].t_ns + td;
    const SampleRange clean_window = samplesInWindow(clean.imu, start, end);
    const SampleRange kept_window = samplesInWindow(d.degraded().imu, start, end);
    EXPECT_EQ(input.image.size(), cv::Size(128, 64));
    EXPECT_EQ(input.image_missing, label.has(DegradationKind::kMissingImage));
    EXPECT_EQ(input.imu_missing, label.has(DegradationKind::kMissingImu));
    ASSERT_EQ(input.imu.size(), clean_window.end - clean_window.begin) << "fixed-length window for the network";
    if (input.image_missing) {
      ++missing_images;
      EXPECT_EQ(cv::countNonZero(input.image), 0);
    } else {
      EXPECT_EQ(cv::countNonZero(input.image != clean.cameras[0].loadImage(k)), 0);
    }
    if (input.imu_missing) {
      ++missing_imu;
      EXPECT_EQ(kept_window.end, kept_window.begin) << "estimators get a gap";
      for (std::size_t i = 0; i < input.imu.size(); ++i) {
        EXPECT_EQ(input.imu[i].t_ns, clean.imu[clean_window.begin + i].t_ns);
        EXPECT_TRUE(input.imu[i].gyro.isZero(0.0));
        EXPECT_TRUE(input.imu[i].accel.isZero(0.0));
      }
    } else {
      EXPECT_EQ(kept_window.end - kept_window.begin, input.imu.size());
      EXPECT_EQ(input.imu.front().gyro, clean.imu[clean_window.begin].gyro);
    }
  }
  EXPECT_GT(missing_images, 3);
  EXPECT_GT(missing_imu, 3);
}

TEST(DegradedSequence, SameSeedSameBytesWithOneOrTwoThreadsOtherSeedOtherLabels) {
  DegradationConfig config = degradationPreset("all");
  for (double* p : {&config.occlusion.event.probability, &config.blur_noise.event.probability,
                    &config.missing_image.event.probability, &config.imu_noise_bias.event.probability,
                    &config.missing_imu.event.probability, &config.spatial_misalignment.event.probability,
                    &config.temporal_misalignment.event.probability}) {
    *p = 0.3;
  }
  config.blur_noise.sigma_px = 6.0;
  config.seed = 3;
  const Sequence clean = smallSequence(30);
  const DegradedSequence a(clean, config);
  const DegradedSequence b(clean, config);
  EXPECT_EQ(labelsText(a.labels()), labelsText(b.labels()));
  for (std::size_t c = 0; c < 2; ++c) {
    const auto one = allImageBytes(a, c, 1);
    const auto two = allImageBytes(b, c, 2);
    EXPECT_EQ(one, two) << "camera " << c;
    // The degradations did change some images (so the comparison means something).
    std::size_t changed = 0;
    for (std::size_t i = 0; i < one.size(); ++i) {
      const cv::Mat original = clean.cameras[c].loadImage(a.cleanFrameIndex(c, i));
      changed += std::vector<std::uint8_t>(original.datastart, original.dataend) != one[i];
    }
    EXPECT_GT(changed, 5u);
  }
  ASSERT_EQ(a.degraded().imu.size(), b.degraded().imu.size());
  for (std::size_t i = 0; i < a.degraded().imu.size(); ++i) {
    EXPECT_EQ(a.degraded().imu[i].t_ns, b.degraded().imu[i].t_ns);
    EXPECT_EQ(a.degraded().imu[i].gyro, b.degraded().imu[i].gyro);
    EXPECT_EQ(a.degraded().imu[i].accel, b.degraded().imu[i].accel);
  }
  config.seed = 4;
  const DegradedSequence other(clean, config);
  EXPECT_NE(labelsText(other.labels()), labelsText(a.labels()));
}

TEST(DegradedSequence, SecondCameraGetsTheLabelOfItsFrameScaled) {
  DegradationConfig config;
  config.occlusion.event.probability = 1.0;
  const Sequence clean = smallSequence(5);
  const DegradedSequence d(clean, config);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(d.labelIndexOf(1, i), i);
    // 128x64 reference image -> patch 32x32; the 64x32 camera gets 16x16.
    EXPECT_EQ(cv::countNonZero(d.loadImage(0, i) != clean.cameras[0].loadImage(i)), 32 * 32);
    EXPECT_EQ(cv::countNonZero(d.loadImage(1, i) != clean.cameras[1].loadImage(i)), 16 * 16);
  }
}

}  // namespace
}  // namespace ssf

namespace ssf {
namespace {

TEST(DegradedSequence, RunnerInputKeepsASlotPerFrameAndLoadsDegradedPixels) {
  DegradationConfig config;
  config.seed = 12;
  config.missing_image.event.probability = 0.25;
  config.blur_noise.event.probability = 0.5;
  config.blur_noise.sigma_px = 4.0;
  config.missing_imu.event.probability = 0.25;
  const Sequence clean = smallSequence(30);
  const DegradedSequence d(clean, config);
  const RunnerInput input = d.runnerInput(0);
  ASSERT_EQ(input.frames.size(), 30u);
  EXPECT_EQ(input.imu.size(), d.degraded().imu.size());
  EXPECT_LT(input.imu.size(), clean.imu.size());
  std::size_t kept = 0;
  for (std::size_t k = 0; k < 30; ++k) {
    const FrameSlot& slot = input.frames[k];
    EXPECT_EQ(slot.t_ns, clean.cameras[0].frames[k].t_ns);
    EXPECT_EQ(slot.index, k);
    EXPECT_EQ(slot.present, !d.labels()[k].has(DegradationKind::kMissingImage));
    if (!slot.present) continue;
    const Image image = input.load_image(slot);
    const cv::Mat expected = d.loadImage(0, kept++);
    ASSERT_EQ(image.width, expected.cols);
    ASSERT_EQ(image.height, expected.rows);
    ASSERT_EQ(image.channels, 1);
    const cv::Mat view(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data), image.stride);
    EXPECT_EQ(cv::countNonZero(view != expected), 0) << "frame " << k;
  }
  EXPECT_EQ(kept, d.degraded().cameras[0].frames.size());
  EXPECT_LT(kept, 28u);
}

}  // namespace
}  // namespace ssf
