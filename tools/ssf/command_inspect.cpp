// `ssf inspect DATASET [--decode]`: what a dataset holds before anything is run on it —
// stream counts, durations, rates, gaps and dropped samples, calibration, ground-truth
// coverage; with --decode also every image opened (unreadable or mis-sized ones listed,
// exit 2 when there is any; blank ones counted).
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "inspect_decode.h"
#include "progress.h"
#include "ssf/datasets/dataset.h"
#include "ssf/datasets/sequence_stats.h"

namespace ssf::cli {
namespace {

struct InspectOptions {
  std::string dataset;      ///< dataset folder (EuRoC ASL or KITTI raw)
  bool json = false;        ///< print JSON instead of text
  bool decode = false;      ///< open every image (slow: one decode per frame)
  double gap_factor = 1.5;  ///< interval > gap_factor x median period counts as a gap [-]
};

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

std::string formatList(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(10);
  out << "[";
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  return out.str() + "]";
}

void printStream(std::ostream& out, const StreamStats& s, const char* unit) {
  out << "  " << s.name << ": " << s.count << " " << unit;
  if (s.count > 0) {
    out << " from t = " << s.first_ns << " ns over " << format("%.3f", s.duration_s) << " s at "
        << format("%.2f", s.median_rate_hz) << " Hz (median period " << format("%.3f", s.median_period_s * 1e3)
        << " ms)";
  }
  out << "\n    gaps " << s.gap_count;
  if (s.gap_count > 0) out << " (largest " << format("%.3f", s.largest_gap_s) << " s)";
  out << ", dropped samples (estimate) " << s.dropped_estimate << ", duplicates " << s.duplicate_count << "\n";
}

void printTransform(std::ostream& out, const char* name, const SE3& T) {
  const Eigen::Matrix4d M = T.matrix();
  out << "    " << name << " =";
  for (int r = 0; r < 3; ++r) {
    out << (r ? "\n            " : " ") << "[";
    for (int c = 0; c < 4; ++c) out << (c ? " " : "") << format("% .9f", M(r, c));
    out << "]";
  }
  out << "\n";
}

void printText(std::ostream& out, const std::string& path, DatasetKind kind, const Sequence& sequence,
               const SequenceStats& stats) {
  out << "dataset " << sequence.name << " (" << toString(kind) << ") at " << path << "\n";
  out << "streams\n";
  for (const StreamStats& camera : stats.cameras) printStream(out, camera, "frames");
  printStream(out, stats.imu, "samples");
  if (stats.ground_truth) {
    printStream(out, *stats.ground_truth, "states");
  } else {
    out << "  ground truth: none\n";
  }

  out << "calibration\n";
  for (const CameraStream& camera : sequence.cameras) {
    const CameraCalibration& c = camera.calibration;
    const CameraIntrinsics& k = c.intrinsics;
    out << "  " << c.name << ": pinhole " << k.width << "x" << k.height << " px, fx " << k.fx << " fy " << k.fy
        << " cx " << k.cx << " cy " << k.cy << " px, nominal rate " << c.rate_hz << " Hz\n"
        << "    distortion " << toString(k.distortion) << " " << formatList(k.coeffs) << "\n";
    printTransform(out, "T_B_C", c.T_B_C);
    out << "    time offset td " << c.time_offset_ns << " ns (t_imu = t_cam + td)\n";
  }
  const ImuCalibration& imu = sequence.imu_calibration;
  out << "  " << imu.name << ": nominal rate " << imu.noise.rate_hz << " Hz\n"
      << "    gyroscope noise density " << imu.noise.gyro_noise_density << " rad/s/sqrt(Hz), random walk "
      << imu.noise.gyro_random_walk << " rad/s^2/sqrt(Hz)\n"
      << "    accelerometer noise density " << imu.noise.accel_noise_density << " m/s^2/sqrt(Hz), random walk "
      << imu.noise.accel_random_walk << " m/s^3/sqrt(Hz)\n";
  printTransform(out, "T_B_I", imu.T_B_I);

  out << "ground-truth coverage\n";
  if (stats.coverage.empty()) out << "  none (no ground truth)\n";
  for (const Coverage& c : stats.coverage) {
    out << "  " << c.stream << ": " << format("%.1f", 100.0 * c.fraction) << " % of " << format("%.3f", c.range_s)
        << " s (uncovered " << format("%.3f", c.uncovered_start_s) << " s at the start, "
        << format("%.3f", c.uncovered_end_s) << " s at the end)\n";
  }
}

nlohmann::json streamJson(const StreamStats& s) {
  return {{"name", s.name},
          {"count", s.count},
          {"first_ns", s.first_ns},
          {"last_ns", s.last_ns},
          {"duration_s", s.duration_s},
          {"median_period_s", s.median_period_s},
          {"median_rate_hz", s.median_rate_hz},
          {"gap_count", s.gap_count},
          {"largest_gap_s", s.largest_gap_s},
          {"dropped_estimate", s.dropped_estimate},
          {"duplicate_count", s.duplicate_count}};
}

nlohmann::json transformJson(const SE3& T) {
  const Eigen::Matrix4d M = T.matrix();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
  return rows;
}

nlohmann::json toJson(const std::string& path, DatasetKind kind, const Sequence& sequence,
                      const SequenceStats& stats) {
  nlohmann::json j;
  j["dataset"] = {{"name", sequence.name}, {"kind", toString(kind)}, {"path", path}};
  j["cameras"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sequence.cameras.size(); ++i) {
    const CameraCalibration& c = sequence.cameras[i].calibration;
    const CameraIntrinsics& k = c.intrinsics;
    j["cameras"].push_back({{"stream", streamJson(stats.cameras[i])},
                            {"calibration",
                             {{"width", k.width},
                              {"height", k.height},
                              {"fx", k.fx},
                              {"fy", k.fy},
                              {"cx", k.cx},
                              {"cy", k.cy},
                              {"distortion_model", toString(k.distortion)},
                              {"distortion_coefficients", k.coeffs},
                              {"rate_hz", c.rate_hz},
                              {"T_B_C", transformJson(c.T_B_C)},
                              {"time_offset_ns", c.time_offset_ns}}}});
  }
  const ImuNoise& noise = sequence.imu_calibration.noise;
  j["imu"] = {{"stream", streamJson(stats.imu)},
              {"calibration",
               {{"rate_hz", noise.rate_hz},
                {"gyroscope_noise_density", noise.gyro_noise_density},
                {"gyroscope_random_walk", noise.gyro_random_walk},
                {"accelerometer_noise_density", noise.accel_noise_density},
                {"accelerometer_random_walk", noise.accel_random_walk},
                {"T_B_I", transformJson(sequence.imu_calibration.T_B_I)}}}};
  j["ground_truth"] = stats.ground_truth ? streamJson(*stats.ground_truth) : nlohmann::json(nullptr);
  j["coverage"] = nlohmann::json::array();
  for (const Coverage& c : stats.coverage) {
    j["coverage"].push_back({{"stream", c.stream},
                             {"range_s", c.range_s},
                             {"covered_s", c.covered_s},
                             {"fraction", c.fraction},
                             {"uncovered_start_s", c.uncovered_start_s},
                             {"uncovered_end_s", c.uncovered_end_s}});
  }
  return j;
}

constexpr std::size_t kProblemsListed = 20;  // the rest are counted, not listed

nlohmann::json decodeJson(const DecodeReport& report) {
  return {{"images", report.images}, {"textureless", report.textureless}, {"problems", report.problems}};
}

void printDecode(std::ostream& out, const DecodeReport& report) {
  out << "images\n  decoded " << report.images << ": " << report.problems.size() << " unreadable or mis-sized, "
      << report.textureless << " blank (no usable texture)\n";
  for (std::size_t i = 0; i < report.problems.size() && i < kProblemsListed; ++i) {
    out << "  " << report.problems[i] << "\n";
  }
  if (report.problems.size() > kProblemsListed) out << "  ... and " << report.problems.size() - kProblemsListed << " more\n";
}

int runInspect(const InspectOptions& options) {
  const Sequence sequence = readDataset(options.dataset);
  const DatasetKind kind = detectDataset(options.dataset).value_or(DatasetKind::kEurocAsl);
  SequenceStatsOptions stats_options;
  stats_options.gap_factor = options.gap_factor;
  const SequenceStats stats = computeSequenceStats(sequence, stats_options);
  DecodeReport decoded;
  if (options.decode) {
    ProgressPrinter progress("decode");
    decoded = decodeAllImages(sequence, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  }
  if (options.json) {
    nlohmann::json j = toJson(options.dataset, kind, sequence, stats);
    if (options.decode) j["decode"] = decodeJson(decoded);
    std::cout << j.dump(2) << "\n";
  } else {
    printText(std::cout, options.dataset, kind, sequence, stats);
    if (options.decode) printDecode(std::cout, decoded);
  }
  if (!decoded.problems.empty()) {
    std::cerr << "ssf inspect: error: " << decoded.problems.size() << " of " << decoded.images
              << " images are unreadable or not the calibrated size (first: " << decoded.problems.front() << ")\n";
    return 2;
  }
  if (decoded.textureless > 0) {
    std::cerr << "ssf inspect: warning: " << decoded.textureless << " of " << decoded.images
              << " images have no usable texture (blank or constant)\n";
  }
  return 0;
}

}  // namespace

Command registerInspect(CLI::App& app) {
  auto options = std::make_shared<InspectOptions>();
  CLI::App* sub = app.add_subcommand("inspect", "Summarise a dataset: streams, rates, gaps, calibration, ground truth");
  sub->add_option("dataset", options->dataset, "dataset folder (EuRoC ASL or KITTI raw)")->required();
  sub->add_flag("--json", options->json, "print JSON instead of text");
  sub->add_flag("--decode", options->decode,
                "open every image: list unreadable or mis-sized ones (exit 2 if any), count blank ones");
  sub->add_option("--gap-factor", options->gap_factor, "interval > factor x median period counts as a gap")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  return {sub, [options] { return runInspect(*options); }};
}

}  // namespace ssf::cli
