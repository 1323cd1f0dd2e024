#include "ssf/evaluation/relative_pose_csv.h"

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "ssf/datasets/csv_reader.h"
#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"

namespace ssf::evaluation {
namespace {

constexpr std::array<std::string_view, 20> kFields = {
    "t_prev_ns", "t_curr_ns", "index",  "tx",     "ty",     "tz",     "rx",
    "ry",        "rz",        "var_tx", "var_ty", "var_tz", "var_rx", "var_ry",
    "var_rz",    "visual_selection", "inertial_selection", "image_missing", "imu_missing", "inference_ms"};

/// A double that may be "nan" (any case).
double numberOrNan(const CsvReader& reader, std::size_t i) {
  const std::string_view text = reader.text(i);
  if (text.size() == 3 && (text[0] == 'n' || text[0] == 'N') && (text[1] == 'a' || text[1] == 'A') &&
      (text[2] == 'n' || text[2] == 'N')) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return reader.number(i, kFields[i]);
}

bool flag(const CsvReader& reader, std::size_t i) {
  const std::int64_t v = reader.int64(i, kFields[i]);
  if (v != 0 && v != 1) reader.fail(kFields[i], "must be 0 or 1, got " + std::to_string(v));
  return v == 1;
}

double selection(const CsvReader& reader, std::size_t i) {
  const double v = numberOrNan(reader, i);
  if (!std::isnan(v) && (v < 0.0 || v > 1.0)) {
    reader.fail(kFields[i], "must lie in [0, 1] or be nan, got " + std::string(reader.text(i)));
  }
  return v;
}

}  // namespace

std::vector<RelativePoseMeasurement> readRelativePoseCsv(const std::filesystem::path& path) {
  CsvReader reader(path.string());
  std::vector<RelativePoseMeasurement> out;
  const std::vector<std::string_view> names(kFields.begin(), kFields.end());
  bool first_line = true;
  while (reader.next()) {
    if (first_line && reader.text(0) == kFields[0]) {  // bare header line
      first_line = false;
      reader.expectFields(names);
      for (std::size_t i = 0; i < kFields.size(); ++i) {
        if (reader.text(i) != kFields[i]) reader.fail(kFields[i], "header column " + std::to_string(i + 1) + " is '" + std::string(reader.text(i)) + "'");
      }
      continue;
    }
    first_line = false;
    reader.expectFields(names);
    RelativePoseMeasurement m;
    m.t_prev_ns = reader.int64(0, kFields[0]);
    m.t_curr_ns = reader.int64(1, kFields[1]);
    if (m.t_curr_ns <= m.t_prev_ns) reader.fail(kFields[1], "must be later than t_prev_ns");
    const std::int64_t index = reader.int64(2, kFields[2]);
    if (index < 0) reader.fail(kFields[2], "must be >= 0");
    m.index = static_cast<std::size_t>(index);
    Eigen::Vector3d t, phi;
    for (int k = 0; k < 3; ++k) t[k] = reader.number(3 + k, kFields[3 + k]);
    for (int k = 0; k < 3; ++k) phi[k] = reader.number(6 + k, kFields[6 + k]);
    m.T_prev_curr = SE3(so3::expQuat(phi), t);
    for (int k = 0; k < 6; ++k) {
      m.variance[k] = numberOrNan(reader, 9 + k);
      if (m.variance[k] < 0.0) reader.fail(kFields[9 + k], "must be >= 0 or nan");
    }
    m.visual_selection = selection(reader, 15);
    m.inertial_selection = selection(reader, 16);
    m.image_missing = flag(reader, 17);
    m.imu_missing = flag(reader, 18);
    m.inference_ms = numberOrNan(reader, 19);
    out.push_back(m);
  }
  return out;
}

}  // namespace ssf::evaluation
