// The bus-free pieces of phri driver-check: its probe plans are what it says they are (an arm
// controller with the shipped safety settings takes the valid ones and refuses the others, and
// takes them all when its limits are switched off, as a broken driver would), and the figures
// it reads off ARM_STATUS samples.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <phri/driver/arm_controller.hpp>
#include <phri/driver/conformance.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

constexpr int64_t kNow = 5'000'000;
constexpr int kJoint = 6;  // the check's default, joint 7

class ConformanceTest : public ::testing::Test {
 protected:
  ConformanceTest() : task_(loadTask(test::defaultTask())) {}
  /// The refusal reason of a fresh controller (limits ignored if `broken`) offered `plan`.
  std::optional<std::string> offer(const TimedPlan& plan, bool broken = false) const {
    ArmControllerConfig config;
    config.test_faults.ignore_plan_limits = broken;
    ArmController controller(*task_.robot, config);
    controller.reset(kNow, task_.start);
    return controller.offerPlan(plan, kNow, task_.start);
  }
  const RobotModel& model() const { return *task_.robot; }
  Task task_;
};

TEST_F(ConformanceTest, ValidProbePlansAreAcceptedAndStayInsideTheLimits) {
  EXPECT_FALSE(offer(conformance::holdPlan(1, kNow, task_.start, 5.0)));
  const TimedPlan out_and_back = conformance::excursionPlan(model(), 2, kNow, task_.start, kJoint, 0.1, 0.2);
  EXPECT_FALSE(offer(out_and_back));
  const Trajectory& t = out_and_back.trajectory;
  EXPECT_NEAR((t.waypoints.colwise().maxCoeff() - t.waypoints.colwise().minCoeff())[kJoint], 0.1, 1e-9);
  EXPECT_NEAR(t.waypoints.row(t.numWaypoints() - 1)[kJoint], task_.start[kJoint], 1e-12);
  const double limit = model().movableJoint(kJoint).limits.velocity;
  for (int i = 1; i < t.numWaypoints(); ++i) {
    const double speed = std::abs(t.waypoints(i, kJoint) - t.waypoints(i - 1, kJoint)) / (t.times[i] - t.times[i - 1]);
    EXPECT_LE(speed, 0.2 * limit + 1e-9);
  }
}

TEST_F(ConformanceTest, PlansThatBreakTheContractAreRefusedByAKeeperAndTakenByABrokenDriver) {
  const TimedPlan fast = conformance::tooFastPlan(model(), 1, kNow, task_.start, kJoint, 2.0);
  const auto beyond = conformance::beyondLimitPlan(model(), 2, kNow, task_.start, 2.0);
  ASSERT_TRUE(beyond.has_value()) << "the JACO has position-limited joints";
  for (const TimedPlan* plan : {&fast, &*beyond}) {
    const auto reason = offer(*plan);
    ASSERT_TRUE(reason.has_value()) << "plan " << plan->plan_id;
    EXPECT_NE(reason->find("plan " + std::to_string(plan->plan_id) + ":"), std::string::npos) << *reason;
    EXPECT_FALSE(offer(*plan, /*broken=*/true)) << "plan " << plan->plan_id;
    // The breach comes only after the hold, so a wrongly accepted plan moves nothing at first.
    const Trajectory& t = plan->trajectory;
    for (int i = 0; i < t.numWaypoints() && t.times[i] <= 2.0; ++i) {
      EXPECT_LT((t.waypoints.row(i).transpose() - task_.start).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

std::vector<ArmStatus> statuses(int n, double period, const Eigen::VectorXd& q) {
  std::vector<ArmStatus> out(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[static_cast<size_t>(i)].utime = kNow + std::llround(1e6 * period * i);
    out[static_cast<size_t>(i)].seq = i;
    out[static_cast<size_t>(i)].q = q;
  }
  return out;
}

TEST_F(ConformanceTest, StatusRateMeasuresRateJitterLossAndOrder) {
  std::vector<ArmStatus> s = statuses(200, 0.01, task_.start);
  s[50].utime += 3000;  // one status 3 ms late
  s.erase(s.begin() + 120);  // one lost
  conformance::RateFigures f = conformance::statusRate(s);
  EXPECT_NEAR(f.rate, 100.0, 1e-6);
  EXPECT_TRUE(f.monotonic);
  EXPECT_EQ(f.seq_gaps, 1);
  EXPECT_GT(f.p99_jitter, 0.0);
  EXPECT_LE(f.p99_jitter, 0.0031);  // the late status; the lost one is divided over its two periods
  s[80].utime = s[79].utime;
  EXPECT_FALSE(conformance::statusRate(s).monotonic);
}

TEST_F(ConformanceTest, DriftTrackingErrorAndCosine) {
  std::vector<ArmStatus> s = statuses(10, 0.01, task_.start);
  s[4].q[2] += 0.03;
  EXPECT_NEAR(conformance::maxDrift(s, task_.start), 0.03, 1e-12);
  const TimedPlan hold = conformance::holdPlan(7, kNow, task_.start, 5.0);
  EXPECT_FALSE(conformance::trackingError(s, hold).has_value()) << "no status tracks plan 7";
  for (ArmStatus& x : s) {
    x.plan_id = 7;
    x.mode = ArmMode::kTracking;
    x.trajectory_time = 1e-6 * static_cast<double>(x.utime - kNow);
  }
  ASSERT_TRUE(conformance::trackingError(s, hold).has_value());
  EXPECT_NEAR(*conformance::trackingError(s, hold), 0.03, 1e-9);
  const Eigen::Vector3d a(1.0, 2.0, 0.0);
  EXPECT_NEAR(conformance::cosine(a, 3.0 * a), 1.0, 1e-12);
  EXPECT_NEAR(conformance::cosine(a, -a), -1.0, 1e-12);
  EXPECT_EQ(conformance::cosine(a, Eigen::Vector3d::Zero()), 0.0);
}

}  // namespace
}  // namespace phri
