#pragma once
// Exact dense optical flow for a static world (the FlyingChairs of our own, issue 8 item 3).
//
// For every pixel centre (u, v) of frame 1 with a surface behind it (depth z1 > 0), the
// 3-D point p_C1 = z1 * unproject(u, v) (CameraModel, distortion included) is moved into
// frame 2, p_C2 = T_C2_W T_W_C1 p_C1, and projected through the same camera: the forward
// flow is project(p_C2) - (u, v) [px], stored as a CV_32FC2 (du, dv) image the size of
// the camera. Each pixel also gets a FlowStatus:
//   kNoSurface  frame 1 sees the sky there: flow NaN;
//   kOutOfView  the point lies behind camera 2 (flow NaN) or projects outside its image
//               area (flow kept: it is still the true motion);
//   kOccluded   the point is inside frame 2 but something nearer hides it: frame 2's
//               depth there, by bilinear interpolation of inverse depth (exact on planes
//               for a pinhole; sky = infinitely far), is below z2 (1 - rel) - abs;
//               flow kept;
//   kValid      seen in both frames.
// Within about one pixel of a depth edge the interpolated depth mixes both sides, so a
// background point next to an occluder may be flagged occluded (never the reverse).
//
// Files: the Middlebury .flo format (little-endian float32 magic 202021.25 ("PIEH"),
// int32 width, int32 height, then width*height (u, v) float32 pairs row by row; flows
// above 1e9 in magnitude mean "unknown"). writeFlo() writes NaN flows as 1e10.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>
#include <functional>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/estimator/camera.h"
#include "ssf/core/se3.h"
#include "ssf/simulator/renderer.h"

namespace ssf::simulator {

class Simulation;

enum class FlowStatus : std::uint8_t { kValid = 0, kNoSurface = 1, kOutOfView = 2, kOccluded = 3 };

struct FlowOptions {
  double occlusion_relative_tolerance = 0.02;     ///< hidden when depth2 < z2 (1 - this) - abs [0, 1)
  double occlusion_absolute_tolerance_m = 0.005;  ///< [m] see above
};

struct FlowField {
  cv::Mat flow;    ///< CV_32FC2 (du, dv) [px], frame 1 pixel -> frame 2 position
  cv::Mat status;  ///< CV_8UC1 FlowStatus per pixel

  /// CV_8UC1, 255 where kValid, 0 elsewhere.
  cv::Mat validMask() const;
  /// Pixels with `status` divided by all pixels.
  double fraction(FlowStatus status) const;
};

/// Flow from depth maps: `depth1` (CV_64F or CV_32F, z in C1 [m], 0 = no surface) and
/// `depth2` (same, seen from C2; empty = no occlusion test) must have the camera's size.
/// Throws std::invalid_argument on wrong sizes, types or tolerances.
FlowField computeFlow(const CameraModel& camera, const cv::Mat& depth1, const SE3& T_W_C1, const SE3& T_W_C2,
                      const cv::Mat& depth2, const FlowOptions& options = {});

/// Renders both depth maps (Renderer::renderDepth) and computes the flow.
FlowField renderFlow(const Renderer& renderer, const SE3& T_W_C1, const SE3& T_W_C2,
                     const FlowOptions& options = {});

/// Middlebury .flo, written atomically; NaN flows become 1e10 ("unknown").
/// Throws std::invalid_argument unless `flow` is CV_32FC2, InputError when unwritable.
void writeFlo(const cv::Mat& flow, const std::filesystem::path& path);
/// Reads a .flo file into CV_32FC2 (unknown flows are returned as they are stored).
/// Throws InputError on a wrong magic number, an implausible size or a short file.
cv::Mat readFlo(const std::filesystem::path& path);

/// Flow for every consecutive frame pair, as a folder `out` (must not exist; built under a
/// temporary name, then renamed):
///   data.csv                 "#t_prev_ns,t_curr_ns,flow,valid,valid_fraction,occluded_fraction"
///   flow/<t_prev>_<t_curr>.flo    forward flow (occluded and out-of-view pixels included)
///   valid/<t_prev>_<t_curr>.png   8-bit mask, 255 = kValid
/// `frame_stamps` are the camera stamps (as in the ASL cam0/data.csv), `camera_pose(i)` is
/// T_W_C of frame i; every frame's depth is rendered once. `progress` gets (done, total).
void writeFlowSequence(const Renderer& renderer, const std::vector<TimestampNs>& frame_stamps,
                       const std::function<SE3(std::size_t)>& camera_pose, const std::filesystem::path& out,
                       const FlowOptions& options = {}, const ProgressCallback& progress = {});
/// The same for a profile simulation (its renderer, frames and camera poses).
void writeFlowSequence(const Simulation& simulation, const std::filesystem::path& out,
                       const FlowOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace ssf::simulator
