// Grid expansion (ssf/experiment/grid.h): which cells a small experiment has and in
// which order, with conditions limited to datasets or profiles, a sweep, two seeds and an
// estimator that is listed but not registered.
#include <gtest/gtest.h>

#include <tuple>
#include <vector>

#include "ssf/experiment/experiment_yaml.h"
#include "ssf/experiment/grid.h"
#include "synthetic_grid.h"

namespace ssf::experiment {
namespace {

using Cell = std::tuple<std::size_t, std::size_t, std::size_t, std::uint64_t>;  // dataset, condition, estimator, seed

const std::vector<std::string> kRegistered = {"msckf", "imu-dead-reckoning"};

// Conditions: 0 normal, 1 occlusion (car only), 2 imu (mav and handheld profiles),
// 3 rate@0 and 4 rate@0.3 (the sweep, mav only). Estimators: 0 msckf, 1 neural-soft
// (not registered, kept as a Fail row), 2 imu-dead-reckoning.
std::string gridYaml(const std::string& unregistered) {
  return "seeds: [3, 5]\n"
         "datasets:\n"
         "  - {name: car, profile: car}\n"
         "  - {name: mav, profile: mav}\n"
         "  - {name: hand, profile: handheld}\n"
         "conditions:\n"
         "  - normal\n"
         "  - {name: occlusion, datasets: [car]}\n"
         "  - {name: imu, kind: missing_imu, profiles: [mav, handheld]}\n"
         "sweeps:\n"
         "  - {name: rate, kind: missing_image, rates: [0, 0.3], datasets: [mav]}\n"
         "unregistered_estimators: " + unregistered + "\n"
         "estimators: [msckf, neural-soft, imu-dead-reckoning]\n";
}

std::vector<PreparedDataset> threeDatasets() {
  return {test::preparedDataset("key-car", 11), test::preparedDataset("key-mav", 7), test::preparedDataset("key-hand", 5)};
}

std::vector<Cell> cellsOf(const std::vector<RunSpec>& runs) {
  std::vector<Cell> cells;
  for (const RunSpec& r : runs) cells.emplace_back(r.dataset, r.condition, r.estimator, r.seed);
  return cells;
}

std::vector<Cell> cellsOfDataset(const std::vector<RunSpec>& runs, std::size_t dataset) {
  std::vector<Cell> cells;
  for (const Cell& c : cellsOf(runs)) {
    if (std::get<0>(c) == dataset) cells.push_back(c);
  }
  return cells;
}

TEST(Grid, CellsOfEachDatasetInOrder) {
  const Experiment x = parseExperiment(gridYaml("fail"), "grid.yaml", "/base", kRegistered);
  ASSERT_EQ(x.conditions.size(), 5u);
  ASSERT_EQ(x.estimators.size(), 3u);
  ASSERT_FALSE(x.estimators[1].unavailable.empty());
  const std::vector<RunSpec> runs = planRuns(x, threeDatasets(), "/runs", "build");
  // car: normal 3 + occlusion 3x2; mav: normal 3 + imu 6 + rate@0 3 + rate@0.3 6; hand: normal 3 + imu 6.
  ASSERT_EQ(runs.size(), 36u);
  EXPECT_EQ(cellsOfDataset(runs, 0),
            (std::vector<Cell>{{0, 0, 0, 3}, {0, 0, 1, 3}, {0, 0, 2, 3}, {0, 1, 0, 3}, {0, 1, 0, 5},
                               {0, 1, 1, 3}, {0, 1, 1, 5}, {0, 1, 2, 3}, {0, 1, 2, 5}}));
  EXPECT_EQ(cellsOfDataset(runs, 1),
            (std::vector<Cell>{{1, 0, 0, 3}, {1, 0, 1, 3}, {1, 0, 2, 3}, {1, 2, 0, 3}, {1, 2, 0, 5}, {1, 2, 1, 3},
                               {1, 2, 1, 5}, {1, 2, 2, 3}, {1, 2, 2, 5}, {1, 3, 0, 3}, {1, 3, 1, 3}, {1, 3, 2, 3},
                               {1, 4, 0, 3}, {1, 4, 0, 5}, {1, 4, 1, 3}, {1, 4, 1, 5}, {1, 4, 2, 3}, {1, 4, 2, 5}}));
  EXPECT_EQ(cellsOfDataset(runs, 2),
            (std::vector<Cell>{{2, 0, 0, 3}, {2, 0, 1, 3}, {2, 0, 2, 3}, {2, 2, 0, 3}, {2, 2, 0, 5},
                               {2, 2, 1, 3}, {2, 2, 1, 5}, {2, 2, 2, 3}, {2, 2, 2, 5}}));
  // Datasets in experiment order: all of car, then mav, then hand.
  EXPECT_EQ(std::get<0>(cellsOf(runs)[8]), 0u);
  EXPECT_EQ(std::get<0>(cellsOf(runs)[9]), 1u);
  EXPECT_EQ(std::get<0>(cellsOf(runs)[27]), 2u);
}

TEST(Grid, CellsCarryTheirSeededDegradationFramesAndFolder) {
  const Experiment x = parseExperiment(gridYaml("fail"), "grid.yaml", "/base", kRegistered);
  const std::vector<RunSpec> runs = planRuns(x, threeDatasets(), "/runs", "build");
  for (const RunSpec& r : runs) {
    const bool clean = r.condition == 0 || r.condition == 3;
    EXPECT_EQ(r.degradation.has_value(), !clean);
    if (r.degradation) {
      EXPECT_EQ(r.degradation->seed, r.seed);
    }
    EXPECT_EQ(r.frames, (std::vector<std::size_t>{11, 7, 5})[r.dataset]);
    EXPECT_EQ(r.dir, std::filesystem::path("/runs") / r.key);
    EXPECT_EQ(r.key.size(), 16u);
  }
  // The sweep point at 0.3 is missing_image alone at that rate.
  const RunSpec& swept = runs[21];
  ASSERT_EQ(swept.condition, 4u);
  EXPECT_DOUBLE_EQ(swept.degradation->missing_image.event.probability, 0.3);
  EXPECT_DOUBLE_EQ(swept.degradation->occlusion.event.probability, 0.0);
  EXPECT_EQ(runLabel(x, runs[4]), "car/occlusion/msckf seed 5");
  EXPECT_EQ(runLabel(x, runs[10]), "mav/normal/neural-soft");  // no seed for a clean cell
}

TEST(Grid, SkippedEstimatorsAndDatasetsHaveNoCells) {
  const Experiment x = parseExperiment(gridYaml("skip"), "grid.yaml", "/base", kRegistered);
  ASSERT_EQ(x.estimators.size(), 2u);  // neural-soft is a skipped note, not a row
  std::vector<PreparedDataset> datasets = threeDatasets();
  EXPECT_EQ(planRuns(x, datasets, "/runs", "build").size(), 24u);
  datasets[1].sequence = nullptr;  // mav skipped (an optional folder that is absent)
  datasets[1].skipped_reason = "absent";
  const std::vector<RunSpec> runs = planRuns(x, datasets, "/runs", "build");
  ASSERT_EQ(runs.size(), 12u);  // car 2 + 4, hand 2 + 4
  for (const RunSpec& r : runs) {
    EXPECT_NE(r.dataset, 1u);
    EXPECT_NE(r.estimator, 2u);
  }
}

TEST(Grid, ConditionsApplyByDatasetNameAndProfile) {
  DatasetSpec car;
  car.name = "car";
  car.profile = "car";
  DatasetSpec kitti;
  kitti.name = "kitti05";
  kitti.profile = "car";
  ConditionSpec every;
  EXPECT_TRUE(conditionApplies(every, car));
  ConditionSpec named;
  named.datasets = {"kitti05"};
  EXPECT_FALSE(conditionApplies(named, car));
  EXPECT_TRUE(conditionApplies(named, kitti));
  ConditionSpec profile;
  profile.profiles = {"mav", "car"};
  EXPECT_TRUE(conditionApplies(profile, car));
  profile.profiles = {"mav"};
  EXPECT_FALSE(conditionApplies(profile, kitti));
  ConditionSpec both;  // both lists must name it
  both.datasets = {"car"};
  both.profiles = {"mav"};
  EXPECT_FALSE(conditionApplies(both, car));
}

}  // namespace
}  // namespace ssf::experiment
