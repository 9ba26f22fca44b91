// Tests of the planner (common/planning): collision distances and their linearisation, the
// Ipopt QP adapter, and the planner's guarantees on the JACO table scene.
#include <gtest/gtest.h>

#include <coin/IpUtils.hpp>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>
#include <nlohmann/json.hpp>

#include <phri/config/planner_options_file.hpp>
#include <phri/features/trajectory_kinematics.hpp>
#include <phri/formats/trajectory_file.hpp>
#include <phri/planning/collision.hpp>
#include <phri/planning/ipopt_solver.hpp>
#include <phri/planning/planner.hpp>
#include <phri/planning/sqp_model.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<int>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

std::string list(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

const Eigen::VectorXd kStart = vec({1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245});
const Eigen::VectorXd kGoal = vec({3.6792, 1.7733, 0.2094, 2.0019, 3.8781, 4.2953, 5.6200});
// Found by a seeded search of the table scene: both ends clear, the joint-space line between
// them takes link 7 about 9 cm into the table.
const Eigen::VectorXd kLowA = vec({0.5629, 1.6400, 3.7486, 3.4258, 4.2473, 3.9402, 4.7863});
const Eigen::VectorXd kLowB = vec({1.7163, 1.2321, 4.8956, 1.9440, 5.4667, 4.3254, 5.8276});
// Link 7 about 10 cm inside the table.
const Eigen::VectorXd kInTable = vec({5.4959, 5.0660, 3.9387, 5.4168, 3.5099, 2.3650, 5.3467});

/// A task file in `dir`: the JACO and the table scene plus `extra_objects` (YAML list items).
std::string writeTask(const test::TempDir& dir, const Eigen::VectorXd& start, const std::string& goal_line,
                      const std::string& extra_objects = "", const std::string& planner = "", double duration = 10.0,
                      double spacing = 1.0) {
  std::ifstream scene_in(test::sourcePath("deploy/scenes/table.yaml"));
  std::string scene((std::istreambuf_iterator<char>(scene_in)), std::istreambuf_iterator<char>());
  const std::string scene_path = dir.file("scene.yaml", scene + extra_objects);
  std::string task = "robot: " + test::jacoUrdf() + "\nscene: " + scene_path +
                     "\nfeature_frame: {link: j2s7s300_link_7}\n"
                     "features:\n  - {name: efficiency}\n  - {name: table}\n  - {name: cup, offset: 1.5}\n"
                     "start: " + list(start) + "\n" + goal_line + "\nduration: " + std::to_string(duration) +
                     "\nwaypoint_spacing: " + std::to_string(spacing) + "\n";
  if (!planner.empty()) task += "planner:\n" + planner;
  return dir.file("task.yaml", task);
}

double minClearanceAlong(CollisionChecker& checker, const Eigen::MatrixXd& w, int substeps) {
  double worst = 1e9;
  for (int t = 0; t + 1 < w.rows(); ++t) {
    for (int k = 0; k <= substeps; ++k) {
      const double s = static_cast<double>(k) / substeps;
      const Eigen::VectorXd q = ((1 - s) * w.row(t) + s * w.row(t + 1)).transpose();
      worst = std::min(worst, checker.clearance(q).scene);
    }
  }
  return worst;
}

// ---- collision ----

TEST(Collision, LinearisationMatchesFiniteDifferencesOfTheSignedDistance) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene, {0.3, true});
  // A configuration near the table (link 7 just above it) and one inside it.
  for (const Eigen::VectorXd& q : {kLowA, kInTable}) {
    std::vector<Contact> contacts;
    checker.contacts(q, contacts, true);
    ASSERT_FALSE(contacts.empty());
    int compared = 0;
    for (const Contact& contact : contacts) {
      if (std::abs(contact.distance) < 1e-3) continue;  // the normal is ill-defined at contact
      Eigen::VectorXd numeric(q.size());
      for (int j = 0; j < q.size(); ++j) {
        const double h = 1e-6;
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h, qm[j] -= h;
        std::vector<Contact> cp, cm;
        checker.contacts(qp, cp, false);
        checker.contacts(qm, cm, false);
        const auto find = [&](const std::vector<Contact>& cs) {
          for (const Contact& c : cs) {
            if (c.pair == contact.pair) return c.distance;
          }
          return std::nan("");
        };
        numeric[j] = (find(cp) - find(cm)) / (2 * h);
      }
      // FCL's GJK witness points are accurate to about 1e-4 m, which tilts the normal a little.
      EXPECT_LT((numeric - contact.gradient).norm(), 1e-3 * std::max(1.0, numeric.norm()))
          << checker.describe(contact.pair) << " at d=" << contact.distance << "\nnumeric " << numeric.transpose()
          << "\nanalytic " << contact.gradient.transpose();
      ++compared;
    }
    EXPECT_GT(compared, 0);
  }
}

