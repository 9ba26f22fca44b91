// The sequential relevance filter, its place in the θ-learner (task boundary, persistence),
// the per-K relevance fits and the config of the relevance mode.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <fstream>
#include <limits>

#include <phri/bus/lcm_inference.hpp>
#include <phri/config/inference_config.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/inference/relevance_fit.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

RelevanceFilterOptions options(double prior, double s) {
  RelevanceFilterOptions o;
  o.prior = prior;
  o.switch_probability = s;
  return o;
}

/// The forward recursion in probability space, as one would do it by hand.
double byHand(double prior, double s, const std::vector<double>& likelihood_ratios) {
  double p = prior;
  for (size_t t = 0; t < likelihood_ratios.size(); ++t) {
    if (t > 0) p = (1 - s) * p + s * (1 - p);
    p = p * likelihood_ratios[t] / (p * likelihood_ratios[t] + (1 - p));
  }
  return p;
}

TEST(RelevanceFilter, TwoAndThreePushesMatchAHandComputation) {
  RelevanceFilter filter(options(0.5, 0.05));
  EXPECT_DOUBLE_EQ(filter.posterior("table"), 0.5);
  // Push 1, LR 3: 0.5·3 / (0.5·3 + 0.5) = 0.75.
  EXPECT_NEAR(filter.update("table", std::log(3.0)), 0.75, 1e-15);
  // Push 2, LR 1/2: predicted 0.75·0.95 + 0.25·0.05 = 0.725; 0.3625 / (0.3625 + 0.275).
  EXPECT_NEAR(filter.update("table", std::log(0.5)), 0.3625 / 0.6375, 1e-15);
  // Push 3, LR 4.
  EXPECT_NEAR(filter.update("table", std::log(4.0)), byHand(0.5, 0.05, {3.0, 0.5, 4.0}), 1e-14);
  EXPECT_NEAR(byHand(0.5, 0.05, {3.0, 0.5, 4.0}), 0.836802, 1e-6);
  // Features are independent chains.
  EXPECT_DOUBLE_EQ(filter.posterior("cup"), 0.5);
  RelevanceFilter other(options(0.2, 0.1));
  other.update("cup", std::log(2.0));
  EXPECT_NEAR(other.update("cup", std::log(7.0)), byHand(0.2, 0.1, {2.0, 7.0}), 1e-14);
}

TEST(RelevanceFilter, SwitchZeroIsTheNormalisedProductOfLikelihoodRatios) {
  RelevanceFilter filter(options(0.3, 0.0));
  const std::vector<double> llr = {0.7, -0.2, 1.1, -2.5};
  double sum = 0.0, p = 0.0;
  for (double l : llr) {
    p = filter.update("table", l);
    sum += l;
  }
  const double odds = 0.3 / 0.7 * std::exp(sum);
  EXPECT_NEAR(p, odds / (1.0 + odds), 1e-15);
}

TEST(RelevanceFilter, SwitchOneHalfGivesThePerPushProbabilityExactly) {
  const RelevanceModel model = loadInferenceConfig(defaultInferenceConfigPath()).relevance;
  ASSERT_EQ(model.prior_relevant, 0.5);
  RelevanceFilter filter(options(0.5, 0.5));
  for (double beta : {0.3, 5.0, 0.01, 1.7, 0.3}) {
    for (const char* feature : {"table", "cup"}) {
      EXPECT_EQ(filter.update(feature, model.logLikelihoodRatio(feature, beta)), model.probabilityRelevant(feature, beta))
          << feature << " β̂ " << beta;
    }
  }
}

