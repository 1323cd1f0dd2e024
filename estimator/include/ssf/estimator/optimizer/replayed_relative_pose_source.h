#pragma once
// A RelativePoseSource that replays recorded learned measurements (the CSV `ssf run
// --measurements` writes, read by evaluation/relative_pose_csv.h), so the hybrid
// sliding window can be re-run and tuned without libtorch: `ssf run -e hybrid-replay
// --replay-measurements M.csv`. The network's output depends only on its input, never
// on the estimator, so a run fed the recording of another run sees the same measurements.
//
// Matching: a frame gets the recorded measurement whose (t_prev_ns, t_curr_ns) are the
// previous frame fed and this frame (camera clock); a frame without one gets nothing,
// as a source that had no pair. reset() forgets the previous frame, as the network's does.
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf::optimizer {

/// Rows read back from the CSV carry no has_predicted_variance flag (the CSV has no
/// column for it); the learned front end always predicts its variance, so rows whose six
/// variances are finite and positive are marked predicted, as the recorded run saw them.
std::vector<RelativePoseMeasurement> markPredictedVariances(std::vector<RelativePoseMeasurement> measurements);

class ReplayedRelativePoseSource final : public RelativePoseSource {
 public:
  /// Throws std::invalid_argument when two measurements share (t_prev_ns, t_curr_ns).
  explicit ReplayedRelativePoseSource(const std::vector<RelativePoseMeasurement>& measurements);

  std::string name() const override { return "replay"; }
  void feedImu(const ImuSample&) override {}
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override;
  void reset() override { previous_t_ns_.reset(); }

  std::size_t replayed() const { return replayed_; }   ///< measurements handed out so far
  std::size_t unmatched() const { return unmatched_; } ///< frames (after the first) with no recording

 private:
  std::map<std::pair<TimestampNs, TimestampNs>, RelativePoseMeasurement> by_times_;
  std::optional<TimestampNs> previous_t_ns_;
  std::size_t replayed_ = 0;
  std::size_t unmatched_ = 0;
};

}  // namespace ssf::optimizer
