// The real EuRoC V1_01 excerpt (95 real frames, the MAV on the ground with its rotors
// running) started with `initialization: static` and the estimators' default options:
// every classical estimator starts, holds the rest within 1 cm of its first pose and
// reports no failure (the zero-velocity update at the start; tracks without parallax are
// not a visual divergence).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/datasets/dataset.h"
#include "ssf/pipeline/estimator_registry.h"
#include "ssf/pipeline/sequence_input.h"
#include "test_data.h"

namespace ssf {
namespace {

class StillStartRealData : public ::testing::TestWithParam<std::string> {};

TEST_P(StillStartRealData, HoldsTheRestWithoutFailures) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt/mav0/cam0/data.csv");
  const std::vector<std::string> built_in = estimatorNames();
  if (std::find(built_in.begin(), built_in.end(), GetParam()) == built_in.end()) GTEST_SKIP() << "not in this build";
  const Sequence sequence = readDataset(test::sharedDataDir() / "euroc/V1_01_easy_excerpt");
  EstimatorRequest request;
  request.name = GetParam();
  request.initialization = "static";
  const BuiltEstimator built = makeEstimator(request, rigCalibration(sequence));
  const RunResult run = runEstimator(*built.estimator, runnerInput(sequence), RunnerOptions{});

  ASSERT_GT(run.trajectory.size(), 60u);   // the static window takes the first second
  double max_change_m = 0.0;
  for (const StampedPose& pose : run.trajectory) {
    max_change_m =
        std::max(max_change_m, (pose.T_W_B.translation() - run.trajectory.front().T_W_B.translation()).norm());
  }
  EXPECT_LT(max_change_m, 0.01);
  EXPECT_TRUE(run.diagnostics.failures.empty()) << run.diagnostics.failures.front().reason;
  EXPECT_EQ(run.diagnostics.start, "static");
  EXPECT_GT(run.diagnostics.counters.at("zero_velocity_frames"), 0.9 * static_cast<double>(run.trajectory.size()));
  std::printf("%s: %zu poses, largest change from the first %.4f m\n", request.name.c_str(), run.trajectory.size(),
              max_change_m);
}

INSTANTIATE_TEST_SUITE_P(Classical, StillStartRealData, ::testing::Values("msckf", "optimizer-classical", "optimizer-full"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace ssf
