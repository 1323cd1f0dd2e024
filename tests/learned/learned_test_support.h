#pragma once
// Small configs and a tiny simulated sequence shared by the learned/ tests.
#include <filesystem>
#include <random>

#include "ssf/core/se3.h"
#include "ssf/core/so3.h"
#include "ssf/learned/network_config.h"
#include "ssf/simulator/simulation.h"
#include "test_data.h"

namespace ssf::learned::test {

/// A pose turned by `angle` [rad] about a random axis and moved by `distance` times a
/// standard normal vector [m].
inline SE3 randomPose(std::mt19937& rng, double angle, double distance) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d r(n(rng), n(rng), n(rng));
  const Eigen::Vector3d t(n(rng), n(rng), n(rng));
  return SE3(so3::expQuat(angle * r.normalized()), distance * t);
}

/// A network small enough that a forward + backward takes milliseconds.
inline NetworkConfig tinyNetwork(FusionVariant variant) {
  NetworkConfig n;
  n.visual.image_width = 128;
  n.visual.image_height = 64;
  n.visual.channel_multiplier = 1.0 / 16.0;
  n.visual.feature_size = 16;
  n.inertial.window_samples = 5;
  n.inertial.fc_size = 8;
  n.inertial.hidden_size = 8;
  n.inertial.dropout = 0.0;
  n.fusion.variant = variant;
  n.regressor.hidden_size = 16;
  n.regressor.dropout = 0.0;
  return n;
}

/// A few seconds of the MAV profile at 128x64, written once per test binary.
inline std::filesystem::path tinySequence() {
  static const std::filesystem::path path = [] {
    const std::filesystem::path dir = ssf::test::makeTempDir("learned_tiny") / "mav";
    simulator::SimulationConfig config = simulator::defaultSimulationConfig(simulator::MotionProfile::kMav);
    config.seed = 5;
    config.duration_s = 2.0;
    config.camera.width = 128;
    config.camera.height = 64;
    const simulator::Simulation simulation(config);
    simulator::writeSimulation(simulation, dir);
    return dir;
  }();
  return path;
}

}  // namespace ssf::learned::test
