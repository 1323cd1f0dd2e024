#include "ssf/evaluation/degradation_split.h"

#include <algorithm>
#include <stdexcept>

namespace ssf::evaluation {

std::string degradationName(DegradationKind kind) {
  // Spelled as in the labels CSV (degradations/include/ssf/degradations/labels.h).
  switch (kind) {
    case DegradationKind::kOcclusion: return "occlusion";
    case DegradationKind::kBlurNoise: return "blur_noise";
    case DegradationKind::kMissingImage: return "missing_image";
    case DegradationKind::kImuNoiseBias: return "imu_noise_bias";
    case DegradationKind::kMissingImu: return "missing_imu";
    case DegradationKind::kSpatialMisalignment: return "spatial_misalignment";
    case DegradationKind::kTemporalMisalignment: return "temporal_misalignment";
  }
  return "unknown";
}

DegradationMask maskOf(const FrameLabel& label) {
  DegradationMask mask = 0;
  for (const auto& applied : label.applied) mask |= 1u << static_cast<unsigned>(applied.kind);
  return mask;
}

std::vector<DegradationMask> masksAtTimes(const std::vector<FrameLabel>& labels, const std::vector<TimestampNs>& times,
                                          TimestampNs tolerance_ns) {
  std::vector<DegradationMask> masks(times.size(), kUnlabelled);
  for (std::size_t i = 0; i < times.size(); ++i) {
    const TimestampNs t = times[i];
    const auto later = std::lower_bound(labels.begin(), labels.end(), t,
                                        [](const FrameLabel& l, TimestampNs time) { return l.t_ns < time; });
    const FrameLabel* best = nullptr;
    TimestampNs best_dt = tolerance_ns + 1;
    if (later != labels.end() && later->t_ns - t < best_dt) {
      best = &*later;
      best_dt = later->t_ns - t;
    }
    if (later != labels.begin() && t - std::prev(later)->t_ns < best_dt) best = &*std::prev(later);
    if (best != nullptr) masks[i] = maskOf(*best);
  }
  return masks;
}

DegradationMask spanMask(const std::vector<DegradationMask>& frame_masks, std::size_t first, std::size_t last) {
  if (last >= frame_masks.size() || first > last) throw std::out_of_range("spanMask: span outside the frames");
  DegradationMask mask = 0;
  bool any_labelled = false;
  for (std::size_t k = first + 1; k <= last; ++k) {
    if (frame_masks[k] == kUnlabelled) continue;
    any_labelled = true;
    mask |= frame_masks[k];
  }
  return any_labelled || first == last ? mask : kUnlabelled;
}

std::map<std::string, std::vector<std::size_t>> groupIndices(const std::vector<DegradationMask>& masks) {
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    groups["all"].push_back(i);
    if (masks[i] == kUnlabelled) continue;
    if (masks[i] == 0) groups["clean"].push_back(i);
    for (std::size_t k = 0; k < kDegradationKindCount; ++k) {
      if (masks[i] & (1u << k)) groups[degradationName(static_cast<DegradationKind>(k))].push_back(i);
    }
  }
  return groups;
}

std::map<std::string, ErrorStatistics> splitStatistics(const std::vector<double>& errors,
                                                       const std::vector<DegradationMask>& masks) {
  if (errors.size() != masks.size()) throw std::invalid_argument("splitStatistics: one mask per error needed");
  std::map<std::string, ErrorStatistics> result;
  for (const auto& [name, indices] : groupIndices(masks)) {
    std::vector<double> subset;
    subset.reserve(indices.size());
    for (const std::size_t i : indices) subset.push_back(errors[i]);
    result[name] = computeStatistics(subset);
  }
  return result;
}

}  // namespace ssf::evaluation
