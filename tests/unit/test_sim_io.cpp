#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <limits>

#include <phri/bus/lcm_arm.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Expects `f` to throw an InputError whose one-line message names `input` and says `words`.
template <typename F>
void expectInputError(F&& f, const std::string& input, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no error for " << words;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(input), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

ArmStatus sampleStatus() {
  ArmStatus s;
  s.utime = 123456;
  s.seq = 7;
  s.q = Eigen::VectorXd::LinSpaced(7, 1, 2);
  s.dq = Eigen::VectorXd::LinSpaced(7, -0.1, 0.1);
  s.tau_measured = Eigen::VectorXd::LinSpaced(7, 3, 4);
  s.tau_external = Eigen::VectorXd::LinSpaced(7, -1, 1);
  s.plan_id = 4;
  s.trajectory_time = 2.5;
  s.mode = ArmMode::kTracking;
  return s;
}

TEST(LcmArm, StatusRoundTripsThroughTheWireFormat) {
  const ArmStatus s = sampleStatus();
  const phri::arm_status_t msg = lcmio::toLcm(s, std::vector<std::string>(7, "j"));
  std::vector<uint8_t> buffer(msg.getEncodedSize());
  ASSERT_EQ(msg.encode(buffer.data(), 0, static_cast<int>(buffer.size())), static_cast<int>(buffer.size()));
  phri::arm_status_t decoded;
  ASSERT_GT(decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size())), 0);
  const ArmStatus back = lcmio::fromLcm(decoded, 7, "ARM_STATUS");
  EXPECT_EQ(back.q, s.q);
  EXPECT_EQ(back.tau_external, s.tau_external);
  EXPECT_EQ(back.mode, s.mode);
  EXPECT_EQ(back.plan_id, 4);
  EXPECT_EQ(back.trajectory_time, 2.5);
}

TEST(LcmArm, BadStatusMessagesAreRefusedWithOneLine) {
  phri::arm_status_t msg = lcmio::toLcm(sampleStatus(), {});
  expectInputError([&] { lcmio::fromLcm(msg, 6, "ARM_STATUS"); }, "ARM_STATUS", "num_joints");
  phri::arm_status_t nan = msg;
  nan.tau_external[3] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, 7, "ARM_STATUS"); }, "ARM_STATUS", "tau_external is not finite");
  phri::arm_status_t short_q = msg;
  short_q.q.pop_back();
  expectInputError([&] { lcmio::fromLcm(short_q, 7, "ARM_STATUS"); }, "ARM_STATUS", "q has 6 values");
  phri::arm_status_t mode = msg;
  mode.mode = 9;
  expectInputError([&] { lcmio::fromLcm(mode, 7, "ARM_STATUS"); }, "ARM_STATUS", "mode");
}

