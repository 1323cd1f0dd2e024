#include "ssf/estimator/neural_odometry.h"

#include <cmath>
#include <stdexcept>

namespace ssf {

NeuralOdometry::NeuralOdometry(std::shared_ptr<RelativePoseSource> source, NeuralOdometryOptions options)
    : source_(std::move(source)), options_(std::move(options)) {
  if (!source_) throw std::invalid_argument("NeuralOdometry: null relative-pose source");
}

void NeuralOdometry::initializeFromState(const ImuState& state) {
  given_state_ = state;
  diagnostics_.initialized_from_ground_truth = true;
}

void NeuralOdometry::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  source_->feedImu(sample);
  if (!state_) {
    recent_imu_.push_back(sample);
    while (!recent_imu_.empty() &&
           nsToSeconds(sample.t_ns - recent_imu_.front().t_ns) > options_.gravity_window_s) {
      recent_imu_.pop_front();
    }
  }
}

SE3 NeuralOdometry::initialPose() const {
  if (given_state_) return given_state_->pose();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : recent_imu_) mean += s.accel;
  if (recent_imu_.empty() || mean.norm() < 1e-9) return SE3();
  // At rest the accelerometer reads -g in the body frame: R_W_B a = |a| e_z.
  const Eigen::Quaterniond q_W_B = Eigen::Quaterniond::FromTwoVectors(mean.normalized(), Eigen::Vector3d::UnitZ());
  return SE3(q_W_B, Eigen::Vector3d::Zero());
}

void NeuralOdometry::feedFrame(const FrameInput& frame) {
  ++diagnostics_.frames;
  if (frame.image.empty()) ++diagnostics_.frames_missing;
  const std::optional<RelativePoseMeasurement> m = source_->feedFrame(frame);
  const TimestampNs t_imu = frame.t_ns + options_.time_offset_ns;
  if (!state_) {
    const SE3 T_W_B = initialPose();
    ImuState s = given_state_ ? *given_state_ : ImuState{};
    s.t_ns = t_imu;
    s.q_W_B = T_W_B.rotation();
    s.p_W_B = T_W_B.translation();
    state_ = s;
    recent_imu_.clear();
    diagnostics_.initialized_at_ns = t_imu;
    trajectory_.push_back({frame.t_ns, T_W_B});
    return;
  }
  SE3 T_W_B = state_->pose();
  if (m) {
    T_W_B = T_W_B * m->T_prev_curr;
    measurements_.push_back(*m);
  } else {
    diagnostics_.failures.push_back({frame.t_ns, "no relative-pose measurement (source reset); pose held"});
  }
  const double dt = nsToSeconds(t_imu - state_->t_ns);
  if (dt > 0) state_->v_W = (T_W_B.translation() - state_->p_W_B) / dt;
  state_->t_ns = t_imu;
  state_->q_W_B = T_W_B.rotation();
  state_->p_W_B = T_W_B.translation();
  trajectory_.push_back({frame.t_ns, T_W_B});
}

EstimatorDiagnostics NeuralOdometry::diagnostics() const {
  EstimatorDiagnostics d = diagnostics_;
  if (measurements_.empty()) return d;
  double visual = 0.0, inertial = 0.0, ms = 0.0;
  std::size_t inertial_count = 0, image_missing = 0, imu_missing = 0;
  for (const RelativePoseMeasurement& m : measurements_) {
    visual += m.visual_selection;
    if (!std::isnan(m.inertial_selection)) {
      inertial += m.inertial_selection;
      ++inertial_count;
    }
    ms += m.inference_ms;
    image_missing += m.image_missing;
    imu_missing += m.imu_missing;
  }
  const double n = static_cast<double>(measurements_.size());
  d.counters["measurements"] = n;
  d.counters["mean_visual_selection"] = visual / n;
  if (inertial_count > 0) d.counters["mean_inertial_selection"] = inertial / static_cast<double>(inertial_count);
  d.counters["measurements_image_missing"] = static_cast<double>(image_missing);
  d.counters["measurements_imu_missing"] = static_cast<double>(imu_missing);
  d.timings_ms["network_inference"] = ms / n;
  return d;
}

}  // namespace ssf
