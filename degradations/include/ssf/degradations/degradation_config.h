#pragma once
// Which degradations to apply, how often and how strongly. One options struct per
// kind; the YAML form (config/degradations/*.yaml) is parsed in one place
// (loadDegradationConfig) with range checks.
//
// Event model (follows Chen et al., CVPR 2019, who degrade per sample window):
//  - For every kind and every camera frame k an event *starts* with probability
//    `probability`, independently of everything else. An event covers
//    `duration_frames` consecutive frames (image kinds) or inter-frame IMU windows
//    (IMU kinds) with the same parameters (same patch, same rotation, same shift,
//    same bias); the default 1 is the paper's one-window events. With d > 1 the
//    fraction of frames touched is 1 - (1 - p)^d; when events overlap the most
//    recent one wins.
//  - IMU window k holds the IMU samples with t in (t_{k-1}, t_k] (camera times
//    mapped to the IMU clock with the calibration's td). Frame 0 has no window, so
//    IMU kinds never touch frame 0.
//  - Sizes are given at the reference resolution (512x256, the paper's network
//    input) and scaled per axis to the image: a 128x128 patch at 512x256 is
//    188x240 on a 752x480 EuRoC image, so that after resizing to the network input
//    it is again 128x128. Blur sigma scales the same way (sigma_x, sigma_y).
#include <cstdint>
#include <filesystem>
#include <string>

namespace ssf {

/// When events of one kind happen.
struct DegradationEventOptions {
  double probability = 0.0;  ///< chance that an event starts at a given frame [0, 1]
  int duration_frames = 1;   ///< frames (image kinds) or IMU windows (IMU kinds) one event covers [frames], >= 1
};

struct OcclusionOptions {
  DegradationEventOptions event;
  int patch_width = 128;   ///< patch width at the reference resolution [px]
  int patch_height = 128;  ///< patch height at the reference resolution [px]
  int fill_value = 0;      ///< grey level written into the patch [0, 255]
};

struct BlurNoiseOptions {
  DegradationEventOptions event;
  double sigma_px = 15.0;               ///< Gaussian blur sigma at the reference resolution [px], > 0
  double salt_pepper_fraction = 0.05;   ///< fraction of pixels set to 0 or 255 (half each) after the blur [0, 1]
};

struct MissingImageOptions {
  DegradationEventOptions event;
};

struct ImuNoiseBiasOptions {
  DegradationEventOptions event;
  double accel_noise_std = 0.5;  ///< white noise added to each accelerometer axis, per sample [m/s^2], >= 0
  double gyro_bias = 0.05;       ///< norm of the constant gyro bias added, random direction per event [rad/s], >= 0
};

struct MissingImuOptions {
  DegradationEventOptions event;
};

struct SpatialMisalignmentOptions {
  DegradationEventOptions event;
  double min_angle_deg = 0.0;   ///< smallest rotation angle, random axis [deg], in [0, max_angle_deg]
  double max_angle_deg = 10.0;  ///< largest rotation angle [deg], in [min_angle_deg, 180]
};

struct TemporalMisalignmentOptions {
  DegradationEventOptions event;
  double min_shift_s = 0.01;  ///< smallest |shift| [s], in [0, max_shift_s]
  double max_shift_s = 0.05;  ///< largest |shift| [s]; the sign is random, in [min_shift_s, 10]
};

struct DegradationConfig {
  std::uint64_t seed = 0;       ///< seeds every random choice (see random.h)
  int reference_width = 512;    ///< resolution at which patch sizes and sigma are given [px], > 0
  int reference_height = 256;   ///< [px], > 0
  OcclusionOptions occlusion;
  BlurNoiseOptions blur_noise;
  MissingImageOptions missing_image;
  ImuNoiseBiasOptions imu_noise_bias;
  MissingImuOptions missing_imu;
  SpatialMisalignmentOptions spatial_misalignment;
  TemporalMisalignmentOptions temporal_misalignment;
};

/// Built-in presets: "none"; "vision" (occlusion, blur_noise, missing_image at 10 %
/// each); "all" (the seven kinds at 5 % each). The files config/degradations/
/// vision.yaml and all.yaml hold the same values (a test checks it).
/// Throws InputError (file "preset") for an unknown name.
DegradationConfig degradationPreset(const std::string& name);

/// Reads the YAML form (see config/degradations/README.md). Throws InputError
/// naming file, line and key for unknown keys, wrong types and out-of-range values.
DegradationConfig loadDegradationConfig(const std::filesystem::path& path);
/// Same from text; `source_name` is used as the file name in errors.
DegradationConfig parseDegradationConfig(const std::string& yaml_text, const std::string& source_name);

/// Range checks for a config built in code. Throws InputError (file `source_name`,
/// line 0) naming the offending key.
void validateDegradationConfig(const DegradationConfig& config, const std::string& source_name = "config");

/// The effective configuration as YAML in the form loadDegradationConfig reads.
std::string toYaml(const DegradationConfig& config);

}  // namespace ssf
