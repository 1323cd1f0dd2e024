// Several starts in one experiment (`initialization: [ground-truth, auto]`): the YAML
// list and its errors, the start as the grid's innermost dimension, cache keys per start
// (a scalar experiment's keys exactly as before starts were a list), shards over the
// distinct runs, and a start an estimator does not have failing as never started.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <tuple>

#include "ssf/core/input_error.h"
#include "ssf/experiment/experiment_yaml.h"
#include "ssf/experiment/run_key.h"
#include "ssf/experiment/run_plan.h"
#include "synthetic_grid.h"
#include "test_data.h"

namespace ssf::experiment {
namespace {

const std::vector<std::string> kRegistered = {"msckf", "imu-dead-reckoning"};

/// car, normal + occlusion, seeds 3 and 5, msckf and imu-dead-reckoning, and `initialization`.
std::string experimentYaml(const std::string& initialization) {
  return "name: keys\nseeds: [3, 5]\n" + initialization +
         "datasets:\n  - {name: car, profile: car}\n"
         "conditions: [normal, occlusion]\n"
         "estimators: [msckf, imu-dead-reckoning]\n";
}

Experiment parse(const std::string& initialization) {
  return parseExperiment(experimentYaml(initialization), "starts.yaml", "/base", kRegistered);
}

InputError errorOf(const std::string& initialization) {
  try {
    parse(initialization);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << initialization;
  return InputError("", 0, "", "");
}

TEST(StartsYaml, AScalarIsOneStartAsBefore) {
  EXPECT_EQ(parse("").starts, std::vector<std::string>{"ground-truth"});
  EXPECT_EQ(parse("initialization: ground-truth\n").starts, std::vector<std::string>{"ground-truth"});
  EXPECT_EQ(parse("initialization: auto\n").starts, std::vector<std::string>{"auto"});
  EXPECT_EQ(parse("initialization: dynamic\n").starts, std::vector<std::string>{"dynamic"});
}

TEST(StartsYaml, AListIsOneStartEachInItsOrder) {
  EXPECT_EQ(parse("initialization: [ground-truth, auto]\n").starts, (std::vector<std::string>{"ground-truth", "auto"}));
  EXPECT_EQ(parse("initialization:\n  - dynamic\n  - static\n  - ground-truth\n").starts,
            (std::vector<std::string>{"dynamic", "static", "ground-truth"}));
  EXPECT_EQ(parse("initialization: [static]\n").starts, std::vector<std::string>{"static"});
}

TEST(StartsYaml, ErrorsNameFileLineAndKey) {
  // Lines: 1 name, 2 seeds, 3 initialization, its block items from line 4.
  InputError e = errorOf("initialization:\n  - ground-truth\n  - dynamik\n");
  EXPECT_EQ(e.file(), "starts.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.field(), "initialization[1]");
  EXPECT_EQ(e.problem(), "must be ground-truth, static, dynamic or auto, got 'dynamik'");
  e = errorOf("initialization: gt\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "initialization");
  EXPECT_NE(e.problem().find("got 'gt'"), std::string::npos) << e.problem();
  e = errorOf("initialization:\n  - auto\n  - ground-truth\n  - auto\n");
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.field(), "initialization[2]");
  EXPECT_EQ(e.problem(), "duplicate start 'auto'");
  e = errorOf("initialization: []\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "initialization");
  EXPECT_EQ(e.problem(), "must be a start or a non-empty list of starts");
  e = errorOf("initialization: [auto, {start: static}]\n");
  EXPECT_EQ(e.field(), "initialization[1]");
  EXPECT_EQ(e.problem(), "expected a single value");
  e = errorOf("initialization: {start: static}\n");
  EXPECT_EQ(e.field(), "initialization");
}

using Cell = std::tuple<std::size_t, std::uint64_t, std::size_t>;  // condition, seed, start (of the estimator's cells)

std::vector<Cell> cellsOfEstimator(const std::vector<RunSpec>& runs, std::size_t estimator) {
  std::vector<Cell> cells;
  for (const RunSpec& r : runs) {
    if (r.estimator == estimator) cells.emplace_back(r.condition, r.seed, r.start);
  }
  return cells;
}

TEST(StartsGrid, TheStartIsTheInnermostDimension) {
  const Experiment x = parse("initialization: [ground-truth, auto]\n");
  const std::vector<PreparedDataset> datasets = {test::preparedDataset("car", 5)};
  const std::vector<RunSpec> runs = planRuns(x, datasets, "/runs", "build");
  // normal: 2 estimators x 1 seed x 2 starts; occlusion: 2 x 2 seeds x 2 starts.
  ASSERT_EQ(runs.size(), 12u);
  const std::vector<Cell> expected = {{0, 3, 0}, {0, 3, 1}, {1, 3, 0}, {1, 3, 1}, {1, 5, 0}, {1, 5, 1}};
  EXPECT_EQ(cellsOfEstimator(runs, 0), expected);
  EXPECT_EQ(cellsOfEstimator(runs, 1), expected);
  // Plan order: normal (msckf gt, msckf auto, dr gt, dr auto), then occlusion by estimator, seed, start.
  EXPECT_EQ(runs[1].estimator, 0u);
  EXPECT_EQ(runs[2].estimator, 1u);
  EXPECT_EQ(runs[4].condition, 1u);
  EXPECT_EQ(runs[4].estimator, 0u);
  EXPECT_EQ(runLabel(x, runs[0]), "car/normal/msckf (ground-truth start)");
  EXPECT_EQ(runLabel(x, runs[7]), "car/occlusion/msckf seed 5 (auto start)");
  EXPECT_EQ(estimatorStartLabel(x, 1, 1), "imu-dead-reckoning (auto start)");
  // One start: labels as ever.
  const Experiment one = parse("initialization: auto\n");
  const std::vector<RunSpec> single = planRuns(one, datasets, "/runs", "build");
  ASSERT_EQ(single.size(), 6u);
  EXPECT_EQ(runLabel(one, single[5]), "car/occlusion/imu-dead-reckoning seed 5");
  EXPECT_EQ(estimatorStartLabel(one, 1, 0), "imu-dead-reckoning");
}

std::string keyOf(const Experiment& x, std::size_t condition, std::size_t estimator, std::size_t start) {
  RunSpec run;
  run.condition = condition;
  run.estimator = estimator;
  run.seed = 5;
  run.start = start;
  run.degradation = x.conditions[condition].degradation;
  if (run.degradation) run.degradation->seed = 5;
  return runKey(x, test::preparedDataset("dataset-key", 5), run, "build-1");
}

// Keys the code computed before `initialization` could be a list (same experiment text,
// dataset key "dataset-key", build "build-1", seed 5): caches of scalar experiments stay valid.
struct RecordedKeys {
  const char* initialization;
  const char* keys[4];  // (normal, msckf), (normal, dr), (occlusion, msckf), (occlusion, dr)
};
const RecordedKeys kBefore[] = {
    {"", {"e0620838c2d00e51", "dae156adc5d15d5a", "ca2e869dfbd5805e", "01efa6f019f9a63d"}},
    {"initialization: ground-truth\n",
     {"e0620838c2d00e51", "dae156adc5d15d5a", "ca2e869dfbd5805e", "01efa6f019f9a63d"}},
    {"initialization: static\n", {"e608508ee93f02d6", "3baedc96cc2ba009", "b5d6a46e25bf51bd", "3b8dd532eb4e87f2"}},
    {"initialization: dynamic\n", {"e4370306515c1312", "27a111312e9fb153", "6fcd01f3f30520f7", "c7816a0502ab53be"}},
    {"initialization: auto\n", {"ae9fad1c7519b3da", "1f29585a4e5a8f37", "fd58f635a4d0201b", "9d2c064d121fc106"}},
};

TEST(StartsKeys, AScalarExperimentKeepsItsKeys) {
  for (const RecordedKeys& recorded : kBefore) {
    const Experiment x = parse(recorded.initialization);
    EXPECT_EQ(keyOf(x, 0, 0, 0), recorded.keys[0]) << recorded.initialization;
    EXPECT_EQ(keyOf(x, 0, 1, 0), recorded.keys[1]) << recorded.initialization;
    EXPECT_EQ(keyOf(x, 1, 0, 0), recorded.keys[2]) << recorded.initialization;
    EXPECT_EQ(keyOf(x, 1, 1, 0), recorded.keys[3]) << recorded.initialization;
  }
}

TEST(StartsKeys, EachStartHasTheKeyOfItsScalarExperiment) {
  const Experiment both = parse("initialization: [ground-truth, auto]\n");
  const Experiment reversed = parse("initialization: [auto, ground-truth]\n");
  std::set<std::string> keys;
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t e = 0; e < 2; ++e) {
      const std::size_t k = 2 * c + e;
      EXPECT_EQ(keyOf(both, c, e, 0), kBefore[0].keys[k]);  // ground-truth, as the scalar experiment
      EXPECT_EQ(keyOf(both, c, e, 1), kBefore[4].keys[k]);  // auto
      EXPECT_EQ(keyOf(reversed, c, e, 1), kBefore[0].keys[k]);  // the start counts, not its place in the list
      keys.insert(keyOf(both, c, e, 0));
      keys.insert(keyOf(both, c, e, 1));
    }
  }
  EXPECT_EQ(keys.size(), 8u);  // every start of every cell its own run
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

TEST(StartsShards, ShardsPartitionTheRunsOfEveryStart) {
  // With a sweep's rate 0 repeating normal: 2 datasets x (normal 2 + occlusion 4 + rate@0 2) x 2 starts.
  const Experiment x = parseExperiment("seeds: [1, 2]\ninitialization: [ground-truth, dynamic]\n"
                                       "datasets:\n  - {name: car, profile: car}\n  - {name: mav, profile: mav}\n"
                                       "conditions: [normal, occlusion]\n"
                                       "sweeps:\n  - {name: rate, kind: missing_image, rates: [0]}\n"
                                       "estimators: [msckf]\n",
                                       "shard.yaml", "/base", {"msckf"});
  const std::vector<PreparedDataset> datasets = {test::preparedDataset("car", 5), test::preparedDataset("mav", 5)};
  const std::filesystem::path runs = ssf::test::makeTempDir("starts_shard") / "runs";
  const RunPlan unsharded = planComparison(x, datasets, runs, "b", false, std::nullopt);
  ASSERT_EQ(unsharded.runs.size(), 16u);
  ASSERT_EQ(unsharded.shared.size(), 4u);  // rate@0 of each dataset and start repeats normal of the same start
  for (const auto& [cell, original] : unsharded.shared) {
    EXPECT_EQ(unsharded.runs[cell].start, unsharded.runs[original].start);
  }
  const std::vector<std::size_t> distinct = distinctCells(unsharded);
  ASSERT_EQ(distinct.size(), 12u);
  for (std::size_t n = 1; n <= 5; ++n) {
    std::vector<int> owners(unsharded.runs.size(), 0);
    for (std::size_t k = 1; k <= n; ++k) {
      const RunPlan plan = planComparison(x, datasets, runs, "b", false, Shard{k, n});
      std::vector<std::size_t> expected;
      for (std::size_t d = k - 1; d < distinct.size(); d += n) expected.push_back(distinct[d]);
      EXPECT_EQ(plan.pending, expected) << k << "/" << n;
      for (std::size_t i : plan.pending) ++owners[i];
    }
    for (std::size_t i = 0; i < owners.size(); ++i) {
      const bool is_distinct = std::find(distinct.begin(), distinct.end(), i) != distinct.end();
      EXPECT_EQ(owners[i], is_distinct ? 1 : 0) << "cell " << i << " with " << n << " shards";
    }
  }
  try {
    requireCompleteCache(x, unsharded);
    ADD_FAILURE() << "an empty cache passed";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("12 of 12 runs are not in the cache (first: car/normal/msckf (ground-truth start))"),
              std::string::npos)
        << e.problem();
  }
}

TEST(StartsCell, AStartTheEstimatorLacksNeverStarts) {
  const Experiment x = parse("initialization: [ground-truth, dynamic]\n");
  PreparedDataset dataset = test::preparedDataset("car", 5);
  const std::shared_ptr<Sequence> with_imu = test::straightLine(5);  // the pipeline wants an IMU before it builds
  for (int i = 0; i < 50; ++i) {
    const TimestampNs t = test::kStartNs + i * test::kTruthNs;
    with_imu->imu.push_back({t, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  }
  dataset.sequence = with_imu;
  const std::vector<RunSpec> runs = planRuns(x, {dataset}, ssf::test::makeTempDir("starts_cell"), "b");
  const RunSpec& dynamic_dr = runs[3];  // normal, imu-dead-reckoning, dynamic
  ASSERT_EQ(dynamic_dr.estimator, 1u);
  ASSERT_EQ(dynamic_dr.start, 1u);
  const RunRecord record = executeRun(dynamic_dr, x, dataset);
  EXPECT_FALSE(record.ok);
  EXPECT_EQ(record.reason.rfind("never started: imu-dead-reckoning has no dynamic start", 0), 0u) << record.reason;
  EXPECT_TRUE(record.started.empty());
  EXPECT_FALSE(record.started_after_s.has_value());
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(dynamic_dr.dir / "result.json"));
  EXPECT_EQ(written["start"]["requested"], "dynamic");
  EXPECT_TRUE(written["start"]["how"].is_null());
  EXPECT_TRUE(written["start"]["after_first_frame_s"].is_null());
  const std::optional<RunRecord> cached = loadCachedRun(dynamic_dr);
  ASSERT_TRUE(cached.has_value());
  EXPECT_EQ(cached->reason, record.reason);
}

TEST(StartsCell, TheCacheKeepsHowAndWhenARunStarted) {
  RunSpec run;
  run.key = "0123456789abcdef";
  run.dir = ssf::test::makeTempDir("starts_cache");
  std::ofstream(run.dir / "trajectory.tum") << "1.0 0 0 0 0 0 0 1\n";
  std::ofstream(run.dir / "result.json")
      << R"({"key": "0123456789abcdef", "status": "ok", "reason": "", "diagnostics": {},
            "start": {"requested": "auto", "how": "dynamic", "after_first_frame_s": 0.8}})";
  std::optional<RunRecord> record = loadCachedRun(run);
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->started, "dynamic");
  ASSERT_TRUE(record->started_after_s.has_value());
  EXPECT_DOUBLE_EQ(*record->started_after_s, 0.8);
  // A record from before starts were kept: read, without them.
  std::ofstream(run.dir / "result.json") << R"({"key": "0123456789abcdef", "status": "ok", "diagnostics": {}})";
  record = loadCachedRun(run);
  ASSERT_TRUE(record.has_value());
  EXPECT_TRUE(record->started.empty());
  EXPECT_FALSE(record->started_after_s.has_value());
}

}  // namespace
}  // namespace ssf::experiment