TEST(Collision, SelfDistanceOfTwoCapsulesHasItsClosedForm) {
  // The JACO's link 5 and link 7: at the candle pose the wrist is straight and the gap between
  // link 5's capsule (ends at joint 6, radius 0.035) and link 7's sphere at joint 7
  // (radius 0.04, 0.10375 m further) is 0.10375 − 0.035 − 0.04 along the axis.
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  const Clearance c = checker.clearance(Eigen::VectorXd::Constant(7, M_PI));
  EXPECT_NEAR(c.self, 0.10375 - 0.035 - 0.04, 1e-9) << checker.describe(c.self_pair);
}

TEST(Collision, ConfigurationInsideTheTableHasNegativeDistance) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  const Clearance c = checker.clearance(kInTable);
  EXPECT_LT(c.scene, -0.05);
  EXPECT_NE(checker.describe(c.scene_pair).find("table"), std::string::npos);
  EXPECT_GT(checker.clearance(kStart).scene, 0.05);
}

TEST(Collision, MotionRadiiBoundTheSpeedOfEveryCapsulePoint) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  ForwardKinematics fk(*task.robot);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*task.robot, rng);
    Eigen::VectorXd direction(7);
    for (int j = 0; j < 7; ++j) direction[j] = normal(rng);
    fk.update(q);
    std::vector<Eigen::Isometry3d> before(task.robot->numLinks());
    for (int l = 0; l < task.robot->numLinks(); ++l) before[l] = fk.linkPose(l);
    fk.update(q + kStep * direction);
    for (int c = 0; c < static_cast<int>(checker.shapes().size()); ++c) {
      const CollisionChecker::Capsule& capsule = checker.shapes()[c];
      const double bound = checker.motionRadii(c).dot(direction.cwiseAbs());
      // The capsule's surface points farthest out: its axis ends pushed out by the radius.
      for (const Eigen::Vector3d& end : {capsule.a, capsule.b}) {
        for (int axis = 0; axis < 3; ++axis) {
          const Eigen::Vector3d point = end + capsule.radius * Eigen::Vector3d::Unit(axis);
          const double speed = (fk.linkPose(capsule.link) * point - before[capsule.link] * point).norm() / kStep;
          EXPECT_LE(speed, bound * (1 + 1e-6) + 1e-9) << "capsule " << c << " trial " << trial;
        }
      }
    }
  }
}

