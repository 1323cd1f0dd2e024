#include "ssf/simulator/scenario.h"

#include <stdexcept>

namespace ssf::simulator {

Scenario generateScenario(const SimulationConfig& config) {
  switch (config.profile) {
    case MotionProfile::kCar: return generateCarScenario(config.car, config.duration_s, config.seed);
    case MotionProfile::kMav: return generateMavScenario(config.mav, config.duration_s, config.seed);
    case MotionProfile::kHandheld: return generateHandheldScenario(config.handheld, config.duration_s, config.seed);
  }
  throw std::invalid_argument("generateScenario: unknown profile");
}

}  // namespace ssf::simulator
