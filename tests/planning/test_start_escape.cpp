// The way out of the safety margin for a start inside it (start_escape.hpp), on the study's scene:
// the table, the mount and the laptop lying on the table.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>

#include <phri/features/trajectory_kinematics.hpp>
#include <phri/planning/planner.hpp>
#include <phri/planning/start_escape.hpp>
#include <phri/task/task_file.hpp>
#include "planning_support.hpp"

namespace phri {
namespace {

/// Seeded starts near the study's start (Gaussian, 1 rad per joint) whose scene clearance is
/// inside the margin by less than 5 cm, and whose self clearance keeps its margin.
std::vector<Eigen::VectorXd> startsInsideTheMargin(const Task& task, CollisionChecker& checker, const PlannerOptions& o,
                                                   int count, bool laptop_and_another) {
  std::mt19937 rng(11);
  std::normal_distribution<double> wiggle(0.0, 1.0);
  std::vector<Eigen::VectorXd> starts;
  std::vector<Contact> contacts;
  for (int k = 0; k < 400000 && static_cast<int>(starts.size()) < count; ++k) {
    Eigen::VectorXd q = task.start;
    for (int j = 0; j < q.size(); ++j) q[j] = task.robot->movableJoint(j).limits.clamp(q[j] + wiggle(rng));
    const Clearance c = checker.clearance(q);
    if (c.self < o.self_margin || c.scene >= o.margin || c.scene <= o.margin - 0.05) continue;
    if (laptop_and_another) {
      checker.contacts(q, contacts, false);
      int inside = 0;
      bool laptop = false;
      for (const Contact& x : contacts) {
        if (checker.pairs()[x.pair].self() || x.distance >= o.margin + o.margin_buffer) continue;
        ++inside;
        laptop |= checker.describe(x.pair).find("laptop") != std::string::npos;
      }
      if (c.scene >= 0.0 || inside < 2 || !laptop) continue;
    }
    starts.push_back(q);
  }
  return starts;
}

EscapeLimits limitsAt(const Task& task, const PlannerOptions& o, double spacing, int segments) {
  EscapeLimits limits;
  limits.max_depth = o.start_escape_depth;
  limits.max_segments = segments;
  limits.max_step = TrajectoryProblem::maxStep(*task.robot, spacing);
  return limits;
}

/// Every segment within one step at the velocity limits and never closer than its own start;
/// the last waypoint clear of margin + buffer.
void expectAWayOut(CollisionChecker& checker, const PlannerOptions& o, const EscapeLimits& limits,
                   const Eigen::VectorXd& start, const StartEscape& escape) {
  ASSERT_FALSE(escape.segments.empty());
  Eigen::VectorXd from = start;
  for (const EscapeSegment& segment : escape.segments) {
    const Clearance at = checker.clearance(from);
    EXPECT_LE(segment.scene_margin, at.scene);
    EXPECT_LE(segment.self_margin, at.self);
    EXPECT_TRUE(((segment.to - from).cwiseAbs().array() <= limits.max_step.array() * (1 + 1e-12)).all());
    for (int k = 0; k <= 50; ++k) {
      const Clearance c = checker.clearance(from + (segment.to - from) * (k / 50.0));
      EXPECT_GE(c.scene, segment.scene_margin);
      EXPECT_GE(c.self, segment.self_margin);
    }
    from = segment.to;
  }
  const Clearance end = checker.clearance(from);
  EXPECT_GE(end.scene, o.margin + o.margin_buffer);
  EXPECT_GE(end.self, o.self_margin + o.margin_buffer);
}

/// The study's task and its planner, with the way out at that planner's margins.
class StartEscapeTest : public ::testing::Test {
 protected:
  StartEscapeTest()
      : task_(loadTask(test::sourcePath("deploy/tasks/study.yaml"))), planner_(task_), checker_(planner_.checker()),
        o_(planner_.options()) {}

