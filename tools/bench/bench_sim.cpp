// Google Benchmark of the simulator's hot path: one 1 kHz physics step of the JACO with
// impedance control and RNEA gravity compensation. The "rtf" counter is simulated seconds per
// wall second in lockstep (target >= 20). Figures: docs/benchmarks.md, "Simulator".
#include <benchmark/benchmark.h>

#include <phri/config/people_file.hpp>
#include <phri/dynamics/rnea.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>

namespace {

const phri::Task& task() {
  static const phri::Task t = phri::loadTask(std::string(PHRI_SOURCE_DIR) + "/deploy/tasks/default.yaml");
  return t;
}

// A new configuration every call (forward kinematics included), as in a control step.
void BM_InverseDynamics(benchmark::State& state) {
  phri::InverseDynamics id(*task().robot);
  Eigen::VectorXd q = task().start;
  const Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.1), ddq = Eigen::VectorXd::Zero(7);
  for (auto _ : state) {
    q[0] += 1e-6;
    benchmark::DoNotOptimize(id.compute(q, dq, ddq));
  }
}
BENCHMARK(BM_InverseDynamics);

// M(q) by 7 unit-acceleration passes sharing one forward kinematics.
void BM_MassMatrix(benchmark::State& state) {
  phri::InverseDynamics id(*task().robot);
  Eigen::VectorXd q = task().start;
  for (auto _ : state) {
    q[0] += 1e-6;
    benchmark::DoNotOptimize(id.massMatrix(q));
  }
}
BENCHMARK(BM_MassMatrix);

void BM_BulletStep(benchmark::State& state) {
  phri::BulletArm arm(*task().robot, {});
  arm.setState(task().start, Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  for (auto _ : state) arm.step(1e-3, tau);
}
BENCHMARK(BM_BulletStep);

// A full step while tracking the 20 s plan, with status (and sensor noise) every 10th step as
// the service publishes it; restarts the plan when it ends. Argument: the driver's overspeed
// stop off (0) or on (1, the default), side by side.
void BM_SimulatedArmStep(benchmark::State& state) {
  phri::SimulatedArmConfig config;
  config.initial_q = task().start;
  if (state.range(0) == 0) config.control.overspeed_stop = 0.0;
  config.sensor_noise = Eigen::VectorXd::Constant(7, 0.3);
  config.control.watchdog_timeout = 0.0;
  auto arm = std::make_unique<phri::SimulatedArm>(*task().robot, config, 0);
  arm->offerPlan(phri::TimedPlan{1, 0, task().straightLine()});
  int64_t steps = 0;
  for (auto _ : state) {
    arm->step();
    if (arm->statusDue()) benchmark::DoNotOptimize(arm->status());
    if (++steps % 20000 == 0) {
      state.PauseTiming();
      arm = std::make_unique<phri::SimulatedArm>(*task().robot, config, 0);
      arm->offerPlan(phri::TimedPlan{1, 0, task().straightLine()});
      state.ResumeTiming();
    }
  }
  state.counters["rtf"] = benchmark::Counter(1e-3 * static_cast<double>(steps), benchmark::Counter::kIsRate);
}
// Wall time: lockstep speed is what a wall clock sees.
BENCHMARK(BM_SimulatedArmStep)->Arg(0)->Arg(1)->UseRealTime();

// One step from a state set each time, side by side: the arm still at its hold set point (0),
// and let go 0.6 rad from it on every joint (1), where every joint pulls at its effort limit
// and the governor holds the wrist: the controller's solve of the governor and the effort
// limits together (ArmController, limitedStep) at its most passes.
void BM_SimulatedArmLimitedStep(benchmark::State& state) {
  phri::SimulatedArmConfig config;
  config.initial_q = task().start;
  config.control.watchdog_timeout = 0.0;
  phri::SimulatedArm arm(*task().robot, config, 0);
  const Eigen::VectorXd q = state.range(0) == 0 ? task().start : Eigen::VectorXd(task().start.array() + 0.6);
  const Eigen::VectorXd at_rest = Eigen::VectorXd::Zero(7);
  for (auto _ : state) {
    arm.physics().setState(q, at_rest);
    arm.step();
  }
}
BENCHMARK(BM_SimulatedArmLimitedStep)->Arg(0)->Arg(1);

// The simulated person watching one 20 s task at 100 Hz (every ARM_STATUS of a run, the
// pushes included): argument 0 the wrench person, 1 the calibrated person (people.yaml). The
// time is per task; "per_status" is the mean cost of one observe().
void BM_PersonWatchesTask(benchmark::State& state) {
  phri::FeatureSet features = task().featureSet();
  phri::SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 0.0;
  if (state.range(0) == 1) {
    config.style = phri::PersonStyle::kCalibrated;
    config.person = phri::PersonModel(phri::loadPeople(std::string(PHRI_SOURCE_DIR) + "/deploy/config/people.yaml"), {});
  }
  const phri::Trajectory plan = task().straightLine();
  int pushes = 0;
  for (auto _ : state) {
    phri::SimulatedHuman human(features, config);
    human.setPlan(phri::TimedPlan{1, 0, plan});
    for (int i = 0; i < 2000; ++i) {
      phri::ArmStatus s;
      s.utime = 10'000 * i;
      s.seq = i;
      s.trajectory_time = 0.01 * i;
      s.q = plan.positionAt(s.trajectory_time);
      s.dq = Eigen::VectorXd::Zero(7);
      s.tau_external = Eigen::VectorXd::Zero(7);
      s.mode = phri::ArmMode::kTracking;
      s.plan_id = 1;
      benchmark::DoNotOptimize(human.observe(s));
    }
    pushes += static_cast<int>(human.pushes().size());
  }
  state.counters["per_status"] = benchmark::Counter(2000.0 * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["pushes"] = benchmark::Counter(pushes, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PersonWatchesTask)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
