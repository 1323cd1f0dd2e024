#include "ssf/frontends/klt_tracker.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ssf/frontends/epipolar_ransac.h"
#include "ssf/frontends/grid_detector.h"

namespace ssf {

KltTracker::KltTracker(const KltOptions& options, const CameraModel& camera) : options_(options), camera_(camera) {
  validateKltOptions(options_);
  if (options_.equalization == ImageEqualization::kClahe) {
    clahe_ = cv::createCLAHE(options_.clahe_clip_limit, cv::Size(options_.clahe_tiles, options_.clahe_tiles));
  }
}

void KltTracker::reset() {
  has_previous_ = false;
  previous_pyramid_.clear();
  previous_features_.clear();
  previous_anchors_.clear();
  anchor_pyramids_.clear();
  // next_id_ is kept: ids are never reused.
}

void KltTracker::checkFrame(TimestampNs t_ns, const cv::Mat& gray) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  if (gray.type() != CV_8UC1 || gray.cols != k.width || gray.rows != k.height) {
    std::ostringstream message;
    message << "KltTracker::track: expected a CV_8UC1 image of " << k.width << "x" << k.height << ", got type "
            << gray.type() << " of " << gray.cols << "x" << gray.rows;
    throw std::invalid_argument(message.str());
  }
  if (has_previous_ && t_ns <= previous_t_ns_) {
    std::ostringstream message;
    message << "KltTracker::track: frame time " << t_ns << " ns is not after the previous frame's " << previous_t_ns_
            << " ns";
    throw std::invalid_argument(message.str());
  }
}

cv::Mat KltTracker::preprocess(const cv::Mat& gray) const {
  cv::Mat out;
  switch (options_.equalization) {
    case ImageEqualization::kNone: return gray;
    case ImageEqualization::kHistogram: cv::equalizeHist(gray, out); return out;
    case ImageEqualization::kClahe: clahe_->apply(gray, out); return out;
  }
  return gray;
}

TrackedFeature KltTracker::makeFeature(TrackId id, const cv::Point2f& uv, TimestampNs first_t_ns, int length) const {
  TrackedFeature f;
  f.id = id;
  f.uv = Eigen::Vector2d(uv.x, uv.y);
  f.xn = camera_.unproject(f.uv).head<2>();
  f.length = length;
  f.first_t_ns = first_t_ns;
  return f;
}

const FlowPyramid* KltTracker::anchorPyramid(std::uint64_t frame) const {
  for (const auto& [index, pyramid] : anchor_pyramids_) {
    if (index == frame) return &pyramid;
  }
  return nullptr;
}

bool KltTracker::refineAffine(const cv::Mat& anchor_image, const cv::Mat& image, TrackAnchor& anchor,
                              cv::Point2f& point) const {
  AffineRefinementOptions affine;
  affine.half_window_px = options_.lk_window_px / 2;
  affine.max_iterations = options_.anchor_max_iterations;
  affine.epsilon_px = options_.anchor_epsilon_px;
  affine.max_deformation = options_.anchor_max_deformation;
  if (!anchor.patch) {
    anchor.patch = std::make_shared<const AffineTemplate>(
        makeAffineTemplate(anchor_image, Eigen::Vector2d(anchor.uv.x, anchor.uv.y), affine.half_window_px));
  }
  AffinePatch guess;
  guess.centre = Eigen::Vector2d(point.x, point.y);
  guess.A = anchor.A;
  const AffinePatch fit = refineAffinePatch(*anchor.patch, image, guess, affine);
  const double max_correction = options_.anchor_max_correction_px;
  if (!fit.ok || (fit.centre - guess.centre).squaredNorm() > max_correction * max_correction ||
      !camera_.isInside(fit.centre, options_.border_px)) {
    return false;
  }
  point = cv::Point2f(static_cast<float>(fit.centre.x()), static_cast<float>(fit.centre.y()));
  anchor.A = fit.A;
  return true;
}

std::vector<unsigned char> KltTracker::refineTranslation(const FlowPyramid& anchor, const FlowPyramid& pyramid,
                                                         const std::vector<std::size_t>& group,
                                                         const std::vector<TrackAnchor>& anchors,
                                                         std::vector<cv::Point2f>& points) const {
  std::vector<cv::Point2f> from, guesses;
  for (const std::size_t j : group) {
    from.push_back(anchors[j].uv);
    guesses.push_back(points[j]);
  }
  const FlowResult refined = refinePyramidalLk(anchor, pyramid, from, guesses, options_.anchor_pyramid_levels, options_);
  const double max_correction2 = options_.anchor_max_correction_px * options_.anchor_max_correction_px;
  std::vector<unsigned char> ok(group.size(), 0);
  for (std::size_t g = 0; g < group.size(); ++g) {
    const cv::Point2f p = refined.points[g];
    const cv::Point2f d = p - points[group[g]];
    if (refined.ok[g] != 0 && d.dot(d) <= max_correction2 && camera_.isInside(Eigen::Vector2d(p.x, p.y), options_.border_px)) {
      points[group[g]] = p;
      ok[g] = 1;
    }
  }
  return ok;
}

