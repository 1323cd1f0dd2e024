#pragma once
// The learned relative-pose front end behind the torch-free RelativePoseSource
// interface (estimator/relative_pose_measurement.h; DESIGN §7): callers never see torch.
//
// Streaming: IMU samples are buffered; each frame pairs with the previous one and
// the window (t_{k-1}, t_k] on the IMU clock (t_imu = t_cam + td). A missing image
// is fed as zeros and a window without samples as zeros at the configured sample
// count, each with its flag set (degraded_sequence.h), as in training. Variance is
// exp(log-variance head) scaled back to physical units; selection rates are the mask
// means over the visual and inertial halves of the fused feature.
//
// Mirror averaging: a model trained with left-right mirrored samples
// (training.mirror_probability > 0) also runs the mirrored pair and IMU window in a
// stream of its own, maps that answer back through the mirror and averages the two. The
// average is exactly mirror-equivariant, so a bias toward one turning direction the
// network kept despite the balanced training cancels (learned/models/README.md).
// Not thread-safe (one stream per object); torch's intra-op thread count is global.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/core/se3.h"
#include "ssf/learned/network_config.h"

namespace ssf::learned {

struct LearnedFrontendOptions {
  int threads = 1;                    ///< torch intra-op threads (process-wide setting)
  /// Where the network runs: cpu | cuda (a CUDA build of libtorch with a usable GPU;
  /// loadLearnedFrontend throws InputError naming --device otherwise).
  std::string device = "cpu";
  bool deterministic_masks = true;    ///< hard fusion: argmax at test time (false: Gumbel noise, random runs)
  std::int64_t time_offset_ns = 0;    ///< td: t_imu = t_cam + td [ns]
  std::uint64_t seed = 0;             ///< Gumbel noise seed when deterministic_masks is false
  /// Mirror averaging (above): unset = when the model was trained with mirrored samples.
  std::optional<bool> mirror_averaging;
  /// The rig's extrinsics, which a camera-frame model (network.frame) and mirror averaging
  /// need: set them from the dataset's calibration (identity is right only for a rig
  /// whose camera is its body and IMU frame).
  SE3 T_B_C;                          ///< camera -> body (cam0)
  SE3 T_B_I;                          ///< IMU sensor -> body
};

/// Loads and validates a model file; throws InputError for a missing, corrupted,
/// truncated or mismatched file.
std::unique_ptr<RelativePoseSource> loadLearnedFrontend(const std::filesystem::path& model_file,
                                                        const LearnedFrontendOptions& options = {});

struct ModelInfo {
  std::int64_t format_version = 0;
  LearnedConfig config;            ///< network and the training settings it was trained with
  std::int64_t parameter_count = 0;
};

/// Reads and validates a model file without running it. Throws InputError like loadLearnedFrontend.
ModelInfo describeModel(const std::filesystem::path& model_file);

}  // namespace ssf::learned
