// KltTracker on synthetic images with known motion: exact displacement, forward-backward
// rejection in a changed region, budget, ids, spacing, refill, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "ssf/frontends/grid_detector.h"
#include "ssf/frontends/klt_tracker.h"
#include "ssf/frontends/tracker_factory.h"
#include "synthetic_images.h"

namespace ssf {
namespace {

constexpr int kWidth = 480;
constexpr int kHeight = 320;
constexpr TimestampNs kFramePeriodNs = 50'000'000;

std::map<TrackId, TrackedFeature> byId(const TrackedFrame& frame) {
  std::map<TrackId, TrackedFeature> m;
  for (const TrackedFeature& f : frame.features) m.emplace(f.id, f);
  return m;
}

bool inside(const Eigen::Vector2d& p, const cv::Rect& r) {
  return p.x() >= r.x && p.y() >= r.y && p.x() < r.x + r.width && p.y() < r.y + r.height;
}

// A sequence translating by (dx, dy) per frame; the texture is larger than the view so
// content leaves at one side and enters at the other.
std::vector<cv::Mat> translatingSequence(int frames, double dx, double dy, std::uint64_t seed) {
  const cv::Mat world = test::texturedImage(kWidth + 400, kHeight + 200, seed);
  std::vector<cv::Mat> out;
  for (int k = 0; k < frames; ++k) {
    const cv::Mat moved = test::shifted(world, k * dx, k * dy);
    out.push_back(moved(cv::Rect(200, 100, kWidth, kHeight)).clone());
  }
  return out;
}

TEST(KltTrackerSynthetic, TrackedDisplacementEqualsTheKnownShift) {
  const double dx = 3.4, dy = -2.15;
  const test::ShiftedViews views =
      test::shiftedViews(test::texturedImage(kWidth + 200, kHeight + 200, 31), cv::Rect(100, 100, kWidth, kHeight), dx, dy);
  const cv::Mat& frame0 = views.before;
  const cv::Mat& frame1 = views.after;
  KltTracker tracker(KltOptions{}, test::pinholeCamera(kWidth, kHeight));
  const TrackedFrame a = tracker.track(0, frame0);
  const TrackedFrame b = tracker.track(kFramePeriodNs, frame1);
  ASSERT_GE(a.features.size(), 80u);
  const auto before = byId(a);
  int carried = 0;
  for (const TrackedFeature& f : b.features) {
    const auto it = before.find(f.id);
    if (it == before.end()) {
      EXPECT_EQ(f.length, 1);
      continue;
    }
    ++carried;
    EXPECT_EQ(f.length, 2);
    EXPECT_EQ(f.first_t_ns, 0);
    EXPECT_NEAR(f.uv.x() - it->second.uv.x(), dx, 0.1) << "id " << f.id;
    EXPECT_NEAR(f.uv.y() - it->second.uv.y(), dy, 0.1) << "id " << f.id;
    // Distortion-free pinhole: xn = (uv - c) / f.
    EXPECT_NEAR(f.xn.x(), (f.uv.x() - 0.5 * (kWidth - 1)) / 450.0, 1e-9);
    EXPECT_NEAR(f.xn.y(), (f.uv.y() - 0.5 * (kHeight - 1)) / 450.0, 1e-9);
  }
  // Only features pushed into the border may be lost; nothing is rejected on a clean pair.
  EXPECT_GE(carried, static_cast<int>(a.features.size()) - 10);
  EXPECT_EQ(b.stats.tracked, carried);
  EXPECT_EQ(b.stats.rejected_fb, 0);
  EXPECT_EQ(b.stats.rejected_ransac, 0);
  EXPECT_EQ(b.stats.tracked + b.stats.lost_flow, static_cast<int>(a.features.size()));
}

// Frame 1 is frame 0 shifted, except a rectangle that shows unrelated texture: the
// features there have no true match.
struct ChangedRegionPair {
  cv::Mat frame0, frame1;
  cv::Rect region{150, 90, 180, 140};
  double dx = 1.3, dy = 0.8;
  ChangedRegionPair() {
    const test::ShiftedViews views = test::shiftedViews(test::texturedImage(kWidth + 200, kHeight + 200, 41),
                                                        cv::Rect(100, 100, kWidth, kHeight), dx, dy);
    frame0 = views.before;
    frame1 = views.after;
    test::texturedImage(kWidth, kHeight, 42)(region).copyTo(frame1(region));
  }
};

TEST(KltTrackerSynthetic, ForwardBackwardCheckDropsTracksWithoutATrueMatch) {
  const ChangedRegionPair pair;
  // The features that LK would keep although they have no true match: counted without
  // the check (and without RANSAC, which would otherwise catch some of them).
  KltOptions unchecked;
  unchecked.forward_backward_check = false;
  unchecked.ransac = false;
  KltOptions checked;
  checked.ransac = false;
  const cv::Rect core(pair.region.x + 12, pair.region.y + 12, pair.region.width - 24, pair.region.height - 24);
  // Coarse pyramid levels of features near the region see its new texture too.
  const cv::Rect halo(pair.region.x - 40, pair.region.y - 40, pair.region.width + 80, pair.region.height + 80);

  int bad_without_check = 0, good_without_check = 0;
  for (const bool with_check : {false, true}) {
    KltTracker tracker(with_check ? checked : unchecked, test::pinholeCamera(kWidth, kHeight));
    const TrackedFrame a = tracker.track(0, pair.frame0);
    const TrackedFrame b = tracker.track(kFramePeriodNs, pair.frame1);
    const auto before = byId(a);
    int bad = 0, good = 0;
    for (const TrackedFeature& f : b.features) {
      const auto it = before.find(f.id);
      if (it == before.end()) continue;
      const Eigen::Vector2d error = f.uv - it->second.uv - Eigen::Vector2d(pair.dx, pair.dy);
      if (inside(it->second.uv, core)) {
        if (error.norm() > 0.5) ++bad;
      } else if (!inside(it->second.uv, halo)) {
        ++good;
        EXPECT_LT(error.norm(), 0.1) << "id " << f.id;
      }
    }
    if (with_check) {
      // A wrong match that happens to be consistent both ways can pass (RANSAC is the
      // next line of defence); most must not.
      EXPECT_LE(bad * 5, bad_without_check) << "too many tracks without a true match passed the check";
      EXPECT_GE(b.stats.rejected_fb, bad_without_check - bad);
      EXPECT_EQ(good, good_without_check) << "the check dropped correct tracks";
    } else {
      bad_without_check = bad;
      good_without_check = good;
      EXPECT_EQ(b.stats.rejected_fb, 0);
    }
    EXPECT_GE(good, 50);
  }
  EXPECT_GE(bad_without_check, 10) << "the pair should produce wrong LK tracks to reject";
}

// Two frames of a camera translating along x over two depth layers (background moves
// 3 px, a nearer rectangle 6 px: parallax, one epipolar geometry with horizontal lines)
// and an independently moving object (3 px right and 3 px down) that breaks it. Integer
// shifts, so frames are exact copies of texture blocks.
struct ParallaxScene {
  cv::Mat frame0, frame1;
  cv::Rect near{40, 60, 160, 200};
  cv::Rect object{300, 80, 120, 150};
  ParallaxScene() {
    const cv::Mat background = test::texturedImage(kWidth + 200, kHeight + 200, 101);
    const cv::Mat near_texture = test::texturedImage(kWidth, kHeight, 102);
    const cv::Mat object_texture = test::texturedImage(kWidth, kHeight, 103);
    for (const int k : {0, 1}) {
      cv::Mat frame = background(cv::Rect(100 - 3 * k, 100, kWidth, kHeight)).clone();
      near_texture(near).copyTo(frame(near + cv::Point(6 * k, 0)));
      object_texture(object).copyTo(frame(object + cv::Point(3 * k, 3 * k)));
      (k == 0 ? frame0 : frame1) = frame;
    }
  }
  enum class Layer { kBackground, kNear, kObject, kEdge };
  // Layer of a frame-0 pixel; kEdge within 20 px of a layer boundary (mixed windows).
  Layer layerOf(const Eigen::Vector2d& uv) const {
    auto grown = [](const cv::Rect& r, int m) { return cv::Rect(r.x - m, r.y - m, r.width + 2 * m, r.height + 2 * m); };
    for (const cv::Rect& r : {near, object}) {
      if (inside(uv, grown(r, 20)) && !inside(uv, grown(r, -20))) return Layer::kEdge;
    }
    if (inside(uv, near)) return Layer::kNear;
    if (inside(uv, object)) return Layer::kObject;
    return Layer::kBackground;
  }
};

TEST(KltTrackerSynthetic, RansacRejectsTracksOffTheEpipolarGeometry) {
  const ParallaxScene scene;
  using Layer = ParallaxScene::Layer;
  std::map<Layer, int> kept_without_ransac;
  for (const bool with_ransac : {false, true}) {
    KltOptions options;
    options.ransac = with_ransac;
    KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
    const TrackedFrame a = tracker.track(0, scene.frame0);
    const TrackedFrame b = tracker.track(kFramePeriodNs, scene.frame1);
    const auto before = byId(a);
    std::map<Layer, int> kept;
    for (const TrackedFeature& f : b.features) {
      const auto it = before.find(f.id);
      if (it == before.end()) continue;
      const Layer layer = scene.layerOf(it->second.uv);
      ++kept[layer];
      const Eigen::Vector2d shift = f.uv - it->second.uv;
      // Every track that passed the forward-backward check is a true track of its layer.
      const std::map<Layer, Eigen::Vector2d> true_shift = {
          {Layer::kBackground, {3, 0}}, {Layer::kNear, {6, 0}}, {Layer::kObject, {3, 3}}};
      if (layer != Layer::kEdge) {
        EXPECT_LT((shift - true_shift.at(layer)).norm(), 0.1) << "id " << f.id;
      }
    }
    if (!with_ransac) {
      kept_without_ransac = kept;
      EXPECT_GE(kept[Layer::kObject], 8) << "the moving object must carry tracks for RANSAC to reject";
      EXPECT_GE(kept[Layer::kNear], 15);
      EXPECT_EQ(b.stats.rejected_ransac, 0);
    } else {
      EXPECT_EQ(kept[Layer::kObject], 0) << "tracks of the moving object survived RANSAC";
      EXPECT_EQ(kept[Layer::kBackground], kept_without_ransac[Layer::kBackground]) << "inliers rejected";
      EXPECT_EQ(kept[Layer::kNear], kept_without_ransac[Layer::kNear]) << "parallax inliers rejected";
      EXPECT_GE(b.stats.rejected_ransac, kept_without_ransac[Layer::kObject]);
    }
  }
}

TEST(KltTrackerSynthetic, RefillsOnlyCellsThatLostTheirFeatures) {
  const ChangedRegionPair pair;
  KltOptions options;
  KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
  const TrackedFrame a = tracker.track(0, pair.frame0);
  const TrackedFrame b = tracker.track(kFramePeriodNs, pair.frame1);
  const DetectionGrid grid(kWidth, kHeight, options);
  std::vector<int> carried_per_cell(static_cast<std::size_t>(grid.cellCount()), 0);
  for (const TrackedFeature& f : b.features) {
    if (f.length > 1) ++carried_per_cell[static_cast<std::size_t>(grid.cellOf({float(f.uv.x()), float(f.uv.y())}))];
  }
  ASSERT_GT(b.stats.detected, 0);
  for (const TrackedFeature& f : b.features) {
    if (f.length != 1) continue;
    const int cell = grid.cellOf({float(f.uv.x()), float(f.uv.y())});
    EXPECT_LT(carried_per_cell[static_cast<std::size_t>(cell)], grid.per_cell) << "new feature in a full cell";
  }
  EXPECT_LE(b.features.size(), static_cast<std::size_t>(options.max_features));
}

TEST(KltTrackerSynthetic, DetectsNothingNewWhenEveryTrackSurvives) {
  const cv::Mat frame = test::texturedImage(kWidth, kHeight, 51);
  KltOptions options;
  options.max_features = 60;
  KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
  const TrackedFrame a = tracker.track(0, frame);
  ASSERT_EQ(a.features.size(), 60u);
  const TrackedFrame b = tracker.track(kFramePeriodNs, frame);
  EXPECT_EQ(b.stats.detected, 0);
  ASSERT_EQ(b.features.size(), 60u);
  for (std::size_t i = 0; i < 60; ++i) {
    EXPECT_EQ(b.features[i].id, a.features[i].id);
    EXPECT_NEAR((b.features[i].uv - a.features[i].uv).norm(), 0.0, 1e-3);
  }
}

class KltTrackerSequenceTest : public ::testing::TestWithParam<CornerDetector> {};

TEST_P(KltTrackerSequenceTest, BudgetIdsAndSpacingHoldOverAMovingSequence) {
  KltOptions options;
  options.detector = GetParam();
  options.max_features = 120;
  const std::vector<cv::Mat> frames = translatingSequence(25, 7.0, 2.5, 61);
  KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
  std::set<TrackId> ever_seen;
  std::set<TrackId> ended;
  std::map<TrackId, int> last_length;
  TrackedFrame previous;
  int total_new = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const TrackedFrame f = tracker.track(static_cast<TimestampNs>(k) * kFramePeriodNs, frames[k]);
    ASSERT_LE(f.features.size(), 120u) << "frame " << k;
    EXPECT_GE(f.features.size(), 100u) << "frame " << k;
    const TrackId max_before = ever_seen.empty() ? 0 : *ever_seen.rbegin();
    for (std::size_t i = 0; i < f.features.size(); ++i) {
      const TrackedFeature& t = f.features[i];
      if (i > 0) {
        ASSERT_LT(f.features[i - 1].id, t.id) << "ids sorted and unique";
      }
      EXPECT_EQ(ended.count(t.id), 0u) << "id " << t.id << " came back after it ended";
      if (ever_seen.count(t.id) == 0) {
        EXPECT_EQ(t.length, 1);
        EXPECT_EQ(t.first_t_ns, f.t_ns);
        if (!ever_seen.empty()) {
          EXPECT_GT(t.id, max_before) << "a new id must exceed every earlier one";
        }
        ++total_new;
      } else {
        EXPECT_EQ(t.length, last_length[t.id] + 1);
      }
      // Pure translation keeps distances; new corners keep min_distance from all.
      for (std::size_t j = 0; j < i; ++j) {
        ASSERT_GE((f.features[j].uv - t.uv).norm(), options.min_distance_px - 1.0) << "frame " << k;
      }
    }
    // lost_ids = previous ids not in this frame.
    std::vector<TrackId> expected_lost;
    const auto now = byId(f);
    for (const TrackedFeature& t : previous.features) {
      if (now.count(t.id) == 0) expected_lost.push_back(t.id);
    }
    EXPECT_EQ(f.lost_ids, expected_lost) << "frame " << k;
    for (const TrackId id : f.lost_ids) ended.insert(id);
    for (const TrackedFeature& t : f.features) {
      ever_seen.insert(t.id);
      last_length[t.id] = t.length;
    }
    previous = f;
  }
  EXPECT_GT(ended.size(), 50u) << "the motion should end tracks at the border";
  EXPECT_EQ(static_cast<std::size_t>(total_new), ever_seen.size());
}

INSTANTIATE_TEST_SUITE_P(Detectors, KltTrackerSequenceTest,
                         ::testing::Values(CornerDetector::kGftt, CornerDetector::kFast),
                         [](const ::testing::TestParamInfo<CornerDetector>& p) { return toString(p.param); });

TEST(KltTrackerSynthetic, TwoRunsGiveIdenticalOutputs) {
  const std::vector<cv::Mat> frames = translatingSequence(8, -4.5, 3.0, 71);
  auto run = [&frames](CornerDetector detector) {
    KltOptions options;
    options.detector = detector;
    options.equalization = ImageEqualization::kClahe;
    KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
    std::vector<TrackedFrame> out;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      out.push_back(tracker.track(static_cast<TimestampNs>(k) * kFramePeriodNs, frames[k]));
    }
    return out;
  };
  for (const CornerDetector detector : {CornerDetector::kGftt, CornerDetector::kFast}) {
    const auto a = run(detector), b = run(detector);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].features.size(), b[k].features.size());
      EXPECT_EQ(a[k].lost_ids, b[k].lost_ids);
      for (std::size_t i = 0; i < a[k].features.size(); ++i) {
        EXPECT_EQ(a[k].features[i].id, b[k].features[i].id);
        EXPECT_EQ(a[k].features[i].uv, b[k].features[i].uv);  // bit-identical
        EXPECT_EQ(a[k].features[i].xn, b[k].features[i].xn);
      }
    }
  }
}

