#pragma once
// How much a learned relative rotation can be trusted, measured against the gyroscope
// (LearnedResidualOptions::rotation_consistency_frames documents why and the formula).
//
// Over one frame pair the gyroscope's relative rotation is far more precise than a
// network's (EuRoC-grade gyro: ~0.002 deg in 50 ms; the shipped networks: ~0.2 deg), so
// the disagreement d = Log(ΔR_imu⁻¹ · ΔR_learned) of a pair with a complete IMU window is,
// to first order, the network's rotation error. This keeps the last H of them and turns
// their robust statistics into a variance floor per axis that accounts for errors that
// are correlated in time (a drift), which the network's own variance head does not.
#include <cstddef>
#include <deque>
#include <optional>

#include <Eigen/Core>

namespace ssf::optimizer {

class LearnedRotationConsistency {
 public:
  /// horizon H >= 1 pairs kept; min_samples >= 1 before a floor is given.
  LearnedRotationConsistency(int horizon, int min_samples);

  /// d [rad] of one pair (body frame of the later frame); non-finite ones are ignored.
  void add(const Eigen::Vector3d& disagreement);

  /// Per-axis variance floor [rad²]: s² + (H − 1)·max(0, m² − s²·π/(2n)), with m the
  /// median of d, s² = median(d²)/0.455 and n the samples; nullopt before min_samples.
  std::optional<Eigen::Vector3d> varianceFloor() const;

  std::size_t samples() const { return history_.size(); }

 private:
  std::size_t horizon_;
  std::size_t min_samples_;
  std::deque<Eigen::Vector3d> history_;
};

}  // namespace ssf::optimizer