TEST(Collision, MotionCheckFindsEveryViolationDenseSamplingFinds) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  CollisionChecker::MotionCheckOptions options;
  // The line through the table is caught, where dense sampling also sees it.
  const CollisionChecker::MotionCheck through = checker.checkMotion(kLowA, kLowB, 0.0, options);
  EXPECT_FALSE(through.clear);
  EXPECT_NE(checker.describe(through.pair).find("table"), std::string::npos);
  EXPECT_LT(checker.clearance((1 - through.s) * kLowA + through.s * kLowB).scene, options.scene_margin);
  // Grazing motions: seeded lines between clear ends that cut into the margin, moved
  // out along the distance gradient until 2000 samples find their deepest point 2 mm or 0.5 mm
  // inside the margin, or 1 mm outside it. The check must fail the first two and pass the last.
  const auto along = [](const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, int k, int n) {
    return Eigen::VectorXd(q0 + (static_cast<double>(k) / n) * (q1 - q0));
  };
  // The smallest sampled clearance of a line (scene, or self if that is below its margin).
  const auto sampled = [&](const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, int n, Eigen::VectorXd* deepest) {
    double worst = 1e9;
    for (int k = 0; k <= n; ++k) {
      const Clearance c = checker.clearance(along(q0, q1, k, n));
      if (c.self < options.self_margin) return -1.0;
      if (c.scene < worst) {
        worst = c.scene;
        if (deepest) *deepest = along(q0, q1, k, n);
      }
    }
    return worst;
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> wiggle(-0.25, 0.25);
  int lines = 0, caught = 0, passed = 0;
  for (int candidate = 0; candidate < 2000 && lines < 4; ++candidate) {
    Eigen::VectorXd q0 = kLowA, q1 = kLowB;  // lines near the one through the table
    for (int j = 0; j < 7; ++j) q0[j] += wiggle(rng), q1[j] += wiggle(rng);
    if (std::min(checker.clearance(q0).scene, checker.clearance(q1).scene) < options.scene_margin + 0.01) continue;
    Eigen::VectorXd deepest;
    const double worst = sampled(q0, q1, 100, &deepest);
    if (worst < 0.0 || worst > options.scene_margin - 0.003) continue;
    std::vector<Contact> contacts;
    checker.contacts(deepest, contacts, true);
    const auto closest = std::min_element(contacts.begin(), contacts.end(), [&](const Contact& x, const Contact& y) {
      return (checker.pairs()[x.pair].self() ? 1e9 : x.distance) < (checker.pairs()[y.pair].self() ? 1e9 : y.distance);
    });
    if (closest == contacts.end() || closest->gradient.norm() < 1e-3) continue;
    const Eigen::VectorXd out = closest->gradient / closest->gradient.squaredNorm();  // +1 m per unit, to first order
    ++lines;
    for (const double depth : {-0.002, -0.0005, 0.001}) {
      double lo = 0.0, hi = options.scene_margin - worst + 0.02;
      for (int k = 0; k < 14; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double d = sampled(q0 + mid * out, q1 + mid * out, 2000, nullptr);
        (d >= 0.0 && d < options.scene_margin + depth ? lo : hi) = mid;
      }
      const Eigen::VectorXd a = q0 + hi * out, b = q1 + hi * out;
      const double d = sampled(a, b, 2000, nullptr);
      if (d < 0.0 || std::min(checker.clearance(a).scene, checker.clearance(b).scene) < options.scene_margin) continue;
      const CollisionChecker::MotionCheck check = checker.checkMotion(a, b, 0.0, options);
      if (d < options.scene_margin - options.resolution) {
        EXPECT_FALSE(check.clear) << "line " << lines << ": sampled " << d;
        ++caught;
      } else if (d > options.scene_margin) {
        EXPECT_TRUE(check.clear) << "line " << lines << ": sampled " << d;
        ++passed;
      }
    }
  }
  EXPECT_EQ(lines, 4);
  EXPECT_GE(caught, 6);
  EXPECT_GE(passed, 3);
}

// ---- the SQP's convex model ----

TEST(SqpModel, PresolveLeavesTheQpSolutionUnchanged) {
  // The straight line through the table: violated and far collision terms, velocity rows.
  test::TempDir dir;
  const Task task = loadTask(writeTask(dir, kLowA, "goal: " + list(kLowB)));
  CollisionChecker checker(*task.robot, task.scene, {0.08, 0.025, true});
  PlannerOptions with, without;
  without.qp_presolve = false;
  PlanningGoal goal;
  goal.joints = kLowB;
  const auto problemWith = [&](const PlannerOptions& options) {
    return TrajectoryProblem(*task.robot, task.featureSet().subset({"table"}), Eigen::VectorXd::Constant(1, 0.5), 1.0,
                             checker, task.frame, options, kLowA, goal, 11, 1.0);
  };
  TrajectoryProblem presolved = problemWith(with), full = problemWith(without);
  SqpIterate at;
  at.x = full.variables(task.straightLine().waypoints);
  evaluateIterate(full, at, true);
  ASSERT_GT(at.violation, 0.05);
  IpoptSettings tight;
  tight.tolerance = tight.constraint_tolerance = 1e-10;
  tight.linear_solver = "ma27";
  IpoptSolver solver(tight);
  for (const double trust : {0.02, 0.1, 0.3}) {
    SparseQp small, large;
    buildConvexModel(presolved, at, 10.0, trust, small);
    buildConvexModel(full, at, 10.0, trust, large);
    EXPECT_LT(small.numConstraints(), large.numConstraints()) << "trust " << trust;
    const IpoptOutcome a = solver.solve(small, Eigen::VectorXd::Zero(small.n));
    const IpoptOutcome b = solver.solve(large, Eigen::VectorXd::Zero(large.n));
    ASSERT_TRUE(a.solved && b.solved) << a.status << " / " << b.status;
    const int n = full.numVariables();
    EXPECT_NEAR(small.value(a.x), large.value(b.x), 1e-7) << "trust " << trust;
    EXPECT_LT((a.x.head(n) - b.x.head(n)).lpNorm<Eigen::Infinity>(), 1e-5) << "trust " << trust;
  }
}

