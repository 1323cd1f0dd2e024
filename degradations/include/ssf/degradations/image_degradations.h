#pragma once
// Pixel-level effects of the image kinds. Images are 8-bit, 1 or 3 channels.
// Order when several hit one frame: occlusion, then blur, then salt-and-pepper
// (an occluder is part of the scene, blur comes from the optics, pixel noise last).
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "ssf/degradations/labels.h"
#include "ssf/degradations/random.h"

namespace ssf {

/// Writes `fill` into the rectangle (clipped to the image), every channel.
void occludeImage(cv::Mat& image, const cv::Rect& patch, int fill);

/// Gaussian blur with separate sigmas [px]; kernel radius ceil(4 sigma), border
/// reflected (OpenCV BORDER_REFLECT_101); computed in float and rounded once.
void blurImage(cv::Mat& image, double sigma_x, double sigma_y);

/// Each pixel independently becomes, with probability `fraction`, pepper (0) or
/// salt (255) with equal chance, in every channel. Returns how many pixels it set.
std::size_t addSaltAndPepper(cv::Mat& image, double fraction, CounterRng& rng);

/// Applies what `label` records to `clean` (returns a new image; `clean` is
/// untouched). `label_width/height` is the size the label's pixel parameters refer
/// to (the reference camera's); another size gets them scaled per axis.
/// The salt-and-pepper pattern comes from CounterRng{seed, kind, frame, camera, purpose},
/// so it is the same whichever thread or order frames are loaded in.
cv::Mat degradeImage(const cv::Mat& clean, const FrameLabel& label, std::uint64_t seed, std::size_t camera,
                     int label_width, int label_height);

}  // namespace ssf
