// Planner benchmark (not a test): a seeded problem set in the JACO table scene — random box
// obstacles with random start/goal pairs, and obstacles (a box, a post or a ball) placed across the
// straight path between start and goal; cold plans, warm replans after a one-correction θ̂
// change, and the scaling of plan time with the number of waypoints. Figures go to
// docs/benchmarks.md ("## Planner").
//
//   phri_bench_planner [--seed 1] [--problems 30] [--across 0] [--balls 0] [--obstacle-scale 1]
//                      [--mode sqp|nlp] [--scaling]
//                      [--inits 6] [--linear-solvers ma27,mumps] [--ipopt-timing off,on]
//                      [--qp-presolve on,off] [--qp-warm-start off,on] [--replan-qp-warm-start off,on]
//                      [--early-plan-from-trial off,on] [--postcheck-threads 1,2]
//                      [--spacing-invariant on,off]
//                      [--budgets 0,2] [--substep-windows 0,0.01,all] [--stop-fractions 1e-3,3e-3]
//                      [--trust-boxes 0.1,0.2] [--warm-trust-boxes 0.02,0.05]
//                      [--trust-expands 1.5,2] [--trust-shrinks 0.1,0.3] [--check-distances 0.08,0.15]
//                      [--init-perturbations 0.6,1.2]
// Every combination of the listed values (linear solvers, Ipopt timings, presolves, QP warm
// starts, replan budgets in ms, sub-step row windows in m, trust-region and check-distance
// settings) is a variant; the variants take turns on each problem, side by side in one run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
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
  std::string scene = "random boxes";  ///< the row of the by-scene table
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

/// Across-path problem: start and goal in the task's own scene with the hands at least 0.3 m
/// apart, then one obstacle centred on the straight (joint-space) path's hand position at
/// `fraction` of the way: a 10–14 cm box, a 3 cm-radius post from the table up to 15 cm
/// above the hand, or a ball of 6–10 cm radius; `scale` multiplies these sizes. Start and goal
/// stay 5 cm clear of it.
enum class AcrossObstacle { kBox, kPost, kBall };

