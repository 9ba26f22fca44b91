#include <phri/config/sim_config.hpp>

#include <phri/config/people_file.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

Eigen::VectorXd optionalVector(const YamlContext& c, const std::string& key, int size) {
  return c.has(key) ? readVector(c, key, size) : Eigen::VectorXd();
}

Eigen::VectorXd nonNegative(const YamlContext& c, const std::string& key, int size) {
  Eigen::VectorXd v = optionalVector(c, key, size);
  if (v.size() && (v.array() < 0.0).any()) throw InputError(c.where + ": " + key, "must be >= 0");
  return v;
}

double positive(const YamlContext& c, const std::string& key, double fallback) {
  const double v = readDouble(c, key, fallback);
  if (!(v > 0.0)) throw InputError(c.where + ": " + key, "must be > 0");
  return v;
}

double nonNegative(const YamlContext& c, const std::string& key, double fallback) {
  const double v = readDouble(c, key, fallback);
  if (v < 0.0) throw InputError(c.where + ": " + key, "must be >= 0");
  return v;
}

// An optional sub-mapping; absent reads as empty (yaml-cpp's node for a missing key is unusable).
YamlContext section(const YamlContext& root, const std::string& key) {
  if (!root.has(key)) return {YAML::Node(YAML::NodeType::Map), root.where + ": " + key};
  YamlContext c = root.child(key);
  if (!c.node.IsMap()) throw InputError(c.where, "expected a mapping");
  return c;
}

}  // namespace

namespace {
ArmSimServiceConfig loadArmSimConfigUnchecked(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  ArmSimServiceConfig out;
  out.source = path;
  out.robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(resolvePath(readString(root, "robot"), path)));
  const int n = out.robot->dof();
  SimulatedArmConfig& arm = out.arm;
  arm.initial_q = readVector(root, "initial_q", n);
  checkConfiguration(arm.initial_q, *out.robot, path + ": initial_q");
  const std::string clock = readString(root, "clock", "realtime");
  if (clock == "realtime") {
    out.clock = ArmSimServiceConfig::Clock::kRealtime;
  } else if (clock == "lockstep") {
    out.clock = ArmSimServiceConfig::Clock::kLockstep;
  } else {
    throw InputError(path + ": clock", "expected realtime or lockstep, got '" + clock + "'");
  }
  out.run_for = nonNegative(root, "run_for", 0.0);
  out.time_scale = positive(root, "time_scale", 1.0);
  arm.physics_rate = positive(root, "physics_rate", 1000.0);
  arm.status_rate = positive(root, "status_rate", 100.0);
  if (arm.status_rate > arm.physics_rate) throw InputError(path + ": status_rate", "must not exceed physics_rate");
  out.channels.prefix = readString(root, "channel_prefix", "");
  if (root.has("gravity")) {
    arm.physics.gravity = readVector(root, "gravity", 3);
    arm.control.gravity = arm.physics.gravity;
  }

  const YamlContext joints = section(root, "joints");
  arm.physics.damping = nonNegative(joints, "damping", n);
  arm.physics.friction = nonNegative(joints, "friction", n);
  arm.physics.friction_smoothing = positive(joints, "friction_smoothing", arm.physics.friction_smoothing);
  arm.physics.joint_limits = readBool(joints, "limits", true);

  const YamlContext control = section(root, "control");
  arm.control.stiffness = nonNegative(control, "stiffness", n);
  arm.control.damping = nonNegative(control, "damping", n);
  arm.control.gravity_compensation = readBool(control, "gravity_compensation", true);
  arm.control.damping_feedforward = readBool(control, "damping_feedforward", true);
  arm.control.acceleration_feedforward_window =
      readDouble(control, "acceleration_feedforward_window", arm.control.acceleration_feedforward_window);
  if (arm.control.acceleration_feedforward_window < 0.0) {
    throw InputError(path + ": control: acceleration_feedforward_window", "must be >= 0");
  }
  arm.stable_pd = readBool(control, "stable_pd", true);

  const YamlContext safety = section(root, "safety");
  ArmControllerConfig& c = arm.control;
  c.max_start_deviation = positive(safety, "max_start_deviation", c.max_start_deviation);
  c.max_start_delay = nonNegative(safety, "max_start_delay", c.max_start_delay);
  c.limit_margin = nonNegative(safety, "limit_margin", c.limit_margin);
  c.velocity_scale = positive(safety, "velocity_scale", c.velocity_scale);
  c.watchdog_timeout = nonNegative(safety, "watchdog_timeout", c.watchdog_timeout);
  c.velocity_brake = nonNegative(safety, "velocity_brake", c.velocity_brake);
  out.commander = readString(safety, "commander", out.commander);

  const YamlContext sensor = section(root, "sensor");
  arm.sensor_noise = nonNegative(sensor, "noise", n);
  arm.sensor_bias = optionalVector(sensor, "bias", n);
  arm.measured_noise = nonNegative(sensor, "measured_noise", n);
  arm.seed = static_cast<uint64_t>(readInt(sensor, "seed", 1));
  return out;
}

