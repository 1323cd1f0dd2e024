#include "preprocessing.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace ssf::learned {

cv::Mat toNetworkImage(const cv::Mat& image, const VisualEncoderConfig& config) {
  const int type = config.color ? CV_8UC3 : CV_8UC1;
  const cv::Size size(config.image_width, config.image_height);
  if (image.empty()) return cv::Mat::zeros(size, type);
  cv::Mat converted = image;
  if (config.color && image.channels() == 1) cv::cvtColor(image, converted, cv::COLOR_GRAY2BGR);
  if (!config.color && image.channels() == 3) cv::cvtColor(image, converted, cv::COLOR_BGR2GRAY);
  if (!config.color && image.channels() == 4) cv::cvtColor(image, converted, cv::COLOR_BGRA2GRAY);
  if (config.color && image.channels() == 4) cv::cvtColor(image, converted, cv::COLOR_BGRA2BGR);
  if (converted.size() == size) return converted.clone();
  cv::Mat resized;
  // Area averaging when shrinking: no aliasing of fine texture into flicker.
  const bool shrinking = converted.cols > size.width || converted.rows > size.height;
  cv::resize(converted, resized, size, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

std::vector<float> resampleImuWindow(const std::vector<ImuSample>& samples, TimestampNs t_begin, TimestampNs t_end,
                                     int count) {
  std::vector<float> out(static_cast<std::size_t>(count) * kImuChannels, 0.0f);
  const double window_s = nsToSeconds(t_end - t_begin);
  std::vector<const ImuSample*> inside;
  for (const ImuSample& s : samples) {
    if (s.t_ns > t_begin && s.t_ns <= t_end) inside.push_back(&s);
  }
  std::size_t j = 0;
  for (int i = 0; i < count; ++i) {
    float* row = &out[static_cast<std::size_t>(i) * kImuChannels];
    row[6] = static_cast<float>(window_s);
    if (inside.empty()) continue;
    const double t = static_cast<double>(t_begin) + (i + 1) * static_cast<double>(t_end - t_begin) / count;
    while (j + 1 < inside.size() && static_cast<double>(inside[j + 1]->t_ns) < t) ++j;
    const ImuSample& a = *inside[j];
    const ImuSample& b = *inside[std::min(j + 1, inside.size() - 1)];
    double alpha = 0.0;
    if (b.t_ns > a.t_ns) alpha = std::clamp((t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns), 0.0, 1.0);
    for (int c = 0; c < 3; ++c) {
      row[c] = static_cast<float>((1 - alpha) * a.gyro[c] + alpha * b.gyro[c]);
      row[3 + c] = static_cast<float>((1 - alpha) * a.accel[c] + alpha * b.accel[c]);
    }
  }
  return out;
}

}  // namespace ssf::learned
