#include "ssf/datasets/trajectory.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>

#include <Eigen/Geometry>

#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/csv_reader.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

constexpr TimestampNs kKittiDefaultPeriodNs = 100'000'000;  // 10 Hz when no times file

// Shortest text that parses back to the same double.
void writeDouble(std::ostream& out, double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.write(buffer, result.ptr - buffer);
}

TimestampNs readSecondsField(const CsvReader& reader, std::size_t i, std::string_view name) {
  const std::string_view text = reader.text(i);
  const auto t_ns = parseSecondsAsNs(text);
  if (!t_ns) reader.fail(name, "'" + std::string(text) + "' is not a time in seconds (or is out of range)");
  return *t_ns;
}

void requireIncreasing(const CsvReader& reader, std::string_view field, bool has_previous, TimestampNs previous,
                       TimestampNs current) {
  if (!has_previous || current > previous) return;
  reader.fail(field, std::string(current == previous ? "duplicate" : "non-increasing") + " timestamp " +
                         std::to_string(current) + " ns after " + std::to_string(previous) + " ns");
}

// Quaternion from its four fields; normalized when it is unit to within the tolerance.
Eigen::Quaterniond readUnitQuaternion(const CsvReader& reader, double w, double x, double y, double z,
                                      std::string_view field) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
    reader.fail(field, "quaternion norm " + std::to_string(norm) + " is not 1 (tolerance " +
                           std::to_string(kQuaternionNormTolerance) + ")");
  }
  return q.normalized();
}

Trajectory readTum(const std::filesystem::path& path) {
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  Trajectory trajectory;
  while (reader.next()) {
    reader.expectFields({"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"});
    StampedPose pose;
    pose.t_ns = readSecondsField(reader, 0, "timestamp");
    requireIncreasing(reader, "timestamp", !trajectory.empty(), trajectory.empty() ? 0 : trajectory.back().t_ns,
                      pose.t_ns);
    const Eigen::Vector3d t(reader.number(1, "tx"), reader.number(2, "ty"), reader.number(3, "tz"));
    const double qx = reader.number(4, "qx"), qy = reader.number(5, "qy"), qz = reader.number(6, "qz");
    const double qw = reader.number(7, "qw");
    pose.T_W_B = SE3(readUnitQuaternion(reader, qw, qx, qy, qz, "qx qy qz qw"), t);
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory readEurocCsv(const std::filesystem::path& path) {
  CsvReader reader(path.string(), CsvReader::Separator::kComma);
  Trajectory trajectory;
  while (reader.next()) {
    reader.expectAtLeast(8, "timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z");
    StampedPose pose;
    pose.t_ns = reader.int64(0, "timestamp");
    requireIncreasing(reader, "timestamp", !trajectory.empty(), trajectory.empty() ? 0 : trajectory.back().t_ns,
                      pose.t_ns);
    const Eigen::Vector3d t(reader.number(1, "p_x"), reader.number(2, "p_y"), reader.number(3, "p_z"));
    const double qw = reader.number(4, "q_w"), qx = reader.number(5, "q_x"), qy = reader.number(6, "q_y");
    const double qz = reader.number(7, "q_z");
    pose.T_W_B = SE3(readUnitQuaternion(reader, qw, qx, qy, qz, "q_w q_x q_y q_z"), t);
    trajectory.push_back(pose);
  }
  return trajectory;
}

struct KittiTimes {
  std::vector<TimestampNs> t_ns;
  std::vector<std::int64_t> lines;  // line of each time in its file, for messages
};

KittiTimes readKittiTimes(const std::filesystem::path& path) {
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  KittiTimes times;
  while (reader.next()) {
    reader.expectFields({"time"});
    const TimestampNs t_ns = readSecondsField(reader, 0, "time");
    requireIncreasing(reader, "time", !times.t_ns.empty(), times.t_ns.empty() ? 0 : times.t_ns.back(), t_ns);
    times.t_ns.push_back(t_ns);
    times.lines.push_back(reader.lineNumber());
  }
  return times;
}

Trajectory readKitti(const std::filesystem::path& path, const std::optional<std::filesystem::path>& times_path) {
  KittiTimes times;
  if (times_path) times = readKittiTimes(*times_path);

  static const std::vector<std::string_view> kNames = {"r11", "r12", "r13", "t1", "r21", "r22",
                                                       "r23", "t2",  "r31", "r32", "r33", "t3"};
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  Trajectory trajectory;
  while (reader.next()) {
    reader.expectFields(kNames);
    Eigen::Matrix<double, 3, 4> T;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) T(r, c) = reader.number(4 * r + c, kNames[4 * r + c]);
    }
    const Eigen::Matrix3d R = T.leftCols<3>();
    const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orthonormality <= kQuaternionNormTolerance) || R.determinant() <= 0.0) {
      reader.fail("r11..r33", "rotation block is not a rotation (max |R^T R - I| = " + std::to_string(orthonormality) +
                                  ", det = " + std::to_string(R.determinant()) + ")");
    }
    const std::size_t index = trajectory.size();
    StampedPose pose;
    if (times_path) {
      if (index >= times.t_ns.size()) {
        reader.fail("", "more poses than times in " + times_path->string() + " (" +
                            std::to_string(times.t_ns.size()) + ")");
      }
      pose.t_ns = times.t_ns[index];
    } else {
      pose.t_ns = static_cast<TimestampNs>(index) * kKittiDefaultPeriodNs;
    }
    pose.T_W_B = SE3::fromMatrix3x4(T);
    trajectory.push_back(pose);
  }
  if (times_path && times.t_ns.size() > trajectory.size()) {
    throw InputError(times_path->string(), times.lines[trajectory.size()], "time",
                     std::to_string(times.t_ns.size()) + " times for " + std::to_string(trajectory.size()) +
                         " poses in " + path.string());
  }
  return trajectory;
}

