// Experiment YAML (ssf/experiment/experiment_yaml.h): the shipped experiments parse,
// conditions become the right degradation configs, unregistered estimators are skipped
// or kept as Fail rows, and errors name file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ssf/core/input_error.h"
#include "ssf/experiment/experiment_yaml.h"

namespace ssf::experiment {
namespace {

const std::vector<std::string> kRegistered = {"msckf", "imu-dead-reckoning"};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Experiment parse(const std::string& text) { return parseExperiment(text, "test.yaml", "/base", kRegistered); }

/// The InputError a text raises (fails the test when none).
InputError errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

const char* kMinimal =
    "datasets:\n"
    "  - {name: car, profile: car}\n"
    "estimators: [msckf]\n";

TEST(ExperimentYaml, ShippedDefaultIsEmbeddedAndParses) {
  const std::string file = readFile(std::string(SSF_SOURCE_DIR) + "/config/experiments/default.yaml");
  ASSERT_FALSE(file.empty());
  const Experiment x = parseExperiment(file, "default.yaml", SSF_SOURCE_DIR, kRegistered);
  EXPECT_EQ(x.name, "default");
  ASSERT_EQ(x.datasets.size(), 5u);
  EXPECT_EQ(x.datasets[0].profile, "car");
  EXPECT_EQ(x.datasets[1].profile, "mav");
  EXPECT_EQ(x.datasets[2].profile, "handheld");
  // normal, vision, all + the seven kinds alone, then the sweeps' points.
  ASSERT_EQ(x.conditions.size(), 18u);
  for (std::size_t c = 0; c < 10; ++c) EXPECT_TRUE(x.conditions[c].sweep.empty());
  EXPECT_EQ(x.conditions[10].name, "vision_rate@0");
  EXPECT_EQ(x.conditions[17].sweep, "all_rate");
  EXPECT_FALSE(x.conditions[0].degradation.has_value());
  EXPECT_EQ(x.datasets[3].kind, DatasetSpec::Kind::kRealMotion);
  EXPECT_EQ(x.datasets[3].max_frames, 200u);
  EXPECT_TRUE(x.datasets[4].optional);
  for (std::size_t c = 3; c < 10; ++c) EXPECT_EQ(x.conditions[c].datasets, std::vector<std::string>{"car"});
  // Only the registered names run; every other listed name is a skipped note.
  ASSERT_EQ(x.estimators.size(), 2u);
  EXPECT_EQ(x.estimators[0].request.name, "msckf");
  EXPECT_EQ(x.skipped_estimators.size(), 10u);
  EXPECT_EQ(x.evaluation.alignment, evaluation::AlignmentMethod::kPosYaw);
}

TEST(ExperimentYaml, QuickExperimentKeepsUnregisteredAsFail) {
  const std::string file = readFile(std::string(SSF_SOURCE_DIR) + "/config/experiments/quick.yaml");
  const Experiment x = parseExperiment(file, "quick.yaml", SSF_SOURCE_DIR, kRegistered);
  ASSERT_EQ(x.estimators.size(), 3u);
  EXPECT_TRUE(x.estimators[0].unavailable.empty());
  EXPECT_NE(x.estimators[2].unavailable.find("not registered"), std::string::npos);
  EXPECT_TRUE(x.skipped_estimators.empty());
  EXPECT_EQ(x.seeds, (std::vector<std::uint64_t>{1, 2}));
}

TEST(ExperimentYaml, ConditionsBuildTheirDegradations) {
  const Experiment x = parse(std::string(kMinimal) +
                             "single_kind_probability: 0.3\n"
                             "conditions: [normal, vision, all, missing_imu, {name: occl, kind: occlusion, probability: 0.5}]\n");
  ASSERT_EQ(x.conditions.size(), 5u);
  EXPECT_FALSE(x.conditions[0].degradation);
  // vision preset: the three image kinds at 10 %, nothing else.
  const DegradationConfig& vision = *x.conditions[1].degradation;
  EXPECT_DOUBLE_EQ(vision.occlusion.event.probability, 0.1);
  EXPECT_DOUBLE_EQ(vision.missing_image.event.probability, 0.1);
  EXPECT_DOUBLE_EQ(vision.missing_imu.event.probability, 0.0);
  EXPECT_DOUBLE_EQ(x.conditions[2].degradation->temporal_misalignment.event.probability, 0.05);
  // A kind alone at the experiment's single-kind rate, every other kind off.
  const DegradationConfig& imu = *x.conditions[3].degradation;
  EXPECT_DOUBLE_EQ(imu.missing_imu.event.probability, 0.3);
  EXPECT_DOUBLE_EQ(imu.occlusion.event.probability, 0.0);
  EXPECT_DOUBLE_EQ(imu.imu_noise_bias.event.probability, 0.0);
  EXPECT_DOUBLE_EQ(x.conditions[4].degradation->occlusion.event.probability, 0.5);
  EXPECT_EQ(x.conditions[4].name, "occl");
}

TEST(ExperimentYaml, SweepsExpandIntoOneConditionPerRate) {
  const Experiment x = parse(std::string(kMinimal) +
                             "conditions: [normal]\n"
                             "sweeps:\n"
                             "  - {name: occ, kind: occlusion, rates: [0, 0.2, 0.5], datasets: [car]}\n"
                             "  - {name: vis, preset: vision, rates: [0.25]}\n");
  ASSERT_EQ(x.conditions.size(), 5u);
  const ConditionSpec& clean = x.conditions[1];
  EXPECT_EQ(clean.name, "occ@0");
  EXPECT_EQ(clean.sweep, "occ");
  EXPECT_FALSE(clean.degradation.has_value());  // rate 0 is the clean run
  const ConditionSpec& half = x.conditions[3];
  EXPECT_EQ(half.name, "occ@0.5");
  EXPECT_DOUBLE_EQ(half.intensity, 0.5);
  EXPECT_EQ(half.intensity_label, "event rate of occlusion");
  EXPECT_DOUBLE_EQ(half.degradation->occlusion.event.probability, 0.5);
  EXPECT_DOUBLE_EQ(half.degradation->missing_image.event.probability, 0.0);
  EXPECT_EQ(half.datasets, std::vector<std::string>{"car"});
  // A preset sweep sets every kind of the preset to the rate and leaves the others off.
  const DegradationConfig& vision = *x.conditions[4].degradation;
  EXPECT_DOUBLE_EQ(vision.occlusion.event.probability, 0.25);
  EXPECT_DOUBLE_EQ(vision.blur_noise.event.probability, 0.25);
  EXPECT_DOUBLE_EQ(vision.missing_image.event.probability, 0.25);
  EXPECT_DOUBLE_EQ(vision.missing_imu.event.probability, 0.0);

  InputError e = errorOf(std::string(kMinimal) + "sweeps:\n  - {name: s, kind: occlusion, rates: [0.5, 0.2]}\n");
  EXPECT_EQ(e.field(), "sweeps[0].rates");
  EXPECT_EQ(e.line(), 5);
  e = errorOf(std::string(kMinimal) + "sweeps:\n  - {name: s, kind: fog, rates: [0.5]}\n");
  EXPECT_EQ(e.field(), "sweeps[0].kind");
  e = errorOf(std::string(kMinimal) + "sweeps:\n  - {name: s, kind: occlusion, preset: all, rates: [0.5]}\n");
  EXPECT_EQ(e.field(), "sweeps[0]");
  e = errorOf(std::string(kMinimal) + "sweeps:\n  - {name: s, kind: occlusion, rates: [1.5]}\n");
  EXPECT_EQ(e.field(), "sweeps[0].rates");
  e = errorOf(std::string(kMinimal) +
              "sweeps:\n  - {name: s, kind: occlusion, rates: [0.1]}\n  - {name: s, preset: all, rates: [0.1]}\n");
  EXPECT_EQ(e.field(), "sweeps[1].name");
  e = errorOf(std::string(kMinimal) + "sweeps:\n  - {name: s, kind: occlusion, rates: [0.1], datasets: [boat]}\n");
  EXPECT_EQ(e.field(), "sweeps[0].datasets");
}

TEST(ExperimentYaml, RelativePathsStartAtTheFilesFolder) {
  const Experiment x = parse(
      "datasets:\n  - {name: real, kind: folder, path: data/V1, optional: true, profile: mav}\nestimators: [msckf]\n");
  EXPECT_EQ(x.datasets[0].path, std::filesystem::path("/base/data/V1"));
  EXPECT_TRUE(x.datasets[0].optional);
}

TEST(ExperimentYaml, AbsentDatasetFailsAtItsLineUnlessOptional) {
  const InputError e = errorOf("datasets:\n  - {name: a, profile: car}\n  - {name: real, kind: folder, path: /no/such/V1}\n"
                               "estimators: [msckf]\n");
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_EQ(e.field(), "datasets[1].path") << e.what();
  EXPECT_NE(e.problem().find("/no/such/V1"), std::string::npos) << e.what();
  const InputError motion = errorOf("datasets:\n  - {name: k, kind: real_motion, trajectory: /no/poses.txt,\n"
                                    "     times: /no/times.txt}\nestimators: [msckf]\n");
  EXPECT_EQ(motion.field(), "datasets[0].trajectory") << motion.what();
  EXPECT_NO_THROW(parse("datasets:\n  - {name: real, kind: folder, path: /no/such/V1, optional: true}\n"
                        "estimators: [msckf]\n"));
}

TEST(ExperimentYaml, MisspeltEstimatorIsAnErrorUnlikeAnUnbuiltOne) {
  const InputError e = errorOf("datasets:\n  - {name: car, profile: car}\nestimators:\n  - msckf\n  - mskcf\n");
  EXPECT_EQ(e.line(), 5) << e.what();
  EXPECT_EQ(e.field(), "estimators[1]") << e.what();
  EXPECT_NE(e.problem().find("unknown estimator 'mskcf'"), std::string::npos) << e.what();
  // Under `unregistered_estimators: fail` too: that policy is for names this build lacks.
  const InputError map = errorOf("datasets:\n  - {name: car, profile: car}\nunregistered_estimators: fail\n"
                                 "estimators:\n  - {name: neural-sfot, label: x}\n  - msckf\n");
  EXPECT_EQ(map.line(), 5) << map.what();
  // A real name this build lacks is skipped with a note, as before.
  const Experiment x = parse("datasets:\n  - {name: car, profile: car}\nestimators: [msckf, neural-soft]\n");
  ASSERT_EQ(x.skipped_estimators.size(), 1u);
  EXPECT_EQ(x.skipped_estimators[0].name, "neural-soft");
}

TEST(ExperimentYaml, ErrorsNameLineAndKey) {
  InputError e = errorOf(std::string(kMinimal) + "conditions:\n  - normal\n  - foggy\n");
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.field(), "conditions[1]");
  EXPECT_NE(e.problem().find("foggy"), std::string::npos);

