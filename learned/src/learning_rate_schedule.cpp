#include "learning_rate_schedule.h"

#include <algorithm>
#include <cmath>

namespace ssf::learned {

double learningRateAt(const TrainingConfig& training, std::size_t step, std::size_t total_steps) {
  if (training.lr_schedule != "cosine" || total_steps < 2) return training.learning_rate;
  const double progress =
      std::min(1.0, static_cast<double>(step) / static_cast<double>(total_steps - 1));
  const double pi = std::acos(-1.0);
  return training.learning_rate_final +
         0.5 * (training.learning_rate - training.learning_rate_final) * (1.0 + std::cos(pi * progress));
}

}  // namespace ssf::learned