TorqueMonitorServiceConfig loadTorqueMonitorConfigUnchecked(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  TorqueMonitorServiceConfig out;
  out.source = path;
  out.channels.prefix = readString(root, "channel_prefix", "");
  TorqueMonitorConfig& m = out.monitor;
  m.thresholds = readVector(root, "thresholds");
  out.dof = static_cast<int>(m.thresholds.size());
  if (root.has("bias")) {
    if (root.node["bias"].IsScalar() && root.node["bias"].as<std::string>() == "measure") {
      m.bias = Eigen::VectorXd();
    } else {
      m.bias = readVector(root, "bias", out.dof);
    }
  }
  m.bias_samples = readInt(root, "bias_samples", m.bias_samples);
  m.still_velocity = positive(root, "still_velocity", m.still_velocity);
  m.start_samples = readInt(root, "start_samples", m.start_samples);
  m.end_samples = readInt(root, "end_samples", m.end_samples);
  m.release_fraction = readDouble(root, "release_fraction", m.release_fraction);
  try {
    TorqueMonitor check(out.dof, m);  // ranges and sizes, with the monitor's own rules
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
  return out;
}

HumanSimServiceConfig loadHumanSimConfigUnchecked(const std::string& path, const std::string& preset) {
  const YamlContext root = loadYamlFile(path);
  HumanSimServiceConfig out;
  out.source = path;
  out.task = loadTask(resolvePath(readString(root, "task"), path));
  out.channels.prefix = readString(root, "channel_prefix", "");
  SimulatedHumanConfig& h = out.human;
  // A preset (the paper's four tasks) gives θ*, the acceptable cost and what the robot knows;
  // keys at the top level override it.
  const auto readObjective = [&](const YamlContext& c) {
    if (c.has("theta_star")) {
      const YamlContext theta = c.child("theta_star");
      if (!theta.node.IsMap()) throw InputError(theta.where, "expected {feature: weight, ...}");
      h.theta_star.clear();
      for (const auto& kv : theta.node) h.theta_star[kv.first.as<std::string>()] = readDouble(theta, kv.first.as<std::string>());
    }
    h.acceptable_cost = readDouble(c, "acceptable_cost", h.acceptable_cost);
    if (c.has("robot_knows")) {
      out.robot_knows.clear();
      const YamlContext list = c.child("robot_knows");
      if (!list.node.IsSequence()) throw InputError(list.where, "expected a list of feature names");
      for (size_t i = 0; i < list.node.size(); ++i) out.robot_knows.push_back(list.node[i].as<std::string>());
    }
  };
  out.preset = preset.empty() ? readString(root, "preset", "") : preset;
  if (!out.preset.empty()) {
    const YamlContext presets = section(root, "presets");
    if (!presets.has(out.preset)) throw InputError(path + ": preset", "no preset '" + out.preset + "' under presets");
    readObjective(section(presets, out.preset));
  }
  readObjective(root);
  h.lookahead = nonNegative(root, "lookahead", h.lookahead);
  h.lookahead_step = positive(root, "lookahead_step", h.lookahead_step);
  h.push_duration = positive(root, "push_duration", h.push_duration);
  h.force = nonNegative(root, "force", h.force);
  h.lever = positive(root, "lever", h.lever);
  h.skill = readDouble(root, "skill", h.skill);
  h.magnitude_noise = nonNegative(root, "magnitude_noise", h.magnitude_noise);
  h.cooldown = nonNegative(root, "cooldown", h.cooldown);
  h.max_pushes_per_plan = readInt(root, "max_pushes_per_plan", h.max_pushes_per_plan);
  h.link = readString(root, "link", h.link);
  if (root.has("point")) h.point = readVector(root, "point", 3);
  h.wrench_hold = positive(root, "wrench_hold", h.wrench_hold);
  h.seed = static_cast<uint64_t>(readInt(root, "seed", 1));
  h.style = parsePersonStyle(readString(root, "person_model", "wrench"), path + ": person_model");
  h.accidental = readBool(root, "accidental", false);
  h.deformation_window = out.task.deformation_window;
  h.deformation_mu = readDouble(root, "deformation_mu", h.deformation_mu);
  if (h.style == PersonStyle::kCalibrated) {
    out.people_path = resolvePath(readString(root, "people"), path);
    const PersonPopulation population = loadPeople(out.people_path);
    std::mt19937_64 rng(h.seed);  // this process's one person: their traits follow the seed
    h.person = PersonModel(population, PersonModel::drawTraits(population, rng));
  }
  try {
    SimulatedHuman check(out.task.featureSet(), h);
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
  return out;
}


}  // namespace

// yaml-cpp throws its own exceptions for shapes the readers do not expect (a map where a
// name should be): they become InputError naming the file.
template <typename F>
auto guarded(const std::string& path, F&& load) {
  try {
    return load(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "unexpected YAML structure: " + e.msg);
  }
}

ArmSimServiceConfig loadArmSimConfig(const std::string& path) { return guarded(path, loadArmSimConfigUnchecked); }
TorqueMonitorServiceConfig loadTorqueMonitorConfig(const std::string& path) {
  return guarded(path, loadTorqueMonitorConfigUnchecked);
}
HumanSimServiceConfig loadHumanSimConfig(const std::string& path, const std::string& preset) {
  return guarded(path, [&](const std::string& p) { return loadHumanSimConfigUnchecked(p, preset); });
}

}  // namespace phri
