#pragma once
// In-memory inputs for the experiment tests: a sequence with camera frames and
// straight-line ground truth (nothing rendered, no images), prepared as a dataset, and
// the independent FNV-1a 64 the cache keys are checked against.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ssf/experiment/datasets.h"

namespace ssf::experiment::test {

inline constexpr TimestampNs kStartNs = 1'000'000'000;  ///< first frame at t = 1 s
inline constexpr TimestampNs kFrameNs = 100'000'000;    ///< 10 Hz camera
inline constexpr TimestampNs kTruthNs = 10'000'000;     ///< 100 Hz ground truth

/// `frames` camera frames every 0.1 s from t = 1 s (td = 0); ground truth every 0.01 s
/// over the same span, moving along +x at `speed` m/s without turning.
inline std::shared_ptr<Sequence> straightLine(std::size_t frames, double speed = 1.0) {
  auto sequence = std::make_shared<Sequence>();
  sequence->name = "straight";
  CameraStream camera;
  for (std::size_t i = 0; i < frames; ++i) camera.frames.push_back({kStartNs + static_cast<TimestampNs>(i) * kFrameNs, ""});
  sequence->cameras.push_back(camera);
  const TimestampNs end = camera.frames.back().t_ns;
  for (TimestampNs t = kStartNs; t <= end; t += kTruthNs) {
    GroundTruthState g;
    g.t_ns = t;
    g.T_W_B = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(speed * nsToSeconds(t - kStartNs), 0.0, 0.0));
    sequence->ground_truth.push_back(g);
  }
  return sequence;
}

inline PreparedDataset preparedDataset(const std::string& key, std::size_t frames) {
  PreparedDataset p;
  p.folder = "/synthetic/" + key;
  p.key = key;
  p.sequence = straightLine(frames);
  return p;
}

/// FNV-1a 64 of the bytes of `text`, as 16 hex digits.
inline std::string fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(h));
  return out;
}

/// What StableHash::add(piece) for each piece should give: every piece as "<length>:<piece>".
inline std::string lengthPrefixedHash(const std::vector<std::string>& pieces) {
  std::string bytes;
  for (const std::string& p : pieces) bytes += std::to_string(p.size()) + ":" + p;
  return fnv1a64(bytes);
}

}  // namespace ssf::experiment::test
