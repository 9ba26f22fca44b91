// Collision distances and their linearisation, motion radii and the continuous motion check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <phri/planning/collision.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include "planning_support.hpp"

namespace phri {
namespace {

using test::kInTable;
using test::kLowA;
using test::kLowB;
using test::kStart;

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

TEST(Collision, APathsSubStepCountsAreEachSegmentsOwn) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene, {0.08, true});
  // Segments of very different lengths: still, short, and a swing of every joint.
  Eigen::MatrixXd path(5, kLowA.size());
  path.row(0) = kLowA.transpose();
  path.row(1) = kLowA.transpose();
  path.row(2) = (0.9 * kLowA + 0.1 * kLowB).transpose();
  path.row(3) = kLowB.transpose();
  path.row(4) = (kLowB + Eigen::VectorXd::Constant(kLowB.size(), 0.8)).transpose();
  const std::vector<int> counts = checker.substepCounts(path, 0.02);
  ASSERT_EQ(counts.size(), 4u);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(counts[t], checker.substeps(path.row(t).transpose(), path.row(t + 1).transpose(), 0.02)) << "segment " << t;
  }
  EXPECT_EQ(counts[0], 1) << "a segment that does not move still has its end checked";
  EXPECT_GT(counts[3], counts[1]);
  EXPECT_TRUE(checker.substepCounts(path.topRows(1), 0.02).empty());
}

// The SQP asks for pairs beyond the check distance that a trial met: they come back with the
// distance and gradient a checker of longer reach gives, and only the ones asked for.
TEST(Collision, PairsAskedForAreMeasuredHoweverFar) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene, {0.08, 0.025, true});
  CollisionChecker everything(*task.robot, task.scene, {100.0, 100.0, true});
  std::vector<Contact> near, all;
  checker.contacts(kLowA, near, true);
  everything.contacts(kLowA, all, true);
  std::vector<int> far;
  for (const Contact& contact : all) {
    const bool self = checker.pairs()[contact.pair].self();
    if (contact.distance >= (self ? 0.025 : 0.08)) far.push_back(contact.pair);
  }
  ASSERT_GE(far.size(), 3u);
  const std::vector<int> asked = {far[0], far[far.size() / 2], far.back()};
  std::vector<Contact> with;
  checker.contacts(kLowA, with, true, asked);
  EXPECT_EQ(with.size(), near.size() + asked.size());
  for (const int pair : asked) {
    const auto in = [pair](const std::vector<Contact>& contacts) {
      return std::find_if(contacts.begin(), contacts.end(), [pair](const Contact& c) { return c.pair == pair; });
    };
    ASSERT_NE(in(with), with.end()) << checker.describe(pair);
    EXPECT_EQ(in(near), near.end()) << checker.describe(pair);
    EXPECT_NEAR(in(with)->distance, in(all)->distance, 1e-12) << checker.describe(pair);
    EXPECT_LT((in(with)->gradient - in(all)->gradient).norm(), 1e-12) << checker.describe(pair);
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

// An arm pressed into the table and the laptop on it has several pairs inside at once. The
// clearance is the deepest of them: a pair whose bounding boxes overlap can be at any depth,
// so it is measured even after a shallower one was found (a soak's planner was told 3 mm when
// another pair was deeper, and judged its way out against that).
TEST(Collision, TheClearanceOfAStartInsideSeveralObstaclesIsTheDeepestPair) {
  const Task task = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  CollisionChecker checker(*task.robot, task.scene);
  std::mt19937 rng(3);
  int checked = 0, several_inside = 0;
  for (int k = 0; k < 20000 && checked < 200; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(*task.robot, rng);
    std::vector<Contact> contacts;
    checker.contacts(q, contacts, false);
    double deepest = std::numeric_limits<double>::infinity();
    int inside = 0;
    for (const Contact& c : contacts) {
      if (checker.pairs()[c.pair].self()) continue;
      deepest = std::min(deepest, c.distance);
      inside += c.distance < 0.0;
    }
    if (!(deepest < 0.0)) continue;
    ++checked;
    several_inside += inside > 1;
    const Clearance clearance = checker.clearance(q);
    EXPECT_DOUBLE_EQ(clearance.scene, deepest) << checker.describe(clearance.scene_pair);
  }
  EXPECT_EQ(checked, 200);
  EXPECT_GT(several_inside, 50);
}

// A way out of an obstacle is checked at the start's own depth: a margin so far inside that
// margin + max_motion is below zero. The pairs inside must still be measured there (their
// boxes overlap, a gap of 0 that bounds nothing), so a motion that stays as deep as it began,
// and not deeper, is told apart from one that must come out a little.
TEST(Collision, AMotionCheckWithAMarginInsideAnObstacleMeasuresThePairsInside) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  const double depth = checker.clearance(kInTable).scene;
  ASSERT_LT(depth, -0.05);
  CollisionChecker::MotionCheckOptions options;
  options.max_motion = 0.03;
  options.scene_margin = depth - 1e-4;  // no closer than the start: a standing arm passes
  EXPECT_TRUE(checker.checkMotion(kInTable, kInTable, 0.0, options).clear);
  options.scene_margin = depth + 1e-3;  // 1 mm less deep than the start: it does not
  ASSERT_LT(options.scene_margin + options.max_motion, 0.0);
  const CollisionChecker::MotionCheck deeper = checker.checkMotion(kInTable, kInTable, 0.0, options);
  EXPECT_FALSE(deeper.clear);
  EXPECT_NE(checker.describe(deeper.pair).find("table"), std::string::npos) << checker.describe(deeper.pair);
}

