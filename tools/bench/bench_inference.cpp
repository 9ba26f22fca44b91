// One full inference for one push: ΔΦ, u*_H and β̂ for the five learnable features,
// P(r | β̂), and both θ̂ updates — with the projection-SQP ("newton") and Ipopt u* solvers.
//   build/tools/bench/phri_bench_inference --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "inference/inference_config.hpp"
#include "inference/theta_learner.hpp"
#include "io/task_file.hpp"

namespace {

void BM_InferOnePush(benchmark::State& state, const std::string& solver) {
  const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  config.estimator.solver = solver;
  const phri::Trajectory plan = task.straightLine();
  phri::BetaEstimator estimator(task.featureSet(), phri::TrajectoryDeformation(task.deformation_window, task.deformation_mu),
                                config.relevance, config.estimator);
  const auto& names = estimator.featureNames();
  phri::LearnerConfig fixed = config.learner, adaptive = config.learner;
  fixed.method = phri::LearningMethod::kFixed;
  adaptive.method = phri::LearningMethod::kAdaptive;
  Eigen::VectorXd u_h(7);
  u_h << 4.0, -6.0, 2.0, 3.0, -1.0, 0.8, 0.4;  // a push of pilot-study size (‖u_H‖ ≈ 8 N·m)
  int iterations = 0;
  for (auto _ : state) {
    phri::ThetaLearner fixed_learner(names, Eigen::VectorXd::Zero(names.size()), fixed);
    phri::ThetaLearner adaptive_learner(names, Eigen::VectorXd::Zero(names.size()), adaptive);
    const phri::PushEstimate estimate = estimator.estimate(plan, 4.1, u_h);
    fixed_learner.update(estimate);
    adaptive_learner.update(estimate);
    benchmark::DoNotOptimize(adaptive_learner.theta().data());
    iterations = 0;
    for (const auto& f : estimate.features) iterations += f.correction.iterations;
  }
  state.counters["solver_iterations"] = iterations;
  state.counters["features"] = static_cast<double>(names.size());
}
BENCHMARK_CAPTURE(BM_InferOnePush, newton, std::string("newton"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_InferOnePush, ipopt, std::string("ipopt"))->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
