#include "ssf/degradations/degradation_plan.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "ssf/degradations/random.h"

namespace ssf {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

bool isImuKind(DegradationKind kind) {
  return kind == DegradationKind::kImuNoiseBias || kind == DegradationKind::kMissingImu ||
         kind == DegradationKind::kSpatialMisalignment || kind == DegradationKind::kTemporalMisalignment;
}

const DegradationEventOptions& eventOptions(const DegradationConfig& c, DegradationKind kind) {
  switch (kind) {
    case DegradationKind::kOcclusion: return c.occlusion.event;
    case DegradationKind::kBlurNoise: return c.blur_noise.event;
    case DegradationKind::kMissingImage: return c.missing_image.event;
    case DegradationKind::kImuNoiseBias: return c.imu_noise_bias.event;
    case DegradationKind::kMissingImu: return c.missing_imu.event;
    case DegradationKind::kSpatialMisalignment: return c.spatial_misalignment.event;
    case DegradationKind::kTemporalMisalignment: return c.temporal_misalignment.event;
  }
  throw std::logic_error("unhandled degradation kind");
}

CounterRng eventRng(const DegradationConfig& c, DegradationKind kind, std::size_t frame) {
  return CounterRng{c.seed, static_cast<std::uint64_t>(kind), frame,
                    static_cast<std::uint64_t>(RandomPurpose::kEventStart)};
}

// Parameters of an event starting at frame `start`, drawn after the start decision
// from the same stream, so they depend on (seed, kind, start) only.
std::map<std::string, double> eventParameters(const DegradationConfig& c, const PlanInput& in, DegradationKind kind,
                                              CounterRng& rng) {
  const double scale_x = static_cast<double>(in.image_width) / c.reference_width;
  const double scale_y = static_cast<double>(in.image_height) / c.reference_height;
  switch (kind) {
    case DegradationKind::kOcclusion: {
      const int w = std::clamp(static_cast<int>(std::lround(c.occlusion.patch_width * scale_x)), 1, in.image_width);
      const int h = std::clamp(static_cast<int>(std::lround(c.occlusion.patch_height * scale_y)), 1, in.image_height);
      const auto x = rng.below(static_cast<std::uint64_t>(in.image_width - w + 1));
      const auto y = rng.below(static_cast<std::uint64_t>(in.image_height - h + 1));
      return {{"x", static_cast<double>(x)}, {"y", static_cast<double>(y)}, {"width", static_cast<double>(w)},
              {"height", static_cast<double>(h)}, {"fill", static_cast<double>(c.occlusion.fill_value)}};
    }
    case DegradationKind::kBlurNoise:
      return {{"sigma_x", c.blur_noise.sigma_px * scale_x},
              {"sigma_y", c.blur_noise.sigma_px * scale_y},
              {"salt_pepper_fraction", c.blur_noise.salt_pepper_fraction}};
    case DegradationKind::kMissingImage:
    case DegradationKind::kMissingImu:
      return {};
    case DegradationKind::kImuNoiseBias: {
      const Eigen::Vector3d bias = c.imu_noise_bias.gyro_bias * rng.unitVector();
      return {{"accel_noise_std", c.imu_noise_bias.accel_noise_std},
              {"gyro_bias_x", bias.x()}, {"gyro_bias_y", bias.y()}, {"gyro_bias_z", bias.z()}};
    }
    case DegradationKind::kSpatialMisalignment: {
      const auto& o = c.spatial_misalignment;
      const double angle_deg = rng.uniform(o.min_angle_deg, o.max_angle_deg);
      const Eigen::Vector3d phi = angle_deg * kDegToRad * rng.unitVector();
      return {{"angle_deg", angle_deg}, {"rx", phi.x()}, {"ry", phi.y()}, {"rz", phi.z()}};
    }
    case DegradationKind::kTemporalMisalignment: {
      const auto& o = c.temporal_misalignment;
      const double magnitude = rng.uniform(o.min_shift_s, o.max_shift_s);
      const double sign = (rng.nextU64() & 1u) ? 1.0 : -1.0;
      return {{"shift_ns", static_cast<double>(secondsToNs(sign * magnitude))}};
    }
  }
  return {};
}

}  // namespace

std::vector<FrameLabel> planDegradations(const PlanInput& in, const DegradationConfig& config) {
  validateDegradationConfig(config);
  const std::size_t n = in.frame_times_ns.size();
  for (std::size_t k = 1; k < n; ++k) {
    if (in.frame_times_ns[k] <= in.frame_times_ns[k - 1]) {
      throw std::invalid_argument("planDegradations: frame times not increasing at frame " + std::to_string(k));
    }
  }
  const bool needs_size = config.occlusion.event.probability > 0 || config.blur_noise.event.probability > 0;
  if (needs_size && n > 0 && (in.image_width <= 0 || in.image_height <= 0)) {
    throw std::invalid_argument("planDegradations: image size unknown but image degradations are enabled");
  }

  std::vector<FrameLabel> labels(n);
  for (std::size_t k = 0; k < n; ++k) {
    labels[k].t_ns = in.frame_times_ns[k];
    labels[k].frame_index = k;
  }

  for (const DegradationKind kind : allDegradationKinds()) {
    const DegradationEventOptions& event = eventOptions(config, kind);
    if (event.probability <= 0.0) continue;
    const std::size_t first = isImuKind(kind) ? 1 : 0;  // frame 0 has no IMU window
    const auto duration = static_cast<std::size_t>(event.duration_frames);

    // Which frames start an event (a pure function of seed, kind, frame).
    std::vector<char> starts(n, 0);
    for (std::size_t j = first; j < n; ++j) starts[j] = eventRng(config, kind, j).uniform() < event.probability;

    std::optional<std::size_t> active;  // latest start covering frame k
    std::map<std::string, double> active_parameters;
    for (std::size_t k = first; k < n; ++k) {
      if (starts[k]) {
        active = k;
        CounterRng rng = eventRng(config, kind, k);
        rng.uniform();  // the start decision
        active_parameters = eventParameters(config, in, kind, rng);
        if (duration > 1) active_parameters["event_start"] = static_cast<double>(k);
      }
      if (!active || k - *active >= duration) continue;
      labels[k].applied.push_back({kind, active_parameters});
    }
  }

  // Record what was done: nothing can be seen on an absent image or IMU window.
  for (FrameLabel& label : labels) {
    const bool image_gone = label.has(DegradationKind::kMissingImage);
    const bool imu_gone = label.has(DegradationKind::kMissingImu);
    auto& applied = label.applied;
    applied.erase(std::remove_if(applied.begin(), applied.end(),
                                 [&](const AppliedDegradation& a) {
                                   if (image_gone && (a.kind == DegradationKind::kOcclusion ||
                                                      a.kind == DegradationKind::kBlurNoise)) {
                                     return true;
                                   }
                                   return imu_gone && isImuKind(a.kind) && a.kind != DegradationKind::kMissingImu;
                                 }),
                  applied.end());
  }
  return labels;
}

}  // namespace ssf