TEST(RelevanceFilter, ExtremeEvidenceKeepsThePosteriorStrictlyInsideZeroOne) {
  const RelevanceModel model = loadInferenceConfig(defaultInferenceConfigPath()).relevance;
  const double inf = std::numeric_limits<double>::infinity();
  RelevanceFilter filter(options(0.5, 0.05));
  for (double beta : {0.0, 1e-300, 1e6, inf, 0.0, inf, 1e-300, 1e6}) {
    for (const char* feature : {"table", "cup", "human"}) {
      const double llr = model.logLikelihoodRatio(feature, beta);
      EXPECT_TRUE(std::isfinite(llr)) << feature << " β̂ " << beta;
      const double p_push = model.probabilityRelevant(feature, beta);
      EXPECT_GE(p_push, 0.0);
      EXPECT_LE(p_push, 1.0);
      const double p = filter.update(feature, llr);
      EXPECT_GT(p, 0.0) << feature << " β̂ " << beta;
      EXPECT_LT(p, 1.0) << feature << " β̂ " << beta;
    }
  }
  // Even infinite ratios, repeated, stay inside.
  RelevanceFilter sure(options(0.5, 0.0));
  for (int i = 0; i < 100; ++i) EXPECT_LT(sure.update("table", inf), 1.0);
  for (int i = 0; i < 100; ++i) EXPECT_GT(sure.update("table", -inf), 0.0);
  EXPECT_THROW(sure.update("table", std::nan("")), InputError);
}

TEST(RelevanceFilter, OptionsOutOfRangeAreRefused) {
  EXPECT_THROW(RelevanceFilter(options(0.0, 0.05)), InputError);
  EXPECT_THROW(RelevanceFilter(options(1.0, 0.05)), InputError);
  EXPECT_THROW(RelevanceFilter(options(0.5, -0.1)), InputError);
  EXPECT_THROW(RelevanceFilter(options(0.5, 0.6)), InputError);
  EXPECT_THROW(RelevanceFilter(options(std::nan(""), 0.05)), InputError);
}

// ---------------------------------------------------------------- in the θ-learner

FeatureEstimate feature(const std::string& name, double delta_phi, double llr, CorrectionStatus status) {
  FeatureEstimate f;
  f.name = name;
  f.delta_phi = delta_phi;
  f.log_likelihood_ratio = llr;
  f.p_relevant = logistic(llr);
  f.beta = 1.0;
  f.correction.status = status;
  return f;
}

BetaReport report(int64_t utime, double llr, const Eigen::VectorXd& goal,
                  CorrectionStatus status = CorrectionStatus::kConverged) {
  BetaReport r;
  r.utime = utime;
  r.interaction_seq = utime;
  r.estimate.goal = goal;
  r.estimate.features = {feature("table", -0.05, llr, status)};
  return r;
}

LearnerConfig sequentialConfig() {
  LearnerConfig config = loadInferenceConfig(defaultInferenceConfigPath()).learner;
  config.method = LearningMethod::kAdaptive;
  config.relevance.mode = RelevanceMode::kSequential;
  return config;
}

const Eigen::VectorXd kGoalA = Eigen::VectorXd::Constant(7, 1.0);
const Eigen::VectorXd kGoalB = Eigen::VectorXd::Constant(7, 1.5);

TEST(ThetaLearnerRelevance, SequentialModeLearnsFromThePosteriorPerPushModeFromThePush) {
  LearnerConfig config = sequentialConfig();
  ThetaLearner sequential({"table"}, Eigen::VectorXd::Zero(1), config);
  config.relevance.mode = RelevanceMode::kPerPush;
  ThetaLearner per_push({"table"}, Eigen::VectorXd::Zero(1), config);
  for (double llr : {2.0, 2.0}) {
    const PushEstimate e = report(1, llr, kGoalA).estimate;
    const ThetaUpdate s = sequential.update(e), p = per_push.update(e);
    EXPECT_EQ(s.p_relevant[0], e.features[0].p_relevant);
    EXPECT_EQ(p.p_sequential[0], s.p_sequential[0]);  // the filter runs in both modes
    const ThetaStep expect_s = adaptiveUpdate(s.before[0], -0.05, s.p_sequential[0], config.gains.at("table"));
    const ThetaStep expect_p = adaptiveUpdate(p.before[0], -0.05, e.features[0].p_relevant, config.gains.at("table"));
    EXPECT_EQ(s.after[0], expect_s.theta);
    EXPECT_EQ(p.after[0], expect_p.theta);
  }
  EXPECT_GT(sequential.theta()[0], per_push.theta()[0]);  // the second push is more certainly relevant
}