// ---- Ipopt QP ----

// In phri's own executables (this test links phri_runtime) Ipopt's task timing is replaced: off,
// CpuTime is a wall clock and SysTime 0; on, both are the process's CPU times again.
TEST(IpoptTiming, PhrisExecutablesReplaceIpoptsCpuTime) {
  const auto whileSleeping = [] {
    const double cpu = Ipopt::CpuTime(), sys = Ipopt::SysTime();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return std::make_pair(Ipopt::CpuTime() - cpu, Ipopt::SysTime() - sys);
  };
  ASSERT_FALSE(ipoptTimingStatistics());
  const auto [wall, sys_off] = whileSleeping();
  EXPECT_GT(wall, 0.18);
  EXPECT_EQ(sys_off, 0.0);
  setIpoptTimingStatistics(true);
  const auto [cpu, sys_on] = whileSleeping();
  setIpoptTimingStatistics(false);
  EXPECT_LT(cpu, 0.1);
  EXPECT_LT(sys_on, 0.1);
}

TEST(IpoptQp, SolvesAnInequalityConstrainedQp) {
  // min ½‖x‖² − x₀ − 2x₁  s.t.  x₀ + x₁ ≤ 1,  x₀ ≥ 0.25: the optimum is (0.25, 0.75).
  SparseQp qp;
  qp.reset(2);
  qp.h_rows = {0, 1}, qp.h_cols = {0, 1}, qp.h_values = {1.0, 1.0};
  qp.c << -1.0, -2.0;
  qp.x_lower[0] = 0.25;
  qp.addRow({{0, 1.0}, {1, 1.0}}, -2e19, 1.0);
  IpoptSolver solver;
  const IpoptOutcome outcome = solver.solve(qp, Eigen::Vector2d(0.5, 0.0));
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_NEAR(outcome.x[0], 0.25, 1e-6);
  EXPECT_NEAR(outcome.x[1], 0.75, 1e-6);
  EXPECT_GT(outcome.iterations, 0);
  EXPECT_EQ(solver.totalIterations(), outcome.iterations);
}

// ---- planner ----

TEST(Planner, MeetsStartAndJointGoalExactlyOnThePapersTask) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.theta[task.featureSet().find("table")] = 0.5;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_EQ(result.status, PlanStatus::kConverged);
  const Eigen::MatrixXd& w = result.trajectory.waypoints;
  ASSERT_EQ(w.rows(), 41);
  EXPECT_LT((w.row(0).transpose() - kStart).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((w.row(40).transpose() - kGoal).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_GE(result.min_clearance, planner.options().self_margin);
  EXPECT_DOUBLE_EQ(result.trajectory.times[40], 20.0);
}

TEST(Planner, MeetsAnEndEffectorGoalPositionTo1e6) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.goal.joints.reset();
  request.goal.position = Eigen::Vector3d(-0.465, 0.290, 0.695);  // the authors' goal, link 7 origin
  request.duration = 10.0, request.spacing = 1.0;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  const Eigen::Vector3d end = kinematics.at(result.trajectory.waypoints.bottomRows<1>().transpose(), false).position;
  EXPECT_LT((end - *request.goal.position).norm(), 1e-6);
  EXPECT_LT((result.trajectory.waypoints.row(0).transpose() - kStart).norm(), 1e-12);
}

TEST(Planner, MeetsAnEndEffectorPoseGoalTo1e6) {
  // A pose link 7 reaches within a quarter turn of its start orientation: position and
  // orientation at the start with joints 1, 5 and 6 turned by 0.5 rad.
  const Task task = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  const FrameSample target = kinematics.at(kStart + vec({0.5, 0, 0, 0, 0.5, 0.5, 0}), false);
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.goal.joints.reset();
  request.goal.position = target.position;
  request.goal.orientation = target.rotation;
  request.duration = 10.0, request.spacing = 1.0;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  const FrameSample end = kinematics.at(result.trajectory.waypoints.bottomRows<1>().transpose(), false);
  EXPECT_LT((end.position - target.position).norm(), 1e-6);
  EXPECT_LT((end.rotation - target.rotation).norm(), 1e-6);
  // A rotation that is not one is bad input.
  request.goal.orientation = 2.0 * target.rotation;
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
}