TEST(KltTrackerSynthetic, ResetForgetsTracksButNeverReusesIds) {
  const cv::Mat frame = test::texturedImage(kWidth, kHeight, 81);
  KltTracker tracker(KltOptions{}, test::pinholeCamera(kWidth, kHeight));
  const TrackedFrame a = tracker.track(0, frame);
  tracker.reset();
  const TrackedFrame b = tracker.track(0, frame);  // time may restart after a reset
  ASSERT_FALSE(a.features.empty());
  ASSERT_EQ(a.features.size(), b.features.size());
  EXPECT_EQ(b.stats.tracked, 0);
  EXPECT_GT(b.features.front().id, a.features.back().id);
  EXPECT_EQ(b.features[0].uv, a.features[0].uv);  // same image, same detections
}

TEST(KltTrackerSynthetic, EqualizationRecoversTracksOnALowContrastImage) {
  // Texture squeezed into 8 grey levels: LK's eigenvalue test fails without equalization.
  cv::Mat low;
  test::texturedImage(kWidth, kHeight, 91).convertTo(low, CV_8UC1, 8.0 / 255.0, 100.0);
  const cv::Mat low1 = test::shifted(low, 1.0, 0.5);
  auto carried = [&](ImageEqualization equalization) {
    KltOptions options;
    options.equalization = equalization;
    options.clahe_clip_limit = 40.0;  // the default 2 deliberately limits the contrast gain
    options.lk_min_eigenvalue = 1e-3;
    KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
    tracker.track(0, low);
    return tracker.track(kFramePeriodNs, low1).stats.tracked;
  };
  const int raw = carried(ImageEqualization::kNone);
  EXPECT_GT(carried(ImageEqualization::kHistogram), raw + 50);
  EXPECT_GT(carried(ImageEqualization::kClahe), raw + 50);
}

