#pragma once
// Summary statistics of an error series, as evo prints them (evo/core/metrics.py
// get_all_statistics): rmse = sqrt(mean(e^2)), mean, median (mean of the two middle
// values for an even count, like numpy.median), std = population standard deviation
// (numpy.std, ddof = 0), min, max, sse = sum(e^2).
#include <cstddef>
#include <vector>

namespace ssf::evaluation {

struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;
};

/// All zeros (count 0) for an empty series.
ErrorStatistics computeStatistics(const std::vector<double>& errors);

}  // namespace ssf::evaluation
