// Streams a dataset through the learned front end from the installed ssf libraries:
// IMU samples and frames go in time order into the RelativePoseSource, and each
// relative pose T_{B(k-1) B(k)} is compared with the ground truth's.
//   ssf_learned_odometry MODEL DATASET
// Prints the number of measurements, the mean per-frame translation and rotation
// errors, the mean visual selection rate of the fusion mask, and the mean true
// per-frame motion (the error of predicting no motion) for scale.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/dataset.h"
#include "ssf/datasets/image_view.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/learned/learned_frontend.h"

namespace {

/// Ground-truth body pose nearest to `t_ns` (IMU clock), within 10 ms.
std::optional<ssf::SE3> groundTruthPose(const ssf::Sequence& sequence, ssf::TimestampNs t_ns) {
  const ssf::GroundTruthState* best = nullptr;
  for (const ssf::GroundTruthState& g : sequence.ground_truth) {
    if (best == nullptr || std::llabs(g.t_ns - t_ns) < std::llabs(best->t_ns - t_ns)) best = &g;
  }
  if (best == nullptr || std::llabs(best->t_ns - t_ns) > 10'000'000) return std::nullopt;
  return best->T_W_B;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: ssf_learned_odometry MODEL DATASET\n";
    return 2;
  }
  try {
    const ssf::Sequence sequence = ssf::readDataset(argv[2]);
    if (sequence.cameras.empty() || sequence.imu.empty()) throw ssf::InputError(argv[2], 0, "", "needs a camera and an IMU");
    const ssf::CameraStream& camera = sequence.cameras.front();
    const ssf::TimestampNs td = camera.calibration.time_offset_ns;

    ssf::learned::LearnedFrontendOptions options;
    options.time_offset_ns = td;
    options.T_B_C = camera.calibration.T_B_C;  // the mirror of a model trained with mirrored samples
    options.T_B_I = sequence.imu_calibration.T_B_I;
    const std::unique_ptr<ssf::RelativePoseSource> source = ssf::learned::loadLearnedFrontend(argv[1], options);

    std::size_t next_imu = 0, count = 0;
    double sum_t = 0.0, sum_r_deg = 0.0, sum_visual = 0.0;
    double sum_motion_t = 0.0, sum_motion_r_deg = 0.0;  // what predicting "no motion" would score
    for (std::size_t i = 0; i < camera.frames.size(); ++i) {
      const ssf::TimestampNs t_cam = camera.frames[i].t_ns;
      // Every sample up to and including the frame time (IMU clock) goes in first.
      while (next_imu < sequence.imu.size() && sequence.imu[next_imu].t_ns <= t_cam + td) {
        source->feedImu(sequence.imu[next_imu++]);
      }
      const std::optional<ssf::RelativePoseMeasurement> m = source->feedFrame({t_cam, i, ssf::imageFromMat(camera.loadImage(i))});
      if (!m) continue;
      const std::optional<ssf::SE3> prev = groundTruthPose(sequence, m->t_prev_ns + td);
      const std::optional<ssf::SE3> curr = groundTruthPose(sequence, m->t_curr_ns + td);
      if (!prev || !curr) continue;
      const ssf::SE3 truth = prev->inverse() * *curr;
      const ssf::Vector6d error = (truth.inverse() * m->T_prev_curr).log();  // [rho; phi]
      sum_t += (m->T_prev_curr.translation() - truth.translation()).norm();
      sum_r_deg += error.tail<3>().norm() * 180.0 / M_PI;
      sum_visual += m->visual_selection;
      sum_motion_t += truth.translation().norm();
      sum_motion_r_deg += truth.log().tail<3>().norm() * 180.0 / M_PI;
      ++count;
    }
    std::cout << source->name() << ": " << count << " measurements";
    if (count > 0) {
      std::cout << ", mean per-frame error " << sum_t / count << " m " << sum_r_deg / count << " deg"
                << ", visual selection " << sum_visual / count
                << ", mean per-frame motion " << sum_motion_t / count << " m " << sum_motion_r_deg / count << " deg"
                << ", translation error / motion " << sum_t / sum_motion_t;
    }
    std::cout << "\n";
    return count > 0 ? 0 : 1;
  } catch (const ssf::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
