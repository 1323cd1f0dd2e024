// Starting the window without a known state: static (at rest) and, with KLT tracks,
// dynamic (while moving; dynamic_initializer.h).
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

#include <algorithm>

namespace ssf::optimizer {

double SlidingWindowEstimator::startWindowS() const {
  const bool dynamic = triesDynamic(options_.initialization) && usesVisual();
  return std::max(triesStatic(options_.initialization) ? options_.static_init.window_s : 0.0,
                  dynamic ? options_.dynamic_init.window_s : 0.0);
}

bool SlidingWindowEstimator::tryToStart(const PendingFrame& frame) {
  // The start window's tracks: the visual stillness vote and the dynamic problem.
  const TimestampNs t_imu_ns = frame.t_cam_ns + options_.time_offset_ns;
  if (usesVisual() && !frame.image_missing) start_frames_.push_back({t_imu_ns, frame.observations});
  while (!start_frames_.empty() && nsToSeconds(t_imu_ns - start_frames_.front().t_ns) > startWindowS()) {
    start_frames_.pop_front();
  }
  if (triesStatic(options_.initialization) && tryStaticStart()) return true;
  return triesDynamic(options_.initialization) && usesVisual() && tryDynamicStart();
}

bool SlidingWindowEstimator::tryStaticStart() {
  const StaticInitResult init = initializeStatic(imu_, options_.static_init);
  if (!init.state) {
    diagnostics_.not_started_reason = "static start: " + init.reason;
    return false;
  }
  // The IMU cannot tell rest from smooth motion; the features of the still window can.
  auto first = start_frames_.begin();
  while (first != start_frames_.end() &&
         nsToSeconds(start_frames_.back().t_ns - first->t_ns) > options_.static_init.window_s) {
    ++first;
  }
  if (start_frames_.end() - first >= 2) {
    const std::string moving = visualMotionReason(first->observations, start_frames_.back().observations,
                                                  options_.visual.focal_length_px, options_.static_init);
    if (!moving.empty()) {
      diagnostics_.not_started_reason = "static start: " + moving;
      return false;
    }
  }
  init_state_ = init.state;
  initialized_from_static_ = true;
  start_frames_.clear();
  diagnostics_.not_started_reason.clear();
  return true;
}

bool SlidingWindowEstimator::tryDynamicStart() {
  std::vector<DynamicInitFrame> frames;
  for (const DynamicInitFrame& f : start_frames_) {
    if (nsToSeconds(start_frames_.back().t_ns - f.t_ns) <= options_.dynamic_init.window_s) frames.push_back(f);
  }
  const DynamicInitResult init = initializeDynamic(imu_, frames, options_.T_B_C, options_.visual.focal_length_px,
                                                   options_.dynamic_init);
  if (!init.state) {
    diagnostics_.not_started_reason = "dynamic start: " + init.reason;
    return false;
  }
  init_state_ = init.state;
  initialized_dynamically_ = true;
  diagnostics_.start = "dynamic";
  diagnostics_.not_started_reason.clear();
  start_frames_.clear();
  return true;
}

}  // namespace ssf::optimizer
