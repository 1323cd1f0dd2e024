// config/experiments/learned_test.yaml (the held-out test of the learned front end):
// it parses, its simulated worlds and real-motion renders use seeds no training or
// validation sequence uses (learned/train_shipped.sh), it covers the paper's real-motion
// test splits (KITTI 05 07 10, EuRoC V2_02) and the three conditions, and it keeps every
// estimator the per-frame table compares (the neural ones as Fail rows without libtorch).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "ssf/experiment/experiment_yaml.h"

namespace ssf::experiment {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(LearnedTestExperiment, HeldOutWorldsSplitsAndEstimators) {
  const std::string dir = std::string(SSF_SOURCE_DIR) + "/config/experiments";
  const std::string text = readFile(dir + "/learned_test.yaml");
  ASSERT_FALSE(text.empty());
  const Experiment x = parseExperiment(text, "learned_test.yaml", dir, {"msckf", "imu-dead-reckoning"});
  EXPECT_EQ(x.name, "learned_test");
  ASSERT_EQ(x.datasets.size(), 7u);
  // Seeds of learned/render_training_data.sh (simulated train / val, real-motion train /
  // val renders) and of the recipe before it (101-303).
  std::set<std::uint64_t> training = {101, 102, 201, 202, 301, 302, 303, 111, 112, 211, 212, 311, 312};
  for (std::uint64_t s = 1; s <= 60; ++s) training.insert({1000 + s, 2000 + s});
  for (std::uint64_t s = 1; s <= 40; ++s) training.insert(3000 + s);
  for (std::uint64_t s = 500; s <= 510; ++s) training.insert(s);
  for (std::uint64_t s = 601; s <= 611; ++s) training.insert(s);
  std::set<std::uint64_t> seen;
  for (const DatasetSpec& d : x.datasets) {
    EXPECT_EQ(training.count(d.seed), 0u) << d.name << " uses training seed " << d.seed;
    EXPECT_TRUE(seen.insert(d.seed).second) << d.name << " shares its world seed";
  }
  std::set<std::string> motions;
  for (const DatasetSpec& d : x.datasets) {
    if (d.kind != DatasetSpec::Kind::kRealMotion) continue;
    motions.insert(d.trajectory.filename().string());
    EXPECT_TRUE(d.optional) << d.name;
    EXPECT_GT(d.max_frames, 0u) << d.name;  // prefixes keep the run short
  }
  EXPECT_EQ(motions, (std::set<std::string>{"05.txt", "07.txt", "10.txt", "V2_02_medium_imu_gt"}));
  ASSERT_EQ(x.conditions.size(), 3u);
  EXPECT_EQ(x.conditions[0].name, "normal");
  EXPECT_EQ(x.conditions[1].name, "vision");
  EXPECT_EQ(x.conditions[2].name, "all");
  std::vector<std::string> names;
  for (const EstimatorSpec& e : x.estimators) names.push_back(e.request.name);
  EXPECT_EQ(names, (std::vector<std::string>{"neural-vo", "neural-direct", "neural-soft", "neural-hard",
                                             "imu-dead-reckoning", "msckf", "optimizer-classical",
                                             "hybrid-direct", "hybrid-soft", "hybrid-hard"}));
  EXPECT_NE(x.estimators[0].unavailable.find("not registered"), std::string::npos);
  EXPECT_TRUE(x.estimators[4].unavailable.empty());
}

}  // namespace
}  // namespace ssf::experiment
