// Anchor refinement (KltOptions::anchor_refinement, affine_refinement.h). When the view
// zooms (the camera approaches a surface), each patch scales about its corner; frame-to-
// frame translation-only LK then follows the window's texture centroid rather than the
// corner, and the small per-frame bias adds up along the track. Refining against the
// track's anchor patch with an affine warp removes it. Truth: frame k is the texture
// scaled by kZoom^k about the image centre, so a point detected at p is at
// c + kZoom^k (p - c).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <vector>

#include "ssf/frontends/affine_refinement.h"
#include "ssf/frontends/klt_tracker.h"
#include "synthetic_images.h"

namespace ssf {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr TimestampNs kFramePeriodNs = 50'000'000;
constexpr int kFrames = 30;
constexpr double kZoom = 1.012;  // per frame: 1.42x over the sequence

const Eigen::Vector2d kCentre(0.5 * (kWidth - 1), 0.5 * (kHeight - 1));

// Frame k: the texture scaled by kZoom^k about the image centre, plus Gaussian pixel
// noise (sigma 1 DN).
std::vector<cv::Mat> zoomingSequence(std::uint64_t seed) {
  const cv::Mat world = test::texturedImage(kWidth, kHeight, seed, 1.5);
  cv::RNG rng(seed + 1);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < kFrames; ++k) {
    const double s = std::pow(kZoom, k);
    const cv::Mat M = (cv::Mat_<double>(2, 3) << s, 0, (1 - s) * kCentre.x(), 0, s, (1 - s) * kCentre.y());
    cv::Mat view;
    cv::warpAffine(world, view, M, world.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
    view.convertTo(view, CV_32F);
    cv::Mat noise(view.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    view += noise;
    cv::Mat gray;
    view.convertTo(gray, CV_8U);
    frames.push_back(gray);
  }
  return frames;
}

Eigen::Vector2d truePosition(const Eigen::Vector2d& detected, int frame) {
  return kCentre + std::pow(kZoom, frame) * (detected - kCentre);
}

struct TrackErrors {
  double rms_last_px = 0.0;  ///< RMS position error at the last frame of tracks born in frame 0
  int tracks = 0;            ///< tracks born in frame 0 and alive at the last frame
};

TrackErrors trackErrors(const KltOptions& options, const std::vector<cv::Mat>& frames) {
  KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
  std::map<TrackId, Eigen::Vector2d> born;
  TrackedFrame last;
  for (int k = 0; k < kFrames; ++k) {
    last = tracker.track(k * kFramePeriodNs, frames[static_cast<std::size_t>(k)]);
    if (k == 0) {
      for (const TrackedFeature& f : last.features) born[f.id] = f.uv;
    }
  }
  TrackErrors e;
  double sum2 = 0.0;
  for (const TrackedFeature& f : last.features) {
    const auto it = born.find(f.id);
    if (it == born.end()) continue;
    sum2 += (f.uv - truePosition(it->second, kFrames - 1)).squaredNorm();
    ++e.tracks;
  }
  e.rms_last_px = e.tracks > 0 ? std::sqrt(sum2 / e.tracks) : 0.0;
  return e;
}

TEST(KltAnchorRefinement, RemovesTheDriftFrameToFrameTrackingAccumulatesUnderZoom) {
  const std::vector<cv::Mat> frames = zoomingSequence(7);
  KltOptions frame_to_frame;
  frame_to_frame.anchor_refinement = false;
  KltOptions anchored;
  anchored.anchor_max_age_frames = kFrames;  // one anchor for the whole sequence
  const TrackErrors drifting = trackErrors(frame_to_frame, frames);
  const TrackErrors refined = trackErrors(anchored, frames);
  std::cout << "RMS error after " << kFrames - 1 << " frames of zoom: frame-to-frame " << drifting.rms_last_px
            << " px (" << drifting.tracks << " tracks), anchored affine " << refined.rms_last_px << " px ("
            << refined.tracks << " tracks)\n";
  ASSERT_GE(drifting.tracks, 20);
  ASSERT_GE(refined.tracks, 20);
  EXPECT_GT(drifting.rms_last_px, 0.3);
  EXPECT_LT(refined.rms_last_px, 0.1);
}

TEST(KltAnchorRefinement, AffinePatchRecoversAKnownScaleAndShift) {
  // One patch: anchor = texture, image = texture scaled by 1.2 about (150.3, 110.7) and shifted.
  const cv::Mat world = test::texturedImage(kWidth, kHeight, 11, 1.5);
  const Eigen::Vector2d p(150.3, 110.7), shift(2.4, -1.7);
  const double s = 1.2;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << s, 0, (1 - s) * p.x() + shift.x(), 0, s, (1 - s) * p.y() + shift.y());
  cv::Mat image;
  cv::warpAffine(world, image, M, world.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  AffinePatch guess;
  guess.centre = p + shift + Eigen::Vector2d(0.8, -0.6);  // a frame-to-frame-like guess, off by 1 px
  const AffinePatch fit = refineAffinePatch(world, p, image, guess, AffineRefinementOptions{});
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.centre.x(), p.x() + shift.x(), 0.05);
  EXPECT_NEAR(fit.centre.y(), p.y() + shift.y(), 0.05);
  EXPECT_NEAR(fit.A(0, 0), s, 0.03);
  EXPECT_NEAR(fit.A(1, 1), s, 0.03);
  EXPECT_NEAR(fit.A(0, 1), 0.0, 0.03);
  EXPECT_NEAR(fit.A(1, 0), 0.0, 0.03);
}

TEST(KltAnchorRefinement, AReusedTemplateFitsAsTheOneOffRefinement) {
  // The tracker builds a track's template once and refines against it every frame: the
  // fit must be the one-off refinement's, frame after frame, and fail where it fails.
  const cv::Mat world = test::texturedImage(kWidth, kHeight, 12, 1.5);
  const Eigen::Vector2d p(140.6, 100.2);
  const AffineRefinementOptions options;
  const AffineTemplate patch = makeAffineTemplate(world, p, options.half_window_px);
  ASSERT_TRUE(patch.ok);
  for (int k = 1; k <= 4; ++k) {
    const double s = 1.0 + 0.04 * k;
    const Eigen::Vector2d shift(1.1 * k, -0.7 * k);
    const cv::Mat M = (cv::Mat_<double>(2, 3) << s, 0, (1 - s) * p.x() + shift.x(), 0, s, (1 - s) * p.y() + shift.y());
    cv::Mat image;
    cv::warpAffine(world, image, M, world.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
    AffinePatch guess;
    guess.centre = p + shift + Eigen::Vector2d(0.5, 0.4);
    const AffinePatch reused = refineAffinePatch(patch, image, guess, options);
    const AffinePatch one_off = refineAffinePatch(world, p, image, guess, options);
    ASSERT_EQ(reused.ok, one_off.ok) << "frame " << k;
    EXPECT_TRUE(reused.ok) << "frame " << k;
    EXPECT_LT((reused.centre - one_off.centre).norm(), 1e-9) << "frame " << k;
    EXPECT_LT((reused.A - one_off.A).cwiseAbs().maxCoeff(), 1e-9) << "frame " << k;
    EXPECT_NEAR(reused.rms_residual, one_off.rms_residual, 1e-9) << "frame " << k;
  }
  // A guess whose window crosses the image edge fails in both forms.
  AffinePatch edge;
  edge.centre = Eigen::Vector2d(2.0, 50.0);
  EXPECT_FALSE(refineAffinePatch(patch, world, edge, options).ok);
  EXPECT_FALSE(refineAffinePatch(world, p, world, edge, options).ok);
  // A template whose window leaves the anchor image is not usable.
  EXPECT_FALSE(makeAffineTemplate(world, Eigen::Vector2d(1.0, 1.0), options.half_window_px).ok);
}

TEST(KltAnchorRefinement, DropsTracksWhoseAnchorPatchDisagrees) {
  // From frame 2 on, a region shows unrelated texture: the frame-to-frame flow there may
  // lock on something, the anchor patch (frame 0) cannot match it.
  std::vector<cv::Mat> frames = zoomingSequence(9);
  frames.resize(4);
  const cv::Rect region(80, 60, 160, 120);
  const cv::Mat other = test::texturedImage(kWidth, kHeight, 99, 1.5);
  for (std::size_t k = 2; k < frames.size(); ++k) other(region).copyTo(frames[k](region));
  KltOptions options;
  options.forward_backward_check = false;  // leave the decision to the anchor check
  options.ransac = false;
  options.anchor_reanchor_on_failure = false;
  KltTracker tracker(options, test::pinholeCamera(kWidth, kHeight));
  // Tracks whose whole window lies in the replaced region.
  const int h = options.lk_window_px / 2;
  const cv::Rect inner(region.x + h, region.y + h, region.width - 2 * h, region.height - 2 * h);
  int rejected = 0, inside_before = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const TrackedFrame f = tracker.track(static_cast<TimestampNs>(k) * kFramePeriodNs, frames[k]);
    rejected += f.stats.rejected_anchor;
    int inside = 0;
    for (const TrackedFeature& t : f.features) {
      if (t.first_t_ns == 0 && inner.contains(cv::Point(static_cast<int>(t.uv.x()), static_cast<int>(t.uv.y())))) ++inside;
    }
    if (k == 1) inside_before = inside;
    if (k >= 2) {
      EXPECT_LE(inside, inside_before / 10) << "frame " << k;
    }
  }
  EXPECT_GE(inside_before, 10);
  EXPECT_GE(rejected, (9 * inside_before) / 10);
}

}  // namespace
}  // namespace ssf
