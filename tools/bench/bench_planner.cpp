// Planner benchmark (not a test): a seeded problem set in the JACO table scene with random box
// obstacles and random start/goal pairs; cold plans, warm replans after a one-correction θ̂
// change, and the scaling of plan time with the number of waypoints. Figures go to
// docs/benchmarks.md ("## Planner").
//
//   phri_bench_planner [--seed 1] [--problems 30] [--mode sqp|nlp] [--scaling] [--inits 3]
//                      [--linear-solvers ma27,mumps] [--ipopt-timing off,on] [--qp-presolve on,off]
// Every combination of the listed linear solvers, Ipopt timings and presolves is a variant; the variants
// take turns on each problem, side by side in one run.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include <time.h>

#include <phri/features/trajectory_kinematics.hpp>
#include <phri/planning/planner.hpp>
#include <phri/task/task_file.hpp>

namespace {

using phri::PlanRequest;
using phri::PlanResult;

struct Problem {
  phri::Task task;
  Eigen::VectorXd start, goal;
};

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p * (values.size() - 1);
  const size_t lo = static_cast<size_t>(rank);
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - lo) * (values[hi] - values[lo]);
}

Eigen::VectorXd randomConfiguration(const phri::RobotModel& robot, std::mt19937& rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const phri::JointLimits& limits = robot.movableJoint(i).limits;
    const double lo = limits.has_position_limits ? limits.lower : 0.0;
    const double hi = limits.has_position_limits ? limits.upper : 2.0 * M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// Problem k of the set: 1–3 boxes over the table, start and goal with the hand above the
/// table and clear of everything by 5 cm, reachable within the velocity limits.
Problem makeProblem(const phri::Task& base, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  while (true) {
    Problem p{base, {}, {}};
    const int boxes = 1 + static_cast<int>(unit(rng) * 3);
    for (int b = 0; b < boxes; ++b) {
      phri::SceneObject box;
      box.name = "box" + std::to_string(b);
      box.shape = phri::SceneObject::Shape::kBox;
      box.collision = true;
      box.half_extents = Eigen::Vector3d(uniform(0.03, 0.10), uniform(0.03, 0.10), uniform(0.03, 0.15));
      box.pose.translation() = Eigen::Vector3d(uniform(-0.75, -0.2), uniform(-0.6, 0.6), uniform(-0.1, 0.4));
      box.pose.linear() = Eigen::AngleAxisd(uniform(0.0, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      p.task.scene.objects.push_back(box);
    }
    phri::CollisionChecker checker(*p.task.robot, p.task.scene);
    phri::TrajectoryKinematics kinematics(*p.task.robot, p.task.frame);
    const auto acceptable = [&](const Eigen::VectorXd& q) {
      const Eigen::Vector3d hand = kinematics.at(q, false).position;
      const phri::Clearance c = checker.clearance(q);
      return hand.z() > 0.0 && hand.z() < 0.6 && hand.x() < -0.1 && c.scene > 0.05 && c.self > 0.015;
    };
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Eigen::VectorXd a = randomConfiguration(*p.task.robot, rng);
      if (!acceptable(a)) continue;
      for (int second = 0; second < 200; ++second) {
        const Eigen::VectorXd b = randomConfiguration(*p.task.robot, rng);
        // Half the velocity limit over the whole duration leaves room for detours.
        if ((b - a).cwiseAbs().maxCoeff() > 3.0 || !acceptable(b)) continue;
        p.start = a, p.goal = b;
        p.task.start = a, p.task.goal_joints = b;
        return p;
      }
    }
  }
}

/// CPU time of this thread, ms: on a shared machine it separates our work from waiting.
double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// Plans of one kind (cold or warm) of one variant.
struct Tally {
  std::vector<double> ms, cpu_ms;
  int tried = 0, usable = 0;
  long ipopt = 0, qps = 0;
  void add(const PlanResult& result, double cpu) {
    ms.push_back(result.time_ms);
    cpu_ms.push_back(cpu);
    ++tried;
    usable += result.usable;
    ipopt += result.ipopt_iterations;
    qps += result.subproblems;
  }
  /// The benchmark's table row for `variant`, `kind` ("cold plan" or "warm replan").
  void printRow(const std::string& variant, const char* kind) const {
    if (tried == 0) return;
    std::printf("| %s | %s | %d/%d (%.0f%%) | %.1f | %.1f | %.1f | %.1f | %.0f | %.1f |\n", variant.c_str(), kind, usable,
                tried, 100.0 * usable / tried, percentile(ms, 0.5), percentile(ms, 0.95), percentile(cpu_ms, 0.5),
                percentile(cpu_ms, 0.95), double(ipopt) / tried, double(qps) / tried);
  }
};

struct Run {
  Tally cold, warm;
};

/// One configuration of the planner to compare: a linear solver and Ipopt's task timing.
struct Variant {
  std::string linear_solver;
  bool ipopt_timing = false;
  bool qp_presolve = true;
  std::string name() const {
    return linear_solver + ", Ipopt timing " + (ipopt_timing ? "on" : "off") + ", presolve " + (qp_presolve ? "on" : "off");
  }
};

bool straightLineCollides(const Problem& problem, double margin) {
  phri::CollisionChecker checker(*problem.task.robot, problem.task.scene);
  const phri::Trajectory line = problem.task.straightLine();
  for (int t = 0; t + 1 < line.numWaypoints(); ++t) {
    for (int s = 0; s <= 10; ++s) {
      const Eigen::VectorXd q = line.waypoints.row(t).transpose() * (1 - s / 10.0) +
                                line.waypoints.row(t + 1).transpose() * (s / 10.0);
      if (checker.clearance(q).scene < margin) return true;
    }
  }
  return false;
}

/// Cold plan and warm replan of problem k with these options, added to `run`.
void runProblem(const Problem& problem, int k, const phri::PlannerOptions& options, int table, Run& run) {
  phri::Planner planner(problem.task, options);
  PlanRequest request = planner.defaultRequest();
  request.theta[table] = 0.1;
  double cpu = cpuMs();
  const PlanResult cold = planner.plan(request);
  run.cold.add(cold, cpuMs() - cpu);
  std::printf("problem %2d cold: %-16s %8.1f ms  %5ld ipopt it  %3d QPs  %d inits  clearance %.3f  cost %.5f\n", k,
              phri::statusName(cold.status).c_str(), cold.time_ms, cold.ipopt_iterations, cold.subproblems,
              cold.inits_tried, cold.min_clearance, cold.cost);
  if (!cold.usable) return;
  // One correction at t = 5 s raises θ_table by 0.1; replan from the arm's state then.
  Eigen::VectorXd theta = request.theta;
  theta[table] += 0.1;
  cpu = cpuMs();
  const PlanResult warm = planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta);
  run.warm.add(warm, cpuMs() - cpu);
  std::printf("problem %2d warm: %-16s %8.1f ms  %5ld ipopt it  %3d QPs  %2d steps  cost %.5f\n", k,
              phri::statusName(warm.status).c_str(), warm.time_ms, warm.ipopt_iterations, warm.subproblems,
              warm.iterations, warm.cost);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) items.push_back(item);
  return items;
}

