#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <limits>
#include <optional>
#include <random>

#include <phri/bus/lcm_arm.hpp>
#include <phri/driver/torque_monitor.hpp>
#include <phri/inference/windowed_feature.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "arm_status_support.hpp"
#include "people_support.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

class SimulatedHumanTest : public ::testing::Test {
 protected:
  SimulatedHumanTest() : task_(loadTask(test::defaultTask())), features_(task_.featureSet()) {}
  // The arm at the task's start, tracking plan 1 of the straight line, at trajectory time t.
  ArmStatus statusAt(double t, int64_t utime) const {
    ArmStatus s;
    s.utime = utime;
    s.q = task_.straightLine().positionAt(t);
    s.dq = Eigen::VectorXd::Zero(7);
    s.tau_external = Eigen::VectorXd::Zero(7);
    s.mode = ArmMode::kTracking;
    s.plan_id = 1;
    s.trajectory_time = t;
    return s;
  }
  // Feeds a 100 Hz stream of the planned motion and returns every wrench the person made.
  std::vector<TimedWrench> watch(SimulatedHuman& human, double seconds) const {
    human.setPlan(TimedPlan{1, 0, task_.straightLine()});
    std::vector<TimedWrench> out;
    for (int i = 0; i < seconds * 100; ++i) {
      if (auto w = human.observe(statusAt(0.01 * i, 10'000 * i))) out.push_back(*w);
    }
    return out;
  }
  Task task_;
  FeatureSet features_;
};

TEST_F(SimulatedHumanTest, WantingTheCupLowerPushesDownward) {
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 0.3;  // m: the hand is at 0.93 m
  config.skill = 1.0;
  SimulatedHuman human(features_, config);
  const auto wrenches = watch(human, 2.0);
  ASSERT_EQ(human.pushes().size(), 1u);
  const auto& push = human.pushes()[0];
  EXPECT_LT((push.force.normalized() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  EXPECT_LT(push.torque.norm(), 1e-6);
  // The profile is smooth: it rises from zero and peaks mid-push at the push's force.
  ASSERT_GE(wrenches.size(), 100u);
  EXPECT_LT(wrenches.front().force.norm(), 1e-9);
  double peak = 0.0;
  for (const auto& w : wrenches) peak = std::max(peak, w.force.norm());
  EXPECT_NEAR(peak, push.force.norm(), 1e-2 * push.force.norm());
  EXPECT_LT(wrenches.back().force.norm(), 1e-9);  // let go
}

TEST_F(SimulatedHumanTest, ANoisyPersonStillPushesMostlyDown) {
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 0.3;
  config.skill = 0.8;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    config.seed = seed;
    SimulatedHuman human(features_, config);
    watch(human, 1.5);
    ASSERT_EQ(human.pushes().size(), 1u);
    EXPECT_GT(-human.pushes()[0].force.normalized().z(), 0.7) << seed;
  }
}

TEST_F(SimulatedHumanTest, WantingDistancePushesAwayFromTheHuman) {
  SimulatedHumanConfig config;
  config.theta_star = {{"human", 1.0}};
  config.acceptable_cost = 0.05;
  config.skill = 1.0;
  SimulatedHuman human(features_, config);
  watch(human, 2.0);
  ASSERT_EQ(human.pushes().size(), 1u);
  ForwardKinematics fk(*task_.robot);
  fk.update(task_.start);
  const Eigen::Vector3d hand = fk.linkPose(task_.frame.link).translation();
  const Eigen::Vector3d person = task_.scene.find("human")->pose.translation();
  Eigen::Vector3d away = hand - person;
  away.z() = 0.0;
  EXPECT_GT(human.pushes()[0].force.normalized().dot(away.normalized()), 0.999);
}

TEST_F(SimulatedHumanTest, TheSameSeedGivesTheSamePushes) {
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}, {"cup", 0.5}};
  config.acceptable_cost = 0.3;
  config.skill = 0.5;
  config.cooldown = 1.0;
  config.seed = 42;
  SimulatedHuman a(features_, config), b(features_, config);
  const auto wa = watch(a, 10.0), wb = watch(b, 10.0);
  ASSERT_GE(a.pushes().size(), 2u);
  ASSERT_EQ(wa.size(), wb.size());
  for (size_t i = 0; i < wa.size(); ++i) {
    EXPECT_EQ(wa[i].force, wb[i].force);
    EXPECT_EQ(wa[i].torque, wb[i].torque);
  }
  config.seed = 43;
  SimulatedHuman c(features_, config);
  watch(c, 10.0);
  EXPECT_NE(c.pushes()[0].force, a.pushes()[0].force);
}

TEST_F(SimulatedHumanTest, BrokenAndStaleSamplesChangeNothing) {
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 0.3;
  config.seed = 5;
  SimulatedHuman clean(features_, config), dirty(features_, config);
  const TimedPlan plan{1, 0, task_.straightLine()};
  clean.setPlan(plan);
  dirty.setPlan(plan);
  for (int i = 1; i < 300; ++i) {
    const ArmStatus s = statusAt(0.01 * i, 10'000 * i);
    ArmStatus broken = s;
    if (i % 2) {
      broken.q[3] = std::numeric_limits<double>::quiet_NaN();
    } else {
      broken.q.conservativeResize(5);
    }
    EXPECT_FALSE(dirty.observe(broken).has_value());
    const auto a = clean.observe(s), b = dirty.observe(s);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) EXPECT_EQ(a->force, b->force);
    EXPECT_FALSE(dirty.observe(statusAt(0.01 * i, 10'000 * (i - 1))).has_value());  // stale
  }
  EXPECT_EQ(clean.pushes().size(), dirty.pushes().size());
}

TEST_F(SimulatedHumanTest, AcceptedMotionGetsNoPush) {
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 1.0;  // above the whole motion
  SimulatedHuman human(features_, config);
  EXPECT_TRUE(watch(human, 5.0).empty());
}

TEST_F(SimulatedHumanTest, CupWishesTurnTheHand) {
  SimulatedHumanConfig config;
  config.theta_star = {{"cup", 1.0}};
  config.acceptable_cost = -10.0;  // always displeased
  config.skill = 1.0;
  SimulatedHuman human(features_, config);
  watch(human, 1.5);
  ASSERT_EQ(human.pushes().size(), 1u);
  const auto& push = human.pushes()[0];
  EXPECT_LT(push.force.norm(), 1e-6);  // orientation only depends on the rotation
  // A small turn along the torque lowers the cup cost.
  const Eigen::Matrix<double, 6, 1> g = human.costGradient(task_.start);
  EXPECT_LT(g.tail<3>().dot(push.torque), 0.0);
}

TEST_F(SimulatedHumanTest, RefusesBadConfiguration) {
  SimulatedHumanConfig config;
  EXPECT_THROW(SimulatedHuman(features_, config), InputError);  // no θ*
  config.theta_star = {{"no_such_feature", 1.0}};
  EXPECT_THROW(SimulatedHuman(features_, config), InputError);
  config.theta_star = {{"efficiency", 1.0}};
  EXPECT_THROW(SimulatedHuman(features_, config), InputError);
  config.theta_star = {{"table", 1.0}};
  config.skill = 1.5;
  EXPECT_THROW(SimulatedHuman(features_, config), InputError);
}

// The physical half of the loop in one process: the person pushes the simulated arm down, the
// arm yields, and the torque monitor reports the push against the plan being tracked.
TEST_F(SimulatedHumanTest, APushMovesTheArmAndTheMonitorSeesIt) {
  SimulatedArmConfig arm_config;
  arm_config.initial_q = task_.start;
  arm_config.sensor_noise = (Eigen::VectorXd(7) << 0.5, 0.5, 0.4, 0.4, 0.2, 0.2, 0.2).finished();
  arm_config.seed = 3;
  SimulatedArm arm(*task_.robot, arm_config, 0);
  SimulatedHumanConfig config;
  config.theta_star = {{"table", 1.0}};
  config.acceptable_cost = 0.5;
  config.force = 20.0;
  config.max_pushes_per_plan = 1;
  SimulatedHuman human(features_, config);
  TorqueMonitorConfig monitor_config;
  TorqueMonitor monitor(7, monitor_config);
  // Still for the monitor's bias, then the plan.
  for (int i = 0; i < 1000; ++i) {
    arm.step();
    if (arm.statusDue()) monitor.process(arm.status());
  }
  const TimedPlan plan{1, arm.utime(), task_.straightLine()};
  ASSERT_FALSE(arm.offerPlan(plan).has_value());
  human.setPlan(plan);
  ForwardKinematics fk(*task_.robot);
  std::vector<InteractionEvent> events;
  double lowest_dip = 0.0;  // hand height below the plan's, m
  for (int i = 0; i < 5000; ++i) {
    arm.step();
    if (arm.utime() % 1'000'000 == 0) arm.commandAlive();
    if (!arm.statusDue()) continue;
    const ArmStatus s = arm.status();
    if (auto w = human.observe(s)) ASSERT_FALSE(arm.applyWrench(*w).has_value());
    if (auto e = monitor.process(s).event) events.push_back(*e);
    fk.update(s.q);
    const double z = fk.linkPose(task_.frame.link).translation().z();
    fk.update(plan.trajectory.positionAt(s.trajectory_time));
    lowest_dip = std::max(lowest_dip, fk.linkPose(task_.frame.link).translation().z() - z);
  }
  ASSERT_EQ(human.pushes().size(), 1u);
  std::printf("[ measured ] a %.0f N push lowered the hand %.3f m below the plan\n", config.force, lowest_dip);
  EXPECT_GT(lowest_dip, 0.02);
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events.front().phase, InteractionEvent::Phase::kStart);
  EXPECT_EQ(events.back().phase, InteractionEvent::Phase::kEnd);
  EXPECT_EQ(events.front().plan_id, 1);
  const double push_time = 1e-6 * static_cast<double>(human.pushes()[0].start_utime - plan.start_utime);
  EXPECT_GT(events.front().trajectory_time, push_time);
  EXPECT_LT(events.front().trajectory_time, push_time + 0.5);
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

using test::knownPopulation;

// A calibrated person: its pushes drawn from a fitted population.
class CalibratedPersonTest : public ::testing::Test {
 protected:
  CalibratedPersonTest() : task_(loadTask(test::sourcePath("deploy/tasks/study.yaml"))), features_(task_.featureSet()) {}
  SimulatedHumanConfig config(uint64_t seed) const {
    SimulatedHumanConfig c;
    c.theta_star = {{"table", 1.0}};
    c.acceptable_cost = 0.0;
    c.style = PersonStyle::kCalibrated;
    std::mt19937_64 rng(seed);
    c.person = PersonModel(knownPopulation(), PersonModel::drawTraits(knownPopulation(), rng));
    c.deformation_window = task_.deformation_window;
    c.deformation_mu = 0.01;  // the simulator's torque sign
    c.seed = seed;
    return c;
  }
  Task task_;
  FeatureSet features_;
};

TEST_F(CalibratedPersonTest, PushesAsItsPopulationSays) {
  const Trajectory plan = task_.straightLine();
  const TrajectoryDeformation deformation(task_.deformation_window, 0.01);
  ForwardKinematics fk(*task_.robot);
  int runs_with_pushes = 0, total = 0, descending = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SimulatedHuman human(features_, config(seed));
    human.setPlan(TimedPlan{1, 0, plan});
    double last_start = -1.0;
    for (int i = 0; i < 2000; ++i) {  // 20 s at 100 Hz, the arm on the plan
      const ArmStatus s = test::trackingSample(plan, i);
      const size_t before = human.pushes().size();
      human.observe(s);
      if (human.pushes().size() == before) continue;
      const auto& push = human.pushes().back();
      // Not before the person's first look, never sooner than the gaps' floor after the last.
      const double t = s.trajectory_time;
      if (last_start >= 0.0) EXPECT_GE(t - last_start, 0.5 - 0.011);
      last_start = t;
      // Its joint torque lowers the table feature through the deformation (positive μ here).
      fk.update(s.q);
      const int link = task_.robot->findLink("j2s7s300_end_effector");
      Jacobian j;
      fk.worldPointJacobian(link, fk.linkPose(link).translation(), j);
      Eigen::Matrix<double, 6, 1> w;
      w << push.force, push.torque;
      const Eigen::VectorXd u = j.transpose() * w;
      const std::optional<int> start = deformation.windowStart(plan, t + 0.25);
      ASSERT_TRUE(start);
      Eigen::VectorXd g(7);
      WindowedFeature table(features_.feature(features_.find("table")), features_.kinematics(), plan.waypoints, *start,
                            deformation);
      table.value(Eigen::VectorXd::Zero(7), g);
      ++total;
      descending += g.dot(u) < 0.0;
      // Every push is big enough to be felt (some joint above its threshold).
      EXPECT_GT((u.cwiseAbs().array() / knownPopulation().detection_thresholds.array()).maxCoeff(), 0.9);
    }
    runs_with_pushes += !human.pushes().empty();
    EXPECT_TRUE(human.stopped() || human.pushes().size() > 3) << "seed " << seed;
  }
  EXPECT_EQ(runs_with_pushes, 20);
  // ρ ≈ 0.69 in the median (logit 0.8): nearly every push goes the right way along the feature.
  EXPECT_GT(descending, 0.9 * total);
  // Geometric stopping with p = 0.35: about 1/0.35 ≈ 2.9 pushes per run.
  EXPECT_GT(total, 20 * 1.8);
  EXPECT_LT(total, 20 * 4.5);
}

// The pilot's people went on correcting after the robot had learned, so by default the
// calibrated person's fitted stop probability alone ends a task's pushes; `stops_when_content`
// brings back the acceptable-cost rule of the first person model.
TEST_F(CalibratedPersonTest, StopsWhenContentOnlyIfAskedTo) {
  const Trajectory plan = task_.straightLine();
  auto pushesOnAcceptedMotion = [&](bool stops_when_content) {
    SimulatedHumanConfig c = config(3);
    c.acceptable_cost = 10.0;  // above the cost of the whole motion
    c.stops_when_content = stops_when_content;
    SimulatedHuman human(features_, c);
    human.setPlan(TimedPlan{1, 0, plan});
    for (int i = 0; i < 2000; ++i) human.observe(test::trackingSample(plan, i));
    return human.pushes().size();
  };
  EXPECT_GT(pushesOnAcceptedMotion(false), 0u);
  EXPECT_EQ(pushesOnAcceptedMotion(true), 0u);
}

TEST_F(CalibratedPersonTest, NeedsAPopulation) {
  SimulatedHumanConfig c = config(1);
  c.person.reset();
  EXPECT_THROW(SimulatedHuman(features_, c), InputError);
  c = config(1);
  c.theta_star.clear();
  EXPECT_THROW(SimulatedHuman(features_, c), InputError);
  c.accidental = true;  // a bump needs no objective
  EXPECT_NO_THROW(SimulatedHuman(features_, c));
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

// The physical half of the loop composed in one process on LCM's memq:// transport, in
// lockstep: the simulated arm, torque monitor and simulated human exchange the real messages
// through the same conversions the services use. Deterministic, so two runs must agree.

struct LoopResult {
  std::vector<phri::interaction_t> interactions;
  int wrenches = 0;
  int statuses = 0;
};

LoopResult runLoop(uint64_t human_seed, const std::string& feature = "table", double acceptable = 0.5) {
  const Task task = loadTask(test::defaultTask());
  const int dof = task.robot->dof();
  lcm::LCM bus("memq://");
  EXPECT_TRUE(bus.good());

  SimulatedArmConfig arm_config;
  arm_config.initial_q = task.start;
  arm_config.sensor_noise = (Eigen::VectorXd(7) << 0.5, 0.5, 0.4, 0.4, 0.2, 0.2, 0.2).finished();
  SimulatedArm arm(*task.robot, arm_config, 0);
  TorqueMonitor monitor(dof, {});
  SimulatedHumanConfig human_config;
  human_config.theta_star = {{feature, 1.0}};
  human_config.acceptable_cost = acceptable;
  human_config.seed = human_seed;
  SimulatedHuman human(task.featureSet(), human_config);

  LoopResult result;
  struct Wiring {
    SimulatedArm* arm;
    TorqueMonitor* monitor;
    SimulatedHuman* human;
    lcm::LCM* bus;
    LoopResult* result;
    int dof;
    void status(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
      ++result->statuses;
      const ArmStatus s = lcmio::fromLcm(*msg, dof, channel);
      if (auto e = monitor->process(s).event) {
        const phri::interaction_t out = lcmio::toLcm(*e);
        bus->publish("INTERACTION", &out);
      }
      if (auto w = human->observe(s)) {
        const phri::human_wrench_t out = lcmio::toLcm(*w);
        bus->publish("HUMAN_WRENCH", &out);
      }
    }
    void trajectory(const lcm::ReceiveBuffer*, const std::string& channel, const phri::trajectory_t* msg) {
      const TimedPlan plan = lcmio::fromLcm(*msg, dof, channel);
      EXPECT_FALSE(arm->offerPlan(plan).has_value());
      human->setPlan(plan);
    }
    void wrench(const lcm::ReceiveBuffer*, const std::string& channel, const phri::human_wrench_t* msg) {
      ++result->wrenches;
      EXPECT_FALSE(arm->applyWrench(lcmio::fromLcm(*msg, channel)).has_value());
    }
    void interaction(const lcm::ReceiveBuffer*, const std::string&, const phri::interaction_t* msg) {
      result->interactions.push_back(*msg);
    }
  } wiring{&arm, &monitor, &human, &bus, &result, dof};
  for (auto* sub : {bus.subscribe("ARM_STATUS", &Wiring::status, &wiring), bus.subscribe("TRAJECTORY", &Wiring::trajectory, &wiring),
                    bus.subscribe("HUMAN_WRENCH", &Wiring::wrench, &wiring),
                    bus.subscribe("INTERACTION", &Wiring::interaction, &wiring)}) {
    sub->setQueueCapacity(1000);
  }
  const auto drain = [&] {
    for (int k = 0; k < 100 && bus.handleTimeout(0) > 0; ++k) {
    }
  };
  const std::vector<std::string> names = task.robot->movableJointNames();
  for (int i = 0; i < 12000; ++i) {  // 12 s of sim time
    if (i == 1000) {                 // after 1 s still (bias), the planner's plan
      const phri::trajectory_t plan = lcmio::toLcm(TimedPlan{1, arm.utime(), task.straightLine()}, arm.utime());
      bus.publish("TRAJECTORY", &plan);
    }
    if (arm.utime() % 1'000'000 == 0) arm.commandAlive();
    arm.step();
    if (arm.statusDue()) {
      const phri::arm_status_t msg = lcmio::toLcm(arm.status(), names);
      bus.publish("ARM_STATUS", &msg);
    }
    drain();  // status → monitor/human → wrench/interaction, before the next step
  }
  return result;
}

TEST(PhysicalLoopMemq, PushesBecomeInteractionsOnTheTrackedPlan) {
  const LoopResult a = runLoop(1);
  EXPECT_EQ(a.statuses, 1200);
  EXPECT_GT(a.wrenches, 100);
  int starts = 0, ends = 0;
  for (const auto& e : a.interactions) {
    EXPECT_EQ(e.plan_id, 1);
    EXPECT_GE(e.trajectory_time, 0.0);
    starts += e.phase == phri::interaction_t::PHASE_START;
    ends += e.phase == phri::interaction_t::PHASE_END;
  }
  EXPECT_GE(starts, 2);  // the person pushes more than once in 11 s (3 s cooldown)
  EXPECT_EQ(starts, ends);
}

TEST(PhysicalLoopMemq, CupCorrectionsAreDetectedToo) {
  // Tasks 3 and 4 of the paper: the person tilts the hand; the wrist joints must register it.
  const LoopResult a = runLoop(1, "cup", 0.1);
  int starts = 0;
  for (const auto& e : a.interactions) starts += e.phase == phri::interaction_t::PHASE_START;
  EXPECT_GE(starts, 2);
}

TEST(PhysicalLoopMemq, IsDeterministicForOneSeed) {
  const LoopResult a = runLoop(7), b = runLoop(7), c = runLoop(8);
  ASSERT_EQ(a.interactions.size(), b.interactions.size());
  for (size_t i = 0; i < a.interactions.size(); ++i) {
    EXPECT_EQ(a.interactions[i].utime, b.interactions[i].utime);
    EXPECT_EQ(a.interactions[i].u_h, b.interactions[i].u_h);
  }
  bool differs = a.interactions.size() != c.interactions.size();
  for (size_t i = 0; !differs && i < a.interactions.size(); ++i) differs = a.interactions[i].u_h != c.interactions[i].u_h;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace phri
