// A sequence as estimator and runner input (see sequence_input.h).
#include "ssf/pipeline/sequence_input.h"

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/image_view.h"
#include "ssf/core/input_error.h"
#include "ssf/pipeline/ground_truth_state.h"

namespace ssf {

RigCalibration rigCalibration(const Sequence& sequence) {
  if (sequence.cameras.empty()) throw InputError(sequence.root, 0, "", "dataset has no camera");
  return {sequence.cameras.front().calibration, sequence.imu_calibration};
}

RunnerInput runnerInput(const Sequence& sequence) {
  if (sequence.cameras.empty()) throw InputError(sequence.root, 0, "", "dataset has no camera");
  if (sequence.imu.empty()) throw InputError(sequence.root, 0, "", "dataset has no IMU samples");
  RunnerInput input;
  input.imu = sequence.imu;
  const CameraStream& camera = sequence.cameras.front();
  for (std::size_t i = 0; i < camera.frames.size(); ++i) {
    FrameSlot slot;
    slot.t_ns = camera.frames[i].t_ns;
    slot.index = i;
    input.frames.push_back(slot);
  }
  input.load_image = [&camera](const FrameSlot& slot) { return imageFromMat(camera.loadImage(slot.index)); };
  // Ground truth is on the IMU clock: t_imu = t_cam + td.
  const TimestampNs td = camera.calibration.time_offset_ns;
  const std::vector<GroundTruthState>& gt = sequence.ground_truth;
  input.ground_truth_state = [&gt, td](TimestampNs t_cam) { return groundTruthStateAt(gt, t_cam + td); };
  return input;
}

}  // namespace ssf
