#include "flow_data.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "preprocessing.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/flow_ground_truth.h"

namespace ssf::learned {
namespace {

// The .flo convention: magnitudes above this mean "unknown".
constexpr float kUnknownFlow = 1e9f;

bool isKnown(const cv::Vec2f& f) {
  return std::isfinite(f[0]) && std::isfinite(f[1]) && std::abs(f[0]) < kUnknownFlow && std::abs(f[1]) < kUnknownFlow;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

}  // namespace

cv::Mat toNetworkFlow(const cv::Mat& flow, const VisualEncoderConfig& visual) {
  const cv::Size size(visual.image_width, visual.image_height);
  cv::Mat masked(flow.size(), CV_32FC2), known(flow.size(), CV_32FC1);
  for (int y = 0; y < flow.rows; ++y) {
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      const bool ok = isKnown(f);
      masked.at<cv::Vec2f>(y, x) = ok ? f : cv::Vec2f(0, 0);
      known.at<float>(y, x) = ok ? 1.0f : 0.0f;
    }
  }
  if (flow.size() != size) {
    // Area averaging of known pixels only (flow * mask / mask), as the images are shrunk.
    const bool shrinking = flow.cols > size.width || flow.rows > size.height;
    const int interpolation = shrinking ? cv::INTER_AREA : cv::INTER_LINEAR;
    cv::Mat masked_small, known_small;
    cv::resize(masked, masked_small, size, 0, 0, interpolation);
    cv::resize(known, known_small, size, 0, 0, interpolation);
    masked = masked_small;
    known = known_small;
  }
  const float sx = static_cast<float>(size.width) / static_cast<float>(flow.cols);
  const float sy = static_cast<float>(size.height) / static_cast<float>(flow.rows);
  cv::Mat out(size, CV_32FC2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float w = known.at<float>(y, x);
      const cv::Vec2f m = masked.at<cv::Vec2f>(y, x);
      // A pixel mostly over sky after resizing is unknown.
      out.at<cv::Vec2f>(y, x) = w >= 0.5f ? cv::Vec2f(m[0] / w * sx, m[1] / w * sy) : cv::Vec2f(nan, nan);
    }
  }
  return out;
}

FlowSequence::FlowSequence(const std::filesystem::path& path, const VisualEncoderConfig& visual) : visual_(visual) {
  const Sequence sequence = readDataset(path);
  name_ = sequence.name.empty() ? path.filename().string() : sequence.name;
  if (sequence.cameras.empty()) throw InputError(path.string(), 0, "", "flow data needs a camera (cam0)");
  const CameraStream& camera = sequence.cameras.front();
  const std::filesystem::path flow_dir = path / "mav0" / "flow0";
  const std::filesystem::path csv = flow_dir / "data.csv";
  std::ifstream in(csv);
  if (!in) {
    throw InputError(csv.string(), 0, "", "missing: render the folder with `ssf simulate --flow` for flow pretraining");
  }
  std::map<TimestampNs, std::size_t> frame_of;
  for (std::size_t k = 0; k < camera.frames.size(); ++k) frame_of[camera.frames[k].t_ns] = k;
  std::map<std::size_t, std::size_t> image_of;  // frame -> images_ index (only frames a pair uses are loaded)
  cv::Size source_size;
  auto image = [&](std::size_t frame) {
    const auto it = image_of.find(frame);
    if (it != image_of.end()) return it->second;
    const cv::Mat raw = camera.loadImage(frame, visual.color);
    source_size = raw.size();
    images_.push_back(toNetworkImage(raw, visual));
    image_of[frame] = images_.size() - 1;
    return images_.size() - 1;
  };
  std::string line;
  std::int64_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() < 3) throw InputError(csv.string(), line_number, "", "expected t_prev_ns,t_curr_ns,flow,...");
    TimestampNs stamps[2];
    for (int c = 0; c < 2; ++c) {
      try {
        std::size_t used = 0;
        stamps[c] = std::stoll(cells[c], &used);
        if (used != cells[c].size()) throw std::invalid_argument("trailing characters");
      } catch (const std::exception&) {
        throw InputError(csv.string(), line_number, c == 0 ? "t_prev_ns" : "t_curr_ns", "not an integer: '" + cells[c] + "'");
      }
    }
    const auto prev = frame_of.find(stamps[0]), curr = frame_of.find(stamps[1]);
    if (prev == frame_of.end() || curr == frame_of.end()) {
      throw InputError(csv.string(), line_number, prev == frame_of.end() ? "t_prev_ns" : "t_curr_ns",
                       "no cam0 frame has this stamp");
    }
    const std::size_t a = image(prev->second);
    const std::size_t b = image(curr->second);
    const cv::Mat flow = simulator::readFlo(flow_dir / cells[2]);
    if (flow.size() != source_size) {
      throw InputError((flow_dir / cells[2]).string(), 0, "size",
                       "flow is " + std::to_string(flow.cols) + "x" + std::to_string(flow.rows) + " but cam0 is " +
                           std::to_string(source_size.width) + "x" + std::to_string(source_size.height));
    }
    frames_.emplace_back(a, b);
    flows_.push_back(toNetworkFlow(flow, visual));
  }
  if (flows_.empty()) throw InputError(csv.string(), 0, "", "no flow pairs listed");
}

void FlowSequence::appendPair(std::size_t i, bool mirror, FlowBatch& batch) const {
  for (std::size_t frame : {frames_[i].first, frames_[i].second}) {
    // A new buffer: flipping into a header of the cached image would flip the cache.
    cv::Mat img;
    if (mirror) {
      cv::flip(images_[frame], img, 1);
    } else {
      img = images_[frame];
    }
    std::vector<cv::Mat> planes;
    cv::split(img, planes);
    for (const cv::Mat& plane : planes) {
      const cv::Mat continuous = plane.isContinuous() ? plane : plane.clone();
      batch.images.insert(batch.images.end(), continuous.datastart, continuous.dataend);
    }
  }
  cv::Mat flow;
  if (mirror) {
    cv::flip(flows_[i], flow, 1);
  } else {
    flow = flows_[i];
  }
  const int h = flow.rows, w = flow.cols;
  const std::size_t base = batch.flow.size();
  batch.flow.resize(base + 2 * static_cast<std::size_t>(h) * w);
  const std::size_t known_base = batch.known.size();
  batch.known.resize(known_base + static_cast<std::size_t>(h) * w);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      const bool ok = std::isfinite(f[0]) && std::isfinite(f[1]);
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      batch.flow[base + p] = ok ? (mirror ? -f[0] : f[0]) : 0.0f;
      batch.flow[base + static_cast<std::size_t>(h) * w + p] = ok ? f[1] : 0.0f;
      batch.known[known_base + p] = ok ? 1.0f : 0.0f;
    }
  }
  ++batch.count;
}

std::pair<double, double> FlowSequence::flowMagnitudeSum() const {
  double sum = 0.0, count = 0.0;
  for (const cv::Mat& flow : flows_) {
    for (int y = 0; y < flow.rows; ++y) {
      for (int x = 0; x < flow.cols; ++x) {
        const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
        if (!std::isfinite(f[0]) || !std::isfinite(f[1])) continue;
        sum += std::hypot(f[0], f[1]);
        count += 1.0;
      }
    }
  }
  return {sum, count};
}

}  // namespace ssf::learned
