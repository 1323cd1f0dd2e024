// Cache keys (ssf/experiment/run_key.h, dataset_key.h, stable_hash.h): stable across
// calls and parses, changed by every input that can change a result (estimator config
// contents, seed, condition, dataset, initialization, build), unchanged by what cannot
// (labels, names, paths, metrics, Fail rules).
#include <gtest/gtest.h>

#include <fstream>

#include "ssf/experiment/dataset_key.h"
#include "ssf/experiment/experiment_yaml.h"
#include "ssf/experiment/run_key.h"
#include "ssf/experiment/stable_hash.h"
#include "synthetic_grid.h"
#include "test_data.h"

namespace ssf::experiment {
namespace {

const std::vector<std::string> kRegistered = {"msckf", "imu-dead-reckoning"};

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

class RunKeyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ssf::test::makeTempDir("run_key");
    writeText(dir_ / "msckf.yaml", "max_features: 100\n");
    writeText(dir_ / "copy.yaml", "max_features: 100\n");
  }

  /// Estimators: 0 msckf + msckf.yaml, 1 the same under another label, 2 msckf +
  /// copy.yaml (same contents), 3 imu-dead-reckoning, 4 plain msckf. Conditions: 0 normal,
  /// 1 occlusion, 2 missing_imu, 3 occlusion at 0.2, 4 sweep point rate@0 (clean).
  Experiment parse(const std::string& extra = "") const {
    return parseExperiment("name: keys\nseeds: [3, 5]\n"
                           "datasets:\n  - {name: car, profile: car}\n"
                           "conditions: [normal, occlusion, missing_imu, {name: occl2, kind: occlusion, probability: 0.2}]\n"
                           "sweeps:\n  - {name: rate, kind: occlusion, rates: [0]}\n"
                           "estimators:\n"
                           "  - {name: msckf, estimator_config: msckf.yaml}\n"
                           "  - {name: msckf, label: again, estimator_config: msckf.yaml}\n"
                           "  - {name: msckf, label: copied, estimator_config: copy.yaml}\n"
                           "  - imu-dead-reckoning\n"
                           "  - {name: msckf, label: plain}\n" +
                               extra,
                           "keys.yaml", dir_, kRegistered);
  }

  static RunSpec cell(const Experiment& x, std::size_t condition, std::size_t estimator, std::uint64_t seed) {
    RunSpec run;
    run.condition = condition;
    run.estimator = estimator;
    run.seed = seed;
    run.degradation = x.conditions[condition].degradation;
    if (run.degradation) run.degradation->seed = seed;
    return run;
  }

  std::string key(const Experiment& x, std::size_t condition, std::size_t estimator, std::uint64_t seed,
                  const std::string& dataset_key = "dataset-key", const std::string& build = "build-1") const {
    return runKey(x, test::preparedDataset(dataset_key, 5), cell(x, condition, estimator, seed), build);
  }

  std::filesystem::path dir_;
};

