#pragma once
// Splitting any per-sample error series by the degradations that touched its frames.
//
// A sample (a pose, a frame pair, a segment) carries a bit mask of DegradationKind bits:
// the OR over the labelled frames it spans. Groups: "all", "clean" (mask 0) and one group
// per kind present (every sample whose mask has that bit; a sample with two kinds counts
// in both). Samples whose frames have no label at all are in "all" only.
// Works from the label structs alone (ssf/degradations/labels.h), no label I/O needed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ssf/degradations/labels.h"
#include "ssf/core/time.h"
#include "ssf/evaluation/statistics.h"

namespace ssf::evaluation {

using DegradationMask = std::uint32_t;
/// Bit for samples none of whose frames had a label.
inline constexpr DegradationMask kUnlabelled = 1u << 31;

/// The label name of a kind ("occlusion", "blur_noise", ...), as in the labels CSV.
std::string degradationName(DegradationKind kind);
DegradationMask maskOf(const FrameLabel& label);

/// Mask of every time in `times`: the label whose stamp is nearest, when within
/// `tolerance_ns`; kUnlabelled otherwise. `labels` must be sorted by time.
std::vector<DegradationMask> masksAtTimes(const std::vector<FrameLabel>& labels, const std::vector<TimestampNs>& times,
                                          TimestampNs tolerance_ns);

/// Mask of the span (first, last] of per-frame masks: what happened to any frame
/// after `first` up to and including `last` (a pair's motion is affected by its end
/// frame and everything between).
DegradationMask spanMask(const std::vector<DegradationMask>& frame_masks, std::size_t first, std::size_t last);

/// Statistics per group ("all", "clean", kind names), only groups with samples.
std::map<std::string, ErrorStatistics> splitStatistics(const std::vector<double>& errors,
                                                       const std::vector<DegradationMask>& masks);

/// Per group, the indices of the samples in it (same grouping as splitStatistics).
std::map<std::string, std::vector<std::size_t>> groupIndices(const std::vector<DegradationMask>& masks);

}  // namespace ssf::evaluation
