#include <algorithm>
#include <cmath>

#include "ssf/datasets/trajectory.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/random.h"
#include "ssf/simulator/real_motion.h"

namespace ssf::simulator {
namespace {

/// K (x right, y down, z forward) -> W (x forward, y left, z up).
Eigen::Matrix3d rotationWK() {
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

}  // namespace

KittiPoses readKittiPoses(const std::filesystem::path& poses, const std::filesystem::path& times) {
  const Trajectory trajectory = readTrajectory(poses, TrajectoryFormat::kKitti, times);
  if (trajectory.size() < 2) throw InputError(poses.string(), 0, "poses", "a drive needs at least 2 poses");
  KittiPoses out;
  for (const StampedPose& p : trajectory) {
    out.t_s.push_back(nsToSeconds(p.t_ns));
    out.T_K_C.push_back(p.T_W_B);
  }
  return out;
}

KittiDriveSimulation::KittiDriveSimulation(const KittiPoses& poses, const KittiDriveOptions& options)
    : options_(options) {
  if (poses.t_s.size() < 2 || poses.t_s.size() != poses.T_K_C.size()) {
    throw std::invalid_argument("KittiDriveSimulation: need >= 2 poses with one time each");
  }
  T_W_K_ = SE3(rotationWK(), Eigen::Vector3d(0.0, 0.0, options_.camera_height_m));
  // The spline and the street always cover the whole drive (so a cut drive still sees
  // the road ahead); max_frames cuts the frames, IMU and ground truth.
  const SE3 T_C_B = options_.camera.T_B_C.inverse();
  std::vector<SE3> T_W_B;
  for (std::size_t i = 0; i < poses.t_s.size(); ++i) {
    t_s_.push_back(poses.t_s[i]);
    T_W_C_.push_back(T_W_K_ * poses.T_K_C[i]);
    T_W_B.push_back(T_W_C_.back() * T_C_B);
  }
  spline_ = std::make_unique<SplineTrajectory>(fitSplineToPoses(t_s_, T_W_B, options_.fit));
  std::size_t count = t_s_.size();
  if (options_.max_frames > 0) count = std::min(count, std::max<std::size_t>(2, options_.max_frames));
  const double t_last = t_s_[count - 1];

  // Road surface under the camera, every 0.1 s of the spline (down along W's z).
  std::vector<Eigen::Vector3d> ground;
  for (double t = spline_->startTime(); t <= spline_->endTime(); t += 0.1) {
    const Eigen::Vector3d c = (spline_->evaluate(t).T_W_B * options_.camera.T_B_C).translation();
    ground.push_back(c - Eigen::Vector3d(0.0, 0.0, options_.camera_height_m));
  }
  world_ = buildStreetAlongRoute(ground, options_.street, options_.seed);

  const TimestampNs t0_ns = options_.start_time_ns + secondsToNs(spline_->startTime());
  const TimestampNs t_last_ns = options_.start_time_ns + secondsToNs(t_last);
  ImuSynthesisOptions imu = options_.imu;
  imu.seed = mix64(options_.seed ^ 0x1B0ULL);
  SynthesizedImu synthesized = synthesizeImu(*spline_, t0_ns, imu);
  // Keep the samples up to the last frame, and one beyond it so the IMU brackets every frame.
  std::size_t keep = 0;
  while (keep < synthesized.samples.size() && synthesized.samples[keep].t_ns <= t_last_ns) ++keep;
  keep = std::min(synthesized.samples.size(), keep + 1);
  synthesized.samples.resize(keep);
  sequence_.name = "kitti_drive_rendered";
  sequence_.imu_calibration.noise = imu.noise;
  for (std::size_t k = 0; k < synthesized.samples.size(); ++k) {
    const TimestampNs t_ns = synthesized.samples[k].t_ns;
    const KinematicState s = spline_->evaluate(spline_->startTime() + nsToSeconds(t_ns - t0_ns));
    GroundTruthState gt;
    gt.t_ns = t_ns;
    gt.T_W_B = s.T_W_B;
    gt.v_W = s.v_W;
    gt.gyro_bias = synthesized.gyro_bias[k];
    gt.accel_bias = synthesized.accel_bias[k];
    sequence_.ground_truth.push_back(gt);
  }
  sequence_.imu = std::move(synthesized.samples);

  CameraStream camera;
  camera.calibration = options_.camera;
  camera.calibration.name = "cam0";
  camera.calibration.intrinsics = options_.camera.intrinsics.scaled(options_.width, options_.height);
  camera.calibration.time_offset_ns = 0;
  for (std::size_t i = 0; i < count; ++i) camera.frames.push_back({options_.start_time_ns + secondsToNs(t_s_[i]), ""});
  sequence_.cameras.push_back(camera);

  RenderOptions render = options_.render;
  render.seed = mix64(options_.seed ^ 0x9E4DE7ULL);
  renderer_ = std::make_unique<Renderer>(world_, CameraModel(camera.calibration.intrinsics), render);
}

double KittiDriveSimulation::frameTime(std::size_t frame) const {
  const double t = nsToSeconds(sequence_.cameras.front().frames.at(frame).t_ns - options_.start_time_ns);
  return std::clamp(t, spline_->startTime(), spline_->endTime());
}

SE3 KittiDriveSimulation::cameraPose(std::size_t frame) const {
  return spline_->evaluate(frameTime(frame)).T_W_B * sequence_.cameras.front().calibration.T_B_C;
}

cv::Mat KittiDriveSimulation::renderFrame(std::size_t frame) const {
  return renderer_->render(cameraPose(frame), frameTime(frame), frame, false);
}

SplineFitResiduals KittiDriveSimulation::residuals() const {
  return splineResiduals(*spline_, t_s_, T_W_C_, options_.camera.T_B_C);
}

void writeKittiDriveSimulation(const KittiDriveSimulation& simulation, const std::filesystem::path& out,
                               const ProgressCallback& progress) {
  writeEurocAsl(
      simulation.sequence(), out, [&](std::size_t, std::size_t frame) { return simulation.renderFrame(frame); },
      progress);
}

}  // namespace ssf::simulator
