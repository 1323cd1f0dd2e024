#pragma once
// Alignment of an estimate to ground truth before absolute errors are taken.
//
//  - none:   the estimate as it is.
//  - se3:    rotation + translation minimising sum |p_gt - (R p_est + t)|^2 (Umeyama 1991,
//            "Least-squares estimation of transformation parameters between two point
//            patterns", without scale) — evo `-a`.
//  - sim3:   the same with a scale s: p_gt ~ s R p_est + t (Umeyama with scale) — evo `-as`.
//  - posyaw: translation + rotation about the world z axis only (4-DoF; gravity makes
//            roll and pitch observable for VIO, so they must stay in the error) — the
//            "posyaw" of rpg_trajectory_evaluation (Zhang & Scaramuzza, IROS 2018).
// Only positions enter (as in evo and rpg). The first `first_n` pairs are used (0 = all),
// like evo's `--n_to_align` and rpg's `n_aligned`; with exactly one pose, se3/posyaw
// align that pose's full rotation (posyaw: its yaw), as rpg does.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/se3.h"

namespace ssf::evaluation {

enum class AlignmentMethod { kNone, kSe3, kSim3, kPosYaw };

std::string toString(AlignmentMethod method);
/// "none" | "se3" | "sim3" | "posyaw"; nullopt otherwise.
std::optional<AlignmentMethod> alignmentMethodFromString(const std::string& name);

/// p_gt = scale * R * p_est + t; a pose maps as T_gt = [R t] * [R_est, scale * p_est].
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;

  SE3 apply(const SE3& T_W_B) const;
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
};

/// Least-squares similarity taking `source` points onto `target` (same count, >= 2):
/// Umeyama's closed form with the reflection guard (det(U) det(V) < 0 flips the last
/// singular direction). Scale fixed to 1 unless `with_scale`.
Similarity umeyama(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                   bool with_scale);

/// Best rotation about z plus translation taking `source` onto `target` (>= 1 point).
/// With centred points d (source) and m (target), sum m^T Rz(theta) d is maximal at
/// theta = atan2(C01 - C10, C00 + C11), C = sum d m^T.
Similarity alignPositionYaw(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target);

/// Aligns `estimate` onto `ground_truth` (paired, same length) with `method`, using the
/// first `first_n` pairs (0 or more than available = all). Throws std::invalid_argument
/// for mismatched or empty input.
Similarity align(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate, AlignmentMethod method,
                 std::size_t first_n = 0);

}  // namespace ssf::evaluation
