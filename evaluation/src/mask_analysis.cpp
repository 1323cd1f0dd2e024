#include "ssf/evaluation/mask_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "ssf/datasets/atomic_output.h"
#include "ssf/core/so3.h"

namespace ssf::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// Index of the label nearest `t` within the tolerance; labels sorted by time.
std::optional<std::size_t> nearestLabel(const std::vector<FrameLabel>& labels, TimestampNs t, TimestampNs tolerance) {
  const auto later = std::lower_bound(labels.begin(), labels.end(), t,
                                      [](const FrameLabel& l, TimestampNs time) { return l.t_ns < time; });
  std::optional<std::size_t> best;
  TimestampNs best_dt = tolerance + 1;
  if (later != labels.end() && later->t_ns - t < best_dt) {
    best = static_cast<std::size_t>(later - labels.begin());
    best_dt = later->t_ns - t;
  }
  if (later != labels.begin() && t - std::prev(later)->t_ns < best_dt) {
    best = static_cast<std::size_t>(std::prev(later) - labels.begin());
  }
  return best;
}

void put(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
  } else {
    out << v;
  }
}

std::string groupsOf(DegradationMask mask) {
  if (mask == kUnlabelled) return "unlabelled";
  if (mask == 0) return "clean";
  std::string s;
  for (std::size_t k = 0; k < kDegradationKindCount; ++k) {
    const auto kind = static_cast<DegradationKind>(k);
    if (!(mask & (1u << static_cast<unsigned>(kind)))) continue;
    if (!s.empty()) s += '|';
    s += degradationName(kind);
  }
  return s;
}

void writeRatesHeader(std::ostream& out) {
  out << "pairs,visual_count,visual_selection,inertial_count,inertial_selection\n";
}

void writeRates(std::ostream& out, const SelectionRates& r) {
  out << r.pairs << ',' << r.visual_count << ',';
  put(out, r.visual_mean);
  out << ',' << r.inertial_count << ',';
  put(out, r.inertial_mean);
  out << '\n';
}

void writeBins(const std::vector<SpeedBinSelection>& bins, const std::filesystem::path& path, const char* unit) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out.precision(9);
    out << "lower_" << unit << ",upper_" << unit << ",";
    writeRatesHeader(out);
    for (const auto& b : bins) {
      out << b.lower << ',' << b.upper << ',';
      writeRates(out, b.rates);
    }
  });
}

}  // namespace

SelectionRates selectionRates(const std::vector<RelativePoseMeasurement>& measurements,
                              const std::vector<std::size_t>& indices) {
  SelectionRates r;
  double visual_sum = 0.0, inertial_sum = 0.0;
  for (const std::size_t i : indices) {
    const RelativePoseMeasurement& m = measurements.at(i);
    ++r.pairs;
    if (!std::isnan(m.visual_selection)) {
      ++r.visual_count;
      visual_sum += m.visual_selection;
    }
    if (!std::isnan(m.inertial_selection)) {
      ++r.inertial_count;
      inertial_sum += m.inertial_selection;
    }
  }
  r.visual_mean = r.visual_count > 0 ? visual_sum / static_cast<double>(r.visual_count) : kNaN;
  r.inertial_mean = r.inertial_count > 0 ? inertial_sum / static_cast<double>(r.inertial_count) : kNaN;
  return r;
}

std::vector<DegradationMask> pairDegradationMasks(const std::vector<FrameLabel>& labels,
                                                  const std::vector<RelativePoseMeasurement>& measurements,
                                                  TimestampNs tolerance_ns) {
  std::vector<DegradationMask> frame_masks;
  frame_masks.reserve(labels.size());
  for (const FrameLabel& l : labels) frame_masks.push_back(maskOf(l));
  std::vector<DegradationMask> masks(measurements.size(), kUnlabelled);
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    const auto curr = nearestLabel(labels, measurements[i].t_curr_ns, tolerance_ns);
    if (!curr) continue;
    const auto prev = nearestLabel(labels, measurements[i].t_prev_ns, tolerance_ns);
    masks[i] = prev && *prev < *curr ? spanMask(frame_masks, *prev, *curr) : frame_masks[*curr];
  }
  return masks;
}

std::vector<PairMotion> pairMotions(const Trajectory& ground_truth,
                                    const std::vector<RelativePoseMeasurement>& measurements,
                                    const AssociationOptions& options) {
  // Associate every distinct frame stamp once (identity "estimate" poses at those stamps).
  std::vector<TimestampNs> stamps;
  for (const auto& m : measurements) {
    stamps.push_back(m.t_prev_ns);
    stamps.push_back(m.t_curr_ns);
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  std::vector<PairMotion> motions(measurements.size(), PairMotion{kNaN, kNaN});
  if (stamps.size() < 2) return motions;
  Trajectory queries;
  for (TimestampNs t : stamps) queries.push_back({t, SE3()});
  const Association a = associate(ground_truth, queries, options, {"ground truth"}, {"measurement stamps"});
  std::vector<std::optional<SE3>> pose_at(stamps.size());
  for (std::size_t k = 0; k < a.size(); ++k) pose_at[a.est_index[k]] = a.T_W_B_gt[k];
  auto poseAt = [&](TimestampNs t) -> const std::optional<SE3>& {
    return pose_at[static_cast<std::size_t>(std::lower_bound(stamps.begin(), stamps.end(), t) - stamps.begin())];
  };
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    const auto& prev = poseAt(measurements[i].t_prev_ns);
    const auto& curr = poseAt(measurements[i].t_curr_ns);
    if (!prev || !curr) continue;
    const double dt = nsToSeconds(measurements[i].t_curr_ns - measurements[i].t_prev_ns);
    const SE3 delta = prev->inverse() * *curr;
    motions[i].angular_speed_deg_s = so3::log(delta.rotation()).norm() / dt * kRadToDeg;
    motions[i].linear_speed_m_s = delta.translation().norm() / dt;
  }
  return motions;
}

