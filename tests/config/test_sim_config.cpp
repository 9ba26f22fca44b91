// The configs of the arm simulator, torque monitor and simulated human services.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <phri/config/sim_config.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

using test::expectInputError;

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
  expectInputError([&] { loadArmSimConfig(dir.file("e2.yaml", "robot: " + urdf + "\n" + q + "safety: {overspeed_stop: 0.9}\n")); },
                   "e2.yaml: safety.overspeed_stop", "above 1");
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

}  // namespace
}  // namespace phri