  std::optional<StartEscape> escape(const Eigen::VectorXd& start, const EscapeLimits& limits, std::string& why) {
    return escapeFromMargin(checker_, start, o_.margin, o_.self_margin, o_.margin_buffer, limits, why);
  }
  std::vector<Eigen::VectorXd> starts(int count, bool laptop_and_another) {
    return startsInsideTheMargin(task_, checker_, o_, count, laptop_and_another);
  }
  EscapeLimits limits(double spacing, int segments) const { return limitsAt(task_, o_, spacing, segments); }

  const Task task_;
  Planner planner_;
  CollisionChecker& checker_;
  const PlannerOptions& o_;
};

// A soak's simulator resumed with link 7 in the laptop, which lies on the table, and the way out
// then was Gauss–Newton steps clamped per joint: pushed out of the laptop into the table, or held
// at the box's edge, it found none, and the arm held for the rest of the run. Of these 90 starts
// (link 7 in the laptop and another pair inside the margin) that way refused 3.
TEST_F(StartEscapeTest, LeavesTheMarginFromLinkSevenInTheLaptopOnTheTable) {
  const std::vector<Eigen::VectorXd> laptop = starts(90, true);
  ASSERT_EQ(laptop.size(), 90u);
  const EscapeLimits one = limits(task_.waypoint_spacing, 1);
  for (const Eigen::VectorXd& start : laptop) {
    std::string why;
    const auto way_out = escape(start, one, why);
    ASSERT_TRUE(way_out) << checker_.clearance(start).scene << ": " << why;
    expectAWayOut(checker_, o_, one, start, *way_out);
  }
}

// At a tenth of a second per segment a deep start needs several; each keeps its own start's
// clearance, so the way out never comes closer to anything than the arm began.
TEST_F(StartEscapeTest, ADeepStartAtAShortSpacingLeavesOverSeveralSegments) {
  const std::vector<Eigen::VectorXd> inside = starts(200, false);
  ASSERT_EQ(inside.size(), 200u);
  const EscapeLimits one = limits(0.1, 1), several = limits(0.1, o_.start_escape_segments);
  int needed_several = 0;
  for (const Eigen::VectorXd& start : inside) {
    std::string why;
    const auto way_out = escape(start, several, why);
    ASSERT_TRUE(way_out) << checker_.clearance(start).scene << ": " << why;
    expectAWayOut(checker_, o_, several, start, *way_out);
    if (way_out->segments.size() == 1) continue;
    ++needed_several;
    std::string refused;
    EXPECT_FALSE(escape(start, one, refused));
    EXPECT_NE(refused.find("no motion within 1 segment leaves it"), std::string::npos) << refused;
  }
  EXPECT_GE(needed_several, 20);
}

// A second 200-task soak held at task 150: a person had pushed the hand down while the plan ran
// 2.5 cm above the table (θ̂_table at its bound), the simulator was killed and resumed with link
// 7 3.2 cm inside the table, 5.2 cm below the margin, which start_escape_depth (5 cm then)
// refused. The capsule's axis was 8 mm above the table, so the way out is plain: up.
TEST_F(StartEscapeTest, LinkSevenThreeCentimetresInsideTheTableWithItsAxisAboveLeavesUpward) {
  const Eigen::VectorXd held = test::vec({2.613650, 1.474699, 3.081785, 1.936266, 3.894671, 4.354405, 4.677318});
  const Clearance at = checker_.clearance(held);
  ASSERT_LT(at.scene, -0.03);
  ASSERT_NE(checker_.describe(at.scene_pair).find("link_7 / table"), std::string::npos);
  std::string why;
  const EscapeLimits one = limits(task_.waypoint_spacing, 1);
  const auto way_out = escape(held, one, why);
  ASSERT_TRUE(way_out) << why;
  expectAWayOut(checker_, o_, one, held, *way_out);
  TrajectoryKinematics kinematics(*task_.robot, task_.frame);
  EXPECT_GT(kinematics.at(way_out->segments.back().to, false).position.z(), kinematics.at(held, false).position.z() + 0.03);
}

// Neither depth nor an unknown way out is guessed at: a start deeper than start_escape_depth,
// or one with a capsule's axis inside an obstacle, is refused before any motion is tried.
TEST_F(StartEscapeTest, TooDeepOrAnAxisInsideAnObstacleIsRefusedWithWhy) {
  std::string why;
  EXPECT_FALSE(escape(test::kInTable, limits(0.5, 4), why));
  EXPECT_NE(why.find("deeper than 0.100 m below the margin"), std::string::npos) << why;
  // Down the joint-space line from a clear posture into the table, to 5.5 cm inside it: link
  // 7's capsule (4 cm) has its axis in the table, though the start is within the depth.
  const Eigen::VectorXd clear = test::kLowA;
  ASSERT_GT(checker_.clearance(clear).scene, o_.margin);
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 40; ++k) {
    const double s = 0.5 * (lo + hi);
    (checker_.clearance((1 - s) * clear + s * test::kInTable).scene > -0.055 ? lo : hi) = s;
  }
  const Eigen::VectorXd axis_inside = (1 - lo) * clear + lo * test::kInTable;
  ASSERT_GT(checker_.clearance(axis_inside).scene, o_.margin - o_.start_escape_depth);
  EXPECT_FALSE(escape(axis_inside, limits(0.5, 4), why));
  EXPECT_NE(why.find("past the capsule's axis, where which way is out is unknown"), std::string::npos) << why;
}

// The planner fixes the way out as the plan's first waypoints; the rest keeps the margin and
// reaches the goal, and the plan says in how many segments it leaves.
TEST_F(StartEscapeTest, APlanFromADeepStartLeavesOverSeveralSegmentsThenKeepsTheMargin) {
  const EscapeLimits several = limits(0.1, o_.start_escape_segments);
  Eigen::VectorXd start;
  int k = 0;
  for (const Eigen::VectorXd& q : starts(200, false)) {
    std::string why;
    const auto way_out = escape(q, several, why);
    if (way_out && way_out->segments.size() >= 2) {
      start = q;
      k = static_cast<int>(way_out->segments.size());
      break;
    }
  }
  ASSERT_GE(k, 2);
  PlanRequest request = planner_.defaultRequest();
  request.start = start;
  request.spacing = 0.1;
  request.duration = 12.0;  // time to reach the goal at the velocity limits from any of these starts
  const PlanResult result = planner_.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  ASSERT_TRUE(result.left_margin);
  EXPECT_NE(result.left_margin->find("the first " + std::to_string(k) + " segments leave the margin"), std::string::npos)
      << *result.left_margin;
  const Eigen::MatrixXd& w = result.trajectory.waypoints;
  EXPECT_GE(checker_.clearance(w.row(k).transpose()).scene, o_.margin + o_.margin_buffer);
  for (int t = k; t + 1 < w.rows(); ++t) {
    for (int s = 0; s <= 10; ++s) {
      EXPECT_GE(checker_.clearance(((1 - s / 10.0) * w.row(t) + s / 10.0 * w.row(t + 1)).transpose()).scene, o_.margin)
          << "segment " << t;
    }
  }
  ASSERT_TRUE(request.goal.joints);
  EXPECT_LT((w.row(w.rows() - 1).transpose() - *request.goal.joints).lpNorm<Eigen::Infinity>(), 1e-6);

  PlannerOptions one_segment = o_;
  one_segment.start_escape_segments = 1;
  Planner strict(task_, one_segment);
  const PlanResult refused = strict.plan(request);
  EXPECT_EQ(refused.status, PlanStatus::kStartInCollision) << refused.message;
  EXPECT_NE(refused.message.find("no way out: no motion within 1 segment leaves it"), std::string::npos)
      << refused.message;
}

}  // namespace
}  // namespace phri
