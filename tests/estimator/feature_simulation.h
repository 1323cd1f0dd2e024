#pragma once
// Feature-level visual-inertial simulation for MSCKF tests and benchmarks: no images,
// just what a tracker would output.
//  - Trajectory: sums of sinusoids with closed-form derivatives (position, and
//    ZYX Euler angles for attitude, so omega_B is closed-form too); a loop of about
//    8 x 6 m at 1.5 +- 0.3 m height, about 1.3 m/s, the camera looking outwards.
//  - World: landmarks on the four walls and the floor of a room around the loop.
//  - IMU at imu_rate_hz from the derivatives, a_B = R^T (p'' - g), omega_B = (R^T R')^v,
//    plus white noise sigma/sqrt(dt) and a bias random walk sigma_b sqrt(dt) (ImuNoise).
//  - Frames at camera_rate_hz: projections of visible landmarks + Gaussian pixel
//    noise, a feature budget, tracks of random limited length with persistent ids,
//    optional outlier tracks that slide away from their landmark.
// Every random choice comes from `seed`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"
#include "ssf/core/se3.h"
#include "ssf/core/so3.h"

namespace ssf::test {

struct FeatureSimOptions {
  double duration_s = 40.0;         ///< [s]
  double camera_rate_hz = 20.0;     ///< [Hz]
  double imu_rate_hz = 200.0;       ///< [Hz]
  ImuNoise imu_noise;               ///< noise added to the IMU (and given to the filter)
  bool add_imu_noise = true;
  Eigen::Vector3d gyro_bias{0.002, -0.003, 0.001};   ///< true initial gyro bias [rad/s]
  Eigen::Vector3d accel_bias{0.03, -0.02, 0.05};     ///< true initial accel bias [m/s^2]
  double focal_px = 460.0;          ///< [px]
  int width_px = 752;               ///< [px]
  int height_px = 480;              ///< [px]
  double pixel_noise_px = 0.5;      ///< feature noise std [px]
  int max_features = 150;           ///< feature budget per frame
  int min_track_length = 4;         ///< random track lifetime bounds [frames]
  int max_track_length = 30;
  int wall_landmarks = 3000;
  int floor_landmarks = 600;
  double room_half_size_m = 9.0;    ///< walls at x, y = +-this [m]
  double wall_height_m = 4.0;       ///< [m]
  double outlier_fraction = 0.0;    ///< share of new tracks that slide off their landmark
  double outlier_slide_px = 4.0;    ///< outlier drift per frame [px]
  TimestampNs time_offset_ns = 0;   ///< true td: frames are stamped t_cam = t_imu - td [ns]
  std::vector<int> missing_frames;  ///< frame indices delivered without image
  double imu_gap_start_s = -1.0;    ///< IMU samples in [start, end) removed (gap) [s]
  double imu_gap_end_s = -1.0;
  double imu_spike_at_s = -1.0;     ///< one sample at this time gets a spike added [s]
  Eigen::Vector3d imu_spike_accel{0.0, 0.0, 0.0};   ///< [m/s^2]
  std::uint64_t seed = 1;
};

struct SimFrame {
  TimestampNs t_ns = 0;             ///< camera clock
  bool missing = false;
  FrameObservations observations;
};

inline SE3 simulatedCameraExtrinsic() {
  // Camera z along body x, camera x along -body y, camera y along -body z, slightly tilted.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(Eigen::Matrix3d(R * so3::exp(Eigen::Vector3d(0.02, -0.01, 0.015))), Eigen::Vector3d(0.05, 0.02, -0.01));
}

/// The smooth trajectory: pose, velocity, acceleration and body rate at time t [s].
struct SimTrajectory {
  struct Sample {
    Eigen::Matrix3d R_W_B;
    Eigen::Vector3d p, v, a, omega_B;
  };
  static constexpr double kW = 2.0 * M_PI / 20.0;  // one loop in 20 s