/// The default task's checker and kinematics, with seeded random configurations and directions.
struct RandomMotions {
  explicit RandomMotions(unsigned seed) : rng(seed) {}
  Eigen::VectorXd configuration() { return test::randomConfiguration(*task.robot, rng); }
  Eigen::VectorXd direction() {
    Eigen::VectorXd d(task.robot->dof());
    for (int j = 0; j < d.size(); ++j) d[j] = normal(rng);
    return d;
  }
  Task task = loadTask(test::defaultTask());
  CollisionChecker checker{*task.robot, task.scene};
  ForwardKinematics fk{*task.robot};
  std::mt19937 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
};

/// The fastest of a capsule's outermost surface points (its axis ends pushed out by the radius
/// along each axis) between its link's pose `before` and the one `fk` holds, per unit of `step`.
double fastestSurfacePoint(const ForwardKinematics& fk, const Eigen::Isometry3d& before,
                           const CollisionChecker::Capsule& capsule, double step) {
  double fastest = 0.0;
  for (const Eigen::Vector3d& end : {capsule.a, capsule.b}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d point = end + capsule.radius * Eigen::Vector3d::Unit(axis);
      fastest = std::max(fastest, (fk.linkPose(capsule.link) * point - before * point).norm() / step);
    }
  }
  return fastest;
}

TEST(Collision, MotionRadiiBoundTheSpeedOfEveryCapsulePoint) {
  RandomMotions motions(3);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = motions.configuration();
    const Eigen::VectorXd direction = motions.direction();
    motions.fk.update(q);
    std::vector<Eigen::Isometry3d> before(motions.task.robot->numLinks());
    for (int l = 0; l < motions.task.robot->numLinks(); ++l) before[l] = motions.fk.linkPose(l);
    motions.fk.update(q + kStep * direction);
    for (int c = 0; c < static_cast<int>(motions.checker.shapes().size()); ++c) {
      const CollisionChecker::Capsule& capsule = motions.checker.shapes()[c];
      const double bound = motions.checker.motionRadii(c).dot(direction.cwiseAbs());
      EXPECT_LE(fastestSurfacePoint(motions.fk, before[capsule.link], capsule, kStep), bound * (1 + 1e-6) + 1e-9)
          << "capsule " << c << " trial " << trial;
    }
  }
}

TEST(Collision, LeverArmsBoundEachJointsSpeedAtTheConfigurationAndGrowOnlyThroughTheJointsBelow) {
  RandomMotions motions(8);
  constexpr double kStep = 1e-6;
  double arms_sum = 0.0, radii_sum = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = motions.configuration();
    const Eigen::VectorXd direction = motions.direction();
    for (int c = 0; c < static_cast<int>(motions.checker.shapes().size()); ++c) {
      const CollisionChecker::Capsule& capsule = motions.checker.shapes()[c];
      const Eigen::VectorXd arms = motions.checker.leverArms(q, c);
      const Eigen::VectorXd& radii = motions.checker.motionRadii(c);
      const std::vector<int>& above = motions.task.robot->movableAncestors(capsule.link);
      for (int j = 0; j < 7; ++j) {
        EXPECT_LE(arms[j], radii[j] * (1 + 1e-12)) << "capsule " << c << " joint " << j + 1;
        // Joint j alone: no surface point moves faster than its arm.
        motions.fk.update(q);
        const Eigen::Isometry3d before = motions.fk.linkPose(capsule.link);
        motions.fk.update(q + kStep * Eigen::VectorXd::Unit(7, j));
        EXPECT_LE(fastestSurfacePoint(motions.fk, before, capsule, kStep), arms[j] * (1 + 1e-5) + 1e-9)
            << "capsule " << c << " joint " << j + 1;
      }
      // Along any motion, arm j grows at most as fast as the joints below j move the capsule.
      const Eigen::VectorXd moved = motions.checker.leverArms(q + kStep * direction, c);
      double below = 0.0;
      for (auto j = above.rbegin(); j != above.rend(); ++j) {
        EXPECT_LE(std::abs(moved[*j] - arms[*j]) / kStep, below * (1 + 1e-4) + 1e-6) << "capsule " << c << " joint " << *j + 1;
        below += radii[*j] * std::abs(direction[*j]);
      }
      arms_sum += arms.sum();
      radii_sum += radii.sum();
    }
  }
  EXPECT_LT(arms_sum, 0.8 * radii_sum);  // the point of them: tighter than the radii
}

