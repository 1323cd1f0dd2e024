#pragma once
// Interpretability of the selective-fusion masks (paper Fig. 4 and Fig. 5): how much of
// the visual and of the inertial feature the fusion mask kept, per degradation label and
// against the true angular and linear speed of the frame pair.
//
// Inputs: per-pair measurements (relative_pose_csv.h), the per-frame degradation labels
// (optional) and the ground-truth body trajectory. A pair (k-1, k) carries the labels of
// the frames after k-1 up to and including k (degradation_split.h spanMask). Its speeds
// come from the ground truth interpolated at t_prev and t_curr (association.h; camera
// stamps are shifted by the association's estimate_time_offset_ns, i.e. td):
//   angular speed = |log(R_W_B(prev)^T R_W_B(curr))| / dt   [deg/s in the outputs]
//   linear speed  = |p_W_B(curr) - p_W_B(prev)| / dt         [m/s]
// A selection rate is the mean of the per-pair rates over the pairs of a group; NaN
// rates (no inertial branch) are left out of that mean, so each rate has its own count.
//
// Speed bins: bin_count equal bins over [0, max speed seen], or a fixed bin_width from 0;
// bin i holds speeds in [i w, (i+1) w), the last bin also its upper edge.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/datasets/trajectory.h"
#include "ssf/degradations/labels.h"
#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/evaluation/association.h"
#include "ssf/evaluation/degradation_split.h"

namespace ssf::evaluation {

struct SpeedBinning {
  int bin_count = 10;      ///< equal bins over [0, max speed] when bin_width is 0; >= 1
  double bin_width = 0.0;  ///< fixed bin width (deg/s or m/s); 0 = from bin_count
};

struct MaskAnalysisOptions {
  SpeedBinning angular;                  ///< bins of angular speed [deg/s]
  SpeedBinning linear;                   ///< bins of linear speed [m/s]
  TimestampNs label_tolerance_ns = 1'000'000;  ///< [ns] a frame stamp matches a label within this
  AssociationOptions association;        ///< ground-truth interpolation (and td as estimate_time_offset_ns)
};

/// Ground-truth motion of one frame pair; NaN when the ground truth does not cover it.
struct PairMotion {
  double angular_speed_deg_s = 0.0;  ///< [deg/s]
  double linear_speed_m_s = 0.0;     ///< [m/s]
};

/// Mean selection rates over a set of pairs.
struct SelectionRates {
  std::size_t pairs = 0;            ///< pairs in the set
  std::size_t visual_count = 0;     ///< pairs with a (non-NaN) visual rate
  double visual_mean = 0.0;         ///< NaN when visual_count is 0
  std::size_t inertial_count = 0;   ///< pairs with a (non-NaN) inertial rate
  double inertial_mean = 0.0;       ///< NaN when inertial_count is 0
};

struct LabelSelection {
  std::string group;  ///< "all", "clean", a kind name ("occlusion", ...) or "unlabelled"
  SelectionRates rates;
};

struct SpeedBinSelection {
  double lower = 0.0;  ///< bin edges (deg/s or m/s)
  double upper = 0.0;
  SelectionRates rates;
};

struct MaskAnalysis {
  std::vector<RelativePoseMeasurement> measurements;
  std::vector<DegradationMask> masks;  ///< per measurement (kUnlabelled without labels)
  std::vector<PairMotion> motions;     ///< per measurement
  std::size_t pairs_without_ground_truth = 0;
  /// "all", then "clean" and each kind in declaration order (only groups with pairs),
  /// then "unlabelled" when some pairs found no label while labels were given.
  std::vector<LabelSelection> by_label;
  std::vector<SpeedBinSelection> by_angular_speed;  ///< [deg/s]
  std::vector<SpeedBinSelection> by_linear_speed;   ///< [m/s]
};

/// Mean rates of the pairs at `indices`.
SelectionRates selectionRates(const std::vector<RelativePoseMeasurement>& measurements,
                              const std::vector<std::size_t>& indices);

/// Per-pair degradation masks: OR of the labels of the frames in (prev, curr]. When
/// t_prev matches no label (within the tolerance) frame k's label alone counts; when
/// t_curr matches none the pair is kUnlabelled.
std::vector<DegradationMask> pairDegradationMasks(const std::vector<FrameLabel>& labels,
                                                  const std::vector<RelativePoseMeasurement>& measurements,
                                                  TimestampNs tolerance_ns);

/// Per-pair ground-truth speeds (NaN where not covered).
std::vector<PairMotion> pairMotions(const Trajectory& ground_truth,
                                    const std::vector<RelativePoseMeasurement>& measurements,
                                    const AssociationOptions& options);

/// Bins `values` (NaN skipped) and averages the rates in each bin.
std::vector<SpeedBinSelection> selectionBySpeed(const std::vector<RelativePoseMeasurement>& measurements,
                                                const std::vector<double>& values, const SpeedBinning& binning);

/// The whole analysis. `labels` may be empty (then only "all" is in by_label).
/// Throws std::invalid_argument on bad binning options.
MaskAnalysis analyzeMasks(std::vector<RelativePoseMeasurement> measurements, const std::vector<FrameLabel>& labels,
                          const Trajectory& ground_truth, const MaskAnalysisOptions& options = {});

/// Writes (atomically) into `dir` (created): selection_by_label.csv,
/// selection_by_angular_speed.csv, selection_by_linear_speed.csv and pairs.csv
/// (one row per measurement with its speeds, labels and rates). NaN is written "nan".
void writeMaskAnalysisCsv(const MaskAnalysis& analysis, const std::filesystem::path& dir);

}  // namespace ssf::evaluation
