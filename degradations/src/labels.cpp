#include "ssf/degradations/labels.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <string_view>

#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/csv_reader.h"

namespace ssf {
namespace {

constexpr std::array<std::pair<DegradationKind, std::string_view>, kDegradationKindCount> kNames = {{
    {DegradationKind::kOcclusion, "occlusion"},
    {DegradationKind::kBlurNoise, "blur_noise"},
    {DegradationKind::kMissingImage, "missing_image"},
    {DegradationKind::kImuNoiseBias, "imu_noise_bias"},
    {DegradationKind::kMissingImu, "missing_imu"},
    {DegradationKind::kSpatialMisalignment, "spatial_misalignment"},
    {DegradationKind::kTemporalMisalignment, "temporal_misalignment"},
}};

// Shortest text that reads back to the same double.
std::string formatNumber(double value) {
  std::array<char, 64> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), ec == std::errc() ? end : buffer.data());
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

}  // namespace

std::string toString(DegradationKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return std::string(name);
  }
  return "unknown";
}

std::optional<DegradationKind> degradationKindFromString(const std::string& name) {
  for (const auto& [k, n] : kNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

const std::vector<DegradationKind>& allDegradationKinds() {
  static const std::vector<DegradationKind> kinds = [] {
    std::vector<DegradationKind> all;
    for (const auto& entry : kNames) all.push_back(entry.first);
    return all;
  }();
  return kinds;
}

bool FrameLabel::has(DegradationKind kind) const { return find(kind) != nullptr; }

const AppliedDegradation* FrameLabel::find(DegradationKind kind) const {
  for (const auto& entry : applied) {
    if (entry.kind == kind) return &entry;
  }
  return nullptr;
}

void writeLabelsCsv(const std::vector<FrameLabel>& labels, const std::filesystem::path& path) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "#timestamp [ns],frame_index,kinds,parameters\n";
    for (const FrameLabel& label : labels) {
      out << label.t_ns << ',' << label.frame_index << ',';
      if (label.applied.empty()) out << "none";
      for (std::size_t i = 0; i < label.applied.size(); ++i) {
        out << (i > 0 ? "|" : "") << toString(label.applied[i].kind);
      }
      out << ',';
      bool first = true;
      for (const auto& entry : label.applied) {
        for (const auto& [key, value] : entry.parameters) {
          out << (first ? "" : ";") << toString(entry.kind) << '.' << key << '=' << formatNumber(value);
          first = false;
        }
      }
      out << '\n';
    }
  });
}

std::vector<FrameLabel> readLabelsCsv(const std::filesystem::path& path) {
  CsvReader reader(path.string());
  std::vector<FrameLabel> labels;
  while (reader.next()) {
    reader.expectFields({"timestamp", "frame_index", "kinds", "parameters"});
    FrameLabel label;
    label.t_ns = reader.int64(0, "timestamp");
    const std::int64_t index = reader.int64(1, "frame_index");
    if (index < 0) reader.fail("frame_index", "must be >= 0");
    label.frame_index = static_cast<std::size_t>(index);

    const std::string_view kinds = reader.text(2);
    if (kinds != "none") {
      for (const std::string_view name : split(kinds, '|')) {
        const auto kind = degradationKindFromString(std::string(name));
        if (!kind) reader.fail("kinds", "unknown degradation '" + std::string(name) + "'");
        if (label.has(*kind)) reader.fail("kinds", "'" + std::string(name) + "' listed twice");
        label.applied.push_back({*kind, {}});
      }
    }

    const std::string_view parameters = reader.text(3);
    if (!parameters.empty()) {
      for (const std::string_view item : split(parameters, ';')) {
        const std::size_t dot = item.find('.');
        const std::size_t equals = item.find('=');
        if (dot == std::string_view::npos || equals == std::string_view::npos || equals < dot + 2) {
          reader.fail("parameters", "'" + std::string(item) + "' is not kind.key=value");
        }
        const std::string kind_name(item.substr(0, dot));
        const auto kind = degradationKindFromString(kind_name);
        auto it = std::find_if(label.applied.begin(), label.applied.end(),
                               [&](const AppliedDegradation& a) { return kind && a.kind == *kind; });
        if (it == label.applied.end()) {
          reader.fail("parameters", "'" + kind_name + "' is not among this row's kinds");
        }
        const std::string_view text = item.substr(equals + 1);
        double value = 0.0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
          reader.fail("parameters", "'" + std::string(text) + "' is not a finite number");
        }
        it->parameters[std::string(item.substr(dot + 1, equals - dot - 1))] = value;
      }
    }
    if (!labels.empty() && label.t_ns <= labels.back().t_ns) reader.fail("timestamp", "not increasing");
    labels.push_back(std::move(label));
  }
  return labels;
}

}  // namespace ssf