TEST(LcmArm, TrajectoryRoundTripsAndBadOnesAreRefused) {
  const Task task = loadTask(test::defaultTask());
  const TimedPlan plan{9, 5'000'000, task.straightLine()};
  const phri::trajectory_t msg = lcmio::toLcm(plan, 1);
  const TimedPlan back = lcmio::fromLcm(msg, 7, "TRAJECTORY");
  EXPECT_EQ(back.plan_id, 9);
  EXPECT_EQ(back.start_utime, 5'000'000);
  EXPECT_EQ(back.trajectory.waypoints, plan.trajectory.waypoints);
  EXPECT_EQ(back.trajectory.joint_names, task.robot->movableJointNames());

  phri::trajectory_t nan = msg;
  nan.waypoints[10][2] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "finite");
  phri::trajectory_t times = msg;
  times.times[5] = times.times[4];
  expectInputError([&] { lcmio::fromLcm(times, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "increas");
  phri::trajectory_t ragged = msg;
  ragged.waypoints[3].pop_back();
  expectInputError([&] { lcmio::fromLcm(ragged, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "waypoint 3");
  phri::trajectory_t one = msg;
  one.num_waypoints = 1;
  expectInputError([&] { lcmio::fromLcm(one, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "at least 2");
  expectInputError([&] { lcmio::fromLcm(msg, 6, "TRAJECTORY"); }, "TRAJECTORY plan 9", "num_joints");
}

TEST(LcmArm, BadWrenchesAreRefused) {
  TimedWrench w;
  w.link = "j2s7s300_end_effector";
  w.force = Eigen::Vector3d(1, 2, 3);
  w.duration = 0.05;
  phri::human_wrench_t msg = lcmio::toLcm(w);
  EXPECT_EQ(lcmio::fromLcm(msg, "HUMAN_WRENCH").force, w.force);
  phri::human_wrench_t nan = msg;
  nan.torque[1] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "torque is not finite");
  phri::human_wrench_t forever = msg;
  forever.duration = 1e9;
  expectInputError([&] { lcmio::fromLcm(forever, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "duration");
  phri::human_wrench_t nowhere = msg;
  nowhere.link = "";
  expectInputError([&] { lcmio::fromLcm(nowhere, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "link");
}

TEST(SimConfig, ShippedConfigsLoad) {
  const ArmSimServiceConfig arm = loadArmSimConfig(test::sourcePath("deploy/config/arm_sim.yaml"));
  EXPECT_EQ(arm.robot->dof(), 7);
  EXPECT_EQ(arm.clock, ArmSimServiceConfig::Clock::kRealtime);
  EXPECT_EQ(arm.arm.control.stiffness.size(), 7);
  EXPECT_EQ(arm.arm.sensor_noise[0], 0.5);
  const TorqueMonitorServiceConfig monitor = loadTorqueMonitorConfig(test::sourcePath("deploy/config/torque_monitor.yaml"));
  EXPECT_EQ(monitor.dof, 7);
  EXPECT_EQ(monitor.monitor.bias.size(), 0);  // measured
  const HumanSimServiceConfig human = loadHumanSimConfig(test::sourcePath("deploy/config/human_sim.yaml"));
  EXPECT_EQ(human.preset, "table_relevant");
  EXPECT_EQ(human.human.theta_star.at("table"), 1.0);
  EXPECT_EQ(human.robot_knows, (std::vector<std::string>{"efficiency", "table"}));
}

TEST(SimConfig, TheFourPaperTasksArePresets) {
  const std::string base = test::sourcePath("deploy/config/human_sim.yaml");
  for (const auto& [preset, feature] : std::vector<std::pair<std::string, std::string>>{
           {"table_relevant", "table"}, {"table_irrelevant", "table"}, {"cup_relevant", "cup"}, {"cup_irrelevant", "cup"}}) {
    test::TempDir dir;
    const std::string path = dir.file("human.yaml", "task: " + test::defaultTask() + "\npreset: " + preset +
                                                        "\npresets:\n" + [&] {
                                                          // Reuse the shipped presets block verbatim.
                                                          std::ifstream f(base);
                                                          std::string line, out;
                                                          bool in = false;
                                                          while (std::getline(f, line)) {
                                                            if (line.rfind("presets:", 0) == 0) { in = true; continue; }
                                                            if (in && line.rfind("  ", 0) != 0) break;
                                                            if (in) out += line + "\n";
                                                          }
                                                          return out;
                                                        }());
    const HumanSimServiceConfig config = loadHumanSimConfig(path);
    EXPECT_EQ(config.human.theta_star.size(), 1u) << preset;
    EXPECT_EQ(config.human.theta_star.count(feature), 1u) << preset;
  }
}

TEST(SimConfig, MalformedConfigsNameTheFileAndKey) {
  test::TempDir dir;
  const std::string urdf = test::jacoUrdf();
  const std::string q = "initial_q: [1.8, 2.6, 0.1, 1.8, 3.9, 3.8, 5.4]\n";
  expectInputError([&] { loadArmSimConfig(dir.file("a.yaml", "robot: " + urdf + "\n" + q + "clock: sometimes\n")); },
                   "a.yaml: clock", "realtime or lockstep");
  expectInputError([&] { loadArmSimConfig(dir.file("b.yaml", "robot: " + urdf + "\n" + q + "control: {stiffness: [1, 2]}\n")); },
                   "b.yaml: control.stiffness", "expected 7 numbers");
  expectInputError([&] { loadArmSimConfig(dir.file("c.yaml", "robot: " + urdf + "\n" + q + "sensor: {noise: [-1, 0, 0, 0, 0, 0, 0]}\n")); },
                   "c.yaml: sensor.noise[0]", "must not be negative");
  expectInputError([&] { loadArmSimConfig(dir.file("d.yaml", "robot: " + urdf + "\n" + q + "status_rate: 5000\n")); },
                   "d.yaml: status_rate", "physics_rate");
  expectInputError([&] { loadArmSimConfig(dir.file("e.yaml", "robot: " + urdf + "\n")); }, "e.yaml", "initial_q");
  expectInputError([&] { loadTorqueMonitorConfig(dir.file("f.yaml", "thresholds: [1, 2]\nrelease_fraction: 3\n")); },
                   "f.yaml", "release_fraction");
  expectInputError([&] { loadTorqueMonitorConfig(dir.file("g.yaml", "thresholds: [1, 2]\nbias: [1]\n")); }, "g.yaml: bias",
                   "expected 2 numbers");
  const std::string task = "task: " + test::defaultTask() + "\n";
  expectInputError([&] { loadHumanSimConfig(dir.file("h.yaml", task + "theta_star: {sofa: 1}\n")); }, "sofa", "not among");
  expectInputError([&] { loadHumanSimConfig(dir.file("i.yaml", task + "preset: table\n")); }, "i.yaml: preset", "no preset");
  expectInputError([&] { loadHumanSimConfig(dir.file("j.yaml", task + "theta_star: {table: 1}\nskill: 2\n")); }, "j.yaml",
                   "skill");
}

// The services' conversions compose on LCM's in-process memq:// transport: a status published
// by the arm side arrives whole at a subscriber.
TEST(LcmArm, StatusTravelsOverMemq) {
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  struct Sink {
    std::vector<ArmStatus> got;
    void on(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
      got.push_back(lcmio::fromLcm(*msg, 7, channel));
    }
  } sink;
  bus.subscribe("ARM_STATUS", &Sink::on, &sink);
  const phri::arm_status_t msg = lcmio::toLcm(sampleStatus(), std::vector<std::string>(7, "j"));
  bus.publish("ARM_STATUS", &msg);
  ASSERT_GT(bus.handleTimeout(100), 0);
  ASSERT_EQ(sink.got.size(), 1u);
  EXPECT_EQ(sink.got[0].tau_external, sampleStatus().tau_external);
}

}  // namespace
}  // namespace phri