Problem makeAcrossProblem(const phri::Task& base, std::mt19937& rng, double fraction, AcrossObstacle kind,
                          double scale) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  phri::TrajectoryKinematics kinematics(*base.robot, base.frame);
  constexpr double kTableTop = -0.1016;
  while (true) {
    Problem p{base, {}, {}};
    phri::CollisionChecker free_space(*p.task.robot, p.task.scene);
    const auto clear = [&](phri::CollisionChecker& checker, const Eigen::VectorXd& q) {
      const Eigen::Vector3d hand = kinematics.at(q, false).position;
      const phri::Clearance c = checker.clearance(q);
      return hand.z() > 0.0 && hand.z() < 0.6 && hand.x() < -0.1 && c.scene > 0.05 && c.self > 0.015;
    };
    const Eigen::VectorXd a = randomConfiguration(*p.task.robot, rng);
    const Eigen::VectorXd b = randomConfiguration(*p.task.robot, rng);
    if ((b - a).cwiseAbs().maxCoeff() > 3.0 || !clear(free_space, a) || !clear(free_space, b)) continue;
    const Eigen::Vector3d hand_a = kinematics.at(a, false).position, hand_b = kinematics.at(b, false).position;
    if ((hand_a - hand_b).norm() < 0.3) continue;
    const Eigen::Vector3d centre = kinematics.at((1.0 - fraction) * a + fraction * b, false).position;
    phri::SceneObject obstacle;
    obstacle.collision = true;
    if (kind == AcrossObstacle::kPost) {
      obstacle.name = "post";
      obstacle.shape = phri::SceneObject::Shape::kCylinder;
      obstacle.radius = 0.03 * scale;
      obstacle.length = centre.z() + 0.15 - kTableTop;
      obstacle.pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), kTableTop + 0.5 * obstacle.length);
    } else if (kind == AcrossObstacle::kBall) {
      obstacle.name = "ball";
      obstacle.shape = phri::SceneObject::Shape::kSphere;
      obstacle.radius = uniform(0.06, 0.10) * scale;
      obstacle.pose.translation() = centre;
    } else {
      obstacle.name = "box";
      obstacle.shape = phri::SceneObject::Shape::kBox;
      obstacle.half_extents = Eigen::Vector3d::Constant(uniform(0.05, 0.07) * scale);
      obstacle.pose.translation() = centre;
      obstacle.pose.linear() = Eigen::AngleAxisd(uniform(0.0, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    p.task.scene.objects.push_back(obstacle);
    phri::CollisionChecker checker(*p.task.robot, p.task.scene);
    if (!clear(checker, a) || !clear(checker, b)) continue;
    p.start = a, p.goal = b;
    p.task.start = a, p.task.goal_joints = b;
    p.scene = std::string(obstacle.name) + " across the path";
    return p;
  }
}

/// CPU time of the process, ms: on a shared machine it separates our work from waiting. The
/// process's, not this thread's, so that the planner's post-check threads count too.
double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// Plans of one kind (cold or warm) of one variant.
struct Tally {
  std::vector<double> ms, cpu_ms;
  std::vector<double> first_ms;     ///< warm: when the first plan was out (early, or the converged one)
  std::vector<double> early_ratio;  ///< warm with an early plan: its cost / the converged plan's
  std::vector<double> early_configurations;  ///< warm: configurations of each early plan's post-check
  long first_qp_ipopt = 0;          ///< warm: Ipopt iterations of the replans' first QPs
  int first_qp_from_last_plan = 0;  ///< warm: replans whose first QP started from the plan's last QP
  std::vector<double> costs;        ///< per problem in order, NaN when not usable
  int tried = 0, usable = 0;
  int lowered = 0, stationary = 0, early = 0;  ///< warm: cost below the seed's; model-stationary otherwise
  int early_returned = 0;  ///< warm: lowered by the early plan alone (PlanResult::early_returned)
  long ipopt = 0, qps = 0;
  void add(const PlanResult& result, double cpu) {
    ms.push_back(result.time_ms);
    cpu_ms.push_back(cpu);
    ++tried;
    usable += result.usable;
    ipopt += result.ipopt_iterations;
    qps += result.subproblems;
    costs.push_back(result.usable ? result.cost : std::nan(""));
    first_qp_ipopt += result.first_qp_iterations;
    first_qp_from_last_plan += result.first_qp_from_last_plan;
    if (std::isnan(result.seed_cost) || !result.usable) return;
    first_ms.push_back(std::isnan(result.early_ms) ? result.time_ms : result.early_ms);
    if (!std::isnan(result.early_ms)) {
      ++early;
      early_ratio.push_back(result.early_cost / result.cost);
    }
    if (result.cost < result.seed_cost) {
      ++lowered;
      early_returned += result.early_returned;
    } else if (result.stop == phri::SqpStop::kModelStationary) ++stationary;
  }
  /// The warm replans' row: the first plan's latency, cost decrease and the budget's price.
  void printWarmRow(const std::string& variant) const {
    if (first_ms.empty()) return;
    const int n = static_cast<int>(first_ms.size());
    char ratio[48] = "–";
    if (!early_ratio.empty()) {
      std::snprintf(ratio, sizeof ratio, "%.4f / %.4f", percentile(early_ratio, 0.5), percentile(early_ratio, 0.95));
    }
    char configurations[48] = "–";
    if (!early_configurations.empty()) {
      std::snprintf(configurations, sizeof configurations, "%.0f / %.0f", percentile(early_configurations, 0.5),
                    percentile(early_configurations, 0.9));
    }
    std::printf("| %s | %.1f | %.1f | %.1f | %d/%d (%d by the early plan alone) | %d | %d | %d | %s | %s | %.1f (%d of %d from the plan's last QP) |\n",
                variant.c_str(), percentile(first_ms, 0.5), percentile(first_ms, 0.99), percentile(ms, 0.99), lowered, n,
                early_returned, stationary, n - lowered - stationary, early, ratio, configurations, double(first_qp_ipopt) / tried,
                first_qp_from_last_plan, tried);
  }
  /// The benchmark's table row for `variant`, `kind` ("cold plan" or "warm replan").
  void printRow(const std::string& variant, const char* kind) const {
    if (tried == 0) return;
    std::printf("| %s | %s | %d/%d (%.1f%%) | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %.1f |\n", variant.c_str(), kind,
                usable, tried, 100.0 * usable / tried, percentile(ms, 0.5), percentile(ms, 0.95), percentile(ms, 0.99),
                percentile(cpu_ms, 0.5), percentile(cpu_ms, 0.95), double(ipopt) / tried, double(qps) / tried);
  }
};

struct Run {
  Tally cold, warm;
  std::map<std::string, Tally> cold_by_scene;
};

std::string fmtNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

/// One configuration of the planner to compare.
struct Variant {
  std::string name;  ///< the values of the options that vary, "default" when none does
  phri::PlannerOptions options;
  bool ipopt_timing = false;
};

/// One option the command line lists values for: each value's label and how it sets a variant.
struct Axis {
  std::string option;
  std::vector<std::pair<std::string, std::function<void(Variant&)>>> values;
};

/// Every combination of the axes' values, in order (the last axis varies fastest).
std::vector<Variant> combine(const Variant& base, const std::vector<Axis>& axes) {
  std::vector<Variant> variants{base};
  for (const Axis& axis : axes) {
    std::vector<Variant> next;
    for (const Variant& v : variants) {
      for (const auto& [label, apply] : axis.values) {
        Variant w = v;
        apply(w);
        if (axis.values.size() > 1) w.name += (w.name.empty() ? "" : ", ") + axis.option + " " + label;
        next.push_back(w);
      }
    }
    variants = next;
  }
  for (Variant& v : variants) {
    if (v.name.empty()) v.name = "default";
  }
  return variants;
}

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
  const double cold_cpu = cpuMs() - cpu;
  run.cold.add(cold, cold_cpu);
  run.cold_by_scene[problem.scene].add(cold, cold_cpu);
  std::printf("problem %2d cold: %-16s %8.1f ms  %5ld ipopt it  %3d QPs  %2d steps  %d inits  clearance %.3f  cost %.5f\n", k,
              phri::statusName(cold.status).c_str(), cold.time_ms, cold.ipopt_iterations, cold.subproblems,
              cold.iterations, cold.inits_tried, cold.min_clearance, cold.cost);
  if (!cold.usable) {
    std::printf("problem %2d cold: not usable: %s\n", k, cold.message.c_str());
    return;
  }
  // One correction at t = 5 s raises θ_table by 0.1; replan from the arm's state then.
  Eigen::VectorXd theta = request.theta;
  theta[table] += 0.1;
  cpu = cpuMs();
  int early_configurations = 0;  // the early plan's post-check: configurations it checked
  const PlanResult warm = planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta,
                                         [&](const PlanResult& early) { early_configurations = early.check.configurations; });
  run.warm.add(warm, cpuMs() - cpu);
  if (early_configurations > 0) run.warm.early_configurations.push_back(early_configurations);
  std::printf("problem %2d warm: %-16s %8.1f ms  %5ld ipopt it  %3d QPs  %2d steps  cost %.5f (seed %.5f)  early %.1f ms %.5f, "
              "its post-check %d configurations  first QP %d it%s%s%s\n",
              k, phri::statusName(warm.status).c_str(), warm.time_ms, warm.ipopt_iterations, warm.subproblems,
              warm.iterations, warm.cost, warm.seed_cost, warm.early_ms, warm.early_cost, early_configurations,
              warm.first_qp_iterations, warm.first_qp_from_last_plan ? " (from the plan's last QP)" : "",
              warm.early_returned ? "  returns the early plan" : "",
              warm.inits_tried > 1 ? ("  " + std::to_string(warm.inits_tried) + " seeds").c_str() : "");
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

