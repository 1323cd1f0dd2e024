#include "ssf/simulator/imu_synthesizer.h"

#include <cmath>
#include <stdexcept>

#include "ssf/simulator/random.h"

namespace ssf::simulator {
namespace {

Eigen::Vector3d normal3(Random& rng, double std) {
  if (std == 0.0) return Eigen::Vector3d::Zero();  // no draws, and no "-0" in the files
  const double x = rng.normal();
  const double y = rng.normal();
  const double z = rng.normal();
  return std * Eigen::Vector3d(x, y, z);
}

}  // namespace

ImuSample idealImuReading(const KinematicTrajectory& trajectory, double t_s) {
  const KinematicState s = trajectory.evaluate(t_s);
  ImuSample sample;
  sample.gyro = s.omega_B;
  sample.accel = s.T_W_B.rotation().conjugate() * (s.a_W - kGravityW);
  return sample;
}

SynthesizedImu synthesizeImu(const KinematicTrajectory& trajectory, TimestampNs t0_ns,
                             const ImuSynthesisOptions& options) {
  const ImuNoise& noise = options.noise;
  if (!(noise.rate_hz > 0.0)) throw std::invalid_argument("synthesizeImu: rate_hz must be > 0");
  if (noise.gyro_noise_density < 0 || noise.accel_noise_density < 0 || noise.gyro_random_walk < 0 ||
      noise.accel_random_walk < 0 || options.gyro_bias_initial_std < 0 || options.accel_bias_initial_std < 0) {
    throw std::invalid_argument("synthesizeImu: noise densities must be >= 0");
  }
  const TimestampNs period_ns = secondsToNs(1.0 / noise.rate_hz);
  if (period_ns <= 0) throw std::invalid_argument("synthesizeImu: rate too high");
  const double dt = nsToSeconds(period_ns);
  const TimestampNs span_ns = secondsToNs(trajectory.endTime() - trajectory.startTime());
  const std::size_t count = static_cast<std::size_t>(span_ns / period_ns) + 1;

  Random rng(options.seed);
  Eigen::Vector3d bg = normal3(rng, options.gyro_bias_initial_std);
  Eigen::Vector3d ba = normal3(rng, options.accel_bias_initial_std);

  SynthesizedImu out;
  out.samples.reserve(count);
  out.gyro_bias.reserve(count);
  out.accel_bias.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const TimestampNs offset_ns = static_cast<TimestampNs>(k) * period_ns;
    ImuSample sample = idealImuReading(trajectory, trajectory.startTime() + nsToSeconds(offset_ns));
    sample.t_ns = t0_ns + offset_ns;
    if (options.add_noise) {
      if (k > 0) {  // the bias walks between samples
        bg += normal3(rng, noise.gyroBiasStepStd(dt));
        ba += normal3(rng, noise.accelBiasStepStd(dt));
      }
      sample.gyro += bg + normal3(rng, noise.gyroNoiseStd(dt));
      sample.accel += ba + normal3(rng, noise.accelNoiseStd(dt));
    } else {
      sample.gyro += bg;
      sample.accel += ba;
    }
    out.samples.push_back(sample);
    out.gyro_bias.push_back(bg);
    out.accel_bias.push_back(ba);
  }
  return out;
}

}  // namespace ssf::simulator
