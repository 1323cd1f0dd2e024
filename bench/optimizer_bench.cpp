// Cost of the sliding-window building blocks, one thread:
//  - BM_PreintegrateSample: one ImuPreintegration::integrate step (deltas, bias
//    Jacobians, 15x15 covariance), measured over 200-sample (1 s at 200 Hz) windows;
//    the time_per_sample counter (CPU time) is the figure to quote.
//  - BM_Repropagate: re-integrating those 200 samples at a new bias.
//  - BM_ImuFactorEvaluate/{0,1}: ImuFactor::Evaluate, residual only / with all four
//    Jacobians (15x7, 15x9, 15x7, 15x9, whitened).
//  - BM_MarginalizeOldestState: linearize a 15-dim prior and one IMU factor and Schur
//    out the oldest pose and speed-bias (prior on the next state), as the window does
//    per frame with only the IMU (visual and learned factors add their own rows).
//
//   ssf_optimizer_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "ssf/estimator/optimizer/imu_factor.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/estimator/optimizer/marginalization.h"
#include "ssf/core/so3.h"

namespace {

using ssf::optimizer::ImuFactor;
using ssf::optimizer::ImuPreintegration;
using Vec3 = Eigen::Vector3d;

struct Reading {
  Vec3 gyro, accel;
};

std::vector<Reading> readings(int count) {
  std::mt19937 rng(1);  // fixed seed: the same work every run
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Reading> out(count);
  for (auto& r : out) {
    r.gyro = Vec3(n01(rng), n01(rng), n01(rng)) * 0.5;
    r.accel = Vec3(0, 0, 9.81) + Vec3(n01(rng), n01(rng), n01(rng));
  }
  return out;
}

std::shared_ptr<ImuPreintegration> preintegrated(int count) {
  auto pre = std::make_shared<ImuPreintegration>(Vec3(0.01, 0, 0), Vec3(0, 0.1, 0), ssf::ImuNoise{});
  for (const Reading& r : readings(count)) pre->integrate(0.005, r.gyro, r.accel);
  return pre;
}

void BM_PreintegrateSample(benchmark::State& state) {
  const auto input = readings(200);
  for (auto _ : state) {
    ImuPreintegration pre(Vec3::Zero(), Vec3::Zero(), ssf::ImuNoise{});
    for (const Reading& r : input) pre.integrate(0.005, r.gyro, r.accel);
    benchmark::DoNotOptimize(pre.covariance().data());
  }
  state.SetItemsProcessed(state.iterations() * 200);
  // Seconds per sample (printed with an SI prefix, e.g. "1.4us").
  state.counters["time_per_sample"] = benchmark::Counter(static_cast<double>(state.iterations()) * 200,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PreintegrateSample);

void BM_Repropagate(benchmark::State& state) {
  auto pre = preintegrated(200);
  double bias = 0.0;
  for (auto _ : state) {
    bias += 1e-6;
    pre->repropagate(Vec3(bias, 0, 0), Vec3::Zero());
    benchmark::DoNotOptimize(pre->covariance().data());
  }
}
BENCHMARK(BM_Repropagate)->Unit(benchmark::kMicrosecond);

struct FactorInput {
  Eigen::Matrix<double, 7, 1> pose_i, pose_j;
  Eigen::Matrix<double, 9, 1> sb_i, sb_j;
};

FactorInput factorInput(const ImuPreintegration& pre) {
  FactorInput in;
  const Eigen::Quaterniond q_i = ssf::so3::expQuat(Vec3(0.1, 0.2, 0.3));
  in.pose_i << 1, 2, 3, q_i.coeffs();
  in.pose_j << 1.5, 2.2, 3.1, (q_i * pre.deltaRotation()).coeffs();
  in.sb_i << 0.5, 0.1, 0, 0.011, 0, 0, 0, 0.1, 0;
  in.sb_j = in.sb_i;
  return in;
}

void BM_ImuFactorEvaluate(benchmark::State& state) {
  const bool with_jacobians = state.range(0) != 0;
  const auto pre = preintegrated(20);  // 0.1 s (10 Hz keyframes); the cost does not depend on it
  const ImuFactor factor(pre);
  FactorInput in = factorInput(*pre);
  const double* params[] = {in.pose_i.data(), in.sb_i.data(), in.pose_j.data(), in.sb_j.data()};
  double residuals[15];
  double J0[15 * 7], J1[15 * 9], J2[15 * 7], J3[15 * 9];
  double* jacobians[] = {J0, J1, J2, J3};
  for (auto _ : state) {
    factor.Evaluate(params, residuals, with_jacobians ? jacobians : nullptr);
    benchmark::DoNotOptimize(residuals);
    benchmark::DoNotOptimize(J3);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ImuFactorEvaluate)->Arg(0)->Arg(1);

void BM_MarginalizeOldestState(benchmark::State& state) {
  const auto pre = preintegrated(20);
  const ImuFactor factor(pre);
  FactorInput in = factorInput(*pre);
  ssf::optimizer::LinearPrior p0;
  p0.blocks = {in.pose_i.data(), in.sb_i.data()};
  p0.ambient_sizes = {7, 9};
  p0.tangent_sizes = {6, 9};
  p0.is_pose = {true, false};
  p0.x0 = {in.pose_i, in.sb_i};
  p0.J = Eigen::MatrixXd::Identity(15, 15) * 100.0;
  p0.r0 = Eigen::VectorXd::Zero(15);
  const ssf::optimizer::MarginalizationPrior prior(p0);
  for (auto _ : state) {
    ssf::optimizer::Marginalizer m;
    m.setPoseBlock(in.pose_i.data());
    m.setPoseBlock(in.pose_j.data());
    m.addResidualBlock(&prior, nullptr, prior.parameterBlocks());
    m.addResidualBlock(&factor, nullptr, {in.pose_i.data(), in.sb_i.data(), in.pose_j.data(), in.sb_j.data()});
    const auto result = m.marginalize({in.pose_i.data(), in.sb_i.data()});
    benchmark::DoNotOptimize(result.J.data());
  }
}
BENCHMARK(BM_MarginalizeOldestState)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
