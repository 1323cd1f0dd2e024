#include "ssf/evaluation/evaluation_json.h"

namespace ssf::evaluation {

nlohmann::json toJson(const ErrorStatistics& s) {
  if (s.count == 0) {
    return {{"count", 0},     {"rmse", nullptr}, {"mean", nullptr}, {"median", nullptr},
            {"std", nullptr}, {"min", nullptr},  {"max", nullptr},  {"sse", nullptr}};
  }
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max},   {"sse", s.sse}};
}

nlohmann::json toJson(const EvaluationResult& r, bool with_series) {
  nlohmann::json j;
  const Association& a = r.association;
  j["association"] = {{"pairs", a.size()},
                      {"estimate_poses", a.estimate_count},
                      {"ground_truth_poses", a.ground_truth_count},
                      {"first_t_ns", a.t_ns.front()},
                      {"last_t_ns", a.t_ns.back()}};
  nlohmann::json R = nlohmann::json::array();
  for (int row = 0; row < 3; ++row) R.push_back({r.alignment.R(row, 0), r.alignment.R(row, 1), r.alignment.R(row, 2)});
  j["alignment"] = {{"method", toString(r.alignment_method)},
                    {"poses_used", r.aligned_on},
                    {"scale", r.alignment.scale},
                    {"rotation", R},
                    {"translation", {r.alignment.t.x(), r.alignment.t.y(), r.alignment.t.z()}}};
  j["path_length_m"] = r.distance_m.empty() ? 0.0 : r.distance_m.back();
  nlohmann::json metrics = nlohmann::json::object();
  for (const Metric& m : r.metrics) {
    nlohmann::json mj;
    mj["description"] = m.description;
    mj["translation_unit"] = m.translation_unit;
    mj["rotation_unit"] = m.rotation_unit;
    mj["translation"] = toJson(m.translation_stats);
    mj["rotation"] = toJson(m.rotation_stats);
    if (r.has_labels) {
      nlohmann::json split = nlohmann::json::object();
      for (const auto& [group, stats] : m.translation_by_label) {
        split[group] = {{"translation", toJson(stats)}, {"rotation", toJson(m.rotation_by_label.at(group))}};
      }
      mj["by_degradation"] = split;
    }
    if (with_series) {
      mj["series"] = {{"distance_m", m.distance_m}, {"translation", m.translation}, {"rotation", m.rotation}};
    }
    metrics[m.name] = mj;
  }
  j["metrics"] = metrics;
  nlohmann::json per_length = nlohmann::json::array();
  for (const auto& l : r.kitti.per_length) {
    per_length.push_back({{"length_m", l.length_m},
                          {"segments", l.segment_count},
                          {"t_rel_percent", l.t_rel_percent},
                          {"r_rel_deg_per_100m", l.r_rel_deg_per_100m}});
  }
  j["kitti"] = {{"t_rel_percent", r.kitti.t_rel_percent},
                {"r_rel_deg_per_100m", r.kitti.r_rel_deg_per_100m},
                {"segments", r.kitti.segments.size()},
                {"per_length", per_length}};
  const MotionBias& b = r.motion_bias;
  j["motion_bias"] = {{"pairs", b.pairs},
                      {"heading_error_mean_deg", b.heading_error_mean_deg},
                      {"heading_error_std_deg", b.heading_error_std_deg},
                      {"heading_error_slope", b.heading_error_vs_truth.slope},
                      {"heading_error_intercept_deg", b.heading_error_vs_truth.intercept},
                      {"step_length_ratio", b.step_length_ratio},
                      {"step_length_gain", b.step_length_vs_truth.slope},
                      {"step_length_offset_m", b.step_length_vs_truth.intercept}};
  j["paper"] = {{"translation_mae_m", r.find("frame_to_frame")->translation_stats.mean},
                {"rotation_mae_deg", r.find("frame_to_frame")->rotation_stats.mean},
                {"translation_rmse_m", r.find("frame_to_frame")->translation_stats.rmse},
                {"rotation_rmse_deg", r.find("frame_to_frame")->rotation_stats.rmse}};
  if (with_series) {
    nlohmann::json traj = nlohmann::json::array();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto& pg = a.T_W_B_gt[i].translation();
      const auto& pe = r.T_W_B_est_aligned[i].translation();
      traj.push_back({a.t_ns[i], pg.x(), pg.y(), pg.z(), pe.x(), pe.y(), pe.z()});
    }
    j["trajectory"] = {{"columns", {"t_ns", "gt_x", "gt_y", "gt_z", "est_x", "est_y", "est_z"}}, {"rows", traj}};
  }
  return j;
}

}  // namespace ssf::evaluation
