#pragma once
// Affine Lucas-Kanade (inverse compositional, Baker & Matthews 2004) of one patch: the
// square window around `anchor_uv` in `anchor` is matched in `image` under
// q = centre + A (r), r the offset from anchor_uv. Frame-to-frame translation-only LK
// (and a translation-only match against an old patch) is biased when the patch scales or
// shears as the camera moves (the window's texture is not centred on the corner), and the
// bias adds up along a track; estimating A removes it (KltTracker's anchor refinement).
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace ssf {

struct AffineRefinementOptions {
  int half_window_px = 7;        ///< the patch is (2 h + 1)^2 pixels [px], >= 2
  int max_iterations = 15;       ///< Gauss-Newton iterations [-], >= 1
  double epsilon_px = 0.01;      ///< stop once the centre moves less than this [px], > 0
  double max_deformation = 0.5;  ///< fail when |A - I| (max abs entry) exceeds this [-], > 0
};

struct AffinePatch {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< position of anchor_uv in `image` [px]
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();   ///< patch deformation (anchor offsets -> image offsets) [-]
  double rms_residual = 0.0;                         ///< RMS intensity difference after the fit [grey levels]
  bool ok = false;                                   ///< converged, inside the image, deformation within bounds
};

/// The anchor's half of the fit: in the inverse compositional form it depends on the
/// anchor patch alone, so a tracker builds it once per anchor and reuses it every frame.
struct AffineTemplate {
  int half_window_px = 0;
  std::vector<double> values;      ///< anchor intensities on the (2 h + 1)^2 window, row-major [grey levels]
  std::vector<double> gradient;    ///< their central differences, (x, y) per pixel [grey levels / px]
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> hessian;  ///< Gauss-Newton Hessian of the warp parameters
  bool ok = false;  ///< false when the window leaves the anchor image or the Hessian is singular
};

/// The template of the window of half size `half_window_px` around `anchor_uv` in
/// `anchor` (CV_8UC1).
AffineTemplate makeAffineTemplate(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, int half_window_px);

/// Refines `guess` (centre and A, e.g. the frame-to-frame result and the track's last A)
/// against a template built with options.half_window_px. `image` is CV_8UC1.
AffinePatch refineAffinePatch(const AffineTemplate& patch, const cv::Mat& image, const AffinePatch& guess,
                              const AffineRefinementOptions& options);

/// The same for a one-off match: builds the template and refines.
AffinePatch refineAffinePatch(const cv::Mat& anchor, const Eigen::Vector2d& anchor_uv, const cv::Mat& image,
                              const AffinePatch& guess, const AffineRefinementOptions& options);

}  // namespace ssf