TEST(StableHash, IsFnv1a64OverLengthPrefixedPieces) {
  // The test's own FNV-1a 64 against the published test vectors first.
  EXPECT_EQ(test::fnv1a64(""), "cbf29ce484222325");
  EXPECT_EQ(test::fnv1a64("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(test::fnv1a64("foobar"), "85944171f73967e8");
  EXPECT_EQ(StableHash().hex(), "cbf29ce484222325");
  EXPECT_EQ(StableHash().add("a").hex(), test::fnv1a64("1:a"));
  EXPECT_EQ(StableHash().add("ab").add("c").hex(), test::lengthPrefixedHash({"ab", "c"}));
  EXPECT_NE(StableHash().add("ab").add("c").hex(), StableHash().add("a").add("bc").hex());
}

TEST_F(RunKeyTest, StableHashOfFileContents) {
  EXPECT_EQ(StableHash().addFileContents(dir_ / "msckf.yaml").hex(),
            test::fnv1a64("max_features: 100\n" + std::string("10:<18 bytes>")));
  EXPECT_EQ(StableHash().addFileContents(dir_ / "msckf.yaml").hex(), StableHash().addFileContents(dir_ / "copy.yaml").hex());
  const std::string missing = (dir_ / "none.yaml").string();
  EXPECT_EQ(StableHash().addFileContents(missing).hex(), StableHash().add("<unreadable " + missing + ">").hex());
}

TEST_F(RunKeyTest, KeyIsTheHashOfItsInputs) {
  const Experiment x = parse();
  // A clean cell of an estimator without files: every piece known.
  EXPECT_EQ(key(x, 0, 4, 3), test::lengthPrefixedHash({"run-v1", "build-1", "dataset-key", "clean", "msckf", "<default>",
                                                       "<default>", "<default>", "init ground-truth"}));
  EXPECT_EQ(key(x, 0, 0, 3), key(x, 0, 0, 3));
  EXPECT_EQ(key(x, 1, 0, 5), key(parse(), 1, 0, 5));  // a fresh parse of the same text
}

TEST_F(RunKeyTest, EstimatorConfigCountsByContent) {
  const Experiment x = parse();
  const std::string before = key(x, 0, 0, 3);
  EXPECT_NE(before, key(x, 0, 4, 3));  // with a config file vs without
  EXPECT_EQ(before, key(x, 0, 1, 3));  // the label does not matter
  EXPECT_EQ(before, key(x, 0, 2, 3));  // nor the file's path: copy.yaml has the same contents
  writeText(dir_ / "msckf.yaml", "max_features: 101\n");
  EXPECT_NE(before, key(x, 0, 0, 3));
  EXPECT_NE(key(x, 0, 0, 3), key(x, 0, 2, 3));
  writeText(dir_ / "msckf.yaml", "max_features: 100\n");
  EXPECT_EQ(before, key(x, 0, 0, 3));
}

TEST_F(RunKeyTest, FrontEndConfigCountsByContent) {
  writeText(dir_ / "klt.yaml", "max_corners: 150\n");
  const Experiment x = parse();
  Experiment y = x;
  y.estimators[4].request.frontend_config = (dir_ / "klt.yaml").string();
  const std::string with = key(y, 0, 4, 3);
  EXPECT_NE(key(x, 0, 4, 3), with);
  writeText(dir_ / "klt.yaml", "max_corners: 151\n");
  EXPECT_NE(key(y, 0, 4, 3), with);
}

TEST_F(RunKeyTest, SeedConditionDatasetInitializationAndBuildCount) {
  const Experiment x = parse();
  EXPECT_NE(key(x, 1, 0, 3), key(x, 1, 0, 5));  // degraded: the seed matters
  EXPECT_EQ(key(x, 0, 0, 3), key(x, 0, 0, 5));  // clean: it does not
  EXPECT_NE(key(x, 0, 0, 3), key(x, 1, 0, 3));  // clean vs occlusion
  EXPECT_NE(key(x, 1, 0, 3), key(x, 2, 0, 3));  // occlusion vs missing_imu
  EXPECT_NE(key(x, 1, 0, 3), key(x, 3, 0, 3));  // occlusion at 0.1 vs 0.2
  EXPECT_EQ(key(x, 0, 0, 3), key(x, 4, 0, 3));  // normal and a sweep's rate 0: one run
  EXPECT_NE(key(x, 0, 0, 3), key(x, 0, 3, 3));  // another estimator
  EXPECT_NE(key(x, 0, 0, 3), key(x, 0, 0, 3, "other-dataset"));
  EXPECT_NE(key(x, 0, 0, 3), key(x, 0, 0, 3, "dataset-key", "build-2"));
  const std::string ground_truth = key(x, 0, 0, 3);
  const std::string from_rest = key(parse("initialization: static\n"), 0, 0, 3);
  const std::string dynamic = key(parse("initialization: dynamic\n"), 0, 0, 3);
  EXPECT_NE(ground_truth, from_rest);
  EXPECT_NE(ground_truth, dynamic);
  EXPECT_NE(from_rest, dynamic);
}

TEST_F(RunKeyTest, WhatCannotChangeAResultDoesNotCount) {
  const Experiment x = parse();
  Experiment y = parse("description: other words\nmetrics: {alignment: se3, rpe_deltas: [2]}\n"
                             "failure: {min_pose_coverage: 0.5, max_ate_over_path: 3, max_resets_per_minute: 4}\n"
                             "single_kind_probability: 0.1\n");
  y.name = "renamed";
  y.estimators[0].label = "relabelled";
  for (std::size_t c = 0; c < x.conditions.size(); ++c) EXPECT_EQ(key(x, c, 0, 5), key(y, c, 0, 5)) << c;
  PreparedDataset elsewhere = test::preparedDataset("dataset-key", 50);  // other frames, folder
  elsewhere.folder = "/somewhere/else";
  RunSpec run = cell(x, 1, 0, 3);
  run.dir = "/other/runs";
  run.frames = 999;
  EXPECT_EQ(runKey(x, elsewhere, run, "build-1"), key(x, 1, 0, 3));
}

TEST_F(RunKeyTest, DatasetKeyFollowsTheDataNotTheName) {
  DatasetSpec a;
  a.name = "car";
  a.profile = "car";
  DatasetSpec renamed = a;
  renamed.name = "auto";
  EXPECT_EQ(datasetKey(a), datasetKey(renamed));
  for (auto change : std::vector<void (*)(DatasetSpec&)>{
           [](DatasetSpec& d) { d.seed = 2; }, [](DatasetSpec& d) { d.duration_s = 21.0; },
           [](DatasetSpec& d) { d.width = 320; }, [](DatasetSpec& d) { d.height = 96; },
           [](DatasetSpec& d) { d.profile = "mav"; }}) {
    DatasetSpec b = a;
    change(b);
    EXPECT_NE(datasetKey(a), datasetKey(b));
  }
  writeText(dir_ / "sim_a.yaml", "profile: car\n");
  writeText(dir_ / "sim_b.yaml", "profile: car\n");
  DatasetSpec configured = a;
  configured.simulator_config = dir_ / "sim_a.yaml";
  DatasetSpec same_text = a;
  same_text.simulator_config = dir_ / "sim_b.yaml";
  EXPECT_NE(datasetKey(a), datasetKey(configured));
  EXPECT_EQ(datasetKey(configured), datasetKey(same_text));
  writeText(dir_ / "sim_b.yaml", "profile: car\n# edited\n");
  EXPECT_NE(datasetKey(configured), datasetKey(same_text));
}

TEST_F(RunKeyTest, FolderKeyFollowsItsListing) {
  std::filesystem::create_directories(dir_ / "seq" / "mav0");
  writeText(dir_ / "seq" / "mav0" / "data.csv", "1,2,3\n");
  DatasetSpec folder;
  folder.kind = DatasetSpec::Kind::kFolder;
  folder.name = "seq";
  folder.path = dir_ / "seq";
  const std::string before = datasetKey(folder);
  EXPECT_EQ(before, datasetKey(folder));
  writeText(dir_ / "seq" / "mav0" / "extra.png", "x");
  EXPECT_NE(before, datasetKey(folder));
}

TEST(BuildIdentity, NamesThisExecutableAndIsStable) {
  const std::string identity = buildIdentity();
  EXPECT_EQ(identity, buildIdentity());
  EXPECT_NE(identity.find("experiment_run_key_test"), std::string::npos) << identity;
}

}  // namespace
}  // namespace ssf::experiment
