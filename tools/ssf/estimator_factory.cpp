// One place that knows every estimator (see estimator_factory.h).
#include "estimator_factory.h"
#include "msckf_config.h"

#include <iostream>

#include "ssf/estimator/dead_reckoning.h"
#include "ssf/estimator/input_error.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/optimizer/sliding_window_config.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/estimator/optimizer/replayed_relative_pose_source.h"
#include "ssf/evaluation/relative_pose_csv.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"
#ifdef SSF_HAVE_TORCH
#include <cstdlib>
#include <filesystem>

#include "ssf/estimator/neural_odometry.h"
#include "ssf/learned/learned_frontend.h"
#endif
#ifndef SSF_MODEL_DIR
#define SSF_MODEL_DIR ""
#endif

namespace ssf::cli {
namespace {

EstimatorBundle makeDeadReckoning(const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  DeadReckoningOptions dr;
  dr.noise = sequence.imu_calibration.noise;
  dr.time_offset_ns = camera.time_offset_ns;
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<ImuDeadReckoning>(dr);
  return bundle;
}

std::shared_ptr<TrackerObservationSource> makeKltSource(const EstimatorRequest& request, const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  const FeatureTrackerOptions tracker_options = request.frontend_config.empty()
                                                    ? FeatureTrackerOptions{}
                                                    : loadFeatureTrackerOptions(request.frontend_config);
  if (request.verbose) {
    if (request.frontend_config.empty()) std::cout << "# feature tracker: built-in defaults\n";
    std::cout << "# effective feature tracker config\n" << toYaml(tracker_options);
  }
  return std::make_shared<TrackerObservationSource>(makeFeatureTracker(tracker_options, CameraModel(camera.intrinsics)));
}

void addFrontendStats(const std::shared_ptr<TrackerObservationSource>& source, EstimatorBundle& bundle) {
  bundle.add_diagnostics = [source](nlohmann::json& j) {
    const ObservationSourceStats& s = source->stats();
    j["frontend"] = {{"frames_tracked", s.frames},
                     {"mean_observations",
                      s.frames > 0 ? static_cast<double>(s.observations) / static_cast<double>(s.frames) : 0.0}};
  };
}

MsckfEstimatorOptions msckfOptionsFor(const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  MsckfEstimatorOptions msckf;
  msckf.filter.imu_noise = sequence.imu_calibration.noise;
  msckf.filter.T_B_C = camera.T_B_C;
  msckf.filter.time_offset_s = nsToSeconds(camera.time_offset_ns);
  msckf.filter.focal_length_px = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  return msckf;
}

/// Sensor values from the dataset, then the estimator YAML's `msckf` section.
MsckfEstimatorOptions msckfOptionsFor(const EstimatorRequest& request, const Sequence& sequence) {
  MsckfEstimatorOptions msckf = msckfOptionsFor(sequence);
  if (!request.estimator_config.empty()) applyMsckfConfig(request.estimator_config, msckf);
  if (request.verbose) std::cout << "# effective MSCKF config\n" << msckfConfigYaml(msckf);
  return msckf;
}

EstimatorBundle makeMsckf(const EstimatorRequest& request, const Sequence& sequence) {
  auto source = makeKltSource(request, sequence);
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<MsckfEstimator>(msckfOptionsFor(request, sequence),
                                                      [source](const FrameInput& frame) { return (*source)(frame); });
  addFrontendStats(source, bundle);
  return bundle;
}

/// Sliding window: sensor values from the dataset, then the estimator YAML's
/// `sliding_window` section; the mode and name follow the estimator name.
optimizer::SlidingWindowOptions slidingWindowOptionsFor(const EstimatorRequest& request, const Sequence& sequence,
                                                        optimizer::SlidingWindowMode mode) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  optimizer::SlidingWindowOptions options;
  options.imu_noise = sequence.imu_calibration.noise;
  options.T_B_C = camera.T_B_C;
  options.time_offset_s = nsToSeconds(camera.time_offset_ns);
  options.visual.focal_length_px = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  if (!request.estimator_config.empty()) {
    options = optimizer::loadSlidingWindowOptions(request.estimator_config, options);
  }
  options.mode = mode;
  options.name = request.name;
  if (request.verbose) std::cout << "# effective sliding-window config\n" << optimizer::toYaml(options);
  return options;
}

/// optimizer-classical: IMU preintegration + inverse-depth reprojection of the KLT tracks.
EstimatorBundle makeOptimizerClassical(const EstimatorRequest& request, const Sequence& sequence) {
  auto source = makeKltSource(request, sequence);
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<optimizer::SlidingWindowEstimator>(
      slidingWindowOptionsFor(request, sequence, optimizer::SlidingWindowMode::kClassical), nullptr,
      [source](const FrameInput& frame) { return (*source)(frame); });
  addFrontendStats(source, bundle);
  return bundle;
}

/// hybrid-replay: the hybrid sliding window fed recorded learned measurements
/// (`ssf run -e hybrid-soft --measurements M.csv`) instead of a network: torch-free
/// re-runs and tuning of the hybrid on exactly what the network said.
EstimatorBundle makeHybridReplay(const EstimatorRequest& request, const Sequence& sequence) {
  if (request.replay_measurements.empty()) {
    throw InputError("", 0, "--replay-measurements", "hybrid-replay needs the recorded measurements CSV");
  }
  auto source = std::make_shared<optimizer::ReplayedRelativePoseSource>(
      optimizer::markPredictedVariances(evaluation::readRelativePoseCsv(request.replay_measurements)));
  auto estimator = std::make_unique<optimizer::SlidingWindowEstimator>(
      slidingWindowOptionsFor(request, sequence, optimizer::SlidingWindowMode::kHybrid), source);
  const optimizer::SlidingWindowEstimator* window = estimator.get();
  EstimatorBundle bundle;
  bundle.estimator = std::move(estimator);
  const std::string file = request.replay_measurements;
  bundle.add_diagnostics = [source, window, file](nlohmann::json& j) {
    j["learned"] = {{"replayed_from", file}, {"measurements", window->learnedMeasurements().size()},
                    {"unmatched_frames", source->unmatched()}};
  };
  bundle.measurement_rows = [window] {
    std::vector<std::string> rows = {relativePoseCsvHeader()};
    for (const RelativePoseMeasurement& m : window->learnedMeasurements()) rows.push_back(toCsvRow(m));
    return rows;
  };
  return bundle;
}

#ifdef SSF_HAVE_TORCH
/// Shipped weights learned/models/<variant>.pt: $SSF_MODEL_DIR, else the source tree
/// this binary was built from, else <prefix>/share/ssf/models beside an installed binary.
std::filesystem::path defaultModelPath(const std::string& variant) {
  const std::string file = variant + ".pt";
  if (const char* env = std::getenv("SSF_MODEL_DIR")) return std::filesystem::path(env) / file;
  const std::filesystem::path source_tree = std::filesystem::path(SSF_MODEL_DIR) / file;
  std::error_code ec;
  if (std::filesystem::exists(source_tree, ec)) return source_tree;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "ssf" / "models" / file;
  return source_tree;
}

/// The requested model (or the shipped weights of `default_variant`), loaded as a
/// streaming front end on the dataset's camera clock.
struct LoadedFrontend {
  std::filesystem::path model;
  std::shared_ptr<RelativePoseSource> source;
};

LoadedFrontend loadFrontend(const EstimatorRequest& request, const Sequence& sequence,
                            const std::string& default_variant) {
  LoadedFrontend loaded;
  loaded.model = request.model.empty() ? defaultModelPath(default_variant) : std::filesystem::path(request.model);
  if (!std::filesystem::exists(loaded.model)) {
    throw InputError(loaded.model.string(), 0, "--model",
                     "model file not found (train one with `ssf train`, see learned/train_shipped.sh)");
  }
  learned::LearnedFrontendOptions frontend;
  frontend.time_offset_ns = sequence.cameras.front().calibration.time_offset_ns;
  frontend.T_B_C = sequence.cameras.front().calibration.T_B_C;
  frontend.T_B_I = sequence.imu_calibration.T_B_I;
  frontend.device = request.device;
  loaded.source = learned::loadLearnedFrontend(loaded.model, frontend);
  return loaded;
}

/// neural-vo | neural-direct | neural-soft | neural-hard: the paper's neural-only odometry.
EstimatorBundle makeNeuralOdometry(const EstimatorRequest& request, const Sequence& sequence,
                                   const std::string& variant) {
  const LoadedFrontend loaded = loadFrontend(request, sequence, variant);
  const std::filesystem::path& model = loaded.model;
  std::shared_ptr<RelativePoseSource> source = loaded.source;
  if (source->name() != "learned-" + variant) {
    throw InputError(model.string(), 0, "--model",
                     "is a " + source->name() + " model but the estimator asks for neural-" + variant);
  }
  if (request.verbose) std::cout << "# learned model: " << model.string() << " (" << source->name() << ")\n";
  NeuralOdometryOptions options;
  options.name = "neural-" + variant;
  options.time_offset_ns = sequence.cameras.front().calibration.time_offset_ns;
  auto estimator = std::make_unique<NeuralOdometry>(source, options);
  const NeuralOdometry* odometry = estimator.get();
  EstimatorBundle bundle;
  bundle.estimator = std::move(estimator);
  bundle.measurement_rows = [odometry] {
    std::vector<std::string> rows = {relativePoseCsvHeader()};
    for (const RelativePoseMeasurement& m : odometry->measurements()) rows.push_back(toCsvRow(m));
    return rows;
  };
  bundle.add_diagnostics = [odometry, model](nlohmann::json& j) {
    j["learned"] = {{"model", model.string()}, {"measurements", odometry->measurements().size()}};
  };
  return bundle;
}

/// msckf-learned: the MSCKF plus a relative-pose update between consecutive clones
/// from the learned front end (default weights: the soft-fusion model).
EstimatorBundle makeMsckfLearned(const EstimatorRequest& request, const Sequence& sequence) {
  const LoadedFrontend loaded = loadFrontend(request, sequence, "soft");
  const std::filesystem::path& model = loaded.model;
  std::shared_ptr<RelativePoseSource> learned_source = loaded.source;
  if (request.verbose) std::cout << "# learned model: " << model.string() << " (" << learned_source->name() << ")\n";
  auto source = makeKltSource(request, sequence);
  auto recorder = std::make_shared<std::vector<RelativePoseMeasurement>>();
  // Records what the source said, for --measurements, on its way to the filter.
  class RecordingSource final : public RelativePoseSource {
   public:
    RecordingSource(std::shared_ptr<RelativePoseSource> inner, std::shared_ptr<std::vector<RelativePoseMeasurement>> out)
        : inner_(std::move(inner)), out_(std::move(out)) {}
    std::string name() const override { return inner_->name(); }
    void feedImu(const ImuSample& sample) override { inner_->feedImu(sample); }
    std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
      auto m = inner_->feedFrame(frame);
      if (m) out_->push_back(*m);
      return m;
    }
    void reset() override { inner_->reset(); }

   private:
    std::shared_ptr<RelativePoseSource> inner_;
    std::shared_ptr<std::vector<RelativePoseMeasurement>> out_;
  };
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<MsckfEstimator>(msckfOptionsFor(request, sequence),
                                                      [source](const FrameInput& frame) { return (*source)(frame); },
                                                      std::make_shared<RecordingSource>(learned_source, recorder));
  addFrontendStats(source, bundle);
  const auto frontend_stats = bundle.add_diagnostics;
  bundle.add_diagnostics = [frontend_stats, recorder, model](nlohmann::json& j) {
    frontend_stats(j);
    j["learned"] = {{"model", model.string()}, {"measurements", recorder->size()}};
  };
  bundle.measurement_rows = [recorder] {
    std::vector<std::string> rows = {relativePoseCsvHeader()};
    for (const RelativePoseMeasurement& m : *recorder) rows.push_back(toCsvRow(m));
    return rows;
  };
  return bundle;
}