TEST(ThetaLearnerRelevance, ANonConvergedPushChangesNothing) {
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), "");
  node.onEstimate(report(10, 1.5, kGoalA));
  const ThetaState before = node.state();
  const auto result = node.onEstimate(report(20, -8.0, kGoalA, CorrectionStatus::kNotConverged));
  EXPECT_FALSE(result.changed);
  EXPECT_EQ(node.state().theta, before.theta);
  EXPECT_EQ(node.state().p_sequential, before.p_sequential);
  EXPECT_EQ(node.state().relevance_log_odds, before.relevance_log_odds);
  EXPECT_TRUE(std::isnan(node.state().p_relevant[0]));  // this push had no P of its own
}

TEST(ThetaLearnerRelevance, APushOnAPlanWithAnotherGoalStartsANewTask) {
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), "");
  node.onEstimate(report(10, 3.0, kGoalA));
  node.onEstimate(report(20, 3.0, kGoalA));
  const double continued = byHand(0.5, 0.05, {std::exp(3.0), std::exp(3.0)});
  EXPECT_NEAR(node.state().p_sequential[0], continued, 1e-12);
  // A replan to the same goal (within the tolerance) continues the task.
  node.onEstimate(report(30, -1.0, kGoalA + Eigen::VectorXd::Constant(7, 1e-8)));
  EXPECT_NEAR(node.state().p_sequential[0], byHand(0.5, 0.05, {std::exp(3.0), std::exp(3.0), std::exp(-1.0)}), 1e-12);
  // Another goal: the filter restarts from its prior, θ̂ is kept.
  const double theta = node.state().theta[0];
  node.onEstimate(report(40, -1.0, kGoalB));
  EXPECT_NEAR(node.state().p_sequential[0], logistic(-1.0), 1e-15);
  EXPECT_GT(theta, 0.0);
  EXPECT_GE(node.state().theta[0], theta);  // ΔΦ < 0 only raises θ̂: it continued from θ̂, not from 0
  EXPECT_EQ(node.state().task_goal, kGoalB);
}

TEST(ThetaLearnerRelevance, ARestartedLearnerResumesTheFilterWithTheta) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  ThetaLearnerNode uninterrupted(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), "");
  {
    ThetaLearnerNode first(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), path);
    for (int64_t t : {10, 20}) {
      first.onEstimate(report(t, 0.8, kGoalA));
      uninterrupted.onEstimate(report(t, 0.8, kGoalA));
    }
  }
  ThetaLearnerNode restarted(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), path);
  ASSERT_TRUE(restarted.resumed());
  EXPECT_EQ(restarted.state().relevance_log_odds, uninterrupted.state().relevance_log_odds);
  EXPECT_EQ(restarted.state().task_goal, kGoalA);
  restarted.onEstimate(report(30, 0.8, kGoalA));
  uninterrupted.onEstimate(report(30, 0.8, kGoalA));
  EXPECT_EQ(restarted.state().p_sequential, uninterrupted.state().p_sequential);
  EXPECT_EQ(restarted.state().theta, uninterrupted.state().theta);

  // A state file from before the filter (no relevance keys) still loads, with the filter at its prior.
  const std::string old = dir.file("old.json", R"({"utime": 5, "seq": 2, "interaction_seq": 3, "features": ["table"],
                                                   "theta": [0.25], "method": "adaptive"})");
  ThetaLearnerNode from_old(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), old);
  EXPECT_TRUE(from_old.resumed());
  EXPECT_EQ(from_old.state().theta[0], 0.25);
  EXPECT_EQ(from_old.state().p_sequential[0], 0.5);
  from_old.onEstimate(report(30, 0.8, kGoalA));
  EXPECT_NEAR(from_old.state().p_sequential[0], logistic(0.8), 1e-15);
  const std::string bad = dir.file("bad.json", R"({"utime": 5, "seq": 2, "interaction_seq": 3, "features": ["table"],
                                                   "theta": [0.25], "method": "adaptive", "p_sequential": [1.5]})");
  EXPECT_THROW(ThetaLearnerNode(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), bad), InputError);
}

