#pragma once
// Ray-casting renderer: for each pixel, S x S rays through the camera model (a table of
// unprojected sub-pixel bearings, so any distortion is exact), nearest hit in the world,
// procedural albedo band-limited by the pixel footprint, Lambert shading from one
// directional light plus ambient, haze towards the sky, an exposure gain that may vary
// over time, gamma, and per-pixel sensor noise. Every pixel is a pure function of the
// world, pose, time and frame index: the result never depends on evaluation order or on
// the number of threads (RenderOptions::threads splits a frame's rows across threads;
// the image is byte-identical for any count, tests/simulator/parallel_render_test.cpp).
//
// Frames: C camera (x right, y down, z forward); T_W_C maps camera points to the world.
// Pixels: centre of the top-left pixel at (0, 0), as ssf::CameraModel.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ssf/estimator/camera.h"
#include "ssf/core/se3.h"
#include "ssf/simulator/world.h"

namespace ssf::simulator {

struct RenderOptions {
  int supersampling = 2;           ///< S: S x S rays per pixel [1, 8]
  double max_distance_m = 400.0;   ///< rays beyond this see the sky [m]
  Eigen::Vector3d light_dir_W = Eigen::Vector3d(0.4, 0.25, 0.88);  ///< towards the light (normalized)
  double ambient = 0.45;           ///< ambient share of the radiance [0, 1]
  double diffuse = 0.55;           ///< Lambert share of the radiance [0, 1]
  double sky_horizon = 0.85;       ///< sky radiance at the horizon [0, 1]
  double sky_zenith = 0.65;        ///< sky radiance straight up [0, 1]
  double haze_distance_m = 0.0;    ///< e-folding distance of haze towards the sky; 0 = none [m]
  double exposure = 1.0;           ///< radiance gain before gamma
  double exposure_variation = 0.0; ///< relative amplitude of the slow gain change over time [0, 0.9]
  double exposure_period_s = 20.0; ///< period of that change [s]
  double gamma = 1.6;              ///< display gamma (DN = 255 (gain radiance)^(1/gamma))
  double pixel_noise_std = 0.8;    ///< Gaussian sensor noise [DN]
  std::uint64_t seed = 1;          ///< pixel noise and exposure phase
  /// Threads that share each frame's rows [0, 256]; 0 = std::thread::hardware_concurrency().
  /// Default 1: simulations are often run several at a time on shared machines, and a
  /// caller that renders alone asks for more (`ssf simulate --threads N`, YAML render.threads).
  int threads = 1;
};

/// RenderOptions::threads resolved: 0 -> hardware concurrency (at least 1).
int effectiveRenderThreads(int threads);

class Renderer {
 public:
  /// Precomputes the ray table for `camera`; `world` must be finalized and outlive this.
  /// Throws std::invalid_argument on options out of range.
  Renderer(const World& world, const CameraModel& camera, const RenderOptions& options);

  /// 8-bit image (CV_8UC1, or CV_8UC3 BGR when `color`) seen from T_W_C at time t_s [s]
  /// (drives the exposure change); `frame_index` seeds the sensor noise.
  cv::Mat render(const SE3& T_W_C, double t_s, std::uint64_t frame_index, bool color = false) const;

  /// Thread safety: render() and renderDepth() are const and may be called from several
  /// threads at once (each call uses only its own scratch memory).

  /// Depth (z in the camera frame) of the surface seen through each pixel centre, CV_64F
  /// [m]; 0 where the ray sees the sky.
  cv::Mat renderDepth(const SE3& T_W_C) const;

  /// Exposure gain at time t_s (1 + variation sin(...)) * exposure.
  double gainAt(double t_s) const;

  const CameraModel& camera() const { return camera_; }

 private:
  /// Linear radiance (gray or RGB) of a surface hit seen along `dir`.
  Eigen::Vector3d shadeHit(const RayHit& hit, const Eigen::Vector3d& dir, double footprint_per_m, bool color) const;
  double sky(const Eigen::Vector3d& dir) const;
  /// Renders image rows [row_begin, row_end) of one frame into `image`.
  void renderRows(const SE3& T_W_C, double gain, std::uint64_t noise_seed, bool color, int row_begin, int row_end,
                  cv::Mat& image) const;

  const World& world_;
  CameraModel camera_;
  RenderOptions options_;
  Eigen::Vector3d light_dir_;
  double exposure_phase_ = 0.0;
  double footprint_per_m_ = 0.0;    ///< sub-sample footprint per metre of distance (perpendicular)
  std::vector<float> rays_;         ///< width*height*S*S unit bearings (x, y, z) in C
  std::vector<double> tint_luma_;   ///< per material: luminance of its tint
};

}  // namespace ssf::simulator
