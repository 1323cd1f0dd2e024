#pragma once
// Timing statistics of a sequence's streams (what `ssf inspect` prints): counts, rates,
// gaps, dropped samples, duplicates, and how much of the sensor time the ground truth covers.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ssf/datasets/sequence.h"
#include "ssf/core/time.h"

namespace ssf {

struct SequenceStatsOptions {
  double gap_factor = 1.5;  ///< an interval longer than gap_factor x the median period is a gap [-]
};

struct StreamStats {
  std::string name;                 ///< "cam0", "imu0", "ground_truth"
  std::size_t count = 0;            ///< samples
  TimestampNs first_ns = 0;         ///< [ns]; 0 when empty
  TimestampNs last_ns = 0;          ///< [ns]; 0 when empty
  double duration_s = 0;            ///< last - first [s]
  double median_period_s = 0;       ///< median interval between samples [s]; 0 with < 2 samples
  double median_rate_hz = 0;        ///< 1 / median period [Hz]; 0 with < 2 samples
  std::size_t gap_count = 0;        ///< intervals longer than gap_factor x median period
  double largest_gap_s = 0;         ///< longest such interval [s]; 0 without gaps
  std::size_t dropped_estimate = 0; ///< samples missing in the gaps: sum of round(gap / median) - 1
  std::size_t duplicate_count = 0;  ///< intervals <= 0 (repeated or backwards timestamps)
};

/// Ground-truth coverage of one sensor stream's time range.
struct Coverage {
  std::string stream;        ///< the stream whose range is covered ("imu0", "cam0")
  double range_s = 0;        ///< the stream's duration [s]
  double covered_s = 0;      ///< part of it inside ground-truth intervals that are not gaps [s]
  double fraction = 0;       ///< covered_s / range_s, 1 for an empty range that lies inside the ground truth
  double uncovered_start_s = 0;  ///< stream time before the first ground-truth sample [s]
  double uncovered_end_s = 0;    ///< stream time after the last ground-truth sample [s]
};

struct SequenceStats {
  std::vector<StreamStats> cameras;
  StreamStats imu;
  std::optional<StreamStats> ground_truth;  ///< absent when the sequence has none
  std::vector<Coverage> coverage;           ///< IMU first, then each camera; empty without ground truth
};

/// Statistics of one time-ordered stream (times as given, not re-sorted).
StreamStats computeStreamStats(const std::string& name, const std::vector<TimestampNs>& times,
                               const SequenceStatsOptions& options = {});

SequenceStats computeSequenceStats(const Sequence& sequence, const SequenceStatsOptions& options = {});

}  // namespace ssf
