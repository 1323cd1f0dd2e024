#include "ssf/degradations/imu_degradations.h"

#include <algorithm>
#include <stdexcept>

#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/random.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

double parameter(const AppliedDegradation& entry, const char* key) {
  const auto it = entry.parameters.find(key);
  if (it == entry.parameters.end()) {
    throw std::invalid_argument("label of " + toString(entry.kind) + " lacks parameter '" + key + "'");
  }
  return it->second;
}

bool byTime(const ImuSample& s, TimestampNs t) { return s.t_ns < t; }

}  // namespace

ImuSample interpolateImu(const std::vector<ImuSample>& imu, TimestampNs t_ns) {
  if (imu.empty()) throw std::invalid_argument("interpolateImu: empty stream");
  ImuSample result;
  result.t_ns = t_ns;
  const auto after = std::lower_bound(imu.begin(), imu.end(), t_ns, byTime);
  if (after == imu.begin() || after == imu.end()) {
    const ImuSample& held = after == imu.begin() ? imu.front() : imu.back();
    result.gyro = held.gyro;
    result.accel = held.accel;
    return result;
  }
  const ImuSample& a = *(after - 1);
  const ImuSample& b = *after;
  const double alpha = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  result.gyro = (1.0 - alpha) * a.gyro + alpha * b.gyro;
  result.accel = (1.0 - alpha) * a.accel + alpha * b.accel;
  return result;
}

SampleRange samplesInWindow(const std::vector<ImuSample>& imu, TimestampNs start_ns, TimestampNs end_ns) {
  // (start, end]: first sample with t > start, first sample with t > end.
  auto after = [&](TimestampNs t) {
    return static_cast<std::size_t>(
        std::upper_bound(imu.begin(), imu.end(), t, [](TimestampNs v, const ImuSample& s) { return v < s.t_ns; }) -
        imu.begin());
  };
  const std::size_t begin = after(start_ns);
  return {begin, std::max(begin, after(end_ns))};
}

Eigen::Matrix3d misalignmentRotation(const AppliedDegradation& entry) {
  return so3::exp(Eigen::Vector3d(parameter(entry, "rx"), parameter(entry, "ry"), parameter(entry, "rz")));
}

std::vector<ImuSample> degradeImuStream(const std::vector<ImuSample>& clean,
                                        const std::vector<TimestampNs>& frame_times_imu_ns,
                                        const std::vector<FrameLabel>& labels, std::uint64_t seed) {
  if (frame_times_imu_ns.size() != labels.size()) {
    throw std::invalid_argument("degradeImuStream: one label per frame time needed");
  }
  std::vector<ImuSample> degraded = clean;
  std::vector<char> keep(clean.size(), 1);
  for (std::size_t k = 1; k < labels.size() && !clean.empty(); ++k) {
    const FrameLabel& label = labels[k];
    const SampleRange range = samplesInWindow(clean, frame_times_imu_ns[k - 1], frame_times_imu_ns[k]);
    if (label.has(DegradationKind::kMissingImu)) {
      std::fill(keep.begin() + static_cast<std::ptrdiff_t>(range.begin),
                keep.begin() + static_cast<std::ptrdiff_t>(range.end), 0);
      continue;
    }
    const auto* temporal = label.find(DegradationKind::kTemporalMisalignment);
    const auto* spatial = label.find(DegradationKind::kSpatialMisalignment);
    const auto* noise_bias = label.find(DegradationKind::kImuNoiseBias);
    if (!temporal && !spatial && !noise_bias) continue;

    const TimestampNs shift_ns = temporal ? static_cast<TimestampNs>(parameter(*temporal, "shift_ns")) : 0;
    const Eigen::Matrix3d R = spatial ? misalignmentRotation(*spatial) : Eigen::Matrix3d::Identity();
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    double accel_std = 0.0;
    if (noise_bias) {
      bias = {parameter(*noise_bias, "gyro_bias_x"), parameter(*noise_bias, "gyro_bias_y"),
              parameter(*noise_bias, "gyro_bias_z")};
      accel_std = parameter(*noise_bias, "accel_noise_std");
    }
    CounterRng rng{seed, static_cast<std::uint64_t>(DegradationKind::kImuNoiseBias), k,
                   static_cast<std::uint64_t>(RandomPurpose::kSampleNoise)};

    for (std::size_t i = range.begin; i < range.end; ++i) {
      ImuSample sample = temporal ? interpolateImu(clean, clean[i].t_ns + shift_ns) : clean[i];
      sample.t_ns = clean[i].t_ns;
      sample.gyro = R * sample.gyro;
      sample.accel = R * sample.accel;
      if (noise_bias) {
        sample.gyro += bias;
        for (int axis = 0; axis < 3; ++axis) sample.accel[axis] += accel_std * rng.normal();
      }
      degraded[i] = sample;
    }
  }
  std::vector<ImuSample> result;
  result.reserve(degraded.size());
  for (std::size_t i = 0; i < degraded.size(); ++i) {
    if (keep[i]) result.push_back(degraded[i]);
  }
  return result;
}

}  // namespace ssf
