// Image kinds measured on real pixels: patch area, blur factor on gradient energy,
// salt-and-pepper values and rate.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/image_degradations.h"
#include "test_images.h"

namespace ssf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The first label carrying `kind` for an image of the given size.
FrameLabel labelWith(const DegradationConfig& config, int width, int height, DegradationKind kind) {
  PlanInput in;
  in.frame_times_ns = test::frameTimes(0, 50, 20.0);
  in.image_width = width;
  in.image_height = height;
  for (const FrameLabel& label : planDegradations(in, config)) {
    if (label.has(kind)) return label;
  }
  ADD_FAILURE() << "no frame with " << toString(kind);
  return {};
}

struct OcclusionCase {
  int width, height, expected_w, expected_h;
};

class Occlusion : public ::testing::TestWithParam<OcclusionCase> {};

TEST_P(Occlusion, ChangedAreaIsThePatch) {
  const OcclusionCase c = GetParam();
  DegradationConfig config;
  config.occlusion.event.probability = 1.0;
  config.seed = 11;
  const cv::Mat clean = test::texturedImage(c.width, c.height, 1, 255, 5);
  PlanInput in;
  in.frame_times_ns = test::frameTimes(0, 20, 20.0);
  in.image_width = c.width;
  in.image_height = c.height;
  int distinct_x = 0;
  double previous_x = -1;
  for (const FrameLabel& label : planDegradations(in, config)) {
    const auto* occ = label.find(DegradationKind::kOcclusion);
    ASSERT_NE(occ, nullptr);
    const int x = static_cast<int>(occ->parameters.at("x")), y = static_cast<int>(occ->parameters.at("y"));
    EXPECT_EQ(occ->parameters.at("width"), c.expected_w);
    EXPECT_EQ(occ->parameters.at("height"), c.expected_h);
    distinct_x += occ->parameters.at("x") != previous_x;
    previous_x = occ->parameters.at("x");
    const cv::Mat degraded = degradeImage(clean, label, config.seed, 0, c.width, c.height);
    cv::Mat changed;
    cv::compare(degraded, clean, changed, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(changed), c.expected_w * c.expected_h);
    // Every changed pixel lies in the labelled rectangle and holds the fill value 0.
    const cv::Rect patch(x, y, c.expected_w, c.expected_h);
    EXPECT_EQ(cv::countNonZero(changed(patch)), c.expected_w * c.expected_h);
    EXPECT_EQ(cv::countNonZero(degraded(patch)), 0);
    EXPECT_GE(x, 0);
    EXPECT_LE(x + c.expected_w, c.width);
    EXPECT_LE(y + c.expected_h, c.height);
  }
  EXPECT_GT(distinct_x, 10);  // the place is random
}

// 128x128 at 512x256; scaled per axis: 752x480 -> round(128*752/512) x round(128*480/256).
INSTANTIATE_TEST_SUITE_P(Resolutions, Occlusion,
                         ::testing::Values(OcclusionCase{512, 256, 128, 128}, OcclusionCase{752, 480, 188, 240},
                                           OcclusionCase{256, 128, 64, 64}));

TEST(Occlusion, AnotherCameraSizeGetsThePatchScaled) {
  DegradationConfig config;
  config.occlusion.event.probability = 1.0;
  const FrameLabel label = labelWith(config, 512, 256, DegradationKind::kOcclusion);
  const cv::Mat clean = test::texturedImage(1024, 512, 1, 255, 6);  // a camera twice the size
  const cv::Mat degraded = degradeImage(clean, label, 0, 1, 512, 256);
  cv::Mat changed;
  cv::compare(degraded, clean, changed, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(changed), 256 * 256);
}

// Image = 128 + sum of cosines; its blur by a Gaussian is known in closed form
// (each cosine scaled by exp(-2 pi^2 (sx^2 u^2 + sy^2 v^2))), so the drop in gradient
// energy is computed without OpenCV. Gradient = finite difference with step kStep px
// (step 1 would be dominated by the 8-bit rounding of the strongly blurred image).
struct Wave {
  double amplitude, u, v, phase;  // grey levels, cycles/px, cycles/px, rad
};
const std::vector<Wave> kWaves = {{40, 1.0 / 128, 0, 0.3}, {30, 0, 1.0 / 64, 1.1}, {25, 1.0 / 96, 1.0 / 80, 2.0},
                                  {20, 1.0 / 40, 0, 0.7}};
constexpr int kStep = 8;

double waveImage(double x, double y, double sx, double sy) {
  double value = 128.0;
  for (const Wave& w : kWaves) {
    const double gain = std::exp(-2.0 * kPi * kPi * (sx * sx * w.u * w.u + sy * sy * w.v * w.v));
    value += w.amplitude * gain * std::cos(2.0 * kPi * (w.u * x + w.v * y) + w.phase);
  }
  return value;
}

template <typename Pixel>
double gradientEnergy(const Pixel& pixel, int width, int height, int margin) {
  double energy = 0.0;
  for (int y = margin; y < height - margin - kStep; ++y) {
    for (int x = margin; x < width - margin - kStep; ++x) {
      const double gx = pixel(x + kStep, y) - pixel(x, y);
      const double gy = pixel(x, y + kStep) - pixel(x, y);
      energy += gx * gx + gy * gy;
    }
  }
  return energy;
}

