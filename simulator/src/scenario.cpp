#include "ssf/simulator/scenario.h"

#include <stdexcept>

#include "ssf/simulator/still_start.h"

namespace ssf::simulator {

namespace {

Scenario generateProfileScenario(const SimulationConfig& config) {
  switch (config.profile) {
    case MotionProfile::kCar: return generateCarScenario(config.car, config.duration_s, config.seed);
    case MotionProfile::kMav: return generateMavScenario(config.mav, config.duration_s, config.seed);
    case MotionProfile::kHandheld: return generateHandheldScenario(config.handheld, config.duration_s, config.seed);
  }
  throw std::invalid_argument("generateScenario: unknown profile");
}

}  // namespace

Scenario generateScenario(const SimulationConfig& config) {
  Scenario scenario = generateProfileScenario(config);
  if (config.still_start_s > 0.0) {
    scenario.trajectory = std::make_unique<StillStartTrajectory>(std::move(scenario.trajectory), config.still_start_s);
  }
  return scenario;
}

}  // namespace ssf::simulator