TEST(Collision, APairsDistanceChangesNoFasterThanItsPairMotionRadiiAllow) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene, {100.0, 100.0, true});  // every pair measured
  std::mt19937 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr double kStep = 1e-6;
  int self_pairs = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*task.robot, rng);
    Eigen::VectorXd direction(7);
    for (int j = 0; j < 7; ++j) direction[j] = normal(rng);
    std::vector<Contact> before, after;
    checker.contacts(q, before, false);
    checker.contacts(q + kStep * direction, after, false);
    ASSERT_EQ(before.size(), checker.pairs().size());
    ASSERT_EQ(after.size(), before.size());
    for (size_t k = 0; k < before.size(); ++k) {
      const int p = before[k].pair;
      const double bound = checker.pairMotionRadii(p).dot(direction.cwiseAbs());
      const double rate = std::abs(after[k].distance - before[k].distance) / kStep;
      EXPECT_LE(rate, bound * (1 + 1e-5) + 1e-6) << checker.describe(p) << " trial " << trial;
      if (checker.pairs()[p].self()) ++self_pairs;
    }
  }
  EXPECT_GT(self_pairs, 0);
}

TEST(Collision, ASelfPairsMotionRadiiLeaveOutTheJointsThatMoveBothCapsulesAsOne) {
  const Task task = loadTask(test::defaultTask());
  CollisionChecker checker(*task.robot, task.scene);
  int tighter = 0;
  for (int p = 0; p < static_cast<int>(checker.pairs().size()); ++p) {
    const CollisionPair& pair = checker.pairs()[p];
    const Eigen::VectorXd& radii = checker.pairMotionRadii(p);
    if (!pair.self()) {
      EXPECT_EQ(radii, checker.motionRadii(pair.shape)) << checker.describe(p);
      continue;
    }
    const int a = checker.shapes()[pair.shape].link, b = checker.shapes()[pair.other_shape].link;
    const std::vector<int>& above_a = task.robot->movableAncestors(a);
    const std::vector<int>& above_b = task.robot->movableAncestors(b);
    const Eigen::VectorXd both = checker.motionRadii(pair.shape) + checker.motionRadii(pair.other_shape);
    for (int j = 0; j < task.robot->dof(); ++j) {
      const bool above_both = std::count(above_a.begin(), above_a.end(), j) && std::count(above_b.begin(), above_b.end(), j);
      EXPECT_EQ(radii[j], above_both ? 0.0 : both[j]) << checker.describe(p) << " joint " << j + 1;
    }
    if (radii.sum() < both.sum()) ++tighter;
  }
  EXPECT_GT(tighter, 0);
}

TEST(Collision, MotionCheckFindsEverySelfViolationDenseSamplingFinds) {
  const Task task = loadTask(test::defaultTask());
  Scene nothing = task.scene;
  nothing.objects.clear();  // self pairs alone
  CollisionChecker checker(*task.robot, nothing);
  CollisionChecker::MotionCheckOptions options;
  std::mt19937 rng(6);
  int caught = 0, passed = 0;
  for (int line = 0; line < 3000 && (caught < 5 || passed < 5); ++line) {
    const Eigen::VectorXd q0 = test::randomConfiguration(*task.robot, rng);
    const Eigen::VectorXd q1 = test::randomConfiguration(*task.robot, rng);
    if (std::min(checker.clearance(q0).self, checker.clearance(q1).self) < options.self_margin) continue;
    double worst = 1e9;
    for (int k = 0; k <= 1000; ++k) {
      worst = std::min(worst, checker.clearance(q0 + (k / 1000.0) * (q1 - q0)).self);
    }
    const CollisionChecker::MotionCheck check = checker.checkMotion(q0, q1, 0.0, options);
    if (worst < options.self_margin - options.resolution) {
      EXPECT_FALSE(check.clear) << "line " << line << ": sampled " << worst;
      ++caught;
    } else if (worst > options.self_margin + 1e-3) {
      EXPECT_TRUE(check.clear) << "line " << line << ": sampled " << worst;
      ++passed;
    }
  }
  EXPECT_GE(caught, 5);
  EXPECT_GE(passed, 5);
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

}  // namespace
}  // namespace phri
