#pragma once
// Options of the KLT feature tracker (klt_tracker.h). Defaults suit 752x480 EuRoC
// images at 20 Hz; scale the pixel sizes with the image for other resolutions.
#include <optional>
#include <string>

#include "ssf/core/field_problem.h"

namespace ssf {

enum class CornerDetector {
  kGftt,  ///< Shi-Tomasi minimum eigenvalue (cv::goodFeaturesToTrack) per grid cell
  kFast,  ///< FAST-9 with non-maximum suppression, strongest responses per grid cell
};

enum class ImageEqualization {
  kNone,       ///< track on the raw image
  kHistogram,  ///< global histogram equalization (cv::equalizeHist)
  kClahe,      ///< contrast-limited adaptive histogram equalization (cv::CLAHE)
};

struct KltOptions {
  // Feature budget and grid.
  int max_features = 200;          ///< feature budget: never more tracks than this per frame [features], >= 1
  int cell_size_px = 32;           ///< edge of the square detection grid cells [px], >= 4
  double min_distance_px = 15.0;   ///< new corners keep at least this distance to every feature [px], >= 0
  int border_px = 12;              ///< no detection and no tracks closer than this to the image edge [px], >= 0;
                                   ///< keep it above lk_window_px / 2: windows reaching past the edge bias the flow

  // Corner detection.
  CornerDetector detector = CornerDetector::kFast;  ///< FAST: about 4x cheaper than GFTT at 752x480
  double gftt_quality = 0.01;      ///< min eigenvalue relative to the best corner of the cell [-], (0, 1]
  int gftt_block_size = 3;         ///< neighbourhood of the structure tensor [px], odd, >= 3
  int fast_threshold = 10;         ///< FAST intensity difference [grey levels], 1..254

  // Pyramidal Lucas-Kanade.
  int lk_window_px = 15;           ///< edge of the square LK window [px], odd, >= 5
  int lk_pyramid_levels = 3;       ///< pyramid levels above the full image (OpenCV maxLevel) [-], 0..8
  int lk_max_iterations = 30;      ///< Gauss-Newton iterations per level [-], >= 1
  double lk_epsilon_px = 0.01;     ///< stop iterating once the update is below this [px], > 0
  double lk_min_eigenvalue = 1e-4; ///< reject points whose window min eigenvalue / window area is below this (OpenCV minEigThreshold) [-], >= 0

  // Anchor refinement: frame-to-frame LK adds a small error at every step, so a track's
  // error is a random walk (strongly correlated from frame to frame, which the MSCKF
  // treats as white noise). Each track keeps an anchor: the frame it was detected in (or
  // last re-anchored in) and its position there; after the frame-to-frame flow, LK is run
  // again from the anchor's patch, started at the frame-to-frame result, so the error no
  // longer accumulates between re-anchorings.
  bool anchor_refinement = true;          ///< refine every carried track against its anchor patch
  int anchor_max_age_frames = 10;         ///< re-anchor a track at its refined position once its anchor is this many tracked frames old [frames], >= 1; also the number of frame pyramids kept
  double anchor_max_correction_px = 1.0;  ///< drop the track when the refinement moves it further than this from the frame-to-frame result [px], > 0
  int anchor_pyramid_levels = 1;          ///< pyramid levels above the full image the translation-only refinement searches [-], 0..8
  bool anchor_affine = true;              ///< refine with an affine patch warp (affine_refinement.h) instead of translation-only LK:
                                          ///< the patch scales and shears as the camera moves, which biases translation-only LK
  bool anchor_reanchor_on_failure = false;  ///< where the refinement fails, keep the frame-to-frame position and re-anchor there instead of dropping the track
                                            ///< (measured 60 s 256x128: dropping gives MAV 0.77 % vs 1.21 %, car 1.13 % vs 2.31 %)
  double anchor_max_deformation = 0.5;    ///< affine refinement: drop the track when |A - I| exceeds this (max abs entry) [-], > 0
  int anchor_max_iterations = 30;         ///< affine refinement: Gauss-Newton iterations [-], >= 1
  double anchor_epsilon_px = 0.01;        ///< affine refinement: stop once the patch moves less than this [px], > 0

  // Outlier rejection.
  bool forward_backward_check = true;   ///< track back from the new frame and compare
  double fb_threshold_px = 0.5;         ///< max forward-backward round-trip error [px], > 0
  bool ransac = true;                   ///< epipolar RANSAC on undistorted points
  double ransac_threshold_px = 1.0;     ///< max distance to the epipolar line, at the mean focal length [px], > 0
  double ransac_confidence = 0.999;     ///< RANSAC success probability [-], (0, 1)
  int ransac_max_iterations = 500;      ///< RANSAC iteration cap [-], >= 1

  // Image preprocessing.
  ImageEqualization equalization = ImageEqualization::kNone;
  double clahe_clip_limit = 2.0;   ///< CLAHE contrast limit [-], > 0
  int clahe_tiles = 8;             ///< CLAHE tiles per image side [-], >= 1
};

/// The first field out of range (its name in KltOptions and in the YAML form, and what
/// is wrong), or nullopt when every field is valid.
std::optional<config::FieldProblem> findKltOptionsProblem(const KltOptions& options);

/// Throws std::invalid_argument "KltOptions.<field> = <value>: expected ..." for the
/// first field out of range.
void validateKltOptions(const KltOptions& options);

/// "gftt" | "fast".
std::optional<CornerDetector> cornerDetectorFromString(const std::string& name);
std::string toString(CornerDetector detector);
/// "none" | "histogram" | "clahe".
std::optional<ImageEqualization> imageEqualizationFromString(const std::string& name);
std::string toString(ImageEqualization equalization);

}  // namespace ssf