  static Sample at(double t) {
    // Position: x = 4 cos(wt) + 0.5 sin(3.1 wt), y = 3 sin(wt) + 0.4 sin(2.3 wt + 1), z = 1.5 + 0.3 sin(1.7 t).
    struct Term { int axis; double amp, freq, phase; };
    static const Term terms[] = {{0, 4.0, kW, M_PI / 2}, {0, 0.5, 3.1 * kW, 0.0}, {1, 3.0, kW, 0.0},
                                 {1, 0.4, 2.3 * kW, 1.0}, {2, 0.3, 1.7, 0.0}};
    Sample s;
    s.p = Eigen::Vector3d(0.0, 0.0, 1.5);
    s.v.setZero();
    s.a.setZero();
    for (const Term& term : terms) {
      const double arg = term.freq * t + term.phase;
      s.p[term.axis] += term.amp * std::sin(arg);
      s.v[term.axis] += term.amp * term.freq * std::cos(arg);
      s.a[term.axis] -= term.amp * term.freq * term.freq * std::sin(arg);
    }
    // ZYX Euler angles and rates: yaw follows the loop outwards, small roll/pitch.
    const double yaw = kW * t + 0.3 * std::sin(1.3 * t), yaw_d = kW + 0.39 * std::cos(1.3 * t);
    const double pitch = 0.1 * std::sin(0.9 * t), pitch_d = 0.09 * std::cos(0.9 * t);
    const double roll = 0.15 * std::sin(1.1 * t + 0.5), roll_d = 0.165 * std::cos(1.1 * t + 0.5);
    s.R_W_B = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                  .toRotationMatrix();
    s.omega_B = Eigen::Vector3d(roll_d - yaw_d * std::sin(pitch),
                                pitch_d * std::cos(roll) + yaw_d * std::cos(pitch) * std::sin(roll),
                                -pitch_d * std::sin(roll) + yaw_d * std::cos(pitch) * std::cos(roll));
    return s;
  }
};

class FeatureSimulation {
 public:
  explicit FeatureSimulation(FeatureSimOptions options) : options_(std::move(options)), rng_(options_.seed) {
    T_B_C_ = simulatedCameraExtrinsic();
    makeWorld();
    makeImu();
    makeFrames();
  }

  const FeatureSimOptions& options() const { return options_; }
  const std::vector<ImuSample>& imu() const { return imu_; }
  const std::vector<SimFrame>& frames() const { return frames_; }
  const std::vector<Eigen::Vector3d>& landmarks() const { return landmarks_; }
  const SE3& T_B_C() const { return T_B_C_; }

  /// True state at IMU time t_ns (biases: the simulated random walk at the nearest sample).
  ImuState trueState(TimestampNs t_ns) const {
    const SimTrajectory::Sample s = SimTrajectory::at(nsToSeconds(t_ns));
    ImuState state;
    state.t_ns = t_ns;
    state.q_W_B = Eigen::Quaterniond(s.R_W_B);
    state.p_W_B = s.p;
    state.v_W = s.v;
    const std::size_t k = std::min(true_gyro_bias_.size() - 1,
                                   static_cast<std::size_t>(std::llround(nsToSeconds(t_ns) * options_.imu_rate_hz)));
    state.gyro_bias = true_gyro_bias_[k];
    state.accel_bias = true_accel_bias_[k];
    return state;
  }

  /// Travelled distance between two times [m] (numerical, 1 ms steps).
  static double distance(double t0, double t1) {
    double d = 0.0;
    for (double t = t0; t < t1; t += 1e-3) d += SimTrajectory::at(t).v.norm() * std::min(1e-3, t1 - t);
    return d;
  }

 private:
  void makeWorld() {
    std::uniform_real_distribution<double> along(-options_.room_half_size_m, options_.room_half_size_m);
    std::uniform_real_distribution<double> height(0.0, options_.wall_height_m);
    std::uniform_int_distribution<int> wall(0, 3);
    const double L = options_.room_half_size_m;
    for (int i = 0; i < options_.wall_landmarks; ++i) {
      const double u = along(rng_), z = height(rng_);
      switch (wall(rng_)) {
        case 0: landmarks_.emplace_back(L, u, z); break;
        case 1: landmarks_.emplace_back(-L, u, z); break;
        case 2: landmarks_.emplace_back(u, L, z); break;
        default: landmarks_.emplace_back(u, -L, z); break;
      }
    }
    for (int i = 0; i < options_.floor_landmarks; ++i) landmarks_.emplace_back(along(rng_), along(rng_), 0.0);
  }

  void makeImu() {
    const double dt = 1.0 / options_.imu_rate_hz;
    const int count = static_cast<int>(std::floor(options_.duration_s * options_.imu_rate_hz)) + 1;
    std::normal_distribution<double> normal(0.0, 1.0);
    auto randn = [&] { return Eigen::Vector3d(normal(rng_), normal(rng_), normal(rng_)); };
    const ImuNoise& n = options_.imu_noise;
    Eigen::Vector3d bg = options_.gyro_bias, ba = options_.accel_bias;
    bool spiked = false;
    for (int k = 0; k < count; ++k) {
      const double t = k * dt;
      const SimTrajectory::Sample s = SimTrajectory::at(t);
      ImuSample sample;
      sample.t_ns = secondsToNs(t);
      sample.gyro = s.omega_B + bg;
      sample.accel = s.R_W_B.transpose() * (s.a - kGravityW) + ba;
      if (options_.add_imu_noise) {
        sample.gyro += n.gyroNoiseStd(dt) * randn();
        sample.accel += n.accelNoiseStd(dt) * randn();
      }
      true_gyro_bias_.push_back(bg);
      true_accel_bias_.push_back(ba);
      if (options_.add_imu_noise) {
        bg += n.gyroBiasStepStd(dt) * randn();
        ba += n.accelBiasStepStd(dt) * randn();
      }
      if (!spiked && options_.imu_spike_at_s >= 0.0 && t >= options_.imu_spike_at_s) {
        sample.accel += options_.imu_spike_accel;
        spiked = true;
      }
      if (t >= options_.imu_gap_start_s && t < options_.imu_gap_end_s) continue;
      imu_.push_back(sample);
    }
  }

