#include "ssf/estimator/optimizer/replayed_relative_pose_source.h"

#include <stdexcept>
#include <string>

namespace ssf::optimizer {

std::vector<RelativePoseMeasurement> markPredictedVariances(std::vector<RelativePoseMeasurement> measurements) {
  for (RelativePoseMeasurement& m : measurements) {
    m.has_predicted_variance = m.variance.allFinite() && (m.variance.array() > 0.0).all();
  }
  return measurements;
}

ReplayedRelativePoseSource::ReplayedRelativePoseSource(const std::vector<RelativePoseMeasurement>& measurements) {
  for (const RelativePoseMeasurement& m : measurements) {
    if (!by_times_.emplace(std::make_pair(m.t_prev_ns, m.t_curr_ns), m).second) {
      throw std::invalid_argument("replayed measurements: two rows for the pair " + std::to_string(m.t_prev_ns) +
                                  " -> " + std::to_string(m.t_curr_ns));
    }
  }
}

std::optional<RelativePoseMeasurement> ReplayedRelativePoseSource::feedFrame(const FrameInput& frame) {
  std::optional<RelativePoseMeasurement> out;
  if (previous_t_ns_) {
    const auto it = by_times_.find({*previous_t_ns_, frame.t_ns});
    if (it != by_times_.end()) {
      out = it->second;
      ++replayed_;
    } else {
      ++unmatched_;
    }
  }
  previous_t_ns_ = frame.t_ns;
  return out;
}

}  // namespace ssf::optimizer