TEST(Planner, StraightLineSeedThroughTheTableBecomesCollisionFree) {
  test::TempDir dir;
  const Task task = loadTask(writeTask(dir, kLowA, "goal: " + list(kLowB)));
  Planner planner(task);
  ASSERT_LT(minClearanceAlong(planner.checker(), task.straightLine().waypoints, 20), -0.05);
  // The straight line fails the independent post-check…
  EXPECT_FALSE(planner.postCheck(task.straightLine().waypoints, planner.defaultRequest()).passed);
  // …and the planner, seeded with it, leaves the table alone.
  const PlanResult result = planner.plan(planner.defaultRequest());
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_GE(minClearanceAlong(planner.checker(), result.trajectory.waypoints, 50), planner.options().margin);
  EXPECT_GE(result.check.scene_clearance, planner.options().margin);
}

TEST(Planner, GoesAroundAKnownObstacleBetweenStartAndGoal) {
  // A 20 cm box where the straight line's end effector passes half-way.
  const Task plain = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*plain.robot, plain.frame);
  const Eigen::Vector3d middle = kinematics.at(plain.straightLine().waypoints.row(20).transpose(), false).position;
  test::TempDir dir;
  const std::string box = "  - name: obstacle\n    shape: box\n    half_extents: [0.1, 0.1, 0.1]\n    pose: {xyz: [" +
                          std::to_string(middle.x()) + ", " + std::to_string(middle.y()) + ", " +
                          std::to_string(middle.z()) + "]}\n    collision: true\n";
  const Task task = loadTask(writeTask(dir, kStart, "goal: " + list(kGoal), box, "", 20.0, 1.0));
  Planner planner(task);
  ASSERT_LT(minClearanceAlong(planner.checker(), task.straightLine().waypoints, 10), 0.0);
  const PlanResult result = planner.plan(planner.defaultRequest());
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_GE(minClearanceAlong(planner.checker(), result.trajectory.waypoints, 50), planner.options().margin);
  // Around it: the hand's path keeps out of the box (plus the hand's radius).
  double closest = 1e9;
  for (int t = 0; t < result.trajectory.numWaypoints(); ++t) {
    const Eigen::Vector3d p = kinematics.at(result.trajectory.waypoints.row(t).transpose(), false).position;
    closest = std::min(closest, ((p - middle).cwiseAbs() - Eigen::Vector3d::Constant(0.1)).cwiseMax(0.0).norm());
  }
  EXPECT_GT(closest, 0.04);
}

TEST(Planner, LargerTableWeightLowersTheEndEffectorHeightProfile) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  const int table = task.featureSet().find("table");
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  std::vector<double> mean_height;
  for (double theta : {0.0, 0.5}) {
    PlanRequest request = planner.defaultRequest();
    request.duration = 10.0, request.spacing = 1.0;
    request.theta[table] = theta;
    const PlanResult result = planner.plan(request);
    ASSERT_TRUE(result.usable) << theta << ": " << result.message;
    double sum = 0.0;
    for (int t = 1; t + 1 < result.trajectory.numWaypoints(); ++t) {
      sum += kinematics.at(result.trajectory.waypoints.row(t).transpose(), false).position.z();
    }
    mean_height.push_back(sum / (result.trajectory.numWaypoints() - 2));
  }
  EXPECT_LT(mean_height[1], mean_height[0] - 0.05) << mean_height[0] << " → " << mean_height[1];
}

TEST(Planner, UnreachableGoalPositionIsReportedInfeasibleNotPlanned) {
  test::TempDir dir;
  const Task task = loadTask(writeTask(dir, kStart, "goal_position: [3.0, 0.0, 0.5]", "", "  num_inits: 1\n"));
  Planner planner(task, loadPlannerOptions(task.source));
  const PlanResult result = planner.plan(planner.defaultRequest());
  EXPECT_FALSE(result.usable);
  EXPECT_EQ(result.status, PlanStatus::kInfeasible) << statusName(result.status) << ": " << result.message;
  EXPECT_GT(result.max_violation, 1.0);
}

TEST(Planner, StartInCollisionIsReportedWithoutPlanning) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.start = kInTable;
  const PlanResult result = planner.plan(request);
  EXPECT_EQ(result.status, PlanStatus::kStartInCollision);
  EXPECT_FALSE(result.usable);
  EXPECT_NE(result.message.find("table"), std::string::npos) << result.message;
  EXPECT_EQ(result.subproblems, 0);
}