void checkBlurFactor(int width, int height) {
  DegradationConfig config;
  config.blur_noise.event.probability = 1.0;
  config.blur_noise.salt_pepper_fraction = 0.0;
  const FrameLabel label = labelWith(config, width, height, DegradationKind::kBlurNoise);
  const double sx = label.find(DegradationKind::kBlurNoise)->parameters.at("sigma_x");
  const double sy = label.find(DegradationKind::kBlurNoise)->parameters.at("sigma_y");
  EXPECT_DOUBLE_EQ(sx, 15.0 * width / 512.0);
  EXPECT_DOUBLE_EQ(sy, 15.0 * height / 256.0);

  cv::Mat clean(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) clean.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(waveImage(x, y, 0, 0));
  }
  const cv::Mat blurred = degradeImage(clean, label, 0, 0, width, height);
  const int margin = static_cast<int>(std::ceil(4.0 * std::max(sx, sy))) + 1;  // beyond the kernel: no border effect
  auto measured = [](const cv::Mat& m) {
    return [&m](int x, int y) { return static_cast<double>(m.at<std::uint8_t>(y, x)); };
  };
  const double expected = gradientEnergy([&](int x, int y) { return waveImage(x, y, sx, sy); }, width, height, margin) /
                          gradientEnergy([&](int x, int y) { return waveImage(x, y, 0, 0); }, width, height, margin);
  const double factor = gradientEnergy(measured(blurred), width, height, margin) /
                        gradientEnergy(measured(clean), width, height, margin);
  EXPECT_LT(expected, 0.7);  // the blur is strong enough to tell apart from no blur
  EXPECT_NEAR(factor, expected, 0.02 * expected) << width << "x" << height << " sigma " << sx << "," << sy;
}

TEST(BlurNoise, GradientEnergyDropsByTheGaussianFactorAtReferenceSize) { checkBlurFactor(512, 256); }
TEST(BlurNoise, GradientEnergyDropsByTheAnisotropicFactorOnEuRoCSize) { checkBlurFactor(752, 480); }

// Binomial bound: |count - n p| <= 4 sqrt(n p (1 - p)).
void expectBinomial(double count, double n, double p, const std::string& what) {
  EXPECT_NEAR(count, n * p, 4.0 * std::sqrt(n * p * (1.0 - p))) << what << ": " << count << " of " << n;
}

TEST(BlurNoise, SaltAndPepperPixelsAreExtremeAtTheConfiguredRate) {
  for (const double fraction : {0.05, 0.2}) {
    DegradationConfig config;
    config.blur_noise.event.probability = 1.0;
    config.blur_noise.salt_pepper_fraction = fraction;
    config.seed = 3;
    const FrameLabel label = labelWith(config, 512, 256, DegradationKind::kBlurNoise);
    const cv::Mat clean = test::texturedImage(512, 256, 20, 235, 8);  // blur keeps values in [20, 235]
    const cv::Mat degraded = degradeImage(clean, label, config.seed, 0, 512, 256);
    int zeros = 0, full = 0, other_extreme = 0;
    for (int y = 0; y < 256; ++y) {
      for (int x = 0; x < 512; ++x) {
        const int v = degraded.at<std::uint8_t>(y, x);
        zeros += v == 0;
        full += v == 255;
        other_extreme += (v < 20 && v != 0) || (v > 235 && v != 255);
      }
    }
    const double n = 512.0 * 256.0;
    expectBinomial(zeros + full, n, fraction, "salt+pepper");
    expectBinomial(zeros, n, fraction / 2, "pepper");
    expectBinomial(full, n, fraction / 2, "salt");
    EXPECT_EQ(other_extreme, 0);
  }
}

TEST(BlurNoise, SaltAndPepperCountMatchesChangedPixelsInColour) {
  cv::Mat image(64, 64, CV_8UC3, cv::Scalar(100, 120, 140));
  CounterRng rng{1, 2};
  const std::size_t count = addSaltAndPepper(image, 0.1, rng);
  int extreme = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p == cv::Vec3b(0, 0, 0) || p == cv::Vec3b(255, 255, 255)) ++extreme;
    }
  }
  EXPECT_EQ(static_cast<std::size_t>(extreme), count);
  expectBinomial(static_cast<double>(count), 64.0 * 64.0, 0.1, "colour");
}

TEST(ImageDegradations, CleanLabelLeavesPixelsAlone) {
  const cv::Mat clean = test::texturedImage(64, 32, 0, 255, 1);
  FrameLabel label;
  label.applied.push_back({DegradationKind::kSpatialMisalignment, {{"rx", 0.1}, {"ry", 0}, {"rz", 0}}});
  const cv::Mat out = degradeImage(clean, label, 0, 0, 0, 0);
  EXPECT_EQ(cv::countNonZero(out != clean), 0);
}

}  // namespace
}  // namespace ssf
