#pragma once
// A world and a body trajectory through it, generated together from one seed (the car
// drives the streets the buildings line; the MAV flies inside the room's free volume;
// the walker follows the corridors). Same config and seed, same scenario.
#include <memory>

#include "ssf/simulator/kinematic_trajectory.h"
#include "ssf/simulator/simulation_config.h"
#include "ssf/simulator/world.h"

namespace ssf::simulator {

struct Scenario {
  World world;                                      ///< finalized
  std::unique_ptr<KinematicTrajectory> trajectory;  ///< spans [0, duration_s] (IMU clock, seconds)
};

/// Dispatches on config.profile. Throws std::invalid_argument on inconsistent options.
Scenario generateScenario(const SimulationConfig& config);

Scenario generateCarScenario(const CarOptions& options, double duration_s, std::uint64_t seed);
Scenario generateMavScenario(const MavOptions& options, double duration_s, std::uint64_t seed);
Scenario generateHandheldScenario(const HandheldOptions& options, double duration_s, std::uint64_t seed);

}  // namespace ssf::simulator
