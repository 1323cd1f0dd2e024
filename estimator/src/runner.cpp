#include "ssf/estimator/runner.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace ssf {
namespace {
template <typename T, typename TimeOf>
void requireIncreasing(const std::vector<T>& items, TimeOf time_of, const char* what) {
  for (std::size_t i = 1; i < items.size(); ++i) {
    if (time_of(items[i]) <= time_of(items[i - 1])) {
      throw std::invalid_argument(std::string("runner: ") + what + " timestamps not increasing at index " +
                                  std::to_string(i));
    }
  }
}
}  // namespace

RunResult runEstimator(Estimator& estimator, const RunnerInput& input, const RunnerOptions& options) {
  requireIncreasing(input.imu, [](const ImuSample& s) { return s.t_ns; }, "IMU");
  requireIncreasing(input.frames, [](const FrameSlot& f) { return f.t_ns; }, "frame");
  const auto start = std::chrono::steady_clock::now();

  if (options.initialize_from_ground_truth && !input.frames.empty()) {
    const TimestampNs t0 = input.frames.front().t_ns;
    const std::optional<ImuState> state = input.ground_truth_state ? input.ground_truth_state(t0) : std::nullopt;
    if (!state) throw std::invalid_argument("runner: no ground-truth state at the first frame (" + std::to_string(t0) + " ns)");
    estimator.initializeFromState(*state);
  }

  RunResult result;
  std::size_t next_imu = 0;
  double load_ms = 0.0;
  std::size_t loads = 0;
  for (std::size_t f = 0; f < input.frames.size(); ++f) {
    const FrameSlot& slot = input.frames[f];
    // Feed every sample up to the frame and the first one after it (bracketing).
    while (next_imu < input.imu.size() && (next_imu == 0 || input.imu[next_imu - 1].t_ns <= slot.t_ns)) {
      estimator.feedImu(input.imu[next_imu++]);
    }
    FrameInput frame;
    frame.t_ns = slot.t_ns;
    frame.index = slot.index;
    if (slot.present && input.load_image) {
      const auto load_start = std::chrono::steady_clock::now();
      frame.image = input.load_image(slot);
      load_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - load_start).count();
      ++loads;
    }
    estimator.feedFrame(frame);
    if (std::optional<ImuState> state = estimator.currentState()) result.states.push_back(*state);
    if (options.progress) options.progress(f + 1, input.frames.size());
  }
  // The tail of the IMU stream after the last frame changes no recorded pose.

  result.trajectory = estimator.trajectory();
  result.diagnostics = estimator.diagnostics();
  // Reading and decoding (and degrading) the images is part of every run's cost.
  if (loads > 0) result.diagnostics.timings_ms["image_load"] = load_ms / static_cast<double>(loads);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ssf
