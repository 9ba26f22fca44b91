// Calibrated simulated people: the fit recovers known parameters from a synthetic recording,
// the people file round-trips and rejects bad input, the person pushes as the model says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <unistd.h>

#include <phri/config/people_file.hpp>
#include <phri/evaluation/ks_test.hpp>
#include <phri/experiment/people_calibration.hpp>
#include <phri/experiment/people_comparison.hpp>
#include <phri/inference/windowed_feature.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

std::string temporaryPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("phri_people_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A population with round, known numbers (7 joints, residual along joints 1 and 4).
PersonPopulation knownPopulation() {
  PersonPopulation p;
  p.efficiency.mean = {{"table", 0.8}, {"cup", -0.2}, {"default", 0.3}};
  p.efficiency.between_person_sd = 0.4;
  p.efficiency.within_person_sd = 0.7;
  p.magnitude.mean = {{"table", 2.0}, {"cup", 1.6}, {"default", 1.8}};
  p.magnitude.between_person_sd = 0.15;
  p.magnitude.within_person_sd = 0.4;
  p.detection_thresholds = (Eigen::VectorXd(7) << 4.0, 5.0, 3.0, 4.0, 1.5, 1.5, 1.5).finished();
  ResidualDirection r;
  r.mean = Eigen::VectorXd::Zero(7);
  r.mean[0] = 0.6;
  r.mean[3] = -0.3;
  r.covariance = 0.04 * Eigen::MatrixXd::Identity(7, 7);
  r.samples = 100;
  p.residual["default"] = r;
  p.accident = r;
  p.first_push = {std::log(3.0), 0.3, 0.0};
  p.gap = {std::log(0.3), 0.4, 0.5};
  p.stop_probability = 0.35;
  return p;
}

TEST(KsTest, MatchesAHandComputationAndItsLimits) {
  // ECDFs of {1,2,3} and {2.5}: at 2 they are 2/3 and 0 → D = 2/3.
  EXPECT_NEAR(twoSampleKs({1, 2, 3}, {2.5}).statistic, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({1, 2, 3}, {1, 2, 3}).statistic, 0.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({0, 1}, {5, 6}).statistic, 1.0, 1e-12);
  // Two large samples of one distribution: small D, p far from 0; shifted by 1 sd: p ≈ 0.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> a(2000), b(2000), c(2000);
  for (auto* v : {&a, &b, &c}) {
    for (double& x : *v) x = normal(rng);
  }
  for (double& x : c) x += 1.0;
  EXPECT_GT(twoSampleKs(a, b).p_value, 0.01);
  EXPECT_LT(twoSampleKs(a, c).p_value, 1e-10);
  // Weights: a sample that is half 0s and half 1s, weighted to all 1s, matches {1}.
  EXPECT_NEAR(twoSampleKs({1.0}, {0.0, 1.0}, {0.0, 1.0}).statistic, 0.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({1.0}, {0.0, 1.0}).statistic, 0.5, 1e-12);
  EXPECT_NEAR(twoSampleKs(a, b, std::vector<double>(b.size(), 3.0)).p_value, twoSampleKs(a, b).p_value, 1e-12);
  EXPECT_THROW(twoSampleKs({1.0}, {1.0}, {0.0}), InputError);
  EXPECT_THROW(twoSampleKs({1.0}, {1.0}, {-1.0}), InputError);
  EXPECT_THROW(twoSampleKs({}, {1.0}), InputError);
  EXPECT_THROW(twoSampleKs({std::nan("")}, {1.0}), InputError);
}

TEST(RandomEffects, RecoversBetweenAndWithinSpread) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> values;
  std::vector<int> groups;
  for (int g = 0; g < 60; ++g) {
    const double offset = 0.5 * normal(rng);
    for (int i = 0; i < 5 + g % 7; ++i) {  // unequal group sizes
      values.push_back(2.0 + offset + 1.0 * normal(rng));
      groups.push_back(g);
    }
  }
  const RandomEffectFit fit = fitOneWayRandomEffects(values, groups);
  EXPECT_NEAR(fit.mean, 2.0, 0.15);
  EXPECT_NEAR(fit.between_sd, 0.5, 0.12);
  EXPECT_NEAR(fit.within_sd, 1.0, 0.06);
}

class CalibrationTest : public ::testing::Test {
 protected:
  CalibrationTest() : task_(loadTask(test::sourcePath("deploy/tasks/study.yaml"))) {}

