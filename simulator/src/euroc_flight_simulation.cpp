#include <algorithm>
#include <cmath>
#include <limits>

#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/random.h"
#include "ssf/simulator/real_motion.h"

namespace ssf::simulator {
namespace {

namespace fs = std::filesystem;

fs::path mav0Of(const fs::path& root) {
  if (fs::is_directory(root / "mav0")) return root / "mav0";
  return root;
}

}  // namespace

EurocFlightSimulation::EurocFlightSimulation(const fs::path& root, const EurocFlightOptions& options)
    : options_(options), mav0_(mav0Of(root)) {
  if (!(options_.rate_hz > 0.0)) throw InputError("options", 0, "rate_hz", "must be > 0");
  Sequence real = readEurocAsl(root);
  if (real.ground_truth.size() < 2) {
    throw InputError((mav0_ / "state_groundtruth_estimate0" / "data.csv").string(), 0, "ground truth",
                     "a real flight needs its ground truth (at least 2 rows)");
  }
  sequence_.name = real.name + "_rendered";
  sequence_.root = real.root;
  sequence_.imu = std::move(real.imu);
  sequence_.imu_calibration = real.imu_calibration;
  sequence_.ground_truth = std::move(real.ground_truth);

  std::vector<Eigen::Vector3d> path;
  path.reserve(sequence_.ground_truth.size());
  for (const auto& g : sequence_.ground_truth) path.push_back(g.T_W_B.translation());
  world_ = buildRoomAroundPath(path, options_.room, options_.seed);

  CameraStream camera;
  camera.calibration = options_.camera;
  camera.calibration.name = "cam0";
  camera.calibration.intrinsics = options_.camera.intrinsics.scaled(options_.width, options_.height);
  camera.calibration.rate_hz = options_.rate_hz;
  camera.calibration.time_offset_ns = 0;
  // Frames on a regular grid from the first ground-truth sample, inside its span.
  const TimestampNs period = secondsToNs(1.0 / options_.rate_hz);
  for (TimestampNs t = sequence_.ground_truth.front().t_ns; t <= sequence_.ground_truth.back().t_ns; t += period) {
    if (options_.max_frames > 0 && camera.frames.size() >= options_.max_frames) break;
    camera.frames.push_back({t, ""});
  }
  sequence_.cameras.push_back(camera);

  RenderOptions render = options_.render;
  render.seed = mix64(options_.seed ^ 0x9E4DE7ULL);
  renderer_ = std::make_unique<Renderer>(world_, CameraModel(camera.calibration.intrinsics), render);
}

SE3 EurocFlightSimulation::bodyPoseAt(TimestampNs t_ns) const {
  const auto& gt = sequence_.ground_truth;
  if (t_ns <= gt.front().t_ns) return gt.front().T_W_B;
  if (t_ns >= gt.back().t_ns) return gt.back().T_W_B;
  const auto it = std::upper_bound(gt.begin(), gt.end(), t_ns,
                                   [](TimestampNs t, const GroundTruthState& g) { return t < g.t_ns; });
  const GroundTruthState& b = *it;
  const GroundTruthState& a = *(it - 1);
  const double alpha = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return SE3::interpolateDecoupled(a.T_W_B, b.T_W_B, alpha);
}

SE3 EurocFlightSimulation::cameraPose(std::size_t frame) const {
  const CameraStream& cam = sequence_.cameras.front();
  return bodyPoseAt(cam.frames.at(frame).t_ns + cam.calibration.time_offset_ns) * cam.calibration.T_B_C;
}

cv::Mat EurocFlightSimulation::renderFrame(std::size_t frame) const {
  const CameraStream& cam = sequence_.cameras.front();
  const double t_s = nsToSeconds(cam.frames.at(frame).t_ns - sequence_.ground_truth.front().t_ns);
  return renderer_->render(cameraPose(frame), t_s, frame, false);
}

double EurocFlightSimulation::minClearance() const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& g : sequence_.ground_truth) {
    const Eigen::Vector3d p = g.T_W_B.translation();
    for (const Box& b : world_.boxes()) best = std::min(best, distanceToBox(b, p));
    for (const Cylinder& c : world_.cylinders()) best = std::min(best, distanceToCylinder(c, p));
  }
  return best;
}

void writeEurocFlightSimulation(const EurocFlightSimulation& simulation, const fs::path& out,
                                const ProgressCallback& progress) {
  AtomicDirectory directory(out);
  const fs::path staged = directory.path() / "staged";
  writeEurocAsl(
      simulation.sequence(), staged, [&](std::size_t, std::size_t frame) { return simulation.renderFrame(frame); },
      progress);
  fs::rename(staged / "mav0", directory.path() / "mav0");
  fs::remove_all(staged);
  // The real files, unchanged (the writer's re-formatted copies are replaced).
  const fs::path mav0 = directory.path() / "mav0";
  for (const char* relative : {"imu0/data.csv", "imu0/sensor.yaml", "state_groundtruth_estimate0/data.csv"}) {
    const fs::path source = simulation.mav0() / relative;
    if (!fs::exists(source)) continue;
    fs::copy_file(source, mav0 / relative, fs::copy_options::overwrite_existing);
  }
  directory.commit();
}

}  // namespace ssf::simulator
