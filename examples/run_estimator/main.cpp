// Runs an estimator on a dataset folder with the installed ssf libraries only:
// reads the dataset (ssf::datasets), tracks features with the KLT front end
// (ssf::frontends) and runs the MSCKF (ssf::estimator) through the runner, then
// prints the final position error against the ground truth.
//   ssf_run_estimator DATASET [--dead-reckoning]
// With ground truth the estimator starts from the true state at the first frame
// (benchmarking, as `ssf run --init ground-truth`); without, from a static start.
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/dataset.h"
#include "ssf/datasets/image_view.h"
#include "ssf/estimator/dead_reckoning.h"
#include "ssf/estimator/input_error.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/runner.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"

namespace {

/// The ground-truth sample nearest to `t_ns` (IMU clock) within 10 ms, as a state.
std::optional<ssf::ImuState> nearestGroundTruth(const ssf::Sequence& sequence, ssf::TimestampNs t_ns) {
  const ssf::GroundTruthState* best = nullptr;
  for (const ssf::GroundTruthState& g : sequence.ground_truth) {
    if (best == nullptr || std::llabs(g.t_ns - t_ns) < std::llabs(best->t_ns - t_ns)) best = &g;
  }
  if (best == nullptr || std::llabs(best->t_ns - t_ns) > 10'000'000) return std::nullopt;
  ssf::ImuState state;
  state.t_ns = t_ns;
  state.q_W_B = best->T_W_B.rotation();
  state.p_W_B = best->T_W_B.translation();
  if (best->v_W) state.v_W = *best->v_W;
  if (best->gyro_bias) state.gyro_bias = *best->gyro_bias;
  if (best->accel_bias) state.accel_bias = *best->accel_bias;
  return state;
}

std::unique_ptr<ssf::Estimator> makeMsckf(const ssf::Sequence& sequence) {
  const ssf::CameraCalibration& camera = sequence.cameras.front().calibration;
  ssf::MsckfEstimatorOptions options;
  options.filter.imu_noise = sequence.imu_calibration.noise;
  options.filter.T_B_C = camera.T_B_C;
  options.filter.time_offset_s = ssf::nsToSeconds(camera.time_offset_ns);
  options.filter.focal_length_px = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  auto source = std::make_shared<ssf::TrackerObservationSource>(
      ssf::makeFeatureTracker(ssf::FeatureTrackerOptions{}, ssf::CameraModel(camera.intrinsics)));
  return std::make_unique<ssf::MsckfEstimator>(options, [source](const ssf::FrameInput& f) { return (*source)(f); });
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
    if (sequence.cameras.empty() || sequence.imu.empty()) throw ssf::InputError(argv[1], 0, "", "needs a camera and an IMU");
    const ssf::CameraStream& camera = sequence.cameras.front();
    const ssf::TimestampNs td = camera.calibration.time_offset_ns;

    ssf::RunnerInput input;
    input.imu = sequence.imu;
    for (std::size_t i = 0; i < camera.frames.size(); ++i) input.frames.push_back({camera.frames[i].t_ns, i, true});
    input.load_image = [&camera](const ssf::FrameSlot& slot) { return ssf::imageFromMat(camera.loadImage(slot.index)); };
    input.ground_truth_state = [&](ssf::TimestampNs t_cam) { return nearestGroundTruth(sequence, t_cam + td); };

    std::unique_ptr<ssf::Estimator> estimator;
    if (dead_reckoning) {
      ssf::DeadReckoningOptions options;
      options.noise = sequence.imu_calibration.noise;
      options.time_offset_ns = td;
      estimator = std::make_unique<ssf::ImuDeadReckoning>(options);
    } else {
      estimator = makeMsckf(sequence);
    }
    ssf::RunnerOptions runner;
    runner.initialize_from_ground_truth = !sequence.ground_truth.empty();
    const ssf::RunResult result = ssf::runEstimator(*estimator, input, runner);

    std::cout << estimator->name() << ": " << result.diagnostics.frames << " frames, " << result.trajectory.size()
              << " poses, " << result.diagnostics.failures.size() << " failures, " << result.wall_time_s << " s\n";
    if (!result.trajectory.empty() && !sequence.ground_truth.empty()) {
      const ssf::StampedPose& last = result.trajectory.back();
      const std::optional<ssf::ImuState> truth = nearestGroundTruth(sequence, last.t_ns + td);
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
