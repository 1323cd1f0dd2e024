// Building the window's Ceres problem (blocks, priors, IMU / learned / bias-link factors)
// and solving it. The visual factors are added by sliding_window_tracks.cpp.
#include "sliding_window_problem.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/gauss_markov_factor.h"
#include "ssf/estimator/optimizer/learned_residual_weighting.h"
#include "ssf/estimator/optimizer/relative_pose_factor.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {
namespace {

ceres::Problem::Options nonOwningProblemOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

ceres::LinearSolverType toCeres(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kDenseSchur: return ceres::DENSE_SCHUR;
    case LinearSolverKind::kSparseSchur: return ceres::SPARSE_SCHUR;
    case LinearSolverKind::kDenseQr: return ceres::DENSE_QR;
    case LinearSolverKind::kSparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
  }
  return ceres::DENSE_SCHUR;
}

ceres::Solver::Options solverOptions(const SolverOptions& options, std::size_t features) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = toCeres(options.linear_solver);
  // Without points there is nothing to eliminate: the banded pose/speed-bias system is
  // cheapest by sparse Cholesky (15x less CPU than the dense solvers with reference LAPACK).
  if (features == 0) solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.max_solver_time_in_seconds = options.max_solver_time_s;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  return solver_options;
}

}  // namespace

ProblemBuilder::ProblemBuilder(WindowResiduals& residuals)
    : problem_(nonOwningProblemOptions()), residuals_(residuals) {}

void ProblemBuilder::add(const ceres::CostFunction* cost, const ceres::LossFunction* loss, std::vector<double*> blocks,
                         std::uint64_t track_id, bool visual) {
  problem_.AddResidualBlock(const_cast<ceres::CostFunction*>(cost), const_cast<ceres::LossFunction*>(loss), blocks);
  residuals_.residuals.push_back({cost, loss, std::move(blocks), track_id, visual});
}

void ProblemBuilder::addOwned(std::unique_ptr<ceres::CostFunction> cost, const ceres::LossFunction* loss,
                              std::vector<double*> blocks, std::uint64_t track_id, bool visual) {
  residuals_.owned_costs.push_back(std::move(cost));
  add(residuals_.owned_costs.back().get(), loss, std::move(blocks), track_id, visual);
}

SlidingWindowEstimator::SolveResult SlidingWindowEstimator::solve(WindowResiduals& residuals) {
  const auto start = std::chrono::steady_clock::now();
  ProblemBuilder builder(residuals);
  addStateBlocks(builder);
  addPriors(builder);
  for (std::size_t k = 1; k < window_.size(); ++k) addPairFactors(builder, *window_[k - 1], *window_[k]);
  const VisualFactorsAdded visual = usesVisual() ? addVisualFactors(builder) : VisualFactorsAdded{};
  const std::size_t features = visual.tracks;

  ceres::Solver::Summary summary;
  ceres::Solve(solverOptions(options_.solver, features), &builder.problem(), &summary);
  ++stats_.solves;
  stats_.iterations += summary.iterations.size();
  stats_.features += features;
  stats_.solve_ms += elapsedMs(start);
  if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
    throw std::runtime_error("solver failure: " + summary.message);
  }
  return {summary.final_cost, summary.num_residuals, features, visual.low_parallax, visual.unexplained};
}

void SlidingWindowEstimator::addStateBlocks(ProblemBuilder& builder) {
  for (auto& frame : window_) {
    builder.problem().AddParameterBlock(frame->pose.data(), kPoseSize, pose_manifold_.get());
    builder.problem().AddParameterBlock(frame->speed_bias.data(), kSpeedBiasSize);
    if (usesLearnedBias()) builder.problem().AddParameterBlock(frame->learned_bias.data(), 3);
  }
}

void SlidingWindowEstimator::addPriors(ProblemBuilder& builder) {
  if (prior_) builder.add(prior_.get(), nullptr, prior_->parameterBlocks());
  WindowFrame& first = *window_.front();
  if (usesLearnedBias() && first.bias_prior) {
    const Eigen::Vector3d std_dev = biasStd(first);
    builder.addOwned(std::make_unique<ceres::NormalPrior>(ceres::Matrix(std_dev.cwiseInverse().asDiagonal()),
                                                          ceres::Vector::Zero(3)),
                     nullptr, {first.learned_bias.data()});
  }
}

void SlidingWindowEstimator::addPairFactors(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame) {
  // The preintegration follows a large change of prev's bias estimate (else its first-order correction).
  if (frame.preintegration->biasChangeExceeds(prev.bg(), prev.ba(), RepropagationThresholds{})) {
    frame.preintegration->repropagate(prev.bg(), prev.ba());
    frame.imu_factor.reset();
    ++stats_.repropagations;
  }
  if (!frame.imu_factor) frame.imu_factor = std::make_unique<ImuFactor>(frame.preintegration);
  builder.add(frame.imu_factor.get(), frame.imu_loss.get(),
              {prev.pose.data(), prev.speed_bias.data(), frame.pose.data(), frame.speed_bias.data()});
  if (frame.learned) addLearnedFactor(builder, prev, frame);
  if (frame.still) addZeroVelocityFactors(builder, prev, frame);
  if (usesLearnedBias()) {
    builder.addOwned(
        GaussMarkovFactor::fromCorrelationTime(options_.learned.translation_bias_correlation_frames, biasStd(frame)),
        nullptr, {prev.learned_bias.data(), frame.learned_bias.data()});
  }
}

void SlidingWindowEstimator::addLearnedFactor(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame) {
  const Vector6d variance = learnedVariance(frame);
  recordRotationWeighting(frame, variance);
  if (usesLearnedBias()) {
    builder.addOwned(std::make_unique<BiasedRelativePoseFactor>(
                         frame.learned->T_prev_curr,
                         RelativePoseFactor::sqrtInformationFromVariance(whiteLearnedVariance(variance, frame.bias_alpha)),
                         biasGain(frame.bias_alpha)),
                     learned_loss_.get(), {prev.pose.data(), frame.pose.data(), frame.learned_bias.data()});
    stats_.bias_alpha_sum += frame.bias_alpha.mean();
    ++stats_.biased_factors;
  } else {
    builder.addOwned(std::make_unique<RelativePoseFactor>(frame.learned->T_prev_curr,
                                                          RelativePoseFactor::sqrtInformationFromVariance(variance)),
                     learned_loss_.get(), {prev.pose.data(), frame.pose.data()});
  }
  ++stats_.learned_factors;
}

}  // namespace ssf::optimizer
