// UKF speed: one predict + update of the paper's 90-state filter (BM_UkfStep), its unavoidable
// kernels at the same sizes (BM_UkfKernels: 90x90 Cholesky + 90x181 by 181x90 product), and the
// textbook dynamic-size oracle (BM_UkfTextbook). Same -O2 release flags for all (CMake).
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "core/rt_state.hpp"
#include "firmware/tracking/skeleton_model.hpp"
#include "firmware/tracking/ukf.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "tests/reference/textbook_ukf.hpp"

namespace {

using Model = aca::tracking::SkeletonModel<aca::tracking::Skeleton15Tree>;
using Filter = aca::tracking::Ukf<Model>;
constexpr int N = Model::kStateSize;
constexpr double kDt = 1.0 / 30;

ACA_RT_STATE Filter g_filter;
ACA_RT_STATE Filter::Cov g_p0, g_q;
ACA_RT_STATE Eigen::Matrix<double, 90, 90> g_chol_in;
ACA_RT_STATE Eigen::LLT<Eigen::Matrix<double, 90, 90>> g_llt;
ACA_RT_STATE Eigen::Matrix<double, 90, 181> g_dev;
ACA_RT_STATE Eigen::Matrix<double, 181, 90> g_dev_t;
ACA_RT_STATE Eigen::Matrix<double, 90, 90> g_out;

struct Inputs {
  Filter::State x;
  Filter::Meas z;
  Filter::MeasCov r;
  Filter::MeasMask mask;
};

Inputs make_inputs() {
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  Inputs in;
  for (int i = 0; i < aca::kJointCount; ++i) {
    in.x.segment<3>(6 * i) = Eigen::Vector3d(0.1 * i, 0.05 * i, 2.0);
    for (int c = 0; c < 3; ++c) in.x(6 * i + 3 + c) = n01(rng);
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(N, N);
  g_p0 = 1e-3 * (a * a.transpose() / N + 0.1 * Eigen::MatrixXd::Identity(N, N));
  g_q = 1e-5 * Filter::Cov::Identity();
  in.r = 1e-4 * Filter::MeasCov::Identity();
  Model::Meas z;
  Model::measure(in.x, z);
  in.z = z + 0.01 * Filter::Meas::Random();
  in.mask.fill(true);
  in.mask[12] = in.mask[13] = in.mask[14] = false;
  return in;
}

void BM_UkfStep(benchmark::State& state) {
  const Inputs in = make_inputs();
  aca::UkfParams params;
  g_filter.set_params(params, 1e-9);
  g_filter.model().set_dt(kDt);
  const std::uint64_t before = aca::memory::counted_allocations();
  aca::memory::arm_allocation_counter();
  for (auto _ : state) {
    g_filter.reset(in.x, g_p0);
    g_filter.predict(g_q);
    g_filter.update_linear(in.z, in.r, in.mask);
    benchmark::DoNotOptimize(g_filter.x().data());
  }
  aca::memory::disarm_allocation_counter();
  if (aca::memory::counted_allocations() != before)
    state.SkipWithError("heap allocation in a step");
}
BENCHMARK(BM_UkfStep)->Unit(benchmark::kMicrosecond);

// The three parts of a step the control loop runs in three cycles (sigma points, the prior's
// moments, the measurement): the worst of them is what a cycle pays. Each is timed alone, the
// other two run with the timer paused; the sum is BM_UkfStep plus the pauses' cache effects.
void BM_UkfStepPart(benchmark::State& state) {
  const Inputs in = make_inputs();
  aca::UkfParams params;
  g_filter.set_params(params, 1e-9);
  g_filter.model().set_dt(kDt);
  const auto part = state.range(0);
  for (auto _ : state) {
    state.PauseTiming();
    g_filter.reset(in.x, g_p0);
    if (part > 0) g_filter.predict_sigma_points();
    if (part > 1) g_filter.predict_moments(g_q);
    state.ResumeTiming();
    if (part == 0) g_filter.predict_sigma_points();
    if (part == 1) g_filter.predict_moments(g_q);
    if (part == 2) g_filter.update_linear(in.z, in.r, in.mask);
    benchmark::DoNotOptimize(g_filter.x().data());
  }
}
BENCHMARK(BM_UkfStepPart)->ArgName("part")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// The same step with the caches flushed before each: what the control loop sees, since the
// seven cycles between two frames evict the filter's ~0.4 MB of workspaces.
ACA_RT_STATE std::array<char, 8 << 20> g_cache_flush;

void BM_UkfStepColdCache(benchmark::State& state) {
  const Inputs in = make_inputs();
  aca::UkfParams params;
  g_filter.set_params(params, 1e-9);
  g_filter.model().set_dt(kDt);
  for (auto _ : state) {
    state.PauseTiming();
    g_filter.reset(in.x, g_p0);
    for (std::size_t i = 0; i < g_cache_flush.size(); i += 64) g_cache_flush[i] += 1;
    benchmark::ClobberMemory();
    state.ResumeTiming();
    g_filter.predict(g_q);
    g_filter.update_linear(in.z, in.r, in.mask);
    benchmark::DoNotOptimize(g_filter.x().data());
  }
}
BENCHMARK(BM_UkfStepColdCache)->Unit(benchmark::kMicrosecond);

void BM_UkfKernels(benchmark::State& state) {
  g_dev.setRandom();
  g_dev_t = g_dev.transpose();
  g_chol_in = g_dev * g_dev_t;
  for (auto _ : state) {
    g_llt.compute(g_chol_in);
    g_out.noalias() = g_dev * g_dev_t;
    benchmark::DoNotOptimize(g_llt.matrixLLT().data());
    benchmark::DoNotOptimize(g_out.data());
  }
}
BENCHMARK(BM_UkfKernels)->Unit(benchmark::kMicrosecond);

void BM_UkfTextbook(benchmark::State& state) {
  const Inputs in = make_inputs();
  aca::UkfParams params;
  aca::reference::TextbookUkf oracle(N, params.alpha, params.beta, params.kappa);
  const std::vector<int> parents(aca::kJointParent.begin(), aca::kJointParent.end());
  std::vector<int> seen;
  for (int i = 0; i < aca::kJointCount; ++i) {
    if (in.mask[static_cast<std::size_t>(3 * i)]) seen.push_back(i);
  }
  Eigen::VectorXd z(3 * static_cast<int>(seen.size()));
  for (std::size_t k = 0; k < seen.size(); ++k)
    z.segment<3>(3 * static_cast<int>(k)) = in.z.segment<3>(3 * seen[k]);
  const Eigen::MatrixXd r = 1e-4 * Eigen::MatrixXd::Identity(z.size(), z.size());
  const Eigen::MatrixXd q = g_q;
  auto f = [&](const Eigen::VectorXd& s) {
    return aca::reference::skeleton_process(s, kDt, parents);
  };
  auto h = [&](const Eigen::VectorXd& s) { return aca::reference::skeleton_positions(s, seen); };
  for (auto _ : state) {
    oracle.x = in.x;
    oracle.p = g_p0;
    oracle.predict(f, q);
    oracle.update(h, z, r);
    benchmark::DoNotOptimize(oracle.x.data());
  }
}
BENCHMARK(BM_UkfTextbook)->Unit(benchmark::kMicrosecond);

}  // namespace
