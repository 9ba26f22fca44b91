// The people calibration: the fit recovers known parameters from a synthetic recording.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include <phri/config/people_file.hpp>
#include <phri/experiment/people_calibration.hpp>
#include <phri/formats/recorded_pushes.hpp>
#include <phri/inference/windowed_feature.hpp>
#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "people_support.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using test::knownPopulation;
using test::temporaryPath;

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

}  // namespace
}  // namespace phri
