// Grid corner detection: budget, spacing, border, refill of empty cells only.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ssf/frontends/grid_detector.h"
#include "synthetic_images.h"

namespace ssf {
namespace {

double minDistance(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b, bool same) {
  double best = 1e9;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = same ? i + 1 : 0; j < b.size(); ++j) best = std::min(best, double(cv::norm(a[i] - b[j])));
  }
  return best;
}

class GridDetectorTest : public ::testing::TestWithParam<CornerDetector> {};

TEST_P(GridDetectorTest, FillsTheBudgetWithSpacedCornersInsideTheBorder) {
  const cv::Mat image = test::texturedImage(400, 240, 21);
  KltOptions options;
  options.detector = GetParam();
  options.max_features = 60;
  options.cell_size_px = 40;  // 10 x 6 = 60 cells, one feature each
  options.min_distance_px = 12.0;
  options.border_px = 10;
  const std::vector<cv::Point2f> corners = detectGridCorners(image, {}, options.max_features, options);
  EXPECT_EQ(corners.size(), 60u);
  EXPECT_GE(minDistance(corners, corners, true), options.min_distance_px - 1.0);
  const DetectionGrid grid(400, 240, options);
  std::vector<int> per_cell(static_cast<std::size_t>(grid.cellCount()), 0);
  for (const cv::Point2f& p : corners) {
    EXPECT_GE(p.x, options.border_px);
    EXPECT_GE(p.y, options.border_px);
    EXPECT_LE(p.x, 400 - 1 - options.border_px);
    EXPECT_LE(p.y, 240 - 1 - options.border_px);
    ++per_cell[static_cast<std::size_t>(grid.cellOf(p))];
  }
  for (const int n : per_cell) EXPECT_EQ(n, 1);  // textured everywhere: every cell gets its one feature
}

TEST_P(GridDetectorTest, SearchesOnlyCellsThatLackFeaturesAndKeepsAwayFromExisting) {
  const cv::Mat image = test::texturedImage(400, 240, 22);
  KltOptions options;
  options.detector = GetParam();
  options.max_features = 60;
  options.cell_size_px = 40;
  options.min_distance_px = 15.0;
  const DetectionGrid grid(400, 240, options);
  // Existing features at the centres of all cells of the left half.
  std::vector<cv::Point2f> existing;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols / 2; ++c) existing.emplace_back(c * 40 + 20.3f, r * 40 + 19.6f);
  }
  const std::vector<cv::Point2f> corners = detectGridCorners(image, existing, 100, options);
  EXPECT_EQ(corners.size(), 30u);  // the 30 empty cells, one each; the budget of 100 is not the limit
  for (const cv::Point2f& p : corners) EXPECT_GE(grid.cellOf(p) % grid.cols, grid.cols / 2) << p;
  EXPECT_GE(minDistance(corners, existing, false), options.min_distance_px - 1.0);
}

TEST_P(GridDetectorTest, RespectsASmallBudgetAndIsDeterministic) {
  const cv::Mat image = test::texturedImage(400, 240, 23);
  KltOptions options;
  options.detector = GetParam();
  const std::vector<cv::Point2f> a = detectGridCorners(image, {}, 17, options);
  const std::vector<cv::Point2f> b = detectGridCorners(image, {}, 17, options);
  EXPECT_EQ(a.size(), 17u);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(detectGridCorners(image, {}, 0, options).empty());
}

TEST_P(GridDetectorTest, FindsNothingOnAFlatImage) {
  const cv::Mat flat(240, 400, CV_8UC1, cv::Scalar(128));
  KltOptions options;
  options.detector = GetParam();
  EXPECT_TRUE(detectGridCorners(flat, {}, 50, options).empty());
}

INSTANTIATE_TEST_SUITE_P(Detectors, GridDetectorTest, ::testing::Values(CornerDetector::kGftt, CornerDetector::kFast),
                         [](const ::testing::TestParamInfo<CornerDetector>& p) { return toString(p.param); });

TEST(DetectionGrid, SizesCellsAndQuota) {
  KltOptions options;
  options.cell_size_px = 40;
  options.max_features = 200;
  const DetectionGrid grid(752, 480, options);
  EXPECT_EQ(grid.cols, 19);  // ceil(752 / 40)
  EXPECT_EQ(grid.rows, 12);
  EXPECT_EQ(grid.per_cell, 1);
  options.max_features = 500;
  EXPECT_EQ(DetectionGrid(752, 480, options).per_cell, 3);  // ceil(500 / 228)
  EXPECT_EQ(grid.cellOf({-0.4f, -0.4f}), 0);
  EXPECT_EQ(grid.cellOf({751.4f, 479.4f}), 19 * 12 - 1);
  EXPECT_EQ(grid.cellOf({45.0f, 81.0f}), 2 * 19 + 1);
}

}  // namespace
TEST(ClearDisc, ClearsExactlyTheDiscCvCircleDraws) {
  // The detector's spacing discs are copied from cv::circle's rasterization; any
  // sub-pixel centre, radius and clipping at the border must give its pixels exactly.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-8.0, 88.0), y(-8.0, 68.0), radius(0.5, 14.0);
  for (int trial = 0; trial < 400; ++trial) {
    const cv::Point2f p(static_cast<float>(x(rng)), static_cast<float>(y(rng)));
    const double r = trial % 50 == 0 ? 10.0 : radius(rng);  // also many discs of one radius
    cv::Mat ours(60, 80, CV_8UC1, cv::Scalar(255));
    cv::Mat theirs = ours.clone();
    clearDisc(ours, p, r);
    cv::circle(theirs, cv::Point(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))),
               static_cast<int>(std::lround(r * 16)), cv::Scalar(0), cv::FILLED, cv::LINE_8, 4);
    ASSERT_EQ(cv::countNonZero(ours != theirs), 0) << "centre " << p << " radius " << r;
  }
}

}  // namespace ssf