  // A recording of known people (the file schema of the authors' pilot, Kinova sign μ < 0):
  // every run a one-feature robot that knows what the person corrects.
  std::string writeSyntheticRecording(const PersonPopulation& population, int people, int runs_per_person) {
    const Trajectory plan = task_.straightLine();
    FeatureSet features = task_.featureSet();
    const TrajectoryDeformation deformation(task_.deformation_window, task_.deformation_mu);
    const double sign = task_.deformation_mu > 0 ? 1.0 : -1.0;
    std::mt19937_64 rng(11);
    nlohmann::json records = nlohmann::json::array();
    const auto rows = [](const Eigen::MatrixXd& m) {
      nlohmann::json out = nlohmann::json::array();
      for (int r = 0; r < m.rows(); ++r) {
        std::vector<double> row(m.cols());
        for (int c = 0; c < m.cols(); ++c) row[c] = m(r, c);
        out.push_back(row);
      }
      return out;
    };
    for (int person = 0; person < people; ++person) {
      const PersonModel model(population, PersonModel::drawTraits(population, rng));
      for (int run = 0; run < runs_per_person; ++run) {
        const std::string feature = run % 2 ? "cup" : "table";
        const int f = features.find(feature);
        double t = model.firstPushTime(rng);
        for (int index = 0;; ++index) {
          const std::optional<int> start = deformation.windowStart(plan, t);
          if (!start) break;
          Eigen::VectorXd g(7);
          WindowedFeature windowed(features.feature(f), features.kinematics(), plan.waypoints, *start, deformation);
          windowed.value(Eigen::VectorXd::Zero(7), g);
          const Eigen::VectorXd x = model.correctionDirection(feature, -sign * g, rng);
          const Eigen::VectorXd u = sign * x * model.magnitude(feature, x, rng);
          Eigen::MatrixXd deformed = plan.waypoints;
          deformation.apply(deformed, *start, u);
          records.push_back({{"run", std::to_string(person) + "_" + std::to_string(run)},
                             {"participant", person},
                             {"index", index},
                             {"t_push", t},
                             {"known", {feature == "cup" ? "coffee" : feature}},
                             {"corrected", feature == "cup" ? "coffee" : feature},
                             {"u_h", std::vector<double>(u.data(), u.data() + u.size())},
                             {"deform_start_index", *start},
                             {"plan", rows(plan.waypoints)},
                             {"deformed", rows(deformed)},
                             {"authors", {{"dPhi", {{feature == "cup" ? "coffee" : feature, 0.0}}},
                                          {"beta", {{feature == "cup" ? "coffee" : feature, 0.0}}}}}});
          if (model.stopsAfterPush(rng)) break;
          t += model.gap(rng);
        }
      }
    }
    const std::string path = temporaryPath("synthetic.json");
    std::ofstream(path) << nlohmann::json{{"pushes", records}}.dump();
    return path;
  }

  Task task_;
};

TEST_F(CalibrationTest, RecoversTheParametersOfASyntheticRecording) {
  const PersonPopulation truth = knownPopulation();
  const std::string path = writeSyntheticRecording(truth, 40, 12);
  const RecordedPushFile data = readRecordedPushes(path, 7, task_.deformation_window, task_.deformation_mu);
  ASSERT_TRUE(data.rejected.empty()) << data.rejected.front();
  CalibrationOptions options;
  const CalibrationData observed = observePushes(data, task_, {}, options.detection_thresholds);
  ASSERT_GT(observed.pushes.size(), 600u);
  EXPECT_EQ(observed.participants, 40);
  const PersonPopulation fit = fitPopulation(observed, options);
  // Efficiency of the linearised ρ: the table and cup features are smooth at this scale.
  EXPECT_NEAR(fit.efficiency.mean.at("table"), 0.8, 0.2);
  EXPECT_NEAR(fit.efficiency.mean.at("cup"), -0.2, 0.2);
  EXPECT_NEAR(fit.efficiency.within_person_sd, 0.7, 0.12);
  EXPECT_NEAR(fit.efficiency.between_person_sd, 0.4, 0.2);
  // Magnitude: the truncation at the thresholds is undone (the recorded median is higher).
  EXPECT_NEAR(fit.magnitude.mean.at("table"), 2.0, 0.12);
  EXPECT_NEAR(fit.magnitude.mean.at("cup"), 1.6, 0.15);
  EXPECT_NEAR(std::hypot(fit.magnitude.between_person_sd, fit.magnitude.within_person_sd), std::hypot(0.15, 0.4), 0.08);
  // Timing.
  EXPECT_NEAR(fit.first_push.median(), 3.0, 0.3);
  EXPECT_NEAR(fit.gap.median(), truth.gap.median(), 0.08);
  // The floor is 95 % of the shortest recorded gap (which lies just above the true 0.5 s).
  EXPECT_GT(fit.gap.shift, 0.47);
  EXPECT_LT(fit.gap.shift, 0.6);
  EXPECT_NEAR(fit.stop_probability, 0.35, 0.06);
  // The ignored part leans the way the people's does (joint 1 forward, joint 4 back).
  const Eigen::VectorXd mean = fit.residualFor("table").mean;
  EXPECT_GT(mean.normalized().dot(truth.residual.at("default").mean.normalized()), 0.85);
  std::remove(path.c_str());
}

