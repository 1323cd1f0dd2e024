#include "ssf/estimator/msckf_filter.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/msckf_health.h"
#include "ssf/core/so3.h"
#include "ssf/estimator/triangulation.h"
#include "ssf/estimator/zero_velocity_update.h"

namespace ssf {

MsckfFilter::MsckfFilter(MsckfOptions options)
    : options_(std::move(options)), gate_(options_.chi2_confidence), consistency_(options_.consistency),
      zero_velocity_(options_.zero_velocity) {}

void MsckfFilter::initialize(const ImuState& state) { initialize(state, options_.initial_std); }

void MsckfFilter::initialize(const ImuState& state, const MsckfInitialStd& initial_std) {
  MsckfOptions start = options_;
  start.initial_std = initial_std;
  state_ = MsckfState(state, start);
  initialized_ = true;
  imu_first_estimate_ = state_.imu;
  last_good_ = state_;
  tracks_.clear();
  consistency_.reset();
  zero_velocity_.reset();
  trimImuBuffer();
}

void MsckfFilter::feedImu(const ImuSample& sample) {
  const bool finite = sample.gyro.allFinite() && sample.accel.allFinite();
  if (!finite || (!imu_.empty() && sample.t_ns <= imu_.back().t_ns)) {
    ++dropped_imu_samples_;
    return;
  }
  imu_.push_back(sample);
  if (!initialized_) {
    // Nothing to propagate yet: keep a short history only.
    while (imu_.size() > 2 && nsToSeconds(sample.t_ns - imu_[1].t_ns) > 1.0) imu_.pop_front();
  }
}

void MsckfFilter::trimImuBuffer() {
  // Keep the last sample at or before the state time (the start of the next interval).
  while (imu_.size() > 1 && imu_[1].t_ns <= state_.imu.t_ns) imu_.pop_front();
}

bool MsckfFilter::propagateTo(TimestampNs t_imu_ns, Eigen::Vector3d* omega_B) {
  if (imu_.empty() || imu_.back().t_ns < t_imu_ns) return false;
  ImuTransition Phi = ImuTransition::Identity();
  ImuCovariance Q = ImuCovariance::Zero();
  ImuStepJacobians step;
  const TimestampNs t0 = state_.imu.t_ns;
  // Reading at the state time: interpolated, or held from the first sample when the
  // buffer starts later (the first interval after initialization).
  std::size_t j = 0;
  while (j < imu_.size() && imu_[j].t_ns <= t0) ++j;
  ImuSample previous = j == 0 ? imu_.front() : (j < imu_.size() ? interpolateImu(imu_[j - 1], imu_[j], t0) : imu_.back());
  previous.t_ns = t0;
  ImuSample last_used = previous;
  for (; j < imu_.size() && state_.imu.t_ns < t_imu_ns; ++j) {
    ImuSample next = imu_[j];
    if (next.t_ns > t_imu_ns) next = j == 0 ? ImuSample{t_imu_ns, imu_[0].gyro, imu_[0].accel} : interpolateImu(imu_[j - 1], imu_[j], t_imu_ns);
    state_.imu = propagateStep(state_.imu, previous, next, options_.imu_noise, &step);
    Phi = step.Phi * Phi;
    Q = step.Phi * Q * step.Phi.transpose() + step.Qd;
    previous = next;
    last_used = next;
  }
  state_.imu.t_ns = t_imu_ns;
  if (options_.first_estimate_jacobians && t_imu_ns > t0) applyFirstEstimateTransition(imu_first_estimate_, state_.imu, &Phi);
  imu_first_estimate_ = state_.imu;
  state_.propagateCovariance(Phi, Q);
  if (omega_B) *omega_B = last_used.gyro - state_.imu.gyro_bias;
  trimImuBuffer();
  return true;
}

MsckfFrameReport MsckfFilter::feedFrame(TimestampNs t_cam_ns, const FrameObservations& observations, bool image_missing) {
  MsckfFrameReport report;
  if (!initialized_) return report;
  TimestampNs t_imu_ns = t_cam_ns + secondsToNs(state_.td_s);
  // A td estimate that moved back by more than the frame spacing: clone at the state time.
  t_imu_ns = std::max(t_imu_ns, state_.imu.t_ns);
  if (!state_.clones.empty() && t_cam_ns <= state_.clones.back().t_cam_ns) return report;  // out of order
  // The stillness test needs the interval's samples, which propagation drops.
  const bool try_zupt = options_.zero_velocity.enabled && !image_missing;
  const std::vector<ImuSample> interval_samples = try_zupt ? samplesUntil(t_imu_ns) : std::vector<ImuSample>{};
  const double interval_s = nsToSeconds(t_imu_ns - state_.imu.t_ns);
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  if (!propagateTo(t_imu_ns, &omega_B)) return report;
  report.processed = true;
  if (const auto reason = checkFilterHealth(state_, options_.divergence)) {
    recover(t_cam_ns, t_imu_ns, "after propagation: " + *reason);
    report.diverged = true;
    return report;
  }
  if (image_missing) {
    last_good_ = state_;
    return report;
  }
  if (try_zupt && zeroVelocityUpdateIfStill(interval_samples, interval_s, observations)) {
    report.zero_velocity = true;
    if (const auto reason = checkFilterHealth(state_, options_.divergence)) {
      recover(t_cam_ns, t_imu_ns, "after zero-velocity update: " + *reason);
      report.diverged = true;
      return report;
    }
    last_good_ = state_;
    return report;
  }

  state_.augmentClone(t_cam_ns, omega_B);
  report.cloned = true;
  std::unordered_set<std::uint64_t> seen;
  for (const FeatureObservation& obs : observations) {
    if (!obs.xy.allFinite() || !seen.insert(obs.id).second) continue;
    FeatureTrack& track = tracks_[obs.id];
    track.id = obs.id;
    track.observations[t_cam_ns] = obs.xy;
  }

  // One update with the tracks that ended (use them now or never) and, when the
  // window is over-full, the tracks seen by the oldest clone, which goes next.
  std::vector<std::uint64_t> ended, candidates;
  const bool marginalize = static_cast<int>(state_.clones.size()) > options_.max_clones;
  const TimestampNs oldest = state_.clones.front().t_cam_ns;
  for (const auto& [id, track] : tracks_) {
    if (!seen.count(id)) ended.push_back(id);
    if (!seen.count(id) || (marginalize && track.observations.count(oldest))) candidates.push_back(id);
  }
  update(candidates, &report);
  for (const std::uint64_t id : ended) tracks_.erase(id);
  if (marginalize) {
    state_.marginalizeClone(0);
    for (auto it = tracks_.begin(); it != tracks_.end();) {
      it->second.observations.erase(oldest);
      it = it->second.observations.empty() ? tracks_.erase(it) : std::next(it);
    }
  }

  if (const auto reason = checkFilterHealth(state_, options_.divergence)) {
    recover(t_cam_ns, t_imu_ns, "after update: " + *reason);
    report.diverged = true;
    return report;
  }
  const MsckfDivergenceOptions& limits = options_.divergence;
  const int gated = report.features_used + report.features_rejected_gate;
  const bool suspect = gated >= limits.min_gated_features && report.features_rejected_gate > limits.max_rejected_share * gated;
  suspect_frames_ = suspect ? suspect_frames_ + 1 : 0;
  if (suspect_frames_ >= limits.max_suspect_frames) {
    recover(t_cam_ns, t_imu_ns, "visual measurements inconsistent with the state for " + std::to_string(suspect_frames_) + " frames");
    report.diverged = true;
    return report;
  }
  const MsckfUpdateStatistics update_stats{report.nis_used, report.nis_dof, report.features_used, report.features_rejected_gate};
  if (const auto reason = consistency_.add(t_cam_ns, update_stats)) {
    recover(t_cam_ns, t_imu_ns, "slow drift: " + *reason);
    // A slow drift's velocity error is not bounded by the covariance it drifted with:
    // widen the restart's velocity prior so that vision can pull it back.
    const double v_std = options_.consistency.reinit_velocity_std_mps;
    state_.P.block<3, 3>(ImuErrorIndex::kVelocity, ImuErrorIndex::kVelocity).diagonal().array() += v_std * v_std;
    last_good_ = state_;
    report.diverged = true;
    return report;
  }
  if (!suspect) last_good_ = state_;
  return report;
}

std::vector<ImuSample> MsckfFilter::samplesUntil(TimestampNs t_imu_ns) const {
  std::vector<ImuSample> out;
  for (const ImuSample& s : imu_) {
    if (s.t_ns > state_.imu.t_ns && s.t_ns <= t_imu_ns) out.push_back(s);
  }
  return out;
}

bool MsckfFilter::zeroVelocityUpdateIfStill(const std::vector<ImuSample>& samples, double interval_s,
                                            const FrameObservations& observations) {
  using I = ImuErrorIndex;
  // Uncertainty the test adds to the white noise: biases, and the attitude as the
  // error of gravity's direction in the body frame (roll/pitch, not yaw).
  const Eigen::Matrix3d J = so3::hat(state_.imu.q_W_B.conjugate() * kGravityW) / kGravityW.norm();
  const Eigen::Matrix3d P_theta = state_.P.block<3, 3>(I::kTheta, I::kTheta);
  const Eigen::Vector3d var(state_.P.block<3, 3>(I::kGyroBias, I::kGyroBias).diagonal().maxCoeff(),
                            state_.P.block<3, 3>(I::kAccelBias, I::kAccelBias).diagonal().maxCoeff(),
                            (J * P_theta * J.transpose()).diagonal().maxCoeff());
  if (!zero_velocity_.detect(samples, state_.imu, options_.imu_noise, var, observations, options_.focal_length_px)) return false;
  if (!zeroVelocityUpdate(state_, samples, interval_s, options_.imu_noise, options_.zero_velocity)) return false;
  ++zero_velocity_frames_;
  return true;
}

void MsckfFilter::update(const std::vector<std::uint64_t>& ids, MsckfFrameReport* report) {
  // Candidates with enough observations in the window, longest tracks first.
  std::unordered_set<TimestampNs> clone_times;
  for (const PoseClone& c : state_.clones) clone_times.insert(c.t_cam_ns);
  std::vector<std::pair<int, std::uint64_t>> candidates;
  for (const std::uint64_t id : ids) {
    const auto it = tracks_.find(id);
    if (it == tracks_.end()) continue;
    int in_window = 0;
    for (const auto& obs : it->second.observations) in_window += clone_times.count(obs.first) ? 1 : 0;
    if (in_window >= std::max(2, options_.min_track_length)) candidates.emplace_back(in_window, id);
  }
  if (candidates.empty()) return;
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (static_cast<int>(candidates.size()) > options_.max_features_per_update) candidates.resize(options_.max_features_per_update);

  const double sigma2 = options_.normalizedNoise() * options_.normalizedNoise();
  std::vector<Eigen::MatrixXd> blocks_H;
  std::vector<Eigen::VectorXd> blocks_r;
  int rows = 0;
  std::vector<CameraObservation> views;
  for (const auto& [length, id] : candidates) {
    FeatureTrack& track = tracks_.at(id);
    views.clear();
    for (std::size_t i = 0; i < state_.clones.size(); ++i) {
      const auto obs = track.observations.find(state_.clones[i].t_cam_ns);
      if (obs != track.observations.end()) views.push_back({state_.cameraPose(i), obs->second});
    }
    const TriangulationResult point = triangulate(views, options_.triangulation);
    if (!point.ok()) {
      ++report->features_failed_triangulation;
      continue;
    }
    FeatureJacobian J;
    if (!featureJacobian(state_, track, point.p_W, options_.first_estimate_jacobians, &J)) {
      ++report->features_failed_triangulation;
      continue;
    }
    projectLeftNullspace(J.H_f, J.H_x, J.r);
    const double distance = mahalanobisDistance(J.H_x, J.r, state_.P, sigma2);
    if (options_.chi2_gating && !(distance < options_.chi2_multiplier * gate_.threshold(static_cast<int>(J.r.size())))) {
      ++report->features_rejected_gate;
      tracks_.erase(id);  // an outlier track: do not try it again
      continue;
    }
    if (std::isfinite(distance)) {
      report->nis_used += distance;
      report->nis_dof += static_cast<int>(J.r.size());
    }
    rows += static_cast<int>(J.r.size());
    blocks_H.push_back(std::move(J.H_x));
    blocks_r.push_back(std::move(J.r));
    ++report->features_used;
    tracks_.erase(id);  // its measurements are used up
  }
  if (rows == 0) return;
  Eigen::MatrixXd H(rows, state_.dim());
  Eigen::VectorXd r(rows);
  int row = 0;
  for (std::size_t k = 0; k < blocks_H.size(); ++k) {
    H.middleRows(row, blocks_H[k].rows()) = blocks_H[k];
    r.segment(row, blocks_r[k].size()) = blocks_r[k];
    row += static_cast<int>(blocks_H[k].rows());
  }
  report->measurement_rows += rows;
  compressMeasurement(H, r);
  ekfUpdate(state_, H, r, sigma2);
}

RelativePoseUpdateResult MsckfFilter::feedRelativePose(const RelativePoseMeasurement& m) {
  if (!initialized_) return {};
  const MsckfRelativePoseOptions& o = options_.relative_pose;
  const double scale = (m.image_missing || m.imu_missing) ? o.missing_input_variance_scale : 1.0;
  const RelativePoseUpdateResult result = updateRelativePose(state_, m.t_prev_ns, m.t_curr_ns, m.T_prev_curr,
                                                             scale * m.variance, options_.first_estimate_jacobians, o, gate_);
  if (result.outcome == RelativePoseOutcome::kApplied && !checkFilterHealth(state_, options_.divergence)) {
    last_good_ = state_;
  }
  return result;
}

void MsckfFilter::recover(TimestampNs t_cam_ns, TimestampNs t_imu_ns, const std::string& reason) {
  failures_.push_back({t_cam_ns, reason});
  const MsckfState good = last_good_ ? *last_good_ : state_;
  ImuState restart = good.imu;
  const double dt = nsToSeconds(t_imu_ns - restart.t_ns);
  if (dt > 0.0) restart.p_W_B += restart.v_W * dt;  // constant-velocity bridge over the bad interval
  restart.t_ns = t_imu_ns;
  const double inflation = options_.divergence.reinit_covariance_inflation;
  state_ = MsckfState(restart, options_, inflation);
  // Keep what was known (e.g. the grown position and yaw uncertainty), inflated.
  const int n = state_.firstCloneIndex();
  if (good.P.rows() >= n && good.P.topLeftCorner(n, n).allFinite()) state_.P += inflation * good.P.topLeftCorner(n, n);
  state_.T_B_C = good.T_B_C;
  state_.td_s = good.td_s;
  tracks_.clear();
  trimImuBuffer();
  imu_first_estimate_ = state_.imu;
  last_good_ = state_;
  suspect_frames_ = 0;
  consistency_.reset();
  zero_velocity_.reset();
}

}  // namespace ssf
