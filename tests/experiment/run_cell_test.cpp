// One cell and its cache entry (ssf/experiment/run_cell.h, run_plan.h): an estimator this
// build lacks fails without running and is written like any result; a result.json is
// reused only with its key (and, when ok, its trajectory); shared cells get their
// original's record.
#include <gtest/gtest.h>

#include <fstream>

#include "ssf/experiment/experiment_yaml.h"
#include "ssf/experiment/run_plan.h"
#include "synthetic_grid.h"
#include "test_data.h"

namespace ssf::experiment {
namespace {

const char* kReason = "not built: 'neural-soft' is not registered in this build of ssf";

Experiment unbuiltExperiment() {
  return parseExperiment("datasets:\n  - {name: car, profile: car}\n"
                         "conditions: [normal]\n"
                         "sweeps:\n  - {name: rate, kind: occlusion, rates: [0]}\n"
                         "unregistered_estimators: fail\nestimators: [neural-soft, msckf]\n",
                         "cell.yaml", "/base", {"msckf"});
}

TEST(RunCell, AnUnbuiltEstimatorFailsWithoutRunningAndIsCached) {
  const Experiment x = unbuiltExperiment();
  const std::vector<PreparedDataset> datasets = {test::preparedDataset("car", 5)};
  const std::vector<RunSpec> runs = planRuns(x, datasets, ssf::test::makeTempDir("run_cell"), "b");
  const RunRecord record = executeRun(runs[0], x, datasets[0]);
  EXPECT_FALSE(record.ok);
  EXPECT_EQ(record.reason, kReason);
  EXPECT_FALSE(record.cached);
  EXPECT_FALSE(std::filesystem::exists(runs[0].dir / "trajectory.tum"));
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(runs[0].dir / "result.json"));
  EXPECT_EQ(written["key"], runs[0].key);
  EXPECT_EQ(written["status"], "fail");
  EXPECT_EQ(written["reason"], kReason);
  EXPECT_TRUE(written["diagnostics"].is_null());
  const std::optional<RunRecord> cached = loadCachedRun(runs[0]);
  ASSERT_TRUE(cached.has_value());
  EXPECT_TRUE(cached->cached);
  EXPECT_FALSE(cached->ok);
  EXPECT_EQ(cached->reason, kReason);
}

TEST(RunCell, ACacheEntryCountsOnlyWithItsKeyAndTrajectory) {
  RunSpec run;
  run.key = "0123456789abcdef";
  run.dir = ssf::test::makeTempDir("run_cell");
  EXPECT_FALSE(loadCachedRun(run).has_value());  // nothing there
  auto write = [&](const std::string& text) { std::ofstream(run.dir / "result.json") << text; };
  write(R"({"key": "0123456789abcdef", "status": "ok", "reason": "", "wall_time_s": 2.5, "has_measurements": true,
            "diagnostics": {"failures": 1}})");
  EXPECT_FALSE(loadCachedRun(run).has_value());  // ok but no trajectory.tum: redone
  std::ofstream(run.dir / "trajectory.tum") << "1.0 0 0 0 0 0 0 1\n";
  const std::optional<RunRecord> record = loadCachedRun(run);
  ASSERT_TRUE(record.has_value());
  EXPECT_TRUE(record->ok);
  EXPECT_DOUBLE_EQ(record->wall_time_s, 2.5);
  EXPECT_TRUE(record->has_measurements);
  EXPECT_EQ(record->diagnostics["failures"], 1);
  RunSpec other = run;
  other.key = "fedcba9876543210";
  EXPECT_FALSE(loadCachedRun(other).has_value());  // another run's inputs
  write(R"({"key": "0123456789abcdef", "status": )");
  EXPECT_FALSE(loadCachedRun(run).has_value());  // damaged: redone
}

TEST(RunCell, PendingRunsReportAndSharedCellsCopyTheirOriginal) {
  const Experiment x = unbuiltExperiment();
  const std::vector<PreparedDataset> datasets = {test::preparedDataset("car", 5)};
  const std::filesystem::path runs_dir = ssf::test::makeTempDir("run_cell") / "runs";
  RunPlan plan = planComparison(x, datasets, runs_dir, "b", false, std::nullopt);
  ASSERT_EQ(plan.runs.size(), 4u);  // normal and rate@0, each estimator
  ASSERT_EQ(plan.shared.size(), 2u);
  plan.pending = {0};  // the unbuilt estimator's normal cell only (msckf would need images)
  std::vector<std::size_t> finished;
  std::size_t last_frames = 0, total_frames = 0;
  RunObserver observer;
  observer.finished = [&](std::size_t done, std::size_t count, const RunSpec& run, const RunRecord& record) {
    EXPECT_EQ(count, 1u);
    EXPECT_EQ(record.reason, kReason);
    finished.push_back(done);
    EXPECT_EQ(run.key, plan.runs[0].key);
  };
  observer.frames = [&](std::size_t done, std::size_t total) {
    last_frames = done;
    total_frames = total;
  };
  executePending(plan, x, datasets, 1, observer);
  EXPECT_EQ(finished, std::vector<std::size_t>{1});
  EXPECT_EQ(last_frames, 5u);  // a run that stopped early counts whole
  EXPECT_EQ(total_frames, 5u);
  EXPECT_EQ(plan.records[0].reason, kReason);
  EXPECT_EQ(plan.records[2].reason, kReason);  // rate@0 x neural-soft repeats cell 0
  EXPECT_EQ(plan.shared[0], (std::pair<std::size_t, std::size_t>{2, 0}));
}

}  // namespace
}  // namespace ssf::experiment
