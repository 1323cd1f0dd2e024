#pragma once
// The window's Ceres problem (private to ssf::optimizer): the residuals of one solve, kept
// with the costs made for them because the marginalization linearizes them afterwards.
#include <cstdint>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

namespace ssf::optimizer {

/// One residual block of the last solve.
struct WindowResidual {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;
  std::vector<double*> blocks;
  std::uint64_t track_id = 0;   ///< reprojection residuals: the track; else 0
  bool visual = false;
};

/// The residuals of one solve, and the costs made for it (the problem owns none).
struct WindowResiduals {
  std::vector<WindowResidual> residuals;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned_costs;

  void clear() {
    residuals.clear();
    owned_costs.clear();
  }
};

/// A problem that owns no cost, loss or manifold, and records every residual it gets.
class ProblemBuilder {
 public:
  explicit ProblemBuilder(WindowResiduals& residuals);

  ceres::Problem& problem() { return problem_; }
  void add(const ceres::CostFunction* cost, const ceres::LossFunction* loss, std::vector<double*> blocks,
           std::uint64_t track_id = 0, bool visual = false);
  /// As add, the cost kept alive in WindowResiduals::owned_costs.
  void addOwned(std::unique_ptr<ceres::CostFunction> cost, const ceres::LossFunction* loss, std::vector<double*> blocks,
                std::uint64_t track_id = 0, bool visual = false);

 private:
  ceres::Problem problem_;
  WindowResiduals& residuals_;
};

}  // namespace ssf::optimizer