std::vector<bool> onOffList(const std::string& text) {
  std::vector<bool> values;
  for (const std::string& item : splitList(text)) values.push_back(item == "on");
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned seed = 1;
  int problems = 30, inits = 3;
  std::string mode = "sqp";
  bool scaling = false;
  std::vector<std::string> solvers = {phri::PlannerOptions().linear_solver};
  std::vector<bool> timings = {false}, presolves = {true};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (arg == "--seed") seed = static_cast<unsigned>(std::stoul(next()));
    else if (arg == "--problems") problems = std::stoi(next());
    else if (arg == "--mode") mode = next();
    else if (arg == "--inits") inits = std::stoi(next());
    else if (arg == "--scaling") scaling = true;
    else if (arg == "--linear-solvers") solvers = splitList(next());
    else if (arg == "--ipopt-timing") timings = onOffList(next());
    else if (arg == "--qp-presolve") presolves = onOffList(next());
    else {
      std::cerr << "usage: phri_bench_planner [--seed N] [--problems N] [--mode sqp|nlp] [--inits N] [--scaling]"
                   " [--linear-solvers ma27,mumps] [--ipopt-timing off,on] [--qp-presolve on,off]\n";
      return 2;
    }
  }
  std::vector<Variant> variants;
  for (const std::string& solver : solvers) {
    for (bool timing : timings) {
      for (bool presolve : presolves) variants.push_back({solver, timing, presolve});
    }
  }
  const phri::Task base = phri::loadTask(std::string(PHRI_SOURCE_DIR) + "/deploy/tasks/default.yaml");
  phri::PlannerOptions options;
  options.mode = phri::parseMode(mode, "--mode");
  options.num_inits = inits;
  std::mt19937 rng(seed);
  std::vector<Problem> set;
  for (int k = 0; k < problems; ++k) set.push_back(makeProblem(base, rng));
  const int table = base.featureSet().find("table");

  // Variants take turns on each problem, so a slow spell of this shared machine hits all alike.
  std::vector<Run> runs(variants.size());
  int straight_in_collision = 0;
  for (int k = 0; k < problems; ++k) {
    straight_in_collision += straightLineCollides(set[k], options.margin);
    for (size_t v = 0; v < variants.size(); ++v) {
      options.linear_solver = variants[v].linear_solver;
      options.qp_presolve = variants[v].qp_presolve;
      phri::setIpoptTimingStatistics(variants[v].ipopt_timing);
      std::printf("[%s] ", variants[v].name().c_str());
      runProblem(set[k], k, options, table, runs[v]);
    }
  }
  // The scaling below runs with the first variant's settings.
  options.qp_presolve = variants.front().qp_presolve;
  phri::setIpoptTimingStatistics(variants.front().ipopt_timing);
  std::printf("\nmode %s, seed %u, %d problems (%d with the straight line in collision), %d inits\n", mode.c_str(),
              seed, problems, straight_in_collision, inits);
  std::printf("| variant | | success | median ms | p95 ms | median CPU ms | p95 CPU ms | mean Ipopt iterations | mean QPs |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (size_t v = 0; v < variants.size(); ++v) {
    runs[v].cold.printRow(variants[v].name(), "cold plan");
    runs[v].warm.printRow(variants[v].name(), "warm replan");
  }
  if (variants.size() > 1) {
    std::printf("\nratio of median CPU ms to the first variant's (cold / warm):");
    for (size_t v = 1; v < variants.size(); ++v) {
      std::printf(" %s %.2f / %.2f;", variants[v].name().c_str(),
                  percentile(runs[v].cold.cpu_ms, 0.5) / percentile(runs[0].cold.cpu_ms, 0.5),
                  percentile(runs[v].warm.cpu_ms, 0.5) / percentile(runs[0].warm.cpu_ms, 0.5));
    }
    std::printf("\n");
  }

  if (scaling) {
    std::printf("\n| linear solver | waypoints N | median ms | median CPU ms | success | mean Ipopt iterations |\n"
                "|---|---|---|---|---|---|\n");
    const int count = std::min(problems, 10);
    for (const std::string& solver : solvers) {
    options.linear_solver = solver;
    for (int N : {10, 20, 41, 80}) {
      std::vector<double> ms, cpu_ms;
      int ok = 0;
      long ipopt = 0;
      for (int k = 0; k < count; ++k) {
        phri::Planner planner(set[k].task, options);
        PlanRequest request = planner.defaultRequest();
        request.theta[table] = 0.1;
        request.spacing = request.duration / (N - 1);
        const double cpu = cpuMs();
        const PlanResult result = planner.plan(request);
        cpu_ms.push_back(cpuMs() - cpu);
        ms.push_back(result.time_ms);
        ok += result.usable;
        ipopt += result.ipopt_iterations;
      }
      std::printf("| %s | %d | %.1f | %.1f | %d/%d | %.0f |\n", solver.c_str(), N, percentile(ms, 0.5),
                  percentile(cpu_ms, 0.5), ok, count, double(ipopt) / count);
    }
    }
  }
  return 0;
}