TEST_F(CalibrationTest, TheFitIsDeterministic) {
  const std::string path = writeSyntheticRecording(knownPopulation(), 8, 6);
  const RecordedPushFile data = readRecordedPushes(path, 7, task_.deformation_window, task_.deformation_mu);
  const std::string a = temporaryPath("a.yaml"), b = temporaryPath("b.yaml");
  savePeople(a, fitPopulation(observePushes(data, task_)), "run 1");
  savePeople(b, fitPopulation(observePushes(data, task_)), "run 1");
  std::ifstream fa(a), fb(b);
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, tb);
  // A split keeps only the selected people.
  const CalibrationData even = observePushes(data, task_, [](int id) { return id % 2 == 0; });
  EXPECT_EQ(even.participants, 4);
  for (const auto& p : even.pushes) EXPECT_EQ(p.participant % 2, 0);
  for (const auto& f : {a, b, path}) std::remove(f.c_str());
}

TEST_F(CalibrationTest, TooFewPushesIsAnError) {
  CalibrationData empty;
  try {
    fitPopulation(empty);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corrections"), std::string::npos) << e.what();
  }
}

TEST(PeopleFile, RoundTripsAndNamesWhatIsWrong) {
  const std::string path = temporaryPath("round.yaml");
  const PersonPopulation p = knownPopulation();
  savePeople(path, p, "test");
  const PersonPopulation q = loadPeople(path);
  EXPECT_DOUBLE_EQ(q.efficiency.mean.at("table"), 0.8);
  EXPECT_DOUBLE_EQ(q.gap.shift, 0.5);
  EXPECT_DOUBLE_EQ(q.stop_probability, 0.35);
  EXPECT_TRUE(q.residual.at("default").covariance.isApprox(p.residual.at("default").covariance));
  EXPECT_TRUE(q.detection_thresholds.isApprox(p.detection_thresholds));

  const auto expectError = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      loadPeople(path);
      FAIL() << "expected InputError for: " << needle;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  std::ifstream in(path);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  expectError("dof: 7\n", "efficiency");
  expectError("[not, a, mapping", "malformed YAML");
  std::string bad = good;
  bad.replace(bad.find("stop_probability: 0.35"), 22, "stop_probability: 1.5");
  expectError(bad, "stop_probability");
  bad = good;
  bad.replace(bad.find("- [0.04"), 7, "- [nan");
  expectError(bad, "covariance");
  std::remove(path.c_str());
}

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
      ArmStatus s;
      s.utime = 10'000 * i;
      s.seq = i;
      s.trajectory_time = 0.01 * i;
      s.q = plan.positionAt(s.trajectory_time);
      s.dq = Eigen::VectorXd::Zero(7);
      s.tau_external = Eigen::VectorXd::Zero(7);
      s.mode = ArmMode::kTracking;
      s.plan_id = 1;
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

// Real and simulated pushes from the same per-condition distributions but different condition
// mixes: the composition-matched KS sees them alike, the unweighted one does not.
TEST(PeopleComparison, WeightsTheSimulatedMixToTheRealOne) {
  std::vector<ComparedValue> values;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.5);
  const auto add = [&](const std::string& source, const std::string& condition, double centre, int n) {
    for (int i = 0; i < n; ++i) values.push_back({source, "u_h_norm", "table", "irrelevant", centre + noise(rng), condition});
  };
  add("real", "cup", 5.0, 300);        // the real class: mostly cup corrections (75 %)
  add("real", "accident", 12.0, 100);
  add("simulated", "cup", 5.0, 300);   // the experiment: as many bumps as cup corrections
  add("simulated", "accident", 12.0, 300);
  const std::vector<ComparisonRow> rows = compareValues(values);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].real_samples, 400);
  EXPECT_EQ(rows[0].simulated_samples, 600);
  EXPECT_LT(rows[0].ks, 0.08);
  EXPECT_GT(rows[0].ks_unweighted, 0.2);
  EXPECT_NEAR(rows[0].simulated_median, rows[0].real_median, 0.2);
  // A class only one source has is not compared.
  values.push_back({"real", "rho", "cup", "relevant", 0.5, "cup"});
  EXPECT_EQ(compareValues(values).size(), 1u);
}

TEST(CalibratePeopleCli, BadInputGivesOneLineErrors) {
  test::TempDir dir;
  test::expectOneLineError(test::runCli("calibrate-people --out " + dir.path("p.yaml")), "--data");
  test::expectOneLineError(test::runCli("calibrate-people --data " + test::sourcePath("deploy/tasks/study.yaml") + " --out " +
                                        dir.path("p.yaml")),
                           "study.yaml");
  const std::string empty = dir.path("empty.json");
  std::ofstream(empty) << R"({"pushes": []})";
  test::expectOneLineError(test::runCli("calibrate-people --data " + empty + " --out " + dir.path("p.yaml")), "corrections");
  test::expectOneLineError(test::runCli("calibrate-people --data " + empty + " --fit-participants some --out " + dir.path("p.yaml")),
                           "--fit-participants");
  EXPECT_FALSE(std::filesystem::exists(dir.path("p.yaml")));
}

}  // namespace
}  // namespace phri
