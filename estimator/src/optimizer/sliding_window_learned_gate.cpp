// The learned measurement in the window: its weighting, the translation-bias state carried
// from frame to frame, the gyro check of its rotation, and the gate against the IMU
// prediction (outliers, and a run of them as a divergence). DESIGN.md §9.
#include <algorithm>
#include <cmath>

#include "sliding_window_state.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/optimizer/learned_residual_weighting.h"
#include "ssf/estimator/optimizer/learned_rotation_consistency.h"
#include "ssf/estimator/optimizer/learned_translation_whiteness.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {
namespace {

// Below this slow share an axis counts as white (α = 0, the state not in its factor): even
// a small slow state hides a velocity error of σ_b / Δt. Its Gauss-Markov link keeps this
// share so that it stays well posed.
constexpr double kWhiteAxisShare = 0.05;

}  // namespace

bool SlidingWindowEstimator::usesLearnedBias() const {
  return usesLearned() && options_.learned.translation_bias_correlation_frames > 0.0;
}

Eigen::Vector3d SlidingWindowEstimator::biasStd(const WindowFrame& frame) const {
  if (frame.bias_std) return *frame.bias_std;
  return stationaryBiasStd(RelativePoseMeasurement{}, frame.bias_alpha);   // the configured variance
}

Eigen::Vector3d SlidingWindowEstimator::stationaryBiasStd(const RelativePoseMeasurement& measurement,
                                                          const Eigen::Vector3d& alpha) const {
  // White axes (α = 0) keep the smallest share in their Gauss-Markov link.
  return learnedTranslationBiasStd(measurement, options_.learned, alpha.cwiseMax(kWhiteAxisShare));
}

Eigen::Vector3d SlidingWindowEstimator::learnedBiasAlpha() const {
  const double largest = options_.learned.translation_bias_fraction;
  const std::optional<Eigen::Vector3d> white = translation_whiteness_ ? translation_whiteness_->whiteShareUpperBound() : std::nullopt;
  if (!white) return Eigen::Vector3d::Constant(largest);
  Eigen::Vector3d alpha = (Eigen::Vector3d::Ones() - *white).cwiseMin(largest);
  for (int a = 0; a < 3; ++a) {
    if (alpha[a] < kWhiteAxisShare) alpha[a] = 0.0;
  }
  return alpha;
}

bool SlidingWindowEstimator::learnedMeasuresPair(const std::optional<RelativePoseMeasurement>& learned,
                                                 const WindowFrame& prev) {
  return learned && learned->t_prev_ns == prev.t_cam_ns && learned->T_prev_curr.translation().allFinite() &&
         learned->T_prev_curr.rotation().coeffs().allFinite();
}

void SlidingWindowEstimator::propagateLearnedBias(WindowFrame& prev, WindowFrame& next,
                                                  const std::optional<RelativePoseMeasurement>& learned,
                                                  bool learned_valid) {
  const bool usable = learned_valid && learned->variance.allFinite();
  if (translation_whiteness_) recordTranslationError(prev, next, usable ? &*learned : nullptr);
  next.bias_alpha = learnedBiasAlpha();
  const double phi = std::exp(-1.0 / options_.learned.translation_bias_correlation_frames);
  Eigen::Map<Eigen::Vector3d>(next.learned_bias.data()) = phi * Eigen::Map<const Eigen::Vector3d>(prev.learned_bias.data());
  next.bias_std = prev.bias_std;
  if (usable) next.bias_std = stationaryBiasStd(*learned, next.bias_alpha);
  if (!prev.bias_std) prev.bias_std = next.bias_std;
}

void SlidingWindowEstimator::recordTranslationError(const WindowFrame& prev, const WindowFrame& next,
                                                    const RelativePoseMeasurement* usable) {
  // The network's error against the IMU prediction, where both measured the pair alone.
  std::optional<PairTranslationError> current;
  if (usable && !next.imu_gap && !usable->imu_missing && !usable->image_missing) {
    const Eigen::Vector3d t_imu = (prev.T_W_B().inverse() * next.T_W_B()).translation();
    current = PairTranslationError{next.id, usable->T_prev_curr.translation() - t_imu,
                                   learnedTranslationBaseVariance(*usable, options_.learned)};
    if (last_translation_error_ && last_translation_error_->frame_id == prev.id) {
      translation_whiteness_->add(current->error - last_translation_error_->error,
                                  current->variance + last_translation_error_->variance);
    }
  }
  last_translation_error_ = current;
}

void SlidingWindowEstimator::attachLearned(const WindowFrame& prev, WindowFrame& next,
                                           const RelativePoseMeasurement& measurement) {
  next.learned = measurement;
  if (rotation_consistency_) {
    // Only a complete IMU window measures the network's error; the floor applies to every pair.
    if (!next.imu_gap && !measurement.imu_missing) {
      rotation_consistency_->add(
          so3::log(next.preintegration->deltaRotation().conjugate() * measurement.T_prev_curr.rotation()));
    }
    next.learned_rotation_floor = rotation_consistency_->varianceFloor();
  }
  if (options_.learned.outlier_confidence > 0.0 && !next.imu_gap && !measurement.imu_missing) {
    gateLearnedOutlier(prev, next);
  }
}

