// The IMU side of the window: the sample buffer, and a new frame's preintegration and
// predicted state (the linearization point of its solve and the outlier tests' reference).
#include <algorithm>
#include <stdexcept>

#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {
namespace {

bool plausible(const ImuSample& s, const FailureDetectionOptions& f) {
  return s.gyro.allFinite() && s.accel.allFinite() && s.accel.norm() <= f.max_imu_accel_mps2 &&
         s.gyro.norm() <= f.max_imu_gyro_radps;
}

/// The longest stretch without a sample inside (from, to]: a dropout, or implausible samples dropped.
TimestampNs largestImuGap(const std::vector<ImuSample>& imu, TimestampNs from, TimestampNs to) {
  TimestampNs largest_gap = 0;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    if (imu[i].t_ns <= from) continue;
    largest_gap = std::max(largest_gap, std::min(imu[i].t_ns, to) - std::max(imu[i - 1].t_ns, from));
    if (imu[i].t_ns >= to) break;
  }
  return largest_gap;
}

/// next's pose and velocity from prev's through the preintegration; biases carried over.
void predictState(const WindowFrame& prev, const ImuPreintegration& preintegration, WindowFrame& next) {
  const double dt = preintegration.deltaTime();
  const SE3 T_i = prev.T_W_B();
  const Eigen::Matrix3d R_i = T_i.rotationMatrix();
  const Eigen::Quaterniond q_j = T_i.rotation() * preintegration.deltaRotation();
  const Eigen::Vector3d p_j = T_i.translation() + prev.v() * dt + 0.5 * kGravityW * dt * dt +
                              R_i * preintegration.deltaPosition();
  next.setPose(SE3(q_j, p_j));
  next.p_predicted = p_j;
  next.v() = prev.v() + kGravityW * dt + R_i * preintegration.deltaVelocity();
  next.bg() = prev.bg();
  next.ba() = prev.ba();
}

}  // namespace

void SlidingWindowEstimator::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  if (!plausible(sample, options_.failure) || (!imu_.empty() && sample.t_ns <= imu_.back().t_ns)) {
    ++stats_.imu_dropped;  // never integrated; the hole is bridged like a dropout
    return;
  }
  imu_.push_back(sample);
  if (learned_ && usesLearned()) learned_->feedImu(sample);
  trimImuBuffer();
  processPending();
}

bool SlidingWindowEstimator::imuCovers(TimestampNs t_imu_ns) const {
  return !imu_.empty() && imu_.back().t_ns >= t_imu_ns;
}

void SlidingWindowEstimator::trimImuBuffer() {
  TimestampNs keep_from;
  if (!window_.empty()) {
    keep_from = window_.back()->t_imu_ns;   // integration restarts at the newest frame
    if (!pending_.empty()) keep_from = std::min(keep_from, pending_.front().t_cam_ns);
  } else if (!pending_.empty()) {
    keep_from = pending_.front().t_cam_ns + options_.time_offset_ns - secondsToNs(0.5);
    if (init_state_) keep_from = std::min(keep_from, init_state_->t_ns);
  } else {
    keep_from = imu_.back().t_ns - secondsToNs(startWindowS() + 0.2);
  }
  // Keep the last sample at or before keep_from (integration brackets with it).
  auto first_after = std::upper_bound(imu_.begin(), imu_.end(), keep_from,
                                      [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  if (first_after - imu_.begin() > 1) imu_.erase(imu_.begin(), first_after - 1);
}

std::optional<std::string> SlidingWindowEstimator::predict(const WindowFrame& prev, WindowFrame& next) {
  // Preintegrated at prev's bias.
  auto preintegration = std::make_shared<ImuPreintegration>(prev.bg(), prev.ba(), options_.imu_noise);
  try {
    BridgedHoles holes;
    holes.max_gap_s = options_.max_imu_gap_s;
    holes.model = options_.imu_hole;
    integrateRange(*preintegration, imu_, prev.t_imu_ns, next.t_imu_ns, &holes);
  } catch (const std::invalid_argument& e) {
    return std::string("IMU preintegration: ") + e.what();
  }
  next.imu_gap = nsToSeconds(largestImuGap(imu_, prev.t_imu_ns, next.t_imu_ns)) > options_.max_imu_gap_s;
  if (next.imu_gap) {
    ++stats_.imu_gaps;
    if (options_.imu_gap_information_scale < 1.0) {
      next.imu_loss = std::make_unique<ceres::ScaledLoss>(nullptr, options_.imu_gap_information_scale,
                                                          ceres::TAKE_OWNERSHIP);
    }
  }
  predictState(prev, *preintegration, next);
  next.preintegration = std::move(preintegration);
  return std::nullopt;
}

}  // namespace ssf::optimizer
