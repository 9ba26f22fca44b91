// One full inference for one push: ΔΦ, u*_H and β̂ for the five learnable features,
// P(r | β̂), and both θ̂ updates — with the projection-SQP ("newton") and Ipopt u* solvers —
// what the sequential relevance filter adds per push (BM_RelevanceFilterPerPush), and what the
// misspecification monitor's candidates add (BM_PushWithCandidates: one known feature, with and
// without the task's four other learnable features as candidates).
//   build/tools/bench/phri_bench_inference --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <map>

#include <phri/config/inference_config.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/task/task_file.hpp>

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

/// The filter's work for one push of a five-feature robot: per feature, the log-likelihood
/// ratio of its β̂ (relevance model) and one predict/update step. A task of 8 pushes per
/// iteration, with β̂ cycling over small, typical and large values; reported per push.
void BM_RelevanceFilterPerPush(benchmark::State& state) {
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  const char* features[] = {"table", "cup", "laptop", "human", "origin"};
  const double betas[] = {0.02, 0.4, 1.3, 7.0, 60.0, 0.15, 2.5, 0.9};
  constexpr int kPushes = 8;
  for (auto _ : state) {
    phri::RelevanceFilter filter(config.learner.relevance);
    for (int t = 0; t < kPushes; ++t) {
      for (int i = 0; i < 5; ++i) {
        const double llr = config.relevance.logLikelihoodRatio(features[i], betas[(t + i) % kPushes], 5);
        benchmark::DoNotOptimize(filter.update(features[i], llr));
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * kPushes);
  state.counters["us_per_push"] = benchmark::Counter(static_cast<double>(state.iterations() * kPushes),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RelevanceFilterPerPush)->Unit(benchmark::kMicrosecond);

/// One push's estimate for a robot that knows the cup, alone (0) or with the task's other four
/// learnable features estimated as candidates and the monitor updated (1): the difference is
/// the monitor's extra work per push. (2) is (1) with the relevance model's rival fits removed:
/// (1) − (2) is what the rival evidence (docs/relevance.md) costs.
void BM_PushWithCandidates(benchmark::State& state) {
  const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  const phri::Trajectory plan = task.straightLine();
  const phri::FeatureSet all = task.featureSet();
  phri::RelevanceModel relevance = config.relevance;
  if (state.range(0) == 2) relevance.rivals.clear();
  phri::BetaEstimator estimator(all.subset({"cup"}), phri::TrajectoryDeformation(task.deformation_window, task.deformation_mu),
                                relevance, config.estimator);
  const bool candidates = state.range(0) >= 1;
  if (candidates) estimator.setCandidates(all);
  phri::MisspecificationMonitor monitor(config.learner.misspecification, config.relevance.chance_efficiency);
  Eigen::VectorXd u_h(7);
  u_h << 4.0, -6.0, 2.0, 3.0, -1.0, 0.8, 0.4;
  for (auto _ : state) {
    const phri::PushEstimate estimate = estimator.estimate(plan, 4.1, u_h);
    if (candidates) benchmark::DoNotOptimize(monitor.update({{"cup", 0.2}}, estimate.u_h_norm2, estimate.features, estimate.candidates));
    benchmark::DoNotOptimize(estimate.features.data());
  }
  state.counters["candidates"] = static_cast<double>(estimator.candidateNames().size());
}
BENCHMARK(BM_PushWithCandidates)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

/// What the rival evidence adds per known feature of a push (docs/relevance.md): the best
/// rival's strength and its held log-likelihood ratio, over the task's five features.
void BM_RivalEvidence(benchmark::State& state) {
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  const std::map<std::string, double> efficiencies = {{"cup", 0.3}, {"table", 0.5}, {"human", 0.2}, {"laptop", 0.0}, {"origin", 0.4}};
  for (auto _ : state) benchmark::DoNotOptimize(config.relevance.rivalEvidence("cup", efficiencies));
}
BENCHMARK(BM_RivalEvidence)->Unit(benchmark::kMicrosecond);

/// The θ-learner node's work for one push of a one-feature robot with four candidates: the
/// adaptive update, the relevance filter, the monitor and the state file. Without a state file
/// (0), with one in the build tree (1), and with one and a θ̂ sink as the service has (2):
/// `to_theta_us` is the mean time from the estimate to θ̂ in the sink (the rest, the fsync,
/// comes after it); without a sink θ̂ is out when onEstimate returns.
void BM_LearnerNodePush(benchmark::State& state) {
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  const std::string path = state.range(0) >= 1 ? std::string(PHRI_BINARY_DIR "/bench_learner_state.json") : std::string();
  phri::LearnerConfig learner = config.learner;
  learner.relevance.mode = phri::RelevanceMode::kSequential;
  phri::ThetaLearnerNode node(phri::ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), learner), path);
  phri::BetaReport report;
  report.estimate.goal = Eigen::VectorXd::Constant(7, 1.0);
  report.estimate.u_h_norm2 = 64.0;
  phri::FeatureEstimate cup;
  cup.name = "cup";
  cup.delta_phi = -0.01;
  cup.u_star_norm2 = 20.0;
  cup.log_likelihood_ratio = -0.3;
  cup.p_relevant = 0.43;
  cup.correction.status = phri::CorrectionStatus::kConverged;
  report.estimate.features = {cup};
  for (const char* name : {"table", "laptop", "human", "origin"}) {
    phri::FeatureEstimate c = cup;
    c.name = name;
    report.estimate.candidates.push_back(c);
  }
  using Clock = std::chrono::steady_clock;
  Clock::time_point start, sent;
  if (state.range(0) == 2) node.setThetaSink([&](const phri::ThetaState&) { sent = Clock::now(); });
  double to_theta = 0.0;
  int64_t utime = 1'000'000;
  for (auto _ : state) {
    report.utime = report.interaction_seq = utime += 1000;
    report.estimate.features[0].delta_phi = -report.estimate.features[0].delta_phi;  // θ̂ changes, never reaches its cap
    start = Clock::now();
    const bool changed = node.onEstimate(report).changed.has_value();
    if (state.range(0) != 2) sent = Clock::now();
    benchmark::DoNotOptimize(changed);
    to_theta += std::chrono::duration<double, std::micro>(sent - start).count();
  }
  state.counters["to_theta_us"] = to_theta / static_cast<double>(state.iterations());
  if (!path.empty()) std::remove(path.c_str());
}
BENCHMARK(BM_LearnerNodePush)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
