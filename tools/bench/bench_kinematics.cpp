// Kinematics, feature and collision-distance benchmarks, and the planner's way out of its margin.
//   build/tools/bench/phri_bench_kinematics --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <fcl/fcl.h>

#include <random>

#include <phri/planning/capsule_distance.hpp>
#include <phri/planning/planner.hpp>
#include <phri/planning/start_escape.hpp>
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

/// Capsule–cylinder pairs like the planner's against a post (3 cm radius, 60 cm): a link-sized
/// capsule placed at random, with its axis outside the post (Arg 0) or inside it (Arg 1).
struct CylinderPairs {
  struct Pair {
    Eigen::Vector3d p0, p1;
  };
  std::vector<Pair> pairs;
  Eigen::Isometry3d post = Eigen::Isometry3d(Eigen::Translation3d(-0.5, 0.1, 0.2));
  static constexpr double kCapsuleRadius = 0.04, kPostRadius = 0.03, kPostLength = 0.6;
  explicit CylinderPairs(bool axis_inside) {
    std::mt19937 rng(axis_inside ? 5 : 4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    while (pairs.size() < 256) {
      const double spread = axis_inside ? 0.03 : 0.15;
      const Eigen::Vector3d centre = post.translation() + Eigen::Vector3d(u(rng), u(rng), 3.0 * u(rng)) * spread;
      const Eigen::Vector3d half = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Pair pair{centre - half, centre + half};
      const double axis_distance = phri::capsuleCylinderDistance(pair.p0, pair.p1, 0.0, post, kPostRadius, kPostLength).distance;
      if ((axis_distance < 0.0) == axis_inside) pairs.push_back(pair);
    }
  }
};

void BM_CapsuleCylinderClosedForm(benchmark::State& state) {
  const CylinderPairs set(state.range(0) == 1);
  size_t i = 0;
  for (auto _ : state) {
    const auto& pair = set.pairs[i++ & 255];
    benchmark::DoNotOptimize(phri::capsuleCylinderDistance(pair.p0, pair.p1, CylinderPairs::kCapsuleRadius, set.post,
                                                           CylinderPairs::kPostRadius, CylinderPairs::kPostLength));
  }
}
BENCHMARK(BM_CapsuleCylinderClosedForm)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The same pairs through FCL's signed distance (libccd GJK/EPA), which the planner used before.
void BM_CapsuleCylinderFcl(benchmark::State& state) {
  const CylinderPairs set(state.range(0) == 1);
  fcl::CollisionObjectd post(std::make_shared<fcl::Cylinderd>(CylinderPairs::kPostRadius, CylinderPairs::kPostLength),
                             fcl::Transform3d(set.post.matrix()));
  size_t i = 0;
  for (auto _ : state) {
    const auto& pair = set.pairs[i++ & 255];
    const Eigen::Vector3d axis = pair.p1 - pair.p0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = 0.5 * (pair.p0 + pair.p1);
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(CylinderPairs::kCapsuleRadius, axis.norm()),
                                  fcl::Transform3d(pose.matrix()));
    fcl::DistanceRequestd request(true, true);
    fcl::DistanceResultd result;
    benchmark::DoNotOptimize(fcl::distance(&capsule, &post, request, result));
  }
}
BENCHMARK(BM_CapsuleCylinderFcl)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The way out of the safety margin (start_escape.hpp) from 64 seeded starts of the study's scene
/// inside the margin by less than 5 cm (tests/planning/test_start_escape.cpp's kind), at a
/// waypoint spacing of range(0) ms.
void BM_StartEscape(benchmark::State& state) {
  static const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/study.yaml");
  phri::Planner planner(task);
  phri::CollisionChecker& checker = planner.checker();
  const phri::PlannerOptions& o = planner.options();
  std::mt19937 rng(11);
  std::normal_distribution<double> wiggle(0.0, 1.0);
  std::vector<Eigen::VectorXd> starts;
  while (starts.size() < 64) {
    Eigen::VectorXd q = task.start;
    for (int j = 0; j < q.size(); ++j) q[j] = task.robot->movableJoint(j).limits.clamp(q[j] + wiggle(rng));
    const phri::Clearance c = checker.clearance(q);
    if (c.self >= o.self_margin && c.scene < o.margin && c.scene > o.margin - 0.05) starts.push_back(q);
  }
  phri::EscapeLimits limits;
  limits.max_depth = o.start_escape_depth;
  limits.max_segments = o.start_escape_segments;
  limits.max_step = phri::TrajectoryProblem::maxStep(*task.robot, state.range(0) * 1e-3);
  size_t i = 0, refused = 0;
  std::string why;
  for (auto _ : state) {
    refused += !phri::escapeFromMargin(checker, starts[i++ & 63], o.margin, o.self_margin, o.margin_buffer, limits, why);
  }
  state.counters["refused"] = static_cast<double>(refused);
}
BENCHMARK(BM_StartEscape)->Arg(500)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace

BENCHMARK_MAIN();
