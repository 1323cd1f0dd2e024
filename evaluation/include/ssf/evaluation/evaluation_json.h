#pragma once
// JSON form of an evaluation (what `ssf evaluate --json` writes and the report embeds).
// Statistics objects carry evo's keys: count, rmse, mean, median, std, min, max, sse.
// NaN (e.g. KITTI numbers of a too-short sequence) and the statistics of an empty
// series (count 0) become null.
#include <nlohmann/json.hpp>

#include "ssf/evaluation/evaluate.h"

namespace ssf::evaluation {

nlohmann::json toJson(const ErrorStatistics& statistics);
/// `with_series`: also every per-sample error and the aligned trajectory.
nlohmann::json toJson(const EvaluationResult& result, bool with_series = false);

}  // namespace ssf::evaluation