void SlidingWindowEstimator::gateLearnedOutlier(const WindowFrame& prev, WindowFrame& next) {
  const bool consistent = learnedConsistentWithImu(prev, next);
  recent_learned_failures_.push_back(!consistent);
  // After outlier_max_consecutive rejections the state, not the network, may be wrong.
  if (consistent || consecutive_learned_rejections_ >= options_.learned.outlier_max_consecutive) {
    consecutive_learned_rejections_ = 0;
    return;
  }
  ++consecutive_learned_rejections_;
  ++stats_.learned_rejected;
  next.learned.reset();
}

std::optional<std::string> SlidingWindowEstimator::learnedDivergence() {
  if (options_.failure.learned_divergence_frames <= 0) return std::nullopt;
  while (recent_learned_failures_.size() > static_cast<std::size_t>(options_.failure.learned_divergence_frames)) {
    recent_learned_failures_.pop_front();
  }
  const auto failed = std::count(recent_learned_failures_.begin(), recent_learned_failures_.end(), true);
  if (failed < options_.failure.learned_divergence_rejections) return std::nullopt;
  return std::to_string(failed) + " of the last " + std::to_string(recent_learned_failures_.size()) +
         " learned measurements contradict the IMU prediction (divergence)";
}

void SlidingWindowEstimator::recoverFromDivergence(const PendingFrame& frame, const WindowFrame& prev,
                                                   const std::string& reason) {
  recent_learned_failures_.clear();
  // The diverged state's velocity is what went wrong: take the network's over this pair.
  std::optional<Eigen::Vector3d> v_W;
  const std::optional<RelativePoseMeasurement>& learned = frame.learned;
  if (learned && learned->t_prev_ns == prev.t_cam_ns && learned->T_prev_curr.translation().allFinite()) {
    const double dt = nsToSeconds(learned->t_curr_ns - learned->t_prev_ns);
    if (dt > 0.0) v_W = prev.T_W_B().rotation() * (learned->T_prev_curr.translation() / dt);
  }
  recoverFromFailure(frame, reason, v_W);
}

Vector6d SlidingWindowEstimator::learnedVariance(const WindowFrame& frame) const {
  const PairImu imu = imuMeasured(frame) ? PairImu::kMeasured : PairImu::kNotMeasured;
  Vector6d variance = effectiveLearnedVariance(*frame.learned, options_.learned, imu);
  if (frame.learned_rotation_floor) variance.tail<3>() = variance.tail<3>().cwiseMax(*frame.learned_rotation_floor);
  if (gyroMeasured(frame)) {
    variance.tail<3>() = variance.tail<3>().cwiseMax(
        Eigen::Vector3d::Constant(options_.learned.gyro_measured_rotation_variance));
  }
  return variance;
}

void SlidingWindowEstimator::recordRotationWeighting(const WindowFrame& frame, const Vector6d& variance) {
  // Rotation entries only, which PairImu does not change.
  const Eigen::Vector3d predicted =
      effectiveLearnedVariance(*frame.learned, options_.learned, PairImu::kNotMeasured).tail<3>();
  if ((variance.tail<3>().array() > predicted.array()).any()) ++stats_.rotation_floored;
  if (gyroMeasured(frame)) ++stats_.gyro_measured_rotations;
  stats_.rotation_inflation_log += (variance.tail<3>().array() / predicted.array()).log().mean();
}

bool SlidingWindowEstimator::imuMeasured(const WindowFrame& frame) { return !frame.imu_gap && !frame.imu_gated; }

bool SlidingWindowEstimator::gyroMeasured(const WindowFrame& frame) const {
  return imuMeasured(frame) && options_.learned.gyro_measured_rotation_variance > 0.0;
}

bool SlidingWindowEstimator::learnedConsistentWithImu(const WindowFrame& prev, const WindowFrame& frame) const {
  // Residual of the learned factor at the prediction, in the factor's own tangent order.
  const SE3 T_i_j_predicted = prev.T_W_B().inverse() * frame.T_W_B();
  SE3 measured = frame.learned->T_prev_curr;
  if (usesLearnedBias()) {
    // The slow error the window expects on this pair (φ b of the previous frame).
    measured = SE3(measured.rotation(), measured.translation() - biasGain(frame.bias_alpha).cwiseProduct(
                                                                     Eigen::Map<const Eigen::Vector3d>(frame.learned_bias.data())));
  }
  const Vector6d error = (measured.inverse() * T_i_j_predicted).log();
  const auto& cov = frame.preintegration->covariance();
  const double dt = frame.preintegration->deltaTime();
  Vector6d variance = learnedVariance(frame);
  for (int a = 0; a < 3; ++a) {
    variance[a] += cov(PreintegrationIndex::kPosition + a, PreintegrationIndex::kPosition + a) +
                   std::pow(options_.learned.outlier_velocity_std_mps * dt, 2);
    variance[3 + a] += cov(PreintegrationIndex::kRotation + a, PreintegrationIndex::kRotation + a);
  }
  const double chi2 = (error.array().square() / variance.array()).sum();
  return std::isfinite(chi2) && chi2 <= chiSquareQuantile(options_.learned.outlier_confidence, 6);
}

}  // namespace ssf::optimizer
