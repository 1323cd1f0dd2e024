#include "ssf/simulator/flow_ground_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/simulation.h"

namespace ssf::simulator {
namespace {

constexpr float kFloMagic = 202021.25f;
constexpr float kFloUnknown = 1e10f;

void checkDepth(const cv::Mat& depth, const CameraIntrinsics& k, const char* name) {
  if (depth.rows != k.height || depth.cols != k.width) {
    throw std::invalid_argument(std::string("computeFlow: ") + name + " must be " + std::to_string(k.width) + "x" +
                                std::to_string(k.height));
  }
  if (depth.type() != CV_64FC1 && depth.type() != CV_32FC1) {
    throw std::invalid_argument(std::string("computeFlow: ") + name + " must be CV_64F or CV_32F");
  }
}

double depthAt(const cv::Mat& depth, int y, int x) {
  return depth.type() == CV_64FC1 ? depth.at<double>(y, x) : static_cast<double>(depth.at<float>(y, x));
}

/// Bilinear inverse depth of `depth` at (u, v), image borders clamped; 0 = sky.
double inverseDepthAt(const cv::Mat& depth, double u, double v) {
  const int x0 = static_cast<int>(std::floor(u));
  const int y0 = static_cast<int>(std::floor(v));
  const double ax = u - x0, ay = v - y0;
  double sum = 0.0;
  for (int dy = 0; dy <= 1; ++dy) {
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = std::clamp(x0 + dx, 0, depth.cols - 1);
      const int y = std::clamp(y0 + dy, 0, depth.rows - 1);
      const double d = depthAt(depth, y, x);
      const double w = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
      if (d > 0.0) sum += w / d;
    }
  }
  return sum;
}

std::string pairName(TimestampNs t_prev, TimestampNs t_curr) {
  return std::to_string(t_prev) + "_" + std::to_string(t_curr);
}

}  // namespace

cv::Mat FlowField::validMask() const {
  cv::Mat mask(status.size(), CV_8UC1);
  for (int y = 0; y < status.rows; ++y) {
    for (int x = 0; x < status.cols; ++x) {
      mask.at<std::uint8_t>(y, x) = status.at<std::uint8_t>(y, x) == static_cast<std::uint8_t>(FlowStatus::kValid) ? 255 : 0;
    }
  }
  return mask;
}

double FlowField::fraction(FlowStatus which) const {
  if (status.empty()) return 0.0;
  std::size_t count = 0;
  for (int y = 0; y < status.rows; ++y) {
    for (int x = 0; x < status.cols; ++x) count += status.at<std::uint8_t>(y, x) == static_cast<std::uint8_t>(which);
  }
  return static_cast<double>(count) / static_cast<double>(status.total());
}

FlowField computeFlow(const CameraModel& camera, const cv::Mat& depth1, const SE3& T_W_C1, const SE3& T_W_C2,
                      const cv::Mat& depth2, const FlowOptions& options) {
  const CameraIntrinsics& k = camera.intrinsics();
  checkDepth(depth1, k, "depth1");
  if (!depth2.empty()) checkDepth(depth2, k, "depth2");
  if (!(options.occlusion_relative_tolerance >= 0.0 && options.occlusion_relative_tolerance < 1.0) ||
      !(options.occlusion_absolute_tolerance_m >= 0.0)) {
    throw std::invalid_argument("FlowOptions: tolerances must be >= 0 (relative below 1)");
  }
  const SE3 T_C2_C1 = T_W_C2.inverse() * T_W_C1;
  const Eigen::Matrix3d R = T_C2_C1.rotationMatrix();
  const Eigen::Vector3d t = T_C2_C1.translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  FlowField field;
  field.flow.create(k.height, k.width, CV_32FC2);
  field.status.create(k.height, k.width, CV_8UC1);
  for (int y = 0; y < k.height; ++y) {
    auto* flow = field.flow.ptr<cv::Vec2f>(y);
    auto* status = field.status.ptr<std::uint8_t>(y);
    for (int x = 0; x < k.width; ++x) {
      flow[x] = cv::Vec2f(nan, nan);
      const double z1 = depthAt(depth1, y, x);
      if (!(z1 > 0.0)) {
        status[x] = static_cast<std::uint8_t>(FlowStatus::kNoSurface);
        continue;
      }
      const Eigen::Vector2d uv1(x, y);
      const Eigen::Vector3d p_C2 = R * (z1 * camera.unproject(uv1)) + t;
      const auto uv2 = camera.project(p_C2);
      if (!uv2) {
        status[x] = static_cast<std::uint8_t>(FlowStatus::kOutOfView);
        continue;
      }
      flow[x] = cv::Vec2f(static_cast<float>(uv2->x() - x), static_cast<float>(uv2->y() - y));
      if (!camera.isInside(*uv2)) {
        status[x] = static_cast<std::uint8_t>(FlowStatus::kOutOfView);
        continue;
      }
      FlowStatus s = FlowStatus::kValid;
      if (!depth2.empty()) {
        const double inverse = inverseDepthAt(depth2, uv2->x(), uv2->y());
        const double z2 = p_C2.z();
        // depth2 < z2 (1 - rel) - abs, written without dividing by a possibly zero inverse.
        const double limit = z2 * (1.0 - options.occlusion_relative_tolerance) - options.occlusion_absolute_tolerance_m;
        if (inverse > 0.0 && limit > 0.0 && 1.0 < inverse * limit) s = FlowStatus::kOccluded;
      }
      status[x] = static_cast<std::uint8_t>(s);
    }
  }
  return field;
}