std::vector<std::size_t> KltTracker::refineAgainstAnchors(const FlowPyramid& pyramid, std::vector<TrackAnchor>& anchors,
                                                          std::vector<cv::Point2f>& points,
                                                          std::vector<unsigned char>& reanchor,
                                                          TrackingStats& stats) const {
  const std::size_t n = anchors.size();
  reanchor.assign(n, 0);
  std::vector<unsigned char> pass(n, 1);
  // A failed refinement re-anchors the track on the current frame, or drops it.
  auto refinementFailed = [&](std::size_t j) {
    if (options_.anchor_reanchor_on_failure) {
      reanchor[j] = 1;
      ++stats.reanchored;
    } else {
      pass[j] = 0;
      ++stats.rejected_anchor;
    }
  };
  // Grouped by anchor frame (at most anchor_max_age_frames + 1 groups): one pyramid
  // look-up per group, and one LK call per group for the translation-only refinement.
  std::vector<std::size_t> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return anchors[a].frame < anchors[b].frame; });
  std::size_t begin = 0;
  while (begin < n) {
    const std::uint64_t anchor_frame = anchors[order[begin]].frame;
    std::size_t end = begin;
    while (end < n && anchors[order[end]].frame == anchor_frame) ++end;
    const std::vector<std::size_t> group(order.begin() + static_cast<std::ptrdiff_t>(begin),
                                         order.begin() + static_cast<std::ptrdiff_t>(end));
    begin = end;
    // An anchor in the previous frame is the patch the frame-to-frame flow just used.
    const FlowPyramid* anchor = anchor_frame + 1 == frame_index_ ? nullptr : anchorPyramid(anchor_frame);
    if (anchor == nullptr) continue;
    if (options_.anchor_affine) {
      for (const std::size_t j : group) {
        if (!refineAffine((*anchor)[0], pyramid[0], anchors[j], points[j])) refinementFailed(j);
      }
    } else {
      const std::vector<unsigned char> ok = refineTranslation(*anchor, pyramid, group, anchors, points);
      for (std::size_t g = 0; g < group.size(); ++g) {
        if (ok[g] == 0) refinementFailed(group[g]);
      }
    }
  }
  std::vector<std::size_t> passed;
  passed.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (pass[j] != 0) passed.push_back(j);
  }
  return passed;
}

void KltTracker::continueTracks(const FlowPyramid& pyramid, TrackedFrame& frame, std::vector<TrackAnchor>& anchors) const {
  const std::size_t n = previous_features_.size();
  if (n == 0) return;
  std::vector<cv::Point2f> prev_points(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev_points[i] = cv::Point2f(static_cast<float>(previous_features_[i].uv.x()),
                                 static_cast<float>(previous_features_[i].uv.y()));
  }
  const FlowResult forward = trackPyramidalLk(previous_pyramid_, pyramid, prev_points, options_);

  // LK failures and points that left the usable image area.
  const double border = options_.border_px;
  std::vector<std::size_t> kept;
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d uv(forward.points[i].x, forward.points[i].y);
    if (forward.ok[i] != 0 && camera_.isInside(uv, border)) {
      kept.push_back(i);
    } else {
      ++frame.stats.lost_flow;
    }
  }

  if (options_.forward_backward_check && !kept.empty()) {
    std::vector<cv::Point2f> from, to;
    for (const std::size_t i : kept) {
      from.push_back(prev_points[i]);
      to.push_back(forward.points[i]);
    }
    const std::vector<float> errors = forwardBackwardErrors(previous_pyramid_, pyramid, from, to, options_);
    std::vector<std::size_t> passed;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      if (errors[j] <= options_.fb_threshold_px) {
        passed.push_back(kept[j]);
      } else {
        ++frame.stats.rejected_fb;
      }
    }
    kept.swap(passed);
  }

  std::vector<cv::Point2f> points(kept.size());
  std::vector<TrackAnchor> kept_anchors(kept.size());
  for (std::size_t j = 0; j < kept.size(); ++j) {
    points[j] = forward.points[kept[j]];
    kept_anchors[j] = previous_anchors_[kept[j]];
  }
  std::vector<unsigned char> reanchor(kept.size(), 0);
  if (options_.anchor_refinement && !kept.empty()) {
    std::vector<unsigned char> reanchor_all;
    const std::vector<std::size_t> passed = refineAgainstAnchors(pyramid, kept_anchors, points, reanchor_all, frame.stats);
    reanchor.clear();
    for (std::size_t p = 0; p < passed.size(); ++p) {
      const std::size_t j = passed[p];  // j >= p: compacted in place
      kept[p] = kept[j];
      points[p] = points[j];
      if (j != p) kept_anchors[p] = std::move(kept_anchors[j]);
      reanchor.push_back(reanchor_all[j]);
    }
    kept.resize(passed.size());
    points.resize(passed.size());
    kept_anchors.resize(passed.size());
  }

  std::vector<TrackedFeature> carried;
  std::vector<TrackAnchor> carried_anchors;
  carried.reserve(kept.size());
  carried_anchors.reserve(kept.size());
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const TrackedFeature& before = previous_features_[kept[j]];
    carried.push_back(makeFeature(before.id, points[j], before.first_t_ns, before.length + 1));
    TrackAnchor& anchor = kept_anchors[j];
    // An old anchor is replaced by the refined position here: the error then grows only
    // by one refinement per anchor_max_age_frames instead of one LK step per frame.
    if (reanchor[j] != 0 || frame_index_ - anchor.frame >= static_cast<std::uint64_t>(options_.anchor_max_age_frames)) {
      anchor = TrackAnchor{frame_index_, points[j], Eigen::Matrix2d::Identity(), nullptr};
    }
    carried_anchors.push_back(std::move(anchor));
  }

  if (options_.ransac && !carried.empty()) {
    std::vector<Eigen::Vector2d> xn0, xn1;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      xn0.push_back(previous_features_[kept[j]].xn);
      xn1.push_back(carried[j].xn);
    }
    EpipolarRansacOptions ransac;
    ransac.focal_px = 0.5 * (camera_.intrinsics().fx + camera_.intrinsics().fy);
    ransac.threshold_px = options_.ransac_threshold_px;
    ransac.confidence = options_.ransac_confidence;
    ransac.max_iterations = options_.ransac_max_iterations;
    const std::vector<unsigned char> inlier = epipolarInliers(xn0, xn1, ransac);
    std::vector<TrackedFeature> inliers;
    std::vector<TrackAnchor> inlier_anchors;
    inliers.reserve(carried.size());
    for (std::size_t j = 0; j < carried.size(); ++j) {
      if (inlier[j] != 0) {
        inliers.push_back(carried[j]);
        inlier_anchors.push_back(carried_anchors[j]);
      } else {
        ++frame.stats.rejected_ransac;
      }
    }
    carried.swap(inliers);
    carried_anchors.swap(inlier_anchors);
  }

  // previous_features_ is sorted by id and `carried` keeps its order, so both lists
  // are ascending and the lost ids fall out of one merge.
  std::size_t j = 0;
  for (const TrackedFeature& before : previous_features_) {
    if (j < carried.size() && carried[j].id == before.id) {
      ++j;
    } else {
      frame.lost_ids.push_back(before.id);
    }
  }
  frame.stats.tracked = static_cast<int>(carried.size());
  frame.features = std::move(carried);
  anchors = std::move(carried_anchors);
}

