#include "ssf/frontends/klt_tracker.h"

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

void KltTracker::continueTracks(const FlowPyramid& pyramid, TrackedFrame& frame) const {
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

  std::vector<TrackedFeature> carried;
  carried.reserve(kept.size());
  for (const std::size_t i : kept) {
    const TrackedFeature& before = previous_features_[i];
    carried.push_back(makeFeature(before.id, forward.points[i], before.first_t_ns, before.length + 1));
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
    inliers.reserve(carried.size());
    for (std::size_t j = 0; j < carried.size(); ++j) {
      if (inlier[j] != 0) {
        inliers.push_back(carried[j]);
      } else {
        ++frame.stats.rejected_ransac;
      }
    }
    carried.swap(inliers);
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
  FlowPyramid pyramid = buildFlowPyramid(image, options_);
  if (has_previous_) continueTracks(pyramid, frame);
  detectNew(image, frame);

  has_previous_ = true;
  previous_t_ns_ = t_ns;
  previous_pyramid_ = std::move(pyramid);
  previous_features_ = frame.features;
  return frame;
}

}  // namespace ssf
