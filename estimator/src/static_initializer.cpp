#include "ssf/estimator/static_initializer.h"

#include <cmath>
#include <sstream>
#include <unordered_map>

namespace ssf {
namespace {
struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
};

template <typename Get>
Moments moments(const std::vector<ImuSample>& samples, std::size_t first, Get get) {
  Moments m;
  const double n = static_cast<double>(samples.size() - first);
  for (std::size_t i = first; i < samples.size(); ++i) m.mean += get(samples[i]);
  m.mean /= n;
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (std::size_t i = first; i < samples.size(); ++i) var += (get(samples[i]) - m.mean).cwiseAbs2();
  m.std = (var / std::max(1.0, n - 1.0)).cwiseSqrt();
  return m;
}
}  // namespace

StaticInitResult initializeStatic(const std::vector<ImuSample>& samples, const StaticInitOptions& options) {
  StaticInitResult result;
  if (samples.size() < 2) {
    result.reason = "not enough IMU samples";
    return result;
  }
  const TimestampNs t_last = samples.back().t_ns;
  if (nsToSeconds(t_last - samples.front().t_ns) < options.window_s) {
    result.reason = "still window not filled yet";
    return result;
  }
  std::size_t first = samples.size() - 1;
  while (first > 0 && nsToSeconds(t_last - samples[first - 1].t_ns) <= options.window_s) --first;

  const Moments accel = moments(samples, first, [](const ImuSample& s) { return s.accel; });
  const Moments gyro = moments(samples, first, [](const ImuSample& s) { return s.gyro; });
  std::ostringstream why;
  if (accel.std.maxCoeff() > options.max_accel_std) {
    why << "moving: accelerometer std " << accel.std.maxCoeff() << " m/s^2 > " << options.max_accel_std;
  } else if (gyro.std.maxCoeff() > options.max_gyro_std) {
    why << "moving: gyroscope std " << gyro.std.maxCoeff() << " rad/s > " << options.max_gyro_std;
  } else if (std::abs(accel.mean.norm() - kGravityW.norm()) > options.gravity_tolerance) {
    why << "mean specific force " << accel.mean.norm() << " m/s^2 is not gravity";
  }
  result.reason = why.str();
  if (!result.reason.empty()) return result;

  // World axes expressed in the body frame: z up along the measured specific
  // force, x the body x axis made horizontal, y completing a right-handed frame.
  const Eigen::Vector3d z = accel.mean.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z.y() * z;  // body x vertical
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_W_B;
  R_W_B.row(0) = x.transpose();
  R_W_B.row(1) = y.transpose();
  R_W_B.row(2) = z.transpose();

  ImuState state;
  state.t_ns = t_last;
  state.q_W_B = Eigen::Quaterniond(R_W_B).normalized();
  state.gyro_bias = gyro.mean;
  result.state = state;
  return result;
}

FeatureDisparity featureDisparity(const FrameObservations& first, const FrameObservations& last, double focal_px) {
  std::unordered_map<std::uint64_t, Eigen::Vector2d> before;
  for (const FeatureObservation& o : first) before.emplace(o.id, o.xy);
  FeatureDisparity d;
  double sum = 0.0;
  for (const FeatureObservation& o : last) {
    const auto it = before.find(o.id);
    if (it == before.end()) continue;
    sum += focal_px * (o.xy - it->second).norm();
    ++d.common;
  }
  d.mean_px = d.common > 0 ? sum / d.common : 0.0;
  return d;
}

std::string visualMotionReason(const FrameObservations& first, const FrameObservations& last, double focal_px,
                               const StaticInitOptions& options) {
  const FeatureDisparity d = featureDisparity(first, last, focal_px);
  std::ostringstream why;
  if (static_cast<int>(first.size()) >= options.min_common_features &&
      (d.common < options.min_common_features || 2 * d.common < static_cast<int>(first.size()))) {
    why << "moving: " << d.common << " of " << first.size() << " features still tracked over the still window";
  } else if (d.mean_px > options.max_disparity_px) {
    why << "moving: features moved " << d.mean_px << " px on average > " << options.max_disparity_px;
  }
  return why.str();
}

}  // namespace ssf
