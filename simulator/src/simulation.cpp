#include "ssf/simulator/simulation.h"

#include "ssf/simulator/random.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ssf::simulator {

Simulation::Simulation(const SimulationConfig& config) : config_(config) {
  if (!(config_.duration_s > 0.0)) throw std::invalid_argument("Simulation: duration_s must be > 0");
  scenario_ = generateScenario(config_);
  RenderOptions render = config_.render;
  render.seed = mix64(config_.seed ^ 0x9E4DE7ULL);
  renderer_ = std::make_unique<Renderer>(scenario_.world, CameraModel(cameraIntrinsics(config_.camera)), render);

  sequence_.name = "sim_" + toString(config_.profile) + "_seed" + std::to_string(config_.seed);
  ImuSynthesisOptions imu;
  imu.noise = config_.imu.noise;
  imu.add_noise = config_.imu.add_noise;
  imu.gyro_bias_initial_std = config_.imu.gyro_bias_initial_std;
  imu.accel_bias_initial_std = config_.imu.accel_bias_initial_std;
  imu.seed = mix64(config_.seed ^ 0x1B0ULL);
  SynthesizedImu synthesized = synthesizeImu(*scenario_.trajectory, config_.start_time_ns, imu);
  sequence_.imu_calibration.noise = config_.imu.noise;
  for (std::size_t k = 0; k < synthesized.samples.size(); ++k) {
    const TimestampNs t_ns = synthesized.samples[k].t_ns;
    const KinematicState s = scenario_.trajectory->evaluate(nsToSeconds(t_ns - config_.start_time_ns));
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
  camera.calibration.name = "cam0";
  camera.calibration.intrinsics = renderer_->camera().intrinsics();
  camera.calibration.T_B_C = cameraExtrinsic(config_.camera);
  camera.calibration.rate_hz = config_.camera.rate_hz;
  camera.calibration.time_offset_ns = config_.camera.time_offset_ns;
  // Camera stamps on a regular grid of the camera clock, kept where the scene time they
  // show (t_cam + td) lies inside the trajectory.
  const TimestampNs period_ns = secondsToNs(1.0 / config_.camera.rate_hz);
  const TimestampNs td = camera.calibration.time_offset_ns;
  const TimestampNs end_ns = config_.start_time_ns + secondsToNs(config_.duration_s);
  TimestampNs first = config_.start_time_ns;
  while (first + td < config_.start_time_ns) first += period_ns;
  for (TimestampNs t = first; t + td <= end_ns; t += period_ns) camera.frames.push_back({t, ""});
  sequence_.cameras.push_back(camera);
}

double Simulation::frameTime(std::size_t frame) const {
  const CameraStream& cam = sequence_.cameras.front();
  return nsToSeconds(cam.frames.at(frame).t_ns + cam.calibration.time_offset_ns - config_.start_time_ns);
}

SE3 Simulation::cameraPose(std::size_t frame) const {
  const double t = std::clamp(frameTime(frame), scenario_.trajectory->startTime(), scenario_.trajectory->endTime());
  return scenario_.trajectory->evaluate(t).T_W_B * sequence_.cameras.front().calibration.T_B_C;
}

cv::Mat Simulation::renderFrame(std::size_t frame) const {
  return renderer_->render(cameraPose(frame), frameTime(frame), frame, config_.camera.color);
}

void writeSimulation(const Simulation& simulation, const std::filesystem::path& out,
                     const ProgressCallback& progress) {
  writeEurocAsl(
      simulation.sequence(), out, [&](std::size_t, std::size_t frame) { return simulation.renderFrame(frame); },
      progress);
}

}  // namespace ssf::simulator