void writeTum(const Trajectory& trajectory, std::ostream& out) {
  out << "# timestamp[s] tx ty tz qx qy qz qw\n";
  for (const StampedPose& pose : trajectory) {
    const Eigen::Quaterniond& q = pose.T_W_B.rotation();
    const Eigen::Vector3d& t = pose.T_W_B.translation();
    out << formatNsAsSeconds(pose.t_ns);
    for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      out << ' ';
      writeDouble(out, v);
    }
    out << '\n';
  }
}

void writeKitti(const Trajectory& trajectory, std::ostream& out) {
  for (const StampedPose& pose : trajectory) {
    const Eigen::Matrix<double, 3, 4> T = pose.T_W_B.matrix3x4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (r + c > 0) out << ' ';
        writeDouble(out, T(r, c));
      }
    }
    out << '\n';
  }
}

void writeEurocCsv(const Trajectory& trajectory, std::ostream& out) {
  out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";
  for (const StampedPose& pose : trajectory) {
    const Eigen::Quaterniond& q = pose.T_W_B.rotation();
    const Eigen::Vector3d& t = pose.T_W_B.translation();
    out << pose.t_ns;
    for (const double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) {
      out << ',';
      writeDouble(out, v);
    }
    out << '\n';
  }
}

/// A diverged estimate must fail loudly, never reach a file as "nan" rows.
void requireFinitePoses(const Trajectory& trajectory, const std::filesystem::path& path) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const SE3& T = trajectory[i].T_W_B;
    if (T.translation().allFinite() && T.rotation().coeffs().allFinite()) continue;
    throw InputError(path.string(), 0, "",
                     "not written: pose " + std::to_string(i + 1) + " of " + std::to_string(trajectory.size()) +
                         " (t = " + formatNsAsSeconds(trajectory[i].t_ns) +
                         " s) is not finite; the estimate diverged");
  }
}

}  // namespace

std::string toString(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum: return "tum";
    case TrajectoryFormat::kKitti: return "kitti";
    case TrajectoryFormat::kEurocCsv: return "euroc";
  }
  return "unknown";
}

std::optional<TrajectoryFormat> trajectoryFormatFromString(const std::string& name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEurocCsv;
  return std::nullopt;
}

TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& path) {
  if (path.extension() == ".csv") return TrajectoryFormat::kEurocCsv;
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  if (!reader.next()) throw InputError(path.string(), 0, "", "no data lines: cannot tell the trajectory format");
  if (reader.text(0).find(',') != std::string_view::npos) return TrajectoryFormat::kEurocCsv;
  if (reader.fieldCount() == 12) return TrajectoryFormat::kKitti;
  if (reader.fieldCount() == 8) return TrajectoryFormat::kTum;
  reader.fail("", "cannot tell the trajectory format: " + std::to_string(reader.fieldCount()) +
                      " fields (TUM has 8, KITTI 12; EuRoC CSV is comma separated)");
}

Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          const std::optional<std::filesystem::path>& kitti_times) {
  Trajectory trajectory;
  switch (format) {
    case TrajectoryFormat::kTum: trajectory = readTum(path); break;
    case TrajectoryFormat::kKitti: trajectory = readKitti(path, kitti_times); break;
    case TrajectoryFormat::kEurocCsv: trajectory = readEurocCsv(path); break;
  }
  if (trajectory.empty()) throw InputError(path.string(), 0, "", "no poses in " + toString(format) + " trajectory");
  return trajectory;
}

void writeTrajectory(const Trajectory& trajectory, const std::filesystem::path& path, TrajectoryFormat format,
                     const std::optional<std::filesystem::path>& kitti_times_out) {
  requireFinitePoses(trajectory, path);
  switch (format) {
    case TrajectoryFormat::kTum: writeFileAtomically(path, [&](std::ostream& out) { writeTum(trajectory, out); }); break;
    case TrajectoryFormat::kKitti: writeFileAtomically(path, [&](std::ostream& out) { writeKitti(trajectory, out); }); break;
    case TrajectoryFormat::kEurocCsv:
      writeFileAtomically(path, [&](std::ostream& out) { writeEurocCsv(trajectory, out); });
      break;
  }
  if (format == TrajectoryFormat::kKitti && kitti_times_out) {
    writeFileAtomically(*kitti_times_out, [&](std::ostream& out) {
      for (const StampedPose& pose : trajectory) out << formatNsAsSeconds(pose.t_ns) << '\n';
    });
  }
}

}  // namespace ssf
