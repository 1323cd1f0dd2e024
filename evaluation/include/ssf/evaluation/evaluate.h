#pragma once
// One call that associates, aligns and computes every metric of DESIGN §6, split per
// degradation label when labels are given. Relative metrics (paper, RPE, KITTI) are
// taken on the aligned estimate: a rigid alignment leaves them unchanged (they are
// invariant to T -> A T), a Sim3 alignment corrects the scale first (as evo_rpe -as).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ssf/degradations/labels.h"
#include "ssf/evaluation/alignment.h"
#include "ssf/evaluation/association.h"
#include "ssf/evaluation/degradation_split.h"
#include "ssf/evaluation/kitti_odometry.h"
#include "ssf/evaluation/motion_bias.h"
#include "ssf/evaluation/statistics.h"

namespace ssf::evaluation {

/// evo_rpe's choices (evo/core/metrics.py RPE, id_pairs_from_delta): pairs are picked on
/// the (aligned) estimate's path unless `pairs_from_reference`, and all-pairs mode
/// accepts a path length within relative_tolerance * delta of delta.
struct RpeOptions {
  std::vector<double> deltas_m = {1.0, 10.0};  ///< [m] path-length deltas between pair poses
  bool all_pairs = false;              ///< evo --all_pairs: a pair from every pose
  double relative_tolerance = 0.1;     ///< [-] evo --delta_tol: all-pairs acceptance, relative to delta
  bool pairs_from_reference = false;   ///< evo --pairs_from_reference: pick pairs on the ground truth's path
};

struct EvaluationOptions {
  AssociationOptions association;
  AlignmentMethod alignment = AlignmentMethod::kSe3;  ///< how the estimate is aligned before ATE
  std::size_t align_first_n = 0;   ///< [poses] align on the first N associated poses; 0 = all
  KittiOptions kitti;
  RpeOptions rpe;
  double label_tolerance_s = 0.005;  ///< [s] a label belongs to the associated pose within this time
};

/// One metric: a translation and a rotation error per sample, statistics, and the split.
struct Metric {
  std::string name;               ///< "ate", "frame_to_frame", "rpe_10m", "kitti"
  std::string description;        ///< one line for tables
  std::string translation_unit;   ///< "m" or "%"
  std::string rotation_unit;      ///< "deg" or "deg/100m"
  std::vector<double> translation;
  std::vector<double> rotation;
  std::vector<double> distance_m;        ///< [m] ground-truth path length at each sample's end
  std::vector<DegradationMask> masks;    ///< per sample (empty without labels)
  ErrorStatistics translation_stats;
  ErrorStatistics rotation_stats;
  std::map<std::string, ErrorStatistics> translation_by_label;  ///< groups of degradation_split.h
  std::map<std::string, ErrorStatistics> rotation_by_label;
};

struct EvaluationResult {
  Association association;
  AlignmentMethod alignment_method = AlignmentMethod::kSe3;
  std::size_t aligned_on = 0;          ///< poses the alignment used
  Similarity alignment;
  std::vector<SE3> T_W_B_est_aligned;  ///< the estimate after alignment, paired with association
  std::vector<double> distance_m;      ///< [m] ground-truth path length per associated pose
  KittiResult kitti;
  MotionBias motion_bias;              ///< systematic heading and step-length error (motion_bias.h)
  std::vector<Metric> metrics;
  bool has_labels = false;

  /// nullptr when absent.
  const Metric* find(const std::string& name) const;
};

/// Throws InputError when the trajectories do not overlap in time (association.h).
EvaluationResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate, const EvaluationOptions& options,
                          const std::optional<std::vector<FrameLabel>>& labels = std::nullopt,
                          const TrajectoryDescription& ground_truth_description = {},
                          const TrajectoryDescription& estimate_description = {});

}  // namespace ssf::evaluation