FlowField renderFlow(const Renderer& renderer, const SE3& T_W_C1, const SE3& T_W_C2, const FlowOptions& options) {
  return computeFlow(renderer.camera(), renderer.renderDepth(T_W_C1), T_W_C1, T_W_C2, renderer.renderDepth(T_W_C2),
                     options);
}

void writeFlo(const cv::Mat& flow, const std::filesystem::path& path) {
  if (flow.type() != CV_32FC2 || flow.empty()) throw std::invalid_argument("writeFlo: flow must be a non-empty CV_32FC2");
  writeFileAtomically(path, [&](std::ostream& out) {
    static_assert(sizeof(float) == 4 && sizeof(std::int32_t) == 4, "flo needs 32-bit float and int");
    const std::int32_t size[2] = {flow.cols, flow.rows};
    out.write(reinterpret_cast<const char*>(&kFloMagic), 4);  // the format is little-endian, as x86 and ARM here
    out.write(reinterpret_cast<const char*>(size), 8);
    std::vector<float> row(static_cast<std::size_t>(flow.cols) * 2);
    for (int y = 0; y < flow.rows; ++y) {
      const auto* f = flow.ptr<cv::Vec2f>(y);
      for (int x = 0; x < flow.cols; ++x) {
        const bool known = std::isfinite(f[x][0]) && std::isfinite(f[x][1]);
        row[2 * x] = known ? f[x][0] : kFloUnknown;
        row[2 * x + 1] = known ? f[x][1] : kFloUnknown;
      }
      out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * 4));
    }
  });
}

cv::Mat readFlo(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  float magic = 0.0f;
  std::int32_t size[2] = {0, 0};
  in.read(reinterpret_cast<char*>(&magic), 4);
  in.read(reinterpret_cast<char*>(size), 8);
  if (!in) throw InputError(path.string(), 0, "header", "shorter than the 12-byte .flo header");
  if (magic != kFloMagic) throw InputError(path.string(), 0, "magic", "not a Middlebury .flo file (magic != 202021.25)");
  if (size[0] <= 0 || size[1] <= 0 || size[0] > 100000 || size[1] > 100000) {
    throw InputError(path.string(), 0, "size",
                     "implausible size " + std::to_string(size[0]) + "x" + std::to_string(size[1]));
  }
  cv::Mat flow(size[1], size[0], CV_32FC2);
  for (int y = 0; y < flow.rows; ++y) {
    in.read(reinterpret_cast<char*>(flow.ptr<cv::Vec2f>(y)), static_cast<std::streamsize>(flow.cols) * 8);
    if (!in) throw InputError(path.string(), 0, "data", "truncated at row " + std::to_string(y));
  }
  return flow;
}

void writeFlowSequence(const Renderer& renderer, const std::vector<TimestampNs>& frame_stamps,
                       const std::function<SE3(std::size_t)>& camera_pose, const std::filesystem::path& out,
                       const FlowOptions& options, const ProgressCallback& progress) {
  AtomicDirectory dir(out);
  std::filesystem::create_directories(dir.path() / "flow");
  std::filesystem::create_directories(dir.path() / "valid");
  const std::size_t pairs = frame_stamps.size() > 1 ? frame_stamps.size() - 1 : 0;
  std::string index = "#t_prev_ns,t_curr_ns,flow,valid,valid_fraction,occluded_fraction\n";
  // Each frame's depth is rendered once: frame 2 of one pair is frame 1 of the next.
  SE3 pose_prev = pairs > 0 ? camera_pose(0) : SE3();
  cv::Mat depth_prev = pairs > 0 ? renderer.renderDepth(pose_prev) : cv::Mat();
  for (std::size_t i = 1; i < frame_stamps.size(); ++i) {
    const SE3 pose_curr = camera_pose(i);
    cv::Mat depth_curr = renderer.renderDepth(pose_curr);
    const FlowField field = computeFlow(renderer.camera(), depth_prev, pose_prev, pose_curr, depth_curr, options);
    const std::string name = pairName(frame_stamps[i - 1], frame_stamps[i]);
    writeFlo(field.flow, dir.path() / "flow" / (name + ".flo"));
    const std::filesystem::path mask_path = dir.path() / "valid" / (name + ".png");
    if (!cv::imwrite(mask_path.string(), field.validMask())) {
      throw InputError(mask_path.string(), 0, "", "cannot write the mask PNG");
    }
    char fractions[64];
    std::snprintf(fractions, sizeof(fractions), "%.6f,%.6f", field.fraction(FlowStatus::kValid),
                  field.fraction(FlowStatus::kOccluded));
    index += std::to_string(frame_stamps[i - 1]) + "," + std::to_string(frame_stamps[i]) + ",flow/" + name +
             ".flo,valid/" + name + ".png," + fractions + "\n";
    depth_prev = std::move(depth_curr);
    pose_prev = pose_curr;
    if (progress) progress(i, pairs);
  }
  writeFileAtomically(dir.path() / "data.csv", [&](std::ostream& o) { o << index; });
  dir.commit();
}

void writeFlowSequence(const Simulation& simulation, const std::filesystem::path& out, const FlowOptions& options,
                       const ProgressCallback& progress) {
  std::vector<TimestampNs> stamps;
  for (const auto& frame : simulation.sequence().cameras.front().frames) stamps.push_back(frame.t_ns);
  writeFlowSequence(
      simulation.renderer(), stamps, [&](std::size_t i) { return simulation.cameraPose(i); }, out, options, progress);
}

}  // namespace ssf::simulator