  e = errorOf("datasets:\n  - {name: car, profile: boat}\nestimators: [msckf]\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.field(), "datasets[0].profile");

  e = errorOf(std::string(kMinimal) + "seeds: [1, -2]\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "seeds");

  e = errorOf(std::string(kMinimal) + "metrics: {alignment: rigid}\n");
  EXPECT_EQ(e.field(), "metrics.alignment");

  e = errorOf(std::string(kMinimal) + "estimator: [msckf]\n");  // typo of a top-level key
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "estimator");

  e = errorOf("datasets:\n  - {name: car, profile: car}\nestimators: [neural-soft]\n");
  EXPECT_EQ(e.field(), "estimators");  // nothing left to run

  e = errorOf(std::string(kMinimal) + "conditions: [normal, {name: x, kind: occlusion, probability: 1.5}]\n");
  EXPECT_EQ(e.field(), "conditions[1].probability");

  e = errorOf("datasets: [\n");
  EXPECT_GT(e.line(), 0);
}

TEST(ExperimentYaml, DuplicateNamesAreRejected) {
  const InputError e = errorOf("datasets:\n  - {name: a, profile: car}\n  - {name: a, profile: mav}\nestimators: [msckf]\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.problem().find("duplicate"), std::string::npos);
}

TEST(ExperimentYaml, FailureRulesAreReadAndRangeChecked) {
  const Experiment defaults = parse(kMinimal);
  EXPECT_DOUBLE_EQ(defaults.failure.min_pose_coverage, 0.9);
  EXPECT_DOUBLE_EQ(defaults.failure.max_ate_over_path, 0.5);
  EXPECT_DOUBLE_EQ(defaults.failure.max_resets_per_minute, 1.0);
  const Experiment x = parse(std::string(kMinimal) +
                             "failure: {max_resets_per_minute: 0.5, min_pose_coverage: 0.75, max_ate_over_path: 2}\n");
  EXPECT_DOUBLE_EQ(x.failure.max_resets_per_minute, 0.5);
  EXPECT_DOUBLE_EQ(x.failure.min_pose_coverage, 0.75);
  EXPECT_DOUBLE_EQ(x.failure.max_ate_over_path, 2.0);
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failure: {max_resets_per_minute: -1}\n").field(),
            "failure.max_resets_per_minute");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failure: {min_pose_coverage: 1.5}\n").field(), "failure.min_pose_coverage");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failure: {max_ate: 1}\n").field(), "failure.max_ate");
}

}  // namespace
}  // namespace ssf::experiment
