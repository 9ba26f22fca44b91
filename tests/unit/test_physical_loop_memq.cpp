// The physical half of the loop composed in one process on LCM's memq:// transport, in
// lockstep: the simulated arm, torque monitor and simulated human exchange the real messages
// through the same conversions the services use. Deterministic, so two runs must agree.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/driver/torque_monitor.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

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