std::vector<SpeedBinSelection> selectionBySpeed(const std::vector<RelativePoseMeasurement>& measurements,
                                                const std::vector<double>& values, const SpeedBinning& binning) {
  if (values.size() != measurements.size()) throw std::invalid_argument("selectionBySpeed: one value per measurement");
  if (binning.bin_count < 1) throw std::invalid_argument("SpeedBinning: bin_count must be >= 1");
  if (!(binning.bin_width >= 0.0)) throw std::invalid_argument("SpeedBinning: bin_width must be >= 0");
  double max_value = 0.0;
  bool any = false;
  for (double v : values) {
    if (std::isnan(v)) continue;
    if (v < 0.0) throw std::invalid_argument("selectionBySpeed: speeds must be >= 0");
    any = true;
    max_value = std::max(max_value, v);
  }
  if (!any) return {};
  double width = binning.bin_width;
  std::size_t count = static_cast<std::size_t>(binning.bin_count);
  if (width > 0.0) {
    count = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(max_value / width)) + 1);
  } else {
    width = max_value > 0.0 ? max_value / static_cast<double>(count) : 1.0;
  }
  std::vector<std::vector<std::size_t>> members(count);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) continue;
    const auto bin = std::min(count - 1, static_cast<std::size_t>(std::floor(values[i] / width)));
    members[bin].push_back(i);
  }
  std::vector<SpeedBinSelection> bins(count);
  for (std::size_t b = 0; b < count; ++b) {
    bins[b].lower = static_cast<double>(b) * width;
    bins[b].upper = static_cast<double>(b + 1) * width;
    bins[b].rates = selectionRates(measurements, members[b]);
  }
  return bins;
}

MaskAnalysis analyzeMasks(std::vector<RelativePoseMeasurement> measurements, const std::vector<FrameLabel>& labels,
                          const Trajectory& ground_truth, const MaskAnalysisOptions& options) {
  MaskAnalysis a;
  a.measurements = std::move(measurements);
  const auto& ms = a.measurements;
  a.masks = labels.empty() ? std::vector<DegradationMask>(ms.size(), kUnlabelled)
                           : pairDegradationMasks(labels, ms, options.label_tolerance_ns);
  a.motions = pairMotions(ground_truth, ms, options.association);

  std::vector<std::size_t> all(ms.size());
  for (std::size_t i = 0; i < ms.size(); ++i) all[i] = i;
  a.by_label.push_back({"all", selectionRates(ms, all)});
  if (!labels.empty()) {
    auto add = [&](const std::string& name, auto&& member) {
      std::vector<std::size_t> indices;
      for (std::size_t i = 0; i < ms.size(); ++i) {
        if (member(a.masks[i])) indices.push_back(i);
      }
      if (!indices.empty()) a.by_label.push_back({name, selectionRates(ms, indices)});
    };
    add("clean", [](DegradationMask m) { return m == 0; });
    // Declaration order, without calling into ssf::degradations (the split needs its header only).
    for (std::size_t k = 0; k < kDegradationKindCount; ++k) {
      const auto kind = static_cast<DegradationKind>(k);
      const DegradationMask bit = 1u << static_cast<unsigned>(kind);
      add(degradationName(kind), [bit](DegradationMask m) { return m != kUnlabelled && (m & bit) != 0; });
    }
    add("unlabelled", [](DegradationMask m) { return m == kUnlabelled; });
  }

  std::vector<double> angular, linear;
  for (const PairMotion& motion : a.motions) {
    angular.push_back(motion.angular_speed_deg_s);
    linear.push_back(motion.linear_speed_m_s);
    if (std::isnan(motion.angular_speed_deg_s)) ++a.pairs_without_ground_truth;
  }
  a.by_angular_speed = selectionBySpeed(ms, angular, options.angular);
  a.by_linear_speed = selectionBySpeed(ms, linear, options.linear);
  return a;
}

void writeMaskAnalysisCsv(const MaskAnalysis& analysis, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeFileAtomically(dir / "selection_by_label.csv", [&](std::ostream& out) {
    out.precision(9);
    out << "group,";
    writeRatesHeader(out);
    for (const auto& g : analysis.by_label) {
      out << g.group << ',';
      writeRates(out, g.rates);
    }
  });
  writeBins(analysis.by_angular_speed, dir / "selection_by_angular_speed.csv", "deg_s");
  writeBins(analysis.by_linear_speed, dir / "selection_by_linear_speed.csv", "m_s");
  writeFileAtomically(dir / "pairs.csv", [&](std::ostream& out) {
    out.precision(9);
    out << "t_prev_ns,t_curr_ns,index,angular_speed_deg_s,linear_speed_m_s,labels,visual_selection,"
           "inertial_selection,image_missing,imu_missing\n";
    for (std::size_t i = 0; i < analysis.measurements.size(); ++i) {
      const auto& m = analysis.measurements[i];
      out << m.t_prev_ns << ',' << m.t_curr_ns << ',' << m.index << ',';
      put(out, analysis.motions[i].angular_speed_deg_s);
      out << ',';
      put(out, analysis.motions[i].linear_speed_m_s);
      out << ',' << groupsOf(analysis.masks[i]) << ',';
      put(out, m.visual_selection);
      out << ',';
      put(out, m.inertial_selection);
      out << ',' << (m.image_missing ? 1 : 0) << ',' << (m.imu_missing ? 1 : 0) << '\n';
    }
  });
}

}  // namespace ssf::evaluation
