// Kinematics and feature benchmarks (issue: foundation).
//   build/tools/bench/phri_bench_kinematics --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <random>

#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>

namespace {

const phri::Task& defaultTask() {
  static const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  return task;
}

Eigen::VectorXd randomConfiguration(std::mt19937& rng, int dof) {
  std::uniform_real_distribution<double> angle(0.5, 5.5);
  Eigen::VectorXd q(dof);
  for (int i = 0; i < dof; ++i) q[i] = angle(rng);
  return q;
}

void BM_ForwardKinematicsAndJacobian(benchmark::State& state) {
  const phri::Task& task = defaultTask();
  phri::ForwardKinematics fk(*task.robot);
  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 64; ++i) qs.push_back(randomConfiguration(rng, task.robot->dof()));
  const int ee = task.robot->linkIndex("j2s7s300_end_effector");
  phri::Jacobian jacobian(6, task.robot->dof());
  size_t i = 0;
  for (auto _ : state) {
    fk.update(qs[i++ & 63]);
    fk.pointJacobian(ee, Eigen::Vector3d::Zero(), jacobian);
    benchmark::DoNotOptimize(jacobian.data());
  }
}
BENCHMARK(BM_ForwardKinematicsAndJacobian);

void BM_ForwardKinematicsOnly(benchmark::State& state) {
  const phri::Task& task = defaultTask();
  phri::ForwardKinematics fk(*task.robot);
  std::mt19937 rng(7);
  const Eigen::VectorXd q = randomConfiguration(rng, task.robot->dof());
  for (auto _ : state) {
    fk.update(q);
    benchmark::DoNotOptimize(fk.linkPose(task.robot->numLinks() - 1).data());
  }
}
BENCHMARK(BM_ForwardKinematicsOnly);

void BM_FeaturesValue(benchmark::State& state) {
  phri::FeatureSet features = defaultTask().featureSet();
  const phri::Trajectory trajectory = defaultTask().straightLine();
  for (auto _ : state) benchmark::DoNotOptimize(features.evaluate(trajectory.waypoints));
}
BENCHMARK(BM_FeaturesValue);

void BM_FeaturesValueAndGradient(benchmark::State& state) {
  phri::FeatureSet features = defaultTask().featureSet();
  const phri::Trajectory trajectory = defaultTask().straightLine();
  std::vector<Eigen::MatrixXd> gradients;
  for (auto _ : state) {
    benchmark::DoNotOptimize(features.evaluate(trajectory.waypoints, gradients));
  }
}
BENCHMARK(BM_FeaturesValueAndGradient);

}  // namespace

BENCHMARK_MAIN();