TEST(ThetaLearnerRelevance, ThetaAndEstimatesCarryBothNumbersThroughLcm) {
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), "");
  const BetaReport r = report(10, 1.2, kGoalA);
  node.onEstimate(r);
  const ThetaState back = lcmio::fromLcm(lcmio::toLcm(node.state()), "THETA");
  EXPECT_EQ(back.p_relevant, node.state().p_relevant);
  EXPECT_EQ(back.p_sequential, node.state().p_sequential);
  EXPECT_EQ(back.relevance_mode, RelevanceMode::kSequential);
  phri::theta_t bad = lcmio::toLcm(node.state());
  bad.p_sequential[0] = 1.0;
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);
  bad = lcmio::toLcm(node.state());
  bad.p_relevant.push_back(0.5);
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);
  bad = lcmio::toLcm(node.state());
  bad.relevance_mode = "psychic";
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);

  const BetaReport estimate = lcmio::fromLcm(lcmio::toLcm(r), "BETA_ESTIMATE");
  EXPECT_EQ(estimate.estimate.goal, kGoalA);
  EXPECT_EQ(estimate.estimate.features[0].log_likelihood_ratio, 1.2);
  phri::beta_estimate_t wrong = lcmio::toLcm(r);
  wrong.features[0].log_likelihood_ratio = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lcmio::fromLcm(wrong, "BETA_ESTIMATE"), InputError);
  wrong = lcmio::toLcm(r);
  wrong.num_joints = 3;
  EXPECT_THROW(lcmio::fromLcm(wrong, "BETA_ESTIMATE"), InputError);
}

// ---------------------------------------------------------------- config

std::string inferenceWith(test::TempDir& dir, const std::string& relevance_block) {
  std::ifstream in(defaultInferenceConfigPath());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("relevance:\n");
  const size_t end = text.find("\nlearning:");
  text = text.substr(0, at) + relevance_block + text.substr(end);
  const std::string model = test::sourcePath("deploy/config/relevance.yaml");
  const size_t key = text.find("relevance_model: ");
  text.replace(key, text.find('\n', key) - key, "relevance_model: " + model);
  return dir.file("inference.yaml", text);
}

