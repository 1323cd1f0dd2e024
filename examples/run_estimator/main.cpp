// Runs an estimator on a dataset folder with the installed ssf libraries only, composed
// by hand: reads the dataset (ssf::datasets), tracks features with the KLT front end
// (ssf::frontends) and runs the MSCKF (ssf::estimator) through the runner, then prints
// the final position error against the ground truth. examples/estimators_by_name builds
// estimators by name instead.
//   ssf_run_estimator DATASET [--dead-reckoning]
// With ground truth the estimator starts from the true state at the first frame
// (benchmarking, as `ssf run --init ground-truth`); without, from a static start.
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>

#include "ssf/datasets/dataset.h"
#include "ssf/estimator/dead_reckoning.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/runner.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"
#include "ssf/pipeline/sequence_input.h"

namespace {

/// The MSCKF on the KLT front end, composed by hand (ssf::makeEstimator("msckf") does the same).
std::unique_ptr<ssf::Estimator> makeMsckf(const ssf::RigCalibration& rig) {
  auto source = std::make_shared<ssf::TrackerObservationSource>(
      ssf::makeFeatureTracker(ssf::FeatureTrackerOptions{}, ssf::CameraModel(rig.camera.intrinsics)));
  return std::make_unique<ssf::MsckfEstimator>(ssf::msckfOptionsFor(rig),
                                               [source](const ssf::FrameInput& f) { return (*source)(f); });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: ssf_run_estimator DATASET [--dead-reckoning]\n";
    return 2;
  }
  const bool dead_reckoning = argc > 2 && std::strcmp(argv[2], "--dead-reckoning") == 0;
  try {
    const ssf::Sequence sequence = ssf::readDataset(argv[1]);
    const ssf::RigCalibration rig = ssf::rigCalibration(sequence);
    const ssf::RunnerInput input = ssf::runnerInput(sequence);

    std::unique_ptr<ssf::Estimator> estimator;
    if (dead_reckoning) {
      ssf::DeadReckoningOptions options;
      options.noise = rig.imu.noise;
      options.time_offset_ns = rig.camera.time_offset_ns;
      estimator = std::make_unique<ssf::ImuDeadReckoning>(options);
    } else {
      estimator = makeMsckf(rig);
    }
    ssf::RunnerOptions runner;
    runner.initialize_from_ground_truth = !sequence.ground_truth.empty();
    const ssf::RunResult result = ssf::runEstimator(*estimator, input, runner);

    std::cout << estimator->name() << ": " << result.diagnostics.frames << " frames, " << result.trajectory.size()
              << " poses, " << result.diagnostics.failures.size() << " failures, " << result.wall_time_s << " s\n";
    if (!result.trajectory.empty() && !sequence.ground_truth.empty()) {
      const ssf::StampedPose& last = result.trajectory.back();
      const std::optional<ssf::ImuState> truth = input.ground_truth_state(last.t_ns);
      if (truth) {
        std::cout << "final position error " << (last.T_W_B.translation() - truth->p_W_B).norm() << " m\n";
      }
    }
    return result.trajectory.empty() ? 1 : 0;
  } catch (const ssf::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