/// hybrid-direct | hybrid-soft | hybrid-hard (IMU + learned relative poses of that fusion
/// variant) and optimizer-full (IMU + learned + KLT reprojection; default weights: soft).
EstimatorBundle makeHybrid(const EstimatorRequest& request, const Sequence& sequence, const std::string& variant,
                           optimizer::SlidingWindowMode mode) {
  const LoadedFrontend loaded = loadFrontend(request, sequence, variant);
  const std::filesystem::path& model = loaded.model;
  std::shared_ptr<RelativePoseSource> learned_source = loaded.source;
  if (mode == optimizer::SlidingWindowMode::kHybrid && learned_source->name() != "learned-" + variant) {
    throw InputError(model.string(), 0, "--model",
                     "is a " + learned_source->name() + " model but the estimator asks for hybrid-" + variant);
  }
  if (request.verbose) std::cout << "# learned model: " << model.string() << " (" << learned_source->name() << ")\n";
  std::shared_ptr<TrackerObservationSource> klt;
  FeatureFrontend features;
  if (mode == optimizer::SlidingWindowMode::kFull) {
    klt = makeKltSource(request, sequence);
    features = [klt](const FrameInput& frame) { return (*klt)(frame); };
  }
  auto estimator = std::make_unique<optimizer::SlidingWindowEstimator>(slidingWindowOptionsFor(request, sequence, mode),
                                                                        learned_source, features);
  const optimizer::SlidingWindowEstimator* window = estimator.get();
  EstimatorBundle bundle;
  bundle.estimator = std::move(estimator);
  if (klt) addFrontendStats(klt, bundle);
  const auto frontend_stats = bundle.add_diagnostics;
  bundle.add_diagnostics = [frontend_stats, window, model](nlohmann::json& j) {
    if (frontend_stats) frontend_stats(j);
    j["learned"] = {{"model", model.string()}, {"measurements", window->learnedMeasurements().size()}};
  };
  bundle.measurement_rows = [window] {
    std::vector<std::string> rows = {relativePoseCsvHeader()};
    for (const RelativePoseMeasurement& m : window->learnedMeasurements()) rows.push_back(toCsvRow(m));
    return rows;
  };
  return bundle;
}
#endif

}  // namespace