  struct Track {
    int landmark = 0;
    std::uint64_t id = 0;
    int remaining = 0;      // frames left in its lifetime
    int age = 0;            // frames since the start
    bool outlier = false;
    Eigen::Vector2d slide_direction = Eigen::Vector2d::Zero();
  };

  bool project(const SE3& T_C_W, const Eigen::Vector3d& p_W, Eigen::Vector2d* px) const {
    const Eigen::Vector3d p_C = T_C_W * p_W;
    if (p_C.z() < 0.3 || p_C.z() > 40.0) return false;
    const double cx = 0.5 * options_.width_px, cy = 0.5 * options_.height_px;
    *px = Eigen::Vector2d(options_.focal_px * p_C.x() / p_C.z() + cx, options_.focal_px * p_C.y() / p_C.z() + cy);
    return px->x() >= 5.0 && px->y() >= 5.0 && px->x() < options_.width_px - 5.0 && px->y() < options_.height_px - 5.0;
  }

  void makeFrames() {
    const double dt = 1.0 / options_.camera_rate_hz;
    const int count = static_cast<int>(std::floor((options_.duration_s - 0.1) * options_.camera_rate_hz));
    std::normal_distribution<double> normal(0.0, options_.pixel_noise_px);
    std::uniform_int_distribution<int> lifetime(options_.min_track_length, options_.max_track_length);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::set<int> missing(options_.missing_frames.begin(), options_.missing_frames.end());
    const double cx = 0.5 * options_.width_px, cy = 0.5 * options_.height_px;
    std::vector<Track> tracks;
    std::uint64_t next_id = 1;
    for (int f = 0; f < count; ++f) {
      SimFrame frame;
      const double t_imu = (f + 1) * dt;
      frame.t_ns = secondsToNs(t_imu) - options_.time_offset_ns;
      const SimTrajectory::Sample s = SimTrajectory::at(t_imu);
      const SE3 T_C_W = (SE3(Eigen::Matrix3d(s.R_W_B), s.p) * T_B_C_).inverse();
      if (missing.count(f)) {
        frame.missing = true;
        tracks.clear();  // a tracker loses everything over a missing image
        frames_.push_back(std::move(frame));
        continue;
      }
      // Continue live tracks.
      std::vector<Track> alive;
      std::set<int> tracked;
      for (Track& track : tracks) {
        Eigen::Vector2d px;
        if (track.remaining <= 0 || !project(T_C_W, landmarks_[track.landmark], &px)) continue;
        alive.push_back(track);
        tracked.insert(track.landmark);
      }
      // New tracks from visible, untracked landmarks in random order.
      if (static_cast<int>(alive.size()) < options_.max_features) {
        std::vector<int> candidates;
        Eigen::Vector2d px;
        for (int i = 0; i < static_cast<int>(landmarks_.size()); ++i) {
          if (!tracked.count(i) && project(T_C_W, landmarks_[i], &px)) candidates.push_back(i);
        }
        std::shuffle(candidates.begin(), candidates.end(), rng_);
        for (int i : candidates) {
          if (static_cast<int>(alive.size()) >= options_.max_features) break;
          Track track;
          track.landmark = i;
          track.id = next_id++;
          track.remaining = lifetime(rng_);
          track.outlier = unit(rng_) < options_.outlier_fraction;
          const double angle = 2.0 * M_PI * unit(rng_);
          track.slide_direction = Eigen::Vector2d(std::cos(angle), std::sin(angle));
          alive.push_back(track);
        }
      }
      for (Track& track : alive) {
        Eigen::Vector2d px;
        project(T_C_W, landmarks_[track.landmark], &px);
        px += Eigen::Vector2d(normal(rng_), normal(rng_));
        if (track.outlier) px += track.age * options_.outlier_slide_px * track.slide_direction;
        frame.observations.push_back({track.id, Eigen::Vector2d((px.x() - cx) / options_.focal_px, (px.y() - cy) / options_.focal_px)});
        --track.remaining;
        ++track.age;
      }
      tracks = std::move(alive);
      frames_.push_back(std::move(frame));
    }
  }

  FeatureSimOptions options_;
  std::mt19937_64 rng_;
  SE3 T_B_C_;
  std::vector<Eigen::Vector3d> landmarks_;
  std::vector<ImuSample> imu_;
  std::vector<Eigen::Vector3d> true_gyro_bias_, true_accel_bias_;
  std::vector<SimFrame> frames_;
};

}  // namespace ssf::test