void KltTracker::detectNew(const cv::Mat& image, TrackedFrame& frame) {
  const int budget = options_.max_features - static_cast<int>(frame.features.size());
  if (budget <= 0) return;
  std::vector<cv::Point2f> existing;
  existing.reserve(frame.features.size());
  for (const TrackedFeature& f : frame.features) {
    existing.emplace_back(static_cast<float>(f.uv.x()), static_cast<float>(f.uv.y()));
  }
  const std::vector<cv::Point2f> corners = detectGridCorners(image, existing, budget, options_);
  for (const cv::Point2f& uv : corners) frame.features.push_back(makeFeature(next_id_++, uv, frame.t_ns, 1));
  frame.stats.detected = static_cast<int>(corners.size());
}

TrackedFrame KltTracker::track(TimestampNs t_ns, const cv::Mat& gray) {
  checkFrame(t_ns, gray);
  TrackedFrame frame;
  frame.t_ns = t_ns;
  const cv::Mat image = preprocess(gray);
  FlowPyramid pyramid = std::move(spare_pyramid_);
  spare_pyramid_.clear();
  buildFlowPyramidInto(image, options_, pyramid);
  std::vector<TrackAnchor> anchors;
  if (has_previous_) continueTracks(pyramid, frame, anchors);
  detectNew(image, frame);
  for (std::size_t i = anchors.size(); i < frame.features.size(); ++i) {
    const Eigen::Vector2d& uv = frame.features[i].uv;
    anchors.push_back(TrackAnchor{frame_index_, cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y())),
                                  Eigen::Matrix2d::Identity(), nullptr});
  }

  FlowPyramid released;  // no longer referred to once this frame's pyramid is the previous one
  if (options_.anchor_refinement) {
    // Keep this frame's pyramid (the cv::Mat headers share pixels) and every older one an
    // anchor still refers to.
    anchor_pyramids_.emplace_back(frame_index_, pyramid);
    std::uint64_t oldest = frame_index_;
    for (const TrackAnchor& a : anchors) oldest = std::min(oldest, a.frame);
    while (!anchor_pyramids_.empty() && anchor_pyramids_.front().first < oldest) {
      released = std::move(anchor_pyramids_.front().second);
      anchor_pyramids_.pop_front();
    }
  } else {
    released = std::move(previous_pyramid_);
  }
  has_previous_ = true;
  previous_t_ns_ = t_ns;
  previous_pyramid_ = std::move(pyramid);
  spare_pyramid_ = std::move(released);
  previous_features_ = frame.features;
  previous_anchors_ = std::move(anchors);
  ++frame_index_;
  return frame;
}

}  // namespace ssf
