#pragma once
// One simulated sequence: scenario (world + trajectory), IMU, ground truth, camera frame
// times and the renderer, all from a SimulationConfig; and its EuRoC ASL output.
//
// Clocks: the trajectory, IMU and ground truth share the IMU clock, starting at
// config.start_time_ns. Camera frames are stamped on the camera clock,
// t_cam = t_imu - td, and show the scene at IMU time t_cam + td.
#include <cstddef>
#include <filesystem>
#include <memory>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sequence.h"
#include "ssf/simulator/imu_synthesizer.h"
#include "ssf/simulator/renderer.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/simulation_config.h"

namespace ssf::simulator {

class Simulation {
 public:
  /// Generates everything except pixels (rendered on demand by renderFrame()).
  explicit Simulation(const SimulationConfig& config);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const SimulationConfig& config() const { return config_; }
  const Scenario& scenario() const { return scenario_; }
  const Renderer& renderer() const { return *renderer_; }
  const CameraModel& camera() const { return renderer_->camera(); }
  /// Frames listed by timestamp (image_path empty), IMU, ground truth with velocity and
  /// biases, calibration (T_B_C, time offset, noise densities).
  const Sequence& sequence() const { return sequence_; }

  std::size_t frameCount() const { return sequence_.cameras.front().frames.size(); }
  /// Camera pose T_W_C at frame i (the body pose at t_cam + td, times T_B_C).
  SE3 cameraPose(std::size_t frame) const;
  /// Trajectory time [s] that frame i shows.
  double frameTime(std::size_t frame) const;
  /// Pixels of frame i (grayscale, or BGR when config.camera.color).
  cv::Mat renderFrame(std::size_t frame) const;

 private:
  SimulationConfig config_;
  Scenario scenario_;
  std::unique_ptr<Renderer> renderer_;
  Sequence sequence_;
};

/// Writes the simulation as an EuRoC ASL folder at `out` (which must not exist) through
/// writeEurocAsl, rendering each frame as it goes; `progress` gets (done, total).
void writeSimulation(const Simulation& simulation, const std::filesystem::path& out,
                     const ProgressCallback& progress = {});

}  // namespace ssf::simulator