TEST(RelevanceConfig, ModeAndFilterOptionsLoadAndBadValuesNameTheInput) {
  EXPECT_EQ(loadInferenceConfig(defaultInferenceConfigPath()).learner.relevance.mode, RelevanceMode::kPerPush);
  test::TempDir dir;
  const auto config = loadInferenceConfig(inferenceWith(dir, "relevance: {mode: sequential, prior: 0.3, switch_probability: 0.1}\n"));
  EXPECT_EQ(config.learner.relevance.mode, RelevanceMode::kSequential);
  EXPECT_EQ(config.learner.relevance.prior, 0.3);
  EXPECT_EQ(config.learner.relevance.switch_probability, 0.1);
  for (const auto& [block, names] : std::vector<std::pair<std::string, std::string>>{
           {"relevance: {mode: bogus}\n", "mode"},
           {"relevance: {switch_probability: 0.7}\n", "switch_probability"},
           {"relevance: {prior: 1.0}\n", "prior"},
           {"relevance: {prior: yes}\n", "prior"},
           {"relevance: sequential\n", "relevance"}}) {
    test::TempDir d;
    const std::string path = inferenceWith(d, block);
    try {
      loadInferenceConfig(path);
      ADD_FAILURE() << "accepted " << block;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(names), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// ---------------------------------------------------------------- per-K fits

TEST(RelevanceFit, FitsPerKWithAFallbackAndTheFileRecordsItAndRoundTrips) {
  std::vector<RelevanceSample> samples;
  // K = 1: relevant β̂ around 3, irrelevant around 0.1; K = 2: twice that; K = 3: too few.
  for (int i = 0; i < 40; ++i) {
    const double u = 0.5 + 0.025 * i;
    samples.push_back({"table", true, 3.0 * u, 1});
    samples.push_back({"table", false, 0.1 * u, 1});
    samples.push_back({"table", true, 6.0 * u, 2});
    samples.push_back({"table", false, 0.2 * u, 2});
  }
  for (int i = 0; i < 5; ++i) samples.push_back({"table", i % 2 == 0, 1.0 + i, 3});
  RelevanceFitOptions o;
  o.min_samples_per_k = 20;
  o.source = "samples.csv";
  const RelevanceFitResult fit = fitRelevance(samples, o);
  const RelevanceModel& m = fit.model;
  ASSERT_EQ(m.by_k.at("table").size(), 2u);
  EXPECT_NEAR(m.by_k.at("table").at(1).relevant.df * m.by_k.at("table").at(1).relevant.scale, 3.0 * 0.9875, 1e-6);  // mean
  EXPECT_EQ(&m.of("table", 3), &m.of("table"));  // too few samples: the pooled fit
  EXPECT_NE(&m.of("table", 1), &m.of("table"));
  // The same β̂ is more telling of relevance for a robot whose relevant β̂ are smaller (K = 1).
  EXPECT_GT(m.logLikelihoodRatio("table", 0.5, 1), m.logLikelihoodRatio("table", 0.5, 2));
  EXPECT_NE(m.fitted_on.find("samples.csv"), std::string::npos);
  EXPECT_EQ(fit.report["table"]["k_pooled"][0], 3);

  test::TempDir dir;
  m.save(dir.path("model.yaml"), "test");
  const RelevanceModel back = RelevanceModel::load(dir.path("model.yaml"));
  EXPECT_EQ(back.by_k.at("table").at(2).irrelevant.df, m.by_k.at("table").at(2).irrelevant.df);
  EXPECT_NE(back.fitted_on.find("min_samples_per_k"), std::string::npos);
  EXPECT_EQ(back.probabilityRelevant("table", 2.0, 1), m.probabilityRelevant("table", 2.0, 1));
  // An old file without by_k (the shipped format before per-K fits) loads as pooled.
  const std::string old = dir.file("old.yaml", "variant: authors\nfeatures:\n  table:\n    relevant: {df: 2, scale: 1}\n"
                                               "    irrelevant: {df: 1, scale: 0.1}\n");
  const RelevanceModel old_model = RelevanceModel::load(old);
  EXPECT_EQ(old_model.probabilityRelevant("table", 0.5, 1), old_model.probabilityRelevant("table", 0.5));
  const std::string bad_k = dir.file("bad.yaml", "variant: authors\nfeatures:\n  table:\n    relevant: {df: 2, scale: 1}\n"
                                                 "    irrelevant: {df: 1, scale: 0.1}\nby_k:\n  table:\n    zero:\n"
                                                 "      relevant: {df: 2, scale: 1}\n      irrelevant: {df: 1, scale: 0.1}\n");
  EXPECT_THROW(RelevanceModel::load(bad_k), InputError);
  samples.push_back({"cup", true, 1.0, 1});
  EXPECT_THROW(fitRelevance(samples, o), InputError);  // cup has no irrelevant samples
}

}  // namespace
}  // namespace phri
