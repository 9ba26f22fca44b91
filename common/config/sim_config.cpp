#include <phri/config/sim_config.hpp>

#include <random>

#include <phri/config/people_file.hpp>
#include <phri/formats/config_reader.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

void apply(const HumanObjective& objective, HumanSimServiceConfig& out) {
  if (objective.theta_star) out.human.theta_star = *objective.theta_star;
  if (objective.acceptable_cost) out.human.acceptable_cost = *objective.acceptable_cost;
  if (objective.robot_knows) out.robot_knows = *objective.robot_knows;
}

}  // namespace

ArmSimServiceConfig::Clock ArmSimServiceConfig::parseClock(const std::string& text, const std::string& where) {
  if (text == "realtime") return Clock::kRealtime;
  if (text == "lockstep") return Clock::kLockstep;
  throw InputError(where, "expected realtime or lockstep, got '" + text + "'");
}

std::shared_ptr<const RobotModel> ArmSimServiceConfig::loadRobot(const std::string& urdf_path) {
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(urdf_path));
}

ArmSimServiceConfig loadArmSimConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  ArmSimServiceConfig out;
  out.source = path;
  readConfig(doc, out);
  out.arm.control.gravity = out.arm.physics.gravity;
  try {
    checkConfiguration(out.arm.initial_q, *out.robot, "initial_q");
  } catch (const InputError& e) {
    throw doc.error("initial_q", e.problem());
  }
  return out;
}

TorqueMonitorServiceConfig loadTorqueMonitorConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  TorqueMonitorServiceConfig out;
  out.source = path;
  readConfig(doc, out);
  out.dof = static_cast<int>(out.monitor.thresholds.size());
  return out;
}

HumanSimServiceConfig loadHumanSimConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  HumanSimServiceConfig out;
  out.source = path;
  readConfig(doc, out);
  // The preset (the paper's four tasks) first; the file's top-level keys override it.
  if (!out.preset.empty()) {
    const auto preset = out.presets.find(out.preset);
    if (preset == out.presets.end()) throw doc.error("preset", "no preset '" + out.preset + "' under presets");
    apply(preset->second, out);
  }
  apply(out.objective, out);
  SimulatedHumanConfig& h = out.human;
  h.deformation_window = out.task.deformation_window;
  if (h.style == PersonStyle::kCalibrated) {
    if (out.people_path.empty()) throw doc.error("people", "missing key (person_model: calibrated needs a people file)");
    PersonPopulation population;
    try {
      population = loadPeople(out.people_path);
    } catch (const InputError& e) {
      throw doc.error("people", e.what());
    }
    std::mt19937_64 rng(h.seed);  // this process's one person: their traits follow the seed
    h.person = PersonModel(population, PersonModel::drawTraits(population, rng));
  }
  try {
    SimulatedHuman check(out.task.featureSet(), h);
  } catch (const InputError& e) {
    throw doc.error("", e.what());
  }
  return out;
}

}  // namespace phri