std::string defaultModelFile(const std::string& estimator_name) {
#ifdef SSF_HAVE_TORCH
  for (const char* variant : {"vo", "direct", "soft", "hard"}) {
    if (estimator_name == std::string("neural-") + variant || estimator_name == std::string("hybrid-") + variant) {
      return defaultModelPath(variant).string();
    }
  }
  if (estimator_name == "optimizer-full" || estimator_name == "msckf-learned") return defaultModelPath("soft").string();
#else
  (void)estimator_name;
#endif
  return "";
}

const std::vector<std::string>& estimatorNames() {
  static const std::vector<std::string> names = {
      "msckf",
      "imu-dead-reckoning",
      "optimizer-classical",
      "hybrid-replay",
#ifdef SSF_HAVE_TORCH
      "hybrid-direct",
      "hybrid-soft",
      "hybrid-hard",
      "optimizer-full",
      "neural-vo",
      "neural-direct",
      "neural-soft",
      "neural-hard",
      "msckf-learned",
#endif
  };
  return names;
}

EstimatorBundle makeEstimator(const EstimatorRequest& request, const Sequence& sequence) {
  if (sequence.cameras.empty()) throw InputError("", 0, "estimator", "the dataset has no camera");
  if (request.name == "imu-dead-reckoning") return makeDeadReckoning(sequence);
  if (request.name == "msckf") return makeMsckf(request, sequence);
  if (request.name == "optimizer-classical") return makeOptimizerClassical(request, sequence);
  if (request.name == "hybrid-replay") return makeHybridReplay(request, sequence);
#ifdef SSF_HAVE_TORCH
  for (const char* variant : {"direct", "soft", "hard"}) {
    if (request.name == std::string("hybrid-") + variant) {
      return makeHybrid(request, sequence, variant, optimizer::SlidingWindowMode::kHybrid);
    }
  }
  if (request.name == "optimizer-full") return makeHybrid(request, sequence, "soft", optimizer::SlidingWindowMode::kFull);
  for (const char* variant : {"vo", "direct", "soft", "hard"}) {
    if (request.name == std::string("neural-") + variant) return makeNeuralOdometry(request, sequence, variant);
  }
  if (request.name == "msckf-learned") return makeMsckfLearned(request, sequence);
#endif
  throw InputError("", 0, "estimator", "unknown estimator '" + request.name + "'");
}

}  // namespace ssf::cli
