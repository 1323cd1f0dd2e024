// The estimators with a learned front end (libtorch builds): neural-vo|direct|soft|hard
// (the paper's neural-only odometry), hybrid-direct|soft|hard and optimizer-full (the
// sliding window with learned relative poses), msckf-learned (the MSCKF with them).
#include "builtin_estimators.h"
#include "estimator_parts.h"

#include <ostream>

#include "ssf/core/input_error.h"
#include "ssf/estimator/neural_odometry.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/learned/learned_frontend.h"

namespace ssf::pipeline_detail {
namespace {

/// The requested model (or the shipped weights of `default_variant`), loaded as a
/// streaming front end on the rig's camera clock.
struct LoadedFrontend {
  std::filesystem::path model;
  std::shared_ptr<RelativePoseSource> source;
};

LoadedFrontend loadFrontend(const EstimatorRequest& request, const RigCalibration& rig,
                            const std::string& default_variant) {
  LoadedFrontend loaded;
  loaded.model = request.model.empty() ? shippedModelPath(default_variant) : std::filesystem::path(request.model);
  if (!std::filesystem::exists(loaded.model)) {
    throw InputError(loaded.model.string(), 0, "--model",
                     "model file not found (train one with `ssf train`, see learned/train_shipped.sh)");
  }
  learned::LearnedFrontendOptions frontend;
  frontend.time_offset_ns = rig.camera.time_offset_ns;
  frontend.T_B_C = rig.camera.T_B_C;
  frontend.T_B_I = rig.imu.T_B_I;
  frontend.device = request.device;
  loaded.source = learned::loadLearnedFrontend(loaded.model, frontend);
  if (request.log) *request.log << "# learned model: " << loaded.model.string() << " (" << loaded.source->name() << ")\n";
  return loaded;
}

void requireVariant(const LoadedFrontend& loaded, const std::string& variant, const std::string& estimator) {
  if (loaded.source->name() != "learned-" + variant) {
    throw InputError(loaded.model.string(), 0, "--model",
                     "is a " + loaded.source->name() + " model but the estimator asks for " + estimator);
  }
}

nlohmann::json learnedDiagnostics(const std::filesystem::path& model, std::size_t measurements) {
  return {{"model", model.string()}, {"measurements", measurements}};
}

EstimatorMaker neuralOdometry(const std::string& variant) {
  return [variant](const EstimatorRequest& request, const RigCalibration& rig) {
    requireStaticStart(request);
    const LoadedFrontend loaded = loadFrontend(request, rig, variant);
    requireVariant(loaded, variant, "neural-" + variant);
    NeuralOdometryOptions options;
    options.name = "neural-" + variant;
    options.time_offset_ns = rig.camera.time_offset_ns;
    auto estimator = std::make_unique<NeuralOdometry>(loaded.source, options);
    const NeuralOdometry* odometry = estimator.get();
    BuiltEstimator built;
    built.estimator = std::move(estimator);
    built.measurement_rows = [odometry] { return measurementCsvRows(odometry->measurements()); };
    built.add_diagnostics = [odometry, model = loaded.model](nlohmann::json& j) {
      j["learned"] = learnedDiagnostics(model, odometry->measurements().size());
    };
    return built;
  };
}

/// Passes a source's measurements on to the filter and keeps a copy (--measurements).
class RecordingSource final : public RelativePoseSource {
 public:
  explicit RecordingSource(std::shared_ptr<RelativePoseSource> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  void feedImu(const ImuSample& sample) override { inner_->feedImu(sample); }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    auto m = inner_->feedFrame(frame);
    if (m) recorded_.push_back(*m);
    return m;
  }
  void reset() override { inner_->reset(); }
  const std::vector<RelativePoseMeasurement>& recorded() const { return recorded_; }

 private:
  std::shared_ptr<RelativePoseSource> inner_;
  std::vector<RelativePoseMeasurement> recorded_;
};

/// The MSCKF plus a relative-pose update between consecutive clones (default weights: soft).
BuiltEstimator makeMsckfLearned(const EstimatorRequest& request, const RigCalibration& rig) {
  const LoadedFrontend loaded = loadFrontend(request, rig, "soft");
  auto klt = makeKltSource(request, rig);
  auto recorder = std::make_shared<RecordingSource>(loaded.source);
  BuiltEstimator built;
  built.estimator = std::make_unique<MsckfEstimator>(msckfOptionsFor(request, rig),
                                                     [klt](const FrameInput& frame) { return (*klt)(frame); }, recorder);
  built.add_diagnostics = [stats = frontendStats(klt), recorder, model = loaded.model](nlohmann::json& j) {
    stats(j);
    j["learned"] = learnedDiagnostics(model, recorder->recorded().size());
  };
  built.measurement_rows = [recorder] { return measurementCsvRows(recorder->recorded()); };
  return built;
}

/// hybrid-<variant> (IMU + learned relative poses of that variant); with kFull,
/// optimizer-full (IMU + learned + KLT reprojection).
EstimatorMaker slidingWindow(const std::string& variant, optimizer::SlidingWindowMode mode) {
  return [variant, mode](const EstimatorRequest& request, const RigCalibration& rig) {
    const LoadedFrontend loaded = loadFrontend(request, rig, variant);
    if (mode == optimizer::SlidingWindowMode::kHybrid) requireVariant(loaded, variant, "hybrid-" + variant);
    std::shared_ptr<TrackerObservationSource> klt;
    FeatureFrontend features;
    if (mode == optimizer::SlidingWindowMode::kFull) {
      klt = makeKltSource(request, rig);
      features = [klt](const FrameInput& frame) { return (*klt)(frame); };
    }
    auto estimator = std::make_unique<optimizer::SlidingWindowEstimator>(slidingWindowOptionsFor(request, rig, mode),
                                                                         loaded.source, features);
    const optimizer::SlidingWindowEstimator* window = estimator.get();
    BuiltEstimator built;
    built.estimator = std::move(estimator);
    std::function<void(nlohmann::json&)> stats;
    if (klt) stats = frontendStats(klt);
    built.add_diagnostics = [stats, window, model = loaded.model](nlohmann::json& j) {
      if (stats) stats(j);
      j["learned"] = learnedDiagnostics(model, window->learnedMeasurements().size());
    };
    built.measurement_rows = [window] { return measurementCsvRows(window->learnedMeasurements()); };
    return built;
  };
}

}  // namespace

void registerLearnedEstimators(EstimatorRegistry& registry) {
  for (const char* variant : {"direct", "soft", "hard"}) {
    registry.add(std::string("hybrid-") + variant, slidingWindow(variant, optimizer::SlidingWindowMode::kHybrid));
  }
  registry.add("optimizer-full", slidingWindow("soft", optimizer::SlidingWindowMode::kFull));
  for (const char* variant : {"vo", "direct", "soft", "hard"}) {
    registry.add(std::string("neural-") + variant, neuralOdometry(variant));
  }
  registry.add("msckf-learned", makeMsckfLearned);
}

}  // namespace ssf::pipeline_detail
