// --shard K/N (ssf/experiment/shard.h, run_plan.h): parsing, and the N shards of a plan
// partition its distinct runs exactly (round-robin in plan order), leaving out cached runs
// and cells that repeat an earlier cell's run.
#include <gtest/gtest.h>

#include <set>

#include "ssf/core/input_error.h"
#include "ssf/experiment/experiment_yaml.h"
#include "ssf/experiment/run_plan.h"
#include "synthetic_grid.h"
#include "test_data.h"

namespace ssf::experiment {
namespace {

// 2 datasets x (normal, occlusion x 2 seeds, sweep rate@0 = normal, rate@0.5 x 2 seeds)
// x 2 estimators = 24 cells, 20 distinct runs (rate@0 repeats normal). Only msckf counts
// as registered here, so imu-dead-reckoning's cells fail at once without running.
Experiment shardExperiment() {
  return parseExperiment("seeds: [1, 2]\n"
                         "datasets:\n  - {name: car, profile: car}\n  - {name: mav, profile: mav}\n"
                         "conditions: [normal, occlusion]\n"
                         "sweeps:\n  - {name: rate, kind: missing_image, rates: [0, 0.5]}\n"
                         "unregistered_estimators: fail\n"
                         "estimators: [imu-dead-reckoning, msckf]\n",
                         "shard.yaml", "/base", {"msckf"});
}

std::vector<PreparedDataset> shardDatasets() {
  return {test::preparedDataset("car", 5), test::preparedDataset("mav", 5)};
}

/// Cells whose run is not a repeat, in plan order.
std::vector<std::size_t> distinctCells(const RunPlan& plan) {
  std::set<std::size_t> repeats;
  for (const auto& [cell, original] : plan.shared) repeats.insert(cell);
  std::vector<std::size_t> distinct;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!repeats.count(i)) distinct.push_back(i);
  }
  return distinct;
}

TEST(Shard, ParsesKOfN) {
  const Shard s = parseShard("2/3");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 3u);
  EXPECT_EQ(parseShard("100000/100000").index, 100000u);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2/3", "-1/2", "1/2 ", "1/200000", "", "/2", "+1/2"}) {
    try {
      parseShard(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--shard");
    }
  }
}

TEST(Shard, DealsOrdinalsRoundRobin) {
  const Shard s{2, 3};
  EXPECT_FALSE(inShard(0, s));
  EXPECT_TRUE(inShard(1, s));
  EXPECT_FALSE(inShard(2, s));
  EXPECT_TRUE(inShard(4, s));
  for (std::size_t ordinal = 0; ordinal < 10; ++ordinal) {
    int owners = 0;
    for (std::size_t k = 1; k <= 3; ++k) owners += inShard(ordinal, Shard{k, 3}) ? 1 : 0;
    EXPECT_EQ(owners, 1) << ordinal;
  }
}

TEST(Shard, PlanWithoutShardRunsEveryDistinctRun) {
  const Experiment x = shardExperiment();
  const RunPlan plan = planComparison(x, shardDatasets(), ssf::test::makeTempDir("shard") / "runs", "b", false, std::nullopt);
  ASSERT_EQ(plan.runs.size(), 24u);
  ASSERT_EQ(plan.shared.size(), 4u);  // rate@0 on each dataset, each estimator
  for (const auto& [cell, original] : plan.shared) {
    EXPECT_EQ(plan.runs[cell].key, plan.runs[original].key);
    EXPECT_LT(original, cell);
    EXPECT_EQ(plan.runs[original].condition, 0u);  // normal
    EXPECT_EQ(plan.runs[cell].condition, 2u);      // rate@0
  }
  EXPECT_EQ(plan.pending, distinctCells(plan));
  EXPECT_TRUE(plan.missing.empty());
}

TEST(Shard, ShardsPartitionTheDistinctRunsExactly) {
  const Experiment x = shardExperiment();
  const std::filesystem::path runs = ssf::test::makeTempDir("shard") / "runs";
  const std::vector<PreparedDataset> datasets = shardDatasets();
  const RunPlan unsharded = planComparison(x, datasets, runs, "b", false, std::nullopt);
  ASSERT_EQ(unsharded.runs.size(), 24u);
  const std::vector<std::size_t> distinct = distinctCells(unsharded);
  ASSERT_EQ(distinct.size(), 20u);
  for (std::size_t n = 1; n <= 7; ++n) {
    std::vector<int> owners(unsharded.runs.size(), 0);
    for (std::size_t k = 1; k <= n; ++k) {
      const RunPlan plan = planComparison(x, datasets, runs, "b", false, Shard{k, n});
      std::vector<std::size_t> expected;  // every n-th distinct run, from the k-th
      for (std::size_t d = k - 1; d < distinct.size(); d += n) expected.push_back(distinct[d]);
      EXPECT_EQ(plan.pending, expected) << k << "/" << n;
      EXPECT_EQ(plan.pending.size() + plan.missing.size(), distinct.size()) << k << "/" << n;
      ASSERT_EQ(plan.runs.size(), owners.size());
      for (std::size_t i : plan.pending) ++owners[i];
    }
    for (std::size_t i = 0; i < owners.size(); ++i) {
      const bool is_distinct = std::find(distinct.begin(), distinct.end(), i) != distinct.end();
      EXPECT_EQ(owners[i], is_distinct ? 1 : 0) << "cell " << i << " with " << n << " shards";
    }
  }
}

TEST(Shard, CachedRunsBelongToNoShardAndKeepTheOthersInPlace) {
  const Experiment x = shardExperiment();
  const std::filesystem::path runs = ssf::test::makeTempDir("shard") / "runs";
  const std::vector<PreparedDataset> datasets = shardDatasets();
  const RunPlan all = planComparison(x, datasets, runs, "b", false, std::nullopt);
  ASSERT_EQ(all.runs[0].estimator, 0u);  // not registered here: fails without running
  executeRun(all.runs[0], x, datasets[0]);
  const RunPlan first = planComparison(x, datasets, runs, "b", false, Shard{1, 2});
  EXPECT_TRUE(first.records[0].cached);
  EXPECT_EQ(first.pending.front(), 2u);  // ordinal 2 (cell 2); ordinal 0 is cached
  const RunPlan second = planComparison(x, datasets, runs, "b", false, Shard{2, 2});
  EXPECT_EQ(second.pending.front(), 1u);
  EXPECT_EQ(first.pending.size() + second.pending.size(), 19u);
  // --fresh ignores the cache: the run is shard 1's again.
  EXPECT_EQ(planComparison(x, datasets, runs, "b", true, Shard{1, 2}).pending.front(), 0u);
}

TEST(Shard, ReportOnlyNeedsACompleteCache) {
  const Experiment x = shardExperiment();
  const std::filesystem::path runs = ssf::test::makeTempDir("shard") / "runs";
  const RunPlan plan = planComparison(x, shardDatasets(), runs, "b", false, std::nullopt);
  try {
    requireCompleteCache(x, plan);
    ADD_FAILURE() << "an empty cache passed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--report-only");
    EXPECT_NE(e.problem().find("20 of 20 runs are not in the cache (first: car/normal/imu-dead-reckoning)"), std::string::npos)
        << e.problem();
  }
  RunPlan done = plan;
  done.pending.clear();
  EXPECT_NO_THROW(requireCompleteCache(x, done));
}

}  // namespace
}  // namespace ssf::experiment
