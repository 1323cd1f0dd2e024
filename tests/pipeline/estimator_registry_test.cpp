// The estimator registry: the built-in names, errors for unknown names and bad configs,
// user registrations, and that an estimator built by name runs exactly like the same
// estimator composed by hand (on a rendered MAV sequence, from its ground-truth start).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ssf/datasets/image_view.h"
#include "ssf/estimator/dead_reckoning.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_factory.h"
#include "ssf/pipeline/estimator_registry.h"
#include "ssf/pipeline/sequence_input.h"
#include "ssf/simulator/simulation.h"

namespace ssf {
namespace {

std::string writeYaml(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("ssf_registry_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

/// The InputError text `make` throws ("" when it does not throw one).
template <typename Make>
std::string inputErrorOf(Make make) {
  try {
    make();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RigCalibration someRig() {
  RigCalibration rig;
  rig.camera.intrinsics.fx = rig.camera.intrinsics.fy = 200.0;
  rig.camera.intrinsics.cx = 128.0;
  rig.camera.intrinsics.cy = 64.0;
  rig.camera.intrinsics.width = 256;
  rig.camera.intrinsics.height = 128;
  return rig;
}

TEST(EstimatorRegistry, HasTheBuiltInEstimatorsOfThisBuild) {
  const std::vector<std::string> names = estimatorNames();
  for (const char* name : {"msckf", "imu-dead-reckoning", "optimizer-classical", "hybrid-replay"}) {
    EXPECT_TRUE(estimatorRegistry().has(name)) << name;
  }
#ifdef SSF_TEST_WITH_LEARNED
  for (const char* name : {"hybrid-soft", "optimizer-full", "neural-vo", "msckf-learned"}) {
    EXPECT_TRUE(estimatorRegistry().has(name)) << name;
  }
  EXPECT_FALSE(defaultModelFile("hybrid-soft").empty());
#endif
  // A misspelt name is told apart from an unbuilt one by the list of every built-in name.
  for (const std::string& name : names) EXPECT_TRUE(isBuiltInEstimatorName(name)) << name;
  EXPECT_FALSE(isBuiltInEstimatorName("mskcf"));
  EXPECT_TRUE(defaultModelFile("msckf").empty());
}

TEST(EstimatorRegistry, UnknownNameIsAnInputErrorListingTheKnownOnes) {
  EstimatorRequest request;
  request.name = "mskcf";
  const std::string error = inputErrorOf([&] { makeEstimator(request, someRig()); });
  EXPECT_NE(error.find("unknown estimator 'mskcf'"), std::string::npos) << error;
  EXPECT_NE(error.find("optimizer-classical"), std::string::npos) << error;
}

TEST(EstimatorRegistry, RefusesEmptyAndDuplicateNames) {
  EstimatorRegistry registry;
  const EstimatorMaker maker = [](const EstimatorRequest&, const RigCalibration&) { return BuiltEstimator{}; };
  registry.add("mine", maker);
  EXPECT_THROW(registry.add("mine", maker), std::invalid_argument);
  EXPECT_THROW(registry.add("", maker), std::invalid_argument);
  EXPECT_THROW(registry.add("other", nullptr), std::invalid_argument);
  EXPECT_THROW(estimatorRegistry().add("msckf", maker), std::invalid_argument);
}

TEST(EstimatorRegistry, BuildsARegisteredEstimatorWithTheRigAndRequest) {
  EstimatorRegistry registry;
  registry.add("first", [](const EstimatorRequest&, const RigCalibration&) { return BuiltEstimator{}; });
  registry.add("dead-reckoning-too", [](const EstimatorRequest& request, const RigCalibration& rig) {
    DeadReckoningOptions options;
    options.time_offset_ns = rig.camera.time_offset_ns;
    BuiltEstimator built;
    built.estimator = std::make_unique<ImuDeadReckoning>(options);
    const std::string name = request.name;
    built.add_diagnostics = [name](nlohmann::json& j) { j["made_as"] = name; };
    return built;
  });
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"first", "dead-reckoning-too"}));
  EstimatorRequest request;
  request.name = "dead-reckoning-too";
  const BuiltEstimator built = registry.make(request, someRig());
  ASSERT_TRUE(built.estimator);
  EXPECT_EQ(built.estimator->name(), "imu-dead-reckoning");
  nlohmann::json j;
  built.add_diagnostics(j);
  EXPECT_EQ(j["made_as"], "dead-reckoning-too");
}

TEST(EstimatorRegistry, MsckfReadsAndValidatesItsYaml) {
  EstimatorRequest request;
  request.name = "msckf";
  request.estimator_config = writeYaml("clones", "msckf:\n  max_clones: 15\n  triangulation: {max_depth_m: 40.0}\n");
  std::ostringstream log;
  request.log = &log;
  const BuiltEstimator built = makeEstimator(request, someRig());
  ASSERT_TRUE(built.estimator);
  EXPECT_NE(log.str().find("max_clones: 15\n"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("max_depth_m: 40  # m\n"), std::string::npos) << log.str();

  request.estimator_config = writeYaml("too_few", "# one clone cannot triangulate\nmsckf:\n  max_clones: 1\n");
  request.log = nullptr;
  const std::string error = inputErrorOf([&] { makeEstimator(request, someRig()); });
  EXPECT_NE(error.find("ssf_registry_too_few.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find(":3"), std::string::npos) << error;  // the line of the value
  EXPECT_NE(error.find("msckf.max_clones"), std::string::npos) << error;
}

TEST(EstimatorRegistry, HybridReplayNeedsItsMeasurements) {
  EstimatorRequest request;
  request.name = "hybrid-replay";
  const std::string error = inputErrorOf([&] { makeEstimator(request, someRig()); });
  EXPECT_NE(error.find("--replay-measurements"), std::string::npos) << error;
}

/// A short rendered MAV flight, frames rendered in memory.
struct RenderedFlight {
  simulator::Simulation sim;
  RunnerInput input;
  explicit RenderedFlight(const simulator::SimulationConfig& config) : sim(config), input(runnerInput(sim.sequence())) {
    input.load_image = [this](const FrameSlot& slot) { return imageFromMat(sim.renderFrame(slot.index)); };
  }
};

simulator::SimulationConfig shortMavFlight() {
  simulator::SimulationConfig config = simulator::defaultSimulationConfig(simulator::MotionProfile::kMav);
  config.seed = 11;
  config.duration_s = 4.0;
  config.camera.width = 192;
  config.camera.height = 96;
  return config;
}

TEST(EstimatorRegistry, MsckfByNameRunsExactlyAsComposedByHand) {
  const RenderedFlight flight(shortMavFlight());
  const RigCalibration rig = rigCalibration(flight.sim.sequence());
  RunnerOptions options;
  options.initialize_from_ground_truth = true;

  EstimatorRequest request;
  request.name = "msckf";
  const BuiltEstimator by_name = makeEstimator(request, rig);
  const RunResult a = runEstimator(*by_name.estimator, flight.input, options);

  auto source = std::make_shared<TrackerObservationSource>(
      makeFeatureTracker(FeatureTrackerOptions{}, CameraModel(rig.camera.intrinsics)));
  MsckfEstimator by_hand(msckfOptionsFor(rig), [source](const FrameInput& f) { return (*source)(f); });
  const RunResult b = runEstimator(by_hand, flight.input, options);

  ASSERT_EQ(a.trajectory.size(), flight.input.frames.size());
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].T_W_B.translation(), b.trajectory[i].T_W_B.translation()) << i;
    EXPECT_EQ(a.trajectory[i].T_W_B.rotation().coeffs(), b.trajectory[i].T_W_B.rotation().coeffs()) << i;
  }
  EXPECT_TRUE(a.diagnostics.failures.empty());
  // From the true start over 4 s (about 4 m of flight): a working filter stays within
  // 0.5 m (measured 0.1 m); a broken calibration fill or tracker would leave it.
  const StampedPose& last = a.trajectory.back();
  const std::optional<ImuState> truth = flight.input.ground_truth_state(last.t_ns);
  ASSERT_TRUE(truth);
  EXPECT_LT((last.T_W_B.translation() - truth->p_W_B).norm(), 0.5);
  nlohmann::json diagnostics;
  by_name.add_diagnostics(diagnostics);
  EXPECT_GT(diagnostics["frontend"]["mean_observations"].get<double>(), 20.0);
}

}  // namespace
}  // namespace ssf
