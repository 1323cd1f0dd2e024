#pragma once
// Per-frame labels: which degradations touched each frame, with their parameters.
// Written next to every result so metrics and fusion masks can be split per kind.
//
// CSV form (one row per camera frame of the clean sequence, in time order):
//   #timestamp [ns],frame_index,kinds,parameters
//   1403715273262142976,0,none,
//   1403715273312142976,1,occlusion|blur_noise,occlusion.x=12;occlusion.y=40;occlusion.size=64;blur_noise.sigma=3.75
// `kinds` is '|'-separated (or "none"); `parameters` is ';'-separated kind.key=value.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ssf/core/time.h"

namespace ssf {

enum class DegradationKind {
  kOcclusion,             ///< "occlusion"
  kBlurNoise,             ///< "blur_noise"
  kMissingImage,          ///< "missing_image"
  kImuNoiseBias,          ///< "imu_noise_bias"
  kMissingImu,            ///< "missing_imu"
  kSpatialMisalignment,   ///< "spatial_misalignment"
  kTemporalMisalignment,  ///< "temporal_misalignment"
};

inline constexpr std::size_t kDegradationKindCount = 7;

std::string toString(DegradationKind kind);
std::optional<DegradationKind> degradationKindFromString(const std::string& name);

struct AppliedDegradation {
  DegradationKind kind;
  std::map<std::string, double> parameters;  ///< e.g. {"sigma_x", 3.75}; keys and units: degradation_plan.h
};

struct FrameLabel {
  TimestampNs t_ns = 0;
  std::size_t frame_index = 0;
  std::vector<AppliedDegradation> applied;  ///< empty = clean frame

  bool has(DegradationKind kind) const;
  /// The entry for `kind`, or nullptr when the frame was not touched by it.
  const AppliedDegradation* find(DegradationKind kind) const;
};

/// All kinds in declaration order (the order labels list them in).
const std::vector<DegradationKind>& allDegradationKinds();

/// Atomic write (temporary name, then rename).
void writeLabelsCsv(const std::vector<FrameLabel>& labels, const std::filesystem::path& path);
/// Throws InputError naming file, line and field.
std::vector<FrameLabel> readLabelsCsv(const std::filesystem::path& path);

}  // namespace ssf
