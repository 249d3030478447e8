// Benchmarks of the ILC module: one run-time learning step (the work done in the stance
// phase between two swings) and the convergence analysis of Theorem 1 (5).
#include <benchmark/benchmark.h>

#include <vector>

#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/learner.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_model.hpp"
#include "fesctl/ilc/q_filter.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace {

using namespace fesctl;

model::TransferFunction seed_model() {  // Seel et al. 2013 (7)
  return model::TransferFunction({1.0494, -1.0174}, {1.0, -0.9816}, 10, 0.02);
}

void BM_LearningStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int measured = static_cast<int>(state.range(1));
  ilc::VariablePassLengthLearner learner(
      ilc::diagonal_learning_matrix(n, 0.6), ilc::zero_phase_q_filter(n),
      Eigen::VectorXd::Constant(n, 0.6), Eigen::VectorXd::Constant(n, 0.3));
  const std::vector<double> y(static_cast<std::size_t>(measured), 0.5);
  for (auto _ : state) {
    learner.learn(y);
    benchmark::DoNotOptimize(learner.profile().data());
  }
}
BENCHMARK(BM_LearningStep)->Args({40, 40})->Args({40, 30})->Args({50, 50});

void BM_LearningStepInversionMatrix(benchmark::State& state) {
  const int n = 40;
  ilc::VariablePassLengthLearner learner(
      ilc::inversion_learning_matrix(n, 0.9, -0.01), ilc::zero_phase_q_filter(n),
      Eigen::VectorXd::Constant(n, 0.6), Eigen::VectorXd::Constant(n, 0.3));
  const std::vector<double> y(n, 0.5);
  for (auto _ : state) {
    learner.learn(y);
    benchmark::DoNotOptimize(learner.profile().data());
  }
}
BENCHMARK(BM_LearningStepInversionMatrix);

void BM_ConvergenceGamma(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd P = ilc::lifted_matrix(seed_model(), n);
  const Eigen::MatrixXd L = ilc::inversion_learning_matrix(n, 0.9, -0.01);
  for (auto _ : state) benchmark::DoNotOptimize(ilc::convergence_gamma(P, L));
}
BENCHMARK(BM_ConvergenceGamma)->Arg(40)->Arg(50);

void BM_ConvergenceGamma2Norm(benchmark::State& state) {
  const Eigen::MatrixXd P = ilc::lifted_matrix(seed_model(), 40);
  const Eigen::MatrixXd L = ilc::diagonal_learning_matrix(40, 0.6);
  for (auto _ : state) benchmark::DoNotOptimize(ilc::convergence_gamma_2norm(P, L));
}
BENCHMARK(BM_ConvergenceGamma2Norm);

void BM_DesignDiagonalGain(benchmark::State& state) {
  const Eigen::MatrixXd P = ilc::lifted_matrix(seed_model(), 50);
  for (auto _ : state) benchmark::DoNotOptimize(ilc::design_diagonal_gain(P));
}
BENCHMARK(BM_DesignDiagonalGain);

void BM_ZeroPhaseQFilter(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(ilc::zero_phase_q_filter(40).data());
}
BENCHMARK(BM_ZeroPhaseQFilter);

}  // namespace