/// The planner options a variant axis can take numbers for: flag, label in the tables, unit.
struct NumberOption {
  const char* flag;
  const char* label;
  const char* unit;
  double phri::PlannerOptions::*member;
};

const NumberOption* numberOption(const std::string& flag) {
  using O = phri::PlannerOptions;
  static const NumberOption options[] = {
      {"--budgets", "budget", " ms", &O::replan_budget_ms},
      {"--trust-boxes", "trust box", " rad", &O::trust_box},
      {"--warm-trust-boxes", "warm trust box", " rad", &O::warm_trust_box},
      {"--trust-expands", "trust expand", "", &O::trust_expand},
      {"--trust-shrinks", "trust shrink", "", &O::trust_shrink},
      {"--missed-pair-shrinks", "missed-pair shrink", "", &O::missed_pair_shrink},
      {"--check-distances", "check distance", " m", &O::check_distance},
      {"--stop-fractions", "min_approx_improve_frac", "", &O::min_approx_improve_frac},
      {"--substep-windows", "sub-step window", " m", &O::substep_row_window},
      {"--init-perturbations", "init perturbation", " rad", &O::init_perturbation},
  };
  for (const NumberOption& option : options) {
    if (flag == option.flag) return &option;
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned seed = 1;
  int problems = 30, across = 0, balls = 0, inits = phri::PlannerOptions().num_inits;
  double obstacle_scale = 1.0;
  std::string mode = "sqp";
  bool scaling = false;
  std::vector<Axis> axes;
  const auto onOffAxis = [&](const std::string& option, const std::string& list, std::function<void(Variant&, bool)> set) {
    Axis axis{option, {}};
    for (bool on : onOffList(list)) axis.values.push_back({on ? "on" : "off", [set, on](Variant& v) { set(v, on); }});
    axes.push_back(axis);
  };
  const auto numberAxis = [&](const std::string& option, const std::string& list, const std::string& unit,
                              std::function<void(Variant&, double)> set) {
    Axis axis{option, {}};
    for (const std::string& item : splitList(list)) {
      const double value = item == "all" ? 1e9 : std::stod(item);
      axis.values.push_back({item == "all" ? "all" : fmtNumber(value) + unit, [set, value](Variant& v) { set(v, value); }});
    }
    axes.push_back(axis);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (arg == "--seed") seed = static_cast<unsigned>(std::stoul(next()));
    else if (arg == "--problems") problems = std::stoi(next());
    else if (arg == "--across") across = std::stoi(next());
    else if (arg == "--balls") balls = std::stoi(next());
    else if (arg == "--obstacle-scale") obstacle_scale = std::stod(next());
    else if (arg == "--mode") mode = next();
    else if (arg == "--inits") inits = std::stoi(next());
    else if (arg == "--scaling") scaling = true;
    else if (arg == "--linear-solvers") {
      Axis axis{"linear solver", {}};
      for (const std::string& solver : splitList(next())) {
        axis.values.push_back({solver, [solver](Variant& v) { v.options.linear_solver = solver; }});
      }
      axes.push_back(axis);
    } else if (arg == "--ipopt-timing") {
      onOffAxis("Ipopt timing", next(), [](Variant& v, bool on) { v.ipopt_timing = on; });
    } else if (arg == "--qp-presolve") {
      onOffAxis("presolve", next(), [](Variant& v, bool on) { v.options.qp_presolve = on; });
    } else if (arg == "--qp-warm-start") {
      onOffAxis("QP warm start", next(), [](Variant& v, bool on) { v.options.qp_warm_start = on; });
    } else if (arg == "--replan-qp-warm-start") {
      onOffAxis("replan's first QP warm", next(), [](Variant& v, bool on) { v.options.replan_qp_warm_start = on; });
    } else if (arg == "--early-plan-from-trial") {
      onOffAxis("early plan from a trial", next(), [](Variant& v, bool on) { v.options.early_plan_from_trial = on; });
    } else if (arg == "--spacing-invariant") {
      onOffAxis("spacing-invariant cost", next(), [](Variant& v, bool on) { v.options.spacing_invariant_cost = on; });

    } else if (arg == "--postcheck-threads") {
      numberAxis("post-check threads", next(), "",
                 [](Variant& v, double value) { v.options.postcheck_threads = static_cast<int>(value); });
    } else if (const NumberOption* option = numberOption(arg)) {
      numberAxis(option->label, next(), option->unit,
                 [member = option->member](Variant& v, double value) { v.options.*member = value; });
    } else {
      std::cerr << "usage: phri_bench_planner [--seed N] [--problems N] [--across N] [--balls N] [--obstacle-scale X] [--mode sqp|nlp] [--inits N]"
                   " [--scaling] [--linear-solvers ma27,mumps] [--ipopt-timing off,on] [--qp-presolve on,off]"
                   " [--qp-warm-start off,on] [--replan-qp-warm-start off,on] [--early-plan-from-trial off,on] [--postcheck-threads 1,2]"
                   " [--spacing-invariant on,off] [--budgets 0,2]"
                   " [--substep-windows 0,0.01,all] [--stop-fractions 1e-3,3e-3]"
                   " [--trust-boxes 0.1,0.2] [--warm-trust-boxes 0.02,0.05]"
                   " [--trust-expands 1.5,2] [--trust-shrinks 0.1,0.3] [--check-distances 0.08,0.15]"
                   " [--init-perturbations 0.6,1.2]\n";
      return 2;
    }
  }
  Variant base_variant;
  base_variant.options.mode = phri::parseMode(mode, "--mode");
  base_variant.options.num_inits = inits;
  const std::vector<Variant> variants = combine(base_variant, axes);
  const phri::Task base = phri::loadTask(std::string(PHRI_SOURCE_DIR) + "/deploy/tasks/default.yaml");
  std::mt19937 rng(seed);
  std::vector<Problem> set;
  for (int k = 0; k < problems; ++k) set.push_back(makeProblem(base, rng));
  // Obstacles across the path sit at 0.3, 0.5 and 0.7 of the way, in turns.
  const auto along = [](int k) { return 0.3 + 0.2 * (k % 3); };
  for (int k = 0; k < across; ++k) {  // box and post in turn
    const auto kind = (k / 3) % 2 == 1 ? AcrossObstacle::kPost : AcrossObstacle::kBox;
    set.push_back(makeAcrossProblem(base, rng, along(k), kind, obstacle_scale));
  }
  // Balls come last, so the sets of before keep their problems.
  for (int k = 0; k < balls; ++k) set.push_back(makeAcrossProblem(base, rng, along(k), AcrossObstacle::kBall, obstacle_scale));
  const int total = static_cast<int>(set.size());
  const int table = base.featureSet().find("table");

  // Variants take turns on each problem, so a slow spell of this shared machine hits all alike.
  std::vector<Run> runs(variants.size());
  int straight_in_collision = 0;
  for (int k = 0; k < total; ++k) {
    straight_in_collision += straightLineCollides(set[k], base_variant.options.margin);
    for (size_t v = 0; v < variants.size(); ++v) {
      phri::setIpoptTimingStatistics(variants[v].ipopt_timing);
      std::printf("[%s] ", variants[v].name.c_str());
      runProblem(set[k], k, variants[v].options, table, runs[v]);
    }
  }
  std::printf("\nmode %s, seed %u, %d problems (%d random, %d across the path, %d balls across it; %d with the straight line in "
              "collision), %d inits\n",
              mode.c_str(), seed, total, problems, across, balls, straight_in_collision, inits);
  std::printf("| variant | | success | median ms | p95 ms | p99 ms | median CPU ms | p95 CPU ms | mean Ipopt iterations | mean QPs |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t v = 0; v < variants.size(); ++v) {
    runs[v].cold.printRow(variants[v].name, "cold plan");
    runs[v].warm.printRow(variants[v].name, "warm replan");
  }
  std::printf("\ncold plans by scene\n| variant | scene | success | median ms | p95 ms | p99 ms | median CPU ms | p95 CPU ms | mean Ipopt iterations | mean QPs |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t v = 0; v < variants.size(); ++v) {
    for (const auto& [scene, tally] : runs[v].cold_by_scene) tally.printRow(variants[v].name, scene.c_str());
  }
  std::printf("\nwarm replans: first plan out (the early one, or the converged one), cost under the new θ̂ against the seed's\n"
              "| variant | first plan p50 ms | first plan p99 ms | converged p99 ms | cost below the seed's | not below, model stationary | not below, stuck | early plans | early cost / converged, median / p95 | early plan's post-check configurations, median / p90 | first QP's Ipopt iterations, mean |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t v = 0; v < variants.size(); ++v) runs[v].warm.printWarmRow(variants[v].name);
  if (variants.size() > 1) {
    std::printf("\nratio of median CPU ms to the first variant's (cold / warm):");
    for (size_t v = 1; v < variants.size(); ++v) {
      std::printf(" %s %.2f / %.2f;", variants[v].name.c_str(),
                  percentile(runs[v].cold.cpu_ms, 0.5) / percentile(runs[0].cold.cpu_ms, 0.5),
                  percentile(runs[v].warm.cpu_ms, 0.5) / percentile(runs[0].warm.cpu_ms, 0.5));
    }
    std::printf("\n");
    // Speed bought with worse plans is no gain: each cold plan's cost against the first
    // variant's on the same problem (relative, where that cost is not near 0).
    std::printf("cold plan cost against the first variant's, per problem, relative difference median / p95 / max, and lower / higher by > 1e-4:");
    for (size_t v = 1; v < variants.size(); ++v) {
      std::vector<double> relative;
      int lower = 0, higher = 0;
      const std::vector<double>& base = runs[0].cold.costs;
      for (size_t k = 0; k < base.size(); ++k) {
        const double mine = runs[v].cold.costs[k];
        if (std::isnan(base[k]) || std::isnan(mine) || std::abs(base[k]) < 0.05) continue;
        relative.push_back((mine - base[k]) / std::abs(base[k]));
        lower += relative.back() < -1e-4;
        higher += relative.back() > 1e-4;
      }
      if (relative.empty()) continue;
      std::printf(" %s %+.4f / %+.4f / %+.4f, %d / %d of %zu;", variants[v].name.c_str(), percentile(relative, 0.5),
                  percentile(relative, 0.95), *std::max_element(relative.begin(), relative.end()), lower, higher,
                  relative.size());
    }
    std::printf("\n");
  }

  if (scaling) {
    // Cold plans of the first 10 problems at four spacings, the variants in turns.
    const std::vector<int> sizes = {10, 20, 41, 80};
    const int count = std::min(total, 10);
    std::vector<std::vector<Tally>> tallies(variants.size(), std::vector<Tally>(sizes.size()));
    for (int k = 0; k < count; ++k) {
      for (size_t n = 0; n < sizes.size(); ++n) {
        for (size_t v = 0; v < variants.size(); ++v) {
          phri::setIpoptTimingStatistics(variants[v].ipopt_timing);
          phri::Planner planner(set[k].task, variants[v].options);
          PlanRequest request = planner.defaultRequest();
          request.theta[table] = 0.1;
          request.spacing = request.duration / (sizes[n] - 1);
          const double cpu = cpuMs();
          const PlanResult result = planner.plan(request);
          tallies[v][n].add(result, cpuMs() - cpu);
        }
      }
    }
    std::printf("\n| variant | waypoints N | median ms | median CPU ms | success | mean Ipopt iterations | mean QPs | median ms / N = 10's |\n"
                "|---|---|---|---|---|---|---|---|\n");
    for (size_t v = 0; v < variants.size(); ++v) {
      for (size_t n = 0; n < sizes.size(); ++n) {
        const Tally& t = tallies[v][n];
        std::printf("| %s | %d | %.1f | %.1f | %d/%d | %.0f | %.1f | %.1f |\n", variants[v].name.c_str(), sizes[n],
                    percentile(t.ms, 0.5), percentile(t.cpu_ms, 0.5), t.usable, t.tried, double(t.ipopt) / t.tried,
                    double(t.qps) / t.tried, percentile(t.ms, 0.5) / percentile(tallies[v][0].ms, 0.5));
      }
    }
  }
  return 0;
}
