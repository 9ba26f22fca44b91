// The config schema: --set merged into a document, the one reader's errors, and every shipped
// config read through it with the values it had before.
#include <gtest/gtest.h>

#include <phri/config/inference_config.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/config/planner_options_file.hpp>
#include <phri/config/planner_service_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/config/stack_file.hpp>
#include <phri/formats/config_reader.hpp>

#include "test_support.hpp"

namespace phri {
namespace {

// What a loader reports for bad input, or "" when it accepted it.
template <typename F>
std::string errorOf(F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

YAML::Node merged(const std::string& yaml, const std::vector<std::string>& overrides) {
  YAML::Node root = YAML::Load(yaml);
  for (const auto& o : overrides) applyOverride(root, o);
  return root;
}

TEST(ConfigOverride, MergesDottedKeysAsYamlValues) {
  const YAML::Node root = merged("a: 1\nb: {c: 2, d: [1, 2]}\nlist: [{x: 1}, {x: 2}]\n",
                                 {"a=5", "b.c=hello", "b.d=[3, 4, 5]", "e.f.g=true", "list.1.x=7", "b.url=udpm://h:7667?ttl=0"});
  EXPECT_EQ(root["a"].as<int>(), 5);
  EXPECT_EQ(root["b"]["c"].as<std::string>(), "hello");
  EXPECT_EQ(root["b"]["d"].size(), 3u);
  EXPECT_EQ(root["b"]["d"][2].as<int>(), 5);
  EXPECT_TRUE(root["e"]["f"]["g"].as<bool>());  // absent sections are created
  EXPECT_EQ(root["list"][1]["x"].as<int>(), 7);
  EXPECT_EQ(root["list"][0]["x"].as<int>(), 1);
  EXPECT_EQ(root["b"]["url"].as<std::string>(), "udpm://h:7667?ttl=0");  // split at the first '='
  EXPECT_TRUE(merged("a: 1\n", {"a="})["a"].IsNull());  // empty: back to the default
}

TEST(ConfigOverride, BadOverridesNameThemselves) {
  for (const auto& [assignment, words] : std::vector<std::pair<std::string, std::string>>{
           {"end_samples", "--set end_samples: expected KEY=VALUE"},
           {"=3", "--set =3: expected KEY=VALUE"},
           {"a..b=1", "--set a..b=1: empty part"},
           {"a.b=1", "--set a.b=1: 'a' is not a section"},
           {"list.5=1", "--set list.5=1: 'list' has no element 5"},
           {"b=[1, 2", "--set b=[1, 2: malformed value"}}) {
    YAML::Node root = YAML::Load("a: 1\nlist: [1, 2]\n");
    const std::string what = errorOf([&, a = assignment] { applyOverride(root, a); });
    EXPECT_EQ(what.rfind(words, 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// A small struct with a section and a list of sections, read the way every loader reads.
struct Part {
  std::string name;
  double weight = 1.0;
  template <class V>
  void visit(V& v) {
    v("name", name, schema::required());
    v("weight", weight, schema::positive());
  }
};

struct Sample {
  int count = 3;
  double ratio = 0.5;
  bool on = true;
  std::string mode = "fast";
  std::string file;
  Eigen::VectorXd bias;
  std::vector<Part> parts;
  struct Inner {
    double gain = 2.0;
    template <class V>
    void visit(V& v) {
      v("gain", gain, schema::atLeast(1.0));
    }
  } inner;
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("count", count, atLeast(1));
    v("ratio", ratio, positive() & below(1.0));
    v("on", on);
    v("mode", mode, oneOf({"fast", "slow"}));
    v.path("file", file);
    v("bias", bias, orWord("measure") & size(2));
    v("parts", parts);
    v.section("inner", inner);
    v.require(count > ratio, "count", "must exceed ratio");
  }
};

Sample read(const std::string& path, const std::vector<std::string>& overrides = {}) {
  Sample s;
  readConfig(ConfigDocument::load(path, overrides), s);
  return s;
}

TEST(ConfigReader, ReadsKnownKeysKeepsDefaultsAndResolvesPathsFromTheFile) {
  test::TempDir dir;
  const std::string path = dir.file("s.yaml", "count: 4\nfile: data/x.json\nbias: measure\nparts: [{name: a}, {name: b, weight: 3}]\n");
  const Sample s = read(path);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.ratio, 0.5);
  EXPECT_EQ(s.mode, "fast");
  EXPECT_EQ(s.inner.gain, 2.0);
  EXPECT_EQ(s.bias.size(), 0);
  EXPECT_EQ(s.file, dir.path("data/x.json"));  // relative to the file
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[1].weight, 3.0);
  // A path given by --set is the command line's: relative to the working directory.
  EXPECT_EQ(read(path, {"file=run/x.json"}).file, "run/x.json");
  EXPECT_EQ(read(path, {"inner.gain=4", "bias=[1, 2]"}).inner.gain, 4.0);
  EXPECT_EQ(read(dir.file("empty.yaml", "")).count, 3);  // an empty file: every default
}

TEST(ConfigReader, RejectsUnknownKeysWrongTypesAndRangesWithFileKeyAndReason) {
  test::TempDir dir;
  for (const auto& [yaml, message] : std::vector<std::pair<std::string, std::string>>{
           {"cont: 4\n", "cont: unknown key"},
           {"inner: {gain: 2, gian: 3}\n", "inner.gian: unknown key"},
           {"count: many\n", "count: expected an integer"},
           {"count: 0\n", "count: must be at least 1, got 0"},
           {"ratio: 1\n", "ratio: must be in (0, 1), got 1"},
           {"ratio: .nan\n", "ratio: must be finite"},
           {"on: maybe\n", "on: expected true or false"},
           {"mode: [fast]\n", "mode: expected text, got a list"},
           {"mode: medium\n", "mode: expected one of fast, slow, got 'medium'"},
           {"bias: [1, 2, 3]\n", "bias: expected 2 numbers, got 3"},
           {"bias: guess\n", "bias: expected a list of numbers or 'measure'"},
           {"parts: [{name: a}, {weight: 2}]\n", "parts[1].name: missing key"},
           {"parts: [{name: a, weight: -1}]\n", "parts[0].weight: must be positive, got -1"},
           {"inner: 3\n", "inner: expected a mapping, got a value"},
           {"count: 1\nratio: 0.99\ninner: {gain: 0.5}\n", "inner.gain: must be at least 1, got 0.5"},
           {"- 1\n", "expected a mapping"}}) {
    const std::string path = dir.file("bad.yaml", yaml);
    const std::string what = errorOf([&] { read(path); });
    EXPECT_EQ(what, path + ": " + message) << yaml;
  }
}

TEST(ConfigReader, ErrorsOfAnOverriddenKeyNameTheOverride) {
  test::TempDir dir;
  const std::string path = dir.file("s.yaml", "count: 4\n");
  EXPECT_EQ(errorOf([&] { read(path, {"inner.gian=3"}); }), "--set inner.gian=3: " + path + ": inner.gian: unknown key");
  EXPECT_EQ(errorOf([&] { read(path, {"count=0"}); }), "--set count=0: " + path + ": count: must be at least 1, got 0");
  EXPECT_EQ(errorOf([&] { read(path, {"inner=3"}); }), "--set inner=3: " + path + ": inner: expected a mapping, got a value");
  EXPECT_EQ(errorOf([&] { read(path, {"parts.0.name=x"}); }),
            "--set parts.0.name=x: " + path + ": parts: expected a list, got a mapping");
  // Not the override's key: the error is the file's own.
  EXPECT_EQ(errorOf([&] { read(dir.file("t.yaml", "count: 0\n"), {"ratio=0.2"}); }),
            dir.path("t.yaml") + ": count: must be at least 1, got 0");
}

// ------------------------------------------------------------ the shipped configs

TEST(ShippedConfigs, LoadWithTheirValuesAndPathsRelativeToTheirFile) {
  const std::string cfg = test::sourcePath("deploy/config/");
  const ArmSimServiceConfig arm = loadArmSimConfig(cfg + "arm_sim.yaml");
  EXPECT_EQ(arm.arm.physics_rate, 1000.0);
  EXPECT_EQ(arm.arm.control.watchdog_timeout, 3.0);
  EXPECT_EQ(arm.arm.control.acceleration_feedforward_window, 0.05);
  EXPECT_EQ(arm.arm.physics.gravity.z(), -9.81);
  EXPECT_EQ(arm.arm.control.gravity.z(), -9.81);
  EXPECT_EQ(arm.commander, "phri-planner");
  EXPECT_EQ(arm.arm.seed, 1u);

  const TorqueMonitorServiceConfig monitor = loadTorqueMonitorConfig(cfg + "torque_monitor.yaml");
  EXPECT_EQ(monitor.monitor.end_samples, 10);
  EXPECT_EQ(monitor.monitor.release_fraction, 0.6);

  const HumanSimServiceConfig human = loadHumanSimConfig(cfg + "human_sim.yaml");
  EXPECT_EQ(human.human.acceptable_cost, 0.3);
  EXPECT_EQ(human.human.style, PersonStyle::kCalibrated);
  EXPECT_EQ(human.people_path, test::sourcePath("deploy/config/people.yaml"));
  EXPECT_EQ(human.task.source, test::sourcePath("deploy/tasks/default.yaml"));

  const BetaEstimatorServiceConfig estimator = loadBetaEstimatorServiceConfig(cfg + "beta_estimator.yaml");
  EXPECT_EQ(estimator.known, std::vector<std::string>{"table"});
  EXPECT_EQ(estimator.task.deformation_mu, 0.01);
  EXPECT_EQ(estimator.inference.relevance_model_path, test::sourcePath("deploy/config/relevance.yaml"));
  EXPECT_EQ(estimator.inference.estimator.tolerances.max_iterations, 50);
  EXPECT_EQ(estimator.inference.learner.gains.at("laptop").alpha, 100.0);

  const ThetaLearnerServiceConfig learner = loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml");
  EXPECT_EQ(learner.state_file, test::sourcePath("deploy/config/phri-theta-state.json"));
  EXPECT_EQ(learner.initial_theta.size(), 1);
  EXPECT_EQ(learner.inference.learner.relevance.switch_probability, 0.05);

  const PlannerServiceConfig planner = loadPlannerServiceConfig(cfg + "planner.yaml");
  EXPECT_EQ(planner.node.state_file, test::sourcePath("deploy/config/phri-planner-state.json"));
  EXPECT_EQ(planner.node.start_delay, 1.0);
  EXPECT_EQ(planner.node.theta[planner.task.findFeature("efficiency")], 1.0);
  EXPECT_EQ(planner.node.theta.sum(), 1.0);
  EXPECT_EQ(planner.node.planner.linear_solver, PlannerOptions().linear_solver);

  const Stack stack = loadStack(cfg + "stack_two_host.yaml");
  ASSERT_EQ(stack.services.size(), 6u);
  EXPECT_EQ(stack.services[3].config, test::sourcePath("deploy/config/beta_estimator.yaml"));
  EXPECT_EQ(stack.services[3].host, "brain");
  EXPECT_EQ(stack.restart.max_restarts, 20);
}

TEST(ShippedConfigs, SetOverridesTheirKeysWithTheSameChecks) {
  const std::string cfg = test::sourcePath("deploy/config/");
  EXPECT_EQ(loadTorqueMonitorConfig(cfg + "torque_monitor.yaml", {"end_samples=12"}).monitor.end_samples, 12);
  EXPECT_EQ(loadArmSimConfig(cfg + "arm_sim.yaml", {"safety.watchdog_timeout=6"}).arm.control.watchdog_timeout, 6.0);
  EXPECT_EQ(loadHumanSimConfig(cfg + "human_sim.yaml", {"preset=cup_relevant"}).human.theta_star.count("cup"), 1u);
  const ThetaLearnerServiceConfig learner =
      loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml", {"known=[table, cup]", "initial_theta=[0.5, 0]", "method=fixed"});
  EXPECT_EQ(learner.known.size(), 2u);
  EXPECT_EQ(learner.initial_theta[0], 0.5);
  EXPECT_EQ(learner.inference.learner.method, LearningMethod::kFixed);
  EXPECT_EQ(loadStack(cfg + "stack_sim.yaml", {"restart.initial_backoff=0.2"}).restart.initial_backoff, 0.2);

  const std::string monitor = cfg + "torque_monitor.yaml";
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"end_samples=0"}); }),
            "--set end_samples=0: " + monitor + ": end_samples: must be at least 1, got 0");
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"monitor.end_samples=12"}); }),
            "--set monitor.end_samples=12: " + monitor + ": monitor: unknown key");
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"bias=[1, 2]"}); }),
            "--set bias=[1, 2]: " + monitor + ": bias: expected 7 numbers (one per threshold), got 2");
  const std::string arm = cfg + "arm_sim.yaml";
  EXPECT_EQ(errorOf([&] { loadArmSimConfig(arm, {"initial_q=[1, 2]"}); }),
            "--set initial_q=[1, 2]: " + arm + ": initial_q: expected 7 numbers, got 2");
  const std::string what = errorOf([&] { loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml", {"known=[table, cup]"}); });
  EXPECT_NE(what.find("initial_theta: expected 2 numbers, got 1"), std::string::npos) << what;
  const std::string planner = cfg + "planner.yaml";
  EXPECT_EQ(errorOf([&] { loadPlannerServiceConfig(planner, {"initial_theta.tabel=1"}); }),
            "--set initial_theta.tabel=1: " + planner + ": initial_theta.tabel: the task has no such feature");
}

TEST(PlannerOptionsSection, DefaultsCrossKeyRulesAndUnknownKeys) {
  test::TempDir dir;
  const PlannerOptions defaults;
  const PlannerOptions none = loadPlannerOptions(dir.file("a.yaml", "robot: x.urdf\n"));  // no section: defaults
  EXPECT_EQ(none.check_distance, defaults.check_distance);
  EXPECT_EQ(none.seed, defaults.seed);
  EXPECT_EQ(loadPlannerOptions(dir.file("b.yaml", "planner: {mode: nlp, seed: 7}\n")).mode, PlannerMode::kNlp);
  const std::string c = dir.file("c.yaml", "planner: {margin: 0.1}\n");
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(c); }), c + ": planner.check_distance: must exceed margin plus margin_buffer");
  const std::string d = dir.file("d.yaml", "planner: {mode: fast}\n");
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(d); }), d + ": planner.mode: unknown planner mode 'fast' (sqp, nlp)");
  const std::string e = dir.file("e.yaml", "planner: {seed: -1}\n");
  EXPECT_NE(errorOf([&] { loadPlannerOptions(e); }).find(e + ": planner.seed: must be in [0, "), std::string::npos);
}

}  // namespace
}  // namespace phri
