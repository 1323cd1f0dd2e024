#include "ssf/evaluation/motion_bias.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ssf/core/so3.h"
#include "ssf/evaluation/statistics.h"

namespace ssf::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

/// Turn about the world's z axis from pose a to pose b [rad].
double verticalTurn(const SE3& a, const SE3& b) {
  return so3::log(Eigen::Quaterniond(b.rotation() * a.rotation().inverse())).z();
}

}  // namespace

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fitLine: x and y differ in length");
  if (x.empty()) return {kNaN, kNaN};
  const double mx = mean(x), my = mean(y);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 1e-12 * static_cast<double>(x.size()) * (1.0 + mx * mx))) return {kNaN, kNaN};
  const double slope = sxy / sxx;
  return {slope, my - slope * mx};
}

MotionBias motionBias(const std::vector<SE3>& T_W_B_gt, const std::vector<SE3>& T_W_B_est) {
  if (T_W_B_gt.size() != T_W_B_est.size()) throw std::invalid_argument("motionBias: pose lists differ in length");
  MotionBias b;
  if (T_W_B_gt.size() < 2) {
    b.heading_error_mean_deg = b.heading_error_std_deg = b.step_length_ratio = kNaN;
    b.heading_error_vs_truth = b.step_length_vs_truth = {kNaN, kNaN};
    return b;
  }
  std::vector<double> turn_gt, turn_error, step_gt, step_est;
  for (std::size_t k = 1; k < T_W_B_gt.size(); ++k) {
    const double gt = verticalTurn(T_W_B_gt[k - 1], T_W_B_gt[k]) * kDeg;
    turn_gt.push_back(gt);
    turn_error.push_back(verticalTurn(T_W_B_est[k - 1], T_W_B_est[k]) * kDeg - gt);
    step_gt.push_back((T_W_B_gt[k].translation() - T_W_B_gt[k - 1].translation()).norm());
    step_est.push_back((T_W_B_est[k].translation() - T_W_B_est[k - 1].translation()).norm());
  }
  b.pairs = turn_gt.size();
  const ErrorStatistics heading = computeStatistics(turn_error);  // population std, as evo
  b.heading_error_mean_deg = heading.mean;
  b.heading_error_std_deg = heading.std;
  b.heading_error_vs_truth = fitLine(turn_gt, turn_error);
  const double mean_step_gt = mean(step_gt);
  b.step_length_ratio = mean_step_gt > 0.0 ? mean(step_est) / mean_step_gt : kNaN;
  b.step_length_vs_truth = fitLine(step_gt, step_est);
  return b;
}

}  // namespace ssf::evaluation