TEST(KltTrackerSynthetic, RejectsFramesOfTheWrongKindOrTime) {
  KltTracker tracker(KltOptions{}, test::pinholeCamera(kWidth, kHeight));
  EXPECT_THROW(tracker.track(0, cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar::all(0))), std::invalid_argument);
  EXPECT_THROW(tracker.track(0, cv::Mat(kHeight + 1, kWidth, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  const cv::Mat frame = test::texturedImage(kWidth, kHeight, 92);
  tracker.track(100, frame);
  EXPECT_THROW(tracker.track(100, frame), std::invalid_argument);
  EXPECT_THROW(tracker.track(99, frame), std::invalid_argument);
  EXPECT_NO_THROW(tracker.track(101, frame));
}

TEST(FeatureTrackerFactory, MakesTheConfiguredTracker) {
  FeatureTrackerOptions options;
  options.klt.max_features = 33;
  const auto tracker = makeFeatureTracker(options, test::pinholeCamera(kWidth, kHeight));
  const auto* klt = dynamic_cast<const KltTracker*>(tracker.get());
  ASSERT_NE(klt, nullptr);
  EXPECT_EQ(klt->options().max_features, 33);
  EXPECT_EQ(tracker->track(0, test::texturedImage(kWidth, kHeight, 93)).features.size(), 33u);
  options.klt.lk_window_px = 4;
  EXPECT_THROW(makeFeatureTracker(options, test::pinholeCamera(kWidth, kHeight)), std::invalid_argument);
  EXPECT_EQ(featureTrackerTypeFromString("klt"), FeatureTrackerType::kKlt);
  EXPECT_FALSE(featureTrackerTypeFromString("orb").has_value());
  EXPECT_EQ(toString(FeatureTrackerType::kKlt), "klt");
}

}  // namespace
}  // namespace ssf