TEST(Planner, BadRequestsAreBadInput) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.theta = Eigen::VectorXd::Ones(2);
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
  request = planner.defaultRequest();
  request.start[1] = 0.1;  // joint 2 below its lower limit 0.820
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
  request = planner.defaultRequest();
  request.theta.setZero();  // no efficiency weight: the subproblems are not strictly convex
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
}

TEST(Planner, WarmReplanAfterAThetaChangeStartsFromThePreviousPlan) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.duration = 10.0, request.spacing = 1.0;
  const int table = task.featureSet().find("table");
  request.theta[table] = 0.3;
  const PlanResult cold = planner.plan(request);
  ASSERT_TRUE(cold.usable) << cold.message;
  // A correction at t = 3 s nudges θ_table; replan from the state the arm is in.
  const Eigen::VectorXd q_now = cold.trajectory.positionAt(3.0);
  Eigen::VectorXd theta = request.theta;
  theta[table] = 0.35;
  const PlanResult warm = planner.replan(cold.trajectory, 3.0, q_now, theta);
  ASSERT_TRUE(warm.usable) << warm.message;
  EXPECT_EQ(warm.trajectory.numWaypoints(), 8);
  EXPECT_LT((warm.trajectory.waypoints.row(0).transpose() - q_now).norm(), 1e-12);
  EXPECT_LT((warm.trajectory.waypoints.bottomRows<1>().transpose() - kGoal).norm(), 1e-6);
  EXPECT_EQ(warm.inits_tried, 1);
  EXPECT_LT(warm.ipopt_iterations, cold.ipopt_iterations);
}

TEST(Planner, FullNlpModePlansTheSameTask) {
  const Task task = loadTask(test::defaultTask());
  PlannerOptions options;
  options.mode = PlannerMode::kNlp;
  Planner planner(task, options);
  PlanRequest request = planner.defaultRequest();
  request.duration = 10.0, request.spacing = 1.0;
  request.theta[task.featureSet().find("table")] = 0.3;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_EQ(result.subproblems, result.inits_tried);
}

// ---- command line ----

TEST(PlanCli, WritesTheTrajectoryAndAJsonReport) {
  test::TempDir dir;
  const std::string out = dir.path("plan.json");
  const auto result = test::runCli("plan --task " + test::defaultTask() + " --theta 1,0.2,0,0,0,0 --out " + out);
  ASSERT_EQ(result.exit_code, 0) << result.err << result.out;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["status"], "converged");
  EXPECT_TRUE(report["usable"].get<bool>());
  for (const char* key : {"iterations", "time_ms", "min_clearance", "max_violation", "ipopt_iterations"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  const Trajectory plan = readTrajectoryFile(out);
  EXPECT_EQ(plan.numWaypoints(), 41);
  // Warm start from it.
  const auto again = test::runCli("plan --task " + test::defaultTask() + " --theta 1,0.2,0,0,0,0 --init " + out);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_LE(nlohmann::json::parse(again.out)["ipopt_iterations"].get<int>(), report["ipopt_iterations"].get<int>());
}

TEST(PlanCli, BadInputIsOneLineAndExitCode2) {
  test::TempDir dir;
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --theta 1,2"), "--theta");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --theta 1,x,0,0,0,0"), "--theta");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --init " + dir.path("missing.json")), "missing.json");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --mode fast"), "--mode");
  const std::string bad_option = writeTask(dir, kStart, "goal: " + list(kGoal), "", "  trust_shrink: 2\n");
  test::expectOneLineError(test::runCli("plan --task " + bad_option), "trust_shrink");
  const std::string unknown = writeTask(dir, kStart, "goal: " + list(kGoal), "", "  margn: 0.1\n");
  test::expectOneLineError(test::runCli("plan --task " + unknown), "margn");
  const std::string below = writeTask(dir, vec({1.8186, 0.1, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245}), "goal: " + list(kGoal));
  test::expectOneLineError(test::runCli("plan --task " + below), "limits");
}

TEST(PlanCli, StartInCollisionExitsNonZeroWithItsStatus) {
  test::TempDir dir;
  const auto result = test::runCli("plan --task " + writeTask(dir, kInTable, "goal: " + list(kGoal)));
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out)["status"], "start_in_collision");
}

}  // namespace
}  // namespace phri
