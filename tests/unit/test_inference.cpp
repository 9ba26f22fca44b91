#include <gtest/gtest.h>

#include <random>

#include <phri/config/inference_config.hpp>
#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

/// Φ = Σ_t aᵀ w_t: linear in the waypoints, hence in the push.
class LinearFeature : public Feature {
 public:
  explicit LinearFeature(Eigen::VectorXd a) : Feature("linear"), a_(std::move(a)) {}
  bool needsKinematics() const override { return false; }
  double evaluateSegments(TrajectoryKinematics& k, int first, int last, Eigen::MatrixXd* gradient) const override {
    double total = 0.0;
    for (int t = first; t < last; ++t) {
      total += k.waypoints().row(t + 1).dot(a_);
      if (gradient) gradient->row(t + 1) += a_.transpose();
    }
    return total;
  }

 private:
  Eigen::VectorXd a_;
};

struct Fixture {
  Task task = loadTask(test::defaultTask());
  InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  TrajectoryDeformation deformation{task.deformation_window, task.deformation_mu};
  Trajectory plan = task.straightLine();
  FeatureSet features = task.featureSet();
};

Eigen::VectorXd push(std::initializer_list<double> values) {
  Eigen::VectorXd u(values.size());
  int i = 0;
  for (double v : values) u[i++] = v;
  return u;
}

TEST(OptimalCorrection, LinearFeatureHasTheClosedFormSolution) {
  Fixture fx;
  const Eigen::VectorXd a = push({0.3, -1.2, 0.5, 2.0, -0.7, 0.1, 0.9});
  LinearFeature linear(a);
  TrajectoryKinematics kinematics(*fx.task.robot, fx.task.frame);
  WindowedFeature windowed(linear, kinematics, fx.plan.waypoints, 9, fx.deformation);
  const Eigen::VectorXd u_h = push({5.0, -3.0, 2.0, 1.0, 0.5, -0.2, 0.3});
  const double delta_phi = windowed.value(u_h) - windowed.value(Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd g = fx.deformation.mu() * fx.deformation.shape().sum() * a;
  const Eigen::VectorXd expected = delta_phi * g / g.squaredNorm();
  for (const auto& solver : {makeCorrectionSolver("newton", "test"), makeCorrectionSolver("ipopt", "test")}) {
    const CorrectionResult r = solver->solve(windowed, delta_phi, u_h, CorrectionTolerances{});
    EXPECT_EQ(r.status, CorrectionStatus::kConverged) << solver->name();
    const double tolerance = solver->name() == "newton" ? 1e-12 : 1e-8;
    EXPECT_LT((r.u - expected).cwiseAbs().maxCoeff(), tolerance) << solver->name();
  }
  // β̂ (authors, K = 1) from the closed form.
  const double u2 = expected.squaredNorm(), h2 = u_h.squaredNorm();
  EXPECT_NEAR(betaHat(BetaVariant::kAuthors, h2, u2, 1), u2 / (2 * (h2 - u2)), 1e-15);
  EXPECT_NEAR(betaHat(BetaVariant::kPaper, h2, u2, 7), 7 / (2 * (h2 - u2)), 1e-15);
}

TEST(OptimalCorrection, NonConvergenceAndAnUnreachableTargetAreReported) {
  Fixture fx;
  const Eigen::VectorXd u_h = push({4.0, -6.0, 2.0, 3.0, -1.0, 0.8, 0.4});
  const Feature& human = fx.features.feature(fx.features.find("human"));
  WindowedFeature windowed(human, fx.features.kinematics(), fx.plan.waypoints, 7, fx.deformation);
  const double delta_phi = windowed.value(u_h) - windowed.value(Eigen::VectorXd::Zero(7));
  CorrectionTolerances one_step;
  one_step.max_iterations = 1;
  const CorrectionResult cut = ProjectionSqpSolver().solve(windowed, delta_phi, u_h, one_step);
  EXPECT_EQ(cut.status, CorrectionStatus::kNotConverged);
  EXPECT_STREQ(toString(cut.status), "not_converged");
  // A feature the window cannot move (zero gradient everywhere) asked to change by 0.1.
  LinearFeature flat(Eigen::VectorXd::Zero(7));
  TrajectoryKinematics kinematics(*fx.task.robot, fx.task.frame);
  WindowedFeature frozen(flat, kinematics, fx.plan.waypoints, 7, fx.deformation);
  const CorrectionResult stuck = ProjectionSqpSolver().solve(frozen, 0.1, u_h, CorrectionTolerances{});
  EXPECT_EQ(stuck.status, CorrectionStatus::kUnreachable);
  EXPECT_NEAR(stuck.constraint_residual, 0.1, 1e-12);
}

TEST(Beta, AnAlreadyOptimalPushGivesALargeFiniteBeta) {
  // ‖u*‖² = ‖u_H‖² (the push was optimal) or a hair above it (solver tolerance).
  for (double u_star2 : {25.0, 25.0 + 1e-13}) {
    for (BetaVariant variant : {BetaVariant::kAuthors, BetaVariant::kPaper}) {
      const double beta = betaHat(variant, 25.0, u_star2, 3);
      EXPECT_TRUE(std::isfinite(beta));
      EXPECT_GT(beta, 1e9);
    }
  }
}

/// Scales direction d until Φ_i(ξ(t·d)) hits the target (bisection on t > 0); -1 if none found.
double feasibleScale(WindowedFeature& f, const Eigen::VectorXd& d, double target) {
  double lo = 0.0, hi = 1.0;
  const double c0 = f.value(Eigen::VectorXd::Zero(d.size())) - target;
  while (hi < 1e4 && ((f.value(hi * d) - target) > 0) == (c0 > 0)) hi *= 2;
  if (hi >= 1e4) return -1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (((f.value(mid * d) - target) > 0) == (c0 > 0) ? lo : hi) = mid;
  }
  return hi;
}

TEST(OptimalCorrection, OnTheJacoNoSampledFeasiblePushIsSmallerAndSolversAgree) {
  Fixture fx;
  std::mt19937 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto newton = makeCorrectionSolver("newton", "test");
  const auto ipopt = makeCorrectionSolver("ipopt", "test");
  for (const std::string name : {"table", "cup", "human"}) {
    const Feature& feature = fx.features.feature(fx.features.find(name));
    WindowedFeature windowed(feature, fx.features.kinematics(), fx.plan.waypoints, 7, fx.deformation);
    const Eigen::VectorXd u_h = push({4.0, -6.0, 2.0, 3.0, -1.0, 0.8, 0.4});
    const double base = windowed.value(Eigen::VectorXd::Zero(7));
    const double delta_phi = windowed.value(u_h) - base;
    const CorrectionResult r = newton->solve(windowed, delta_phi, u_h, CorrectionTolerances{});
    ASSERT_EQ(r.status, CorrectionStatus::kConverged) << name;
    EXPECT_LE(std::abs(windowed.value(r.u) - base - delta_phi), 1e-9 * std::abs(delta_phi)) << name;
    EXPECT_LT(r.u.squaredNorm(), u_h.squaredNorm()) << name;
    int feasible = 0;
    for (int sample = 0; sample < 200; ++sample) {
      Eigen::VectorXd d(7);
      for (int j = 0; j < 7; ++j) d[j] = normal(rng);
      // Half the samples near u*, where a smaller feasible push would most likely hide.
      if (sample % 2) d = r.u.normalized() + 0.3 * d.normalized();
      const double t = feasibleScale(windowed, d.normalized(), base + delta_phi);
      if (t > 0) {
        ++feasible;
        EXPECT_GE(t, r.u.norm() * (1 - 1e-9)) << name << " sample " << sample;
      }
    }
    EXPECT_GE(feasible, 100) << name << ": too few sampled directions reach the target to test anything";
    const CorrectionResult other = ipopt->solve(windowed, delta_phi, u_h, CorrectionTolerances{});
    EXPECT_LT((other.u - r.u).cwiseAbs().maxCoeff(), 1e-6) << name;
  }
}

TEST(OptimalCorrection, DegenerateCasesAreExplicitOutcomes) {
  Fixture fx;
  BetaEstimator estimator(fx.features, fx.deformation, fx.config.relevance, fx.config.estimator);
  const PushEstimate none = estimator.estimate(fx.plan, 4.0, Eigen::VectorXd::Zero(7));
  for (const auto& f : none.features) EXPECT_EQ(f.status(), CorrectionStatus::kNoPush) << f.name;
  // The straight line stays far from the laptop: pushing does not change that feature.
  const PushEstimate pushed = estimator.estimate(fx.plan, 4.0, push({1, 1, 1, 1, 1, 1, 1}));
  for (const auto& f : pushed.features) {
    if (f.name == "laptop") {
      EXPECT_EQ(f.delta_phi, 0.0);
      EXPECT_EQ(f.status(), CorrectionStatus::kNoFeatureChange);
      EXPECT_EQ(f.p_relevant, 0.0);
    } else {
      EXPECT_EQ(f.status(), CorrectionStatus::kConverged) << f.name;
    }
  }
  // Fewer than n waypoints left: no deformation, nothing to learn.
  const PushEstimate late = estimator.estimate(fx.plan, 19.0, push({1, 1, 1, 1, 1, 1, 1}));
  EXPECT_FALSE(late.window_start);
  for (const auto& f : late.features) EXPECT_FALSE(f.usable());
  EXPECT_THROW(estimator.estimate(fx.plan, 4.0, push({1, 2, 3})), InputError);
  EXPECT_THROW(estimator.estimate(fx.plan, 4.0, push({1, 2, 3, 4, 5, 6, std::nan("")})), InputError);
  EXPECT_THROW(estimator.estimateWithWindow(fx.plan, 38, push({1, 1, 1, 1, 1, 1, 1})), InputError);
}

TEST(BetaEstimator, PushOnAnUnknownFeatureGivesLowBetaForEveryKnownOne) {
  Fixture fx;
  const FeatureSet known = fx.features.subset({"table", "cup"});
  BetaEstimator estimator(known, fx.deformation, fx.config.relevance, fx.config.estimator);
  // Gradients with respect to u of the two known features and of the unknown human feature.
  const int start = 9;
  Eigen::MatrixXd known_gradients(7, 2);
  Eigen::VectorXd human_gradient;
  FeatureSet all = fx.features;
  for (int i = 0; i < 2; ++i) {
    WindowedFeature w(known.feature(i), all.kinematics(), fx.plan.waypoints, start, fx.deformation);
    Eigen::VectorXd g;
    w.value(Eigen::VectorXd::Zero(7), g);
    known_gradients.col(i) = g;
  }
  WindowedFeature human(fx.features.feature(fx.features.find("human")), all.kinematics(), fx.plan.waypoints, start,
                        fx.deformation);
  human.value(Eigen::VectorXd::Zero(7), human_gradient);
  // Push along the human gradient with the known features' directions projected out.
  const Eigen::MatrixXd q = known_gradients.householderQr().householderQ() * Eigen::MatrixXd::Identity(7, 2);
  Eigen::VectorXd u_h = human_gradient - q * (q.transpose() * human_gradient);
  u_h *= 6.0 / u_h.norm();
  const PushEstimate irrelevant = estimator.estimateWithWindow(fx.plan, start, u_h);
  for (const auto& f : irrelevant.features) {
    ASSERT_TRUE(f.usable()) << f.name;
    EXPECT_LT(f.beta, 0.01) << f.name;
    EXPECT_LT(f.p_relevant, 0.2) << f.name;
  }
  // The same effort straight along the table gradient is a relevant, efficient push. (The
  // shipped fits, made on real pushes, never give the table more than P ≈ 0.66.)
  const Eigen::VectorXd along_table = known_gradients.col(0).normalized() * -6.0;
  const PushEstimate relevant = estimator.estimateWithWindow(fx.plan, start, along_table);
  EXPECT_GT(relevant.features[0].beta, 1.0);
  EXPECT_GT(relevant.features[0].p_relevant, 0.5);
  EXPECT_GT(relevant.features[0].p_relevant, irrelevant.features[0].p_relevant + 0.4);
}

TEST(RelevanceModel, PosteriorNeverFallsAsBetaGrows) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human"}) {
    for (int k : {0, 1, 2, 3}) {  // the pooled fits and those per hypothesis-space size K
      double previous = 0.0;
      for (double beta = 1e-6; beta < 1e7; beta *= 1.5) {
        const double p = fx.config.relevance.probabilityRelevant(name, beta, k);
        EXPECT_GE(p, previous - 1e-12) << name << " K " << k << " at β̂ = " << beta;
        previous = p;
      }
    }
  }
  RelevanceModel raw = fx.config.relevance;
  raw.monotone_in_beta = false;
  // Without the hold, the real-data fits invert for very efficient pushes (longer irrelevant tail).
  EXPECT_LT(raw.probabilityRelevant("table", 1e3), 0.01);
}

TEST(RelevanceModel, PosteriorIsFiniteAndBoundedForExtremeBeta) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human", "laptop"}) {
    for (double beta : {0.0, 1e-300, 1e-8, 0.3, 5.0, 1e6, 1e300, std::numeric_limits<double>::infinity()}) {
      const double p = fx.config.relevance.probabilityRelevant(name, beta);
      EXPECT_TRUE(std::isfinite(p)) << name << " " << beta;
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 1.0);
    }
    // Irrelevant corrections have β̂ near 0, relevant ones large (the authors' fits).
    EXPECT_LT(fx.config.relevance.probabilityRelevant(name, 0.01), 0.5) << name;
    EXPECT_GT(fx.config.relevance.probabilityRelevant(name, 3.0), 0.5) << name;
  }
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", std::nan("")), InputError);
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", -1.0), InputError);
}

TEST(ThetaUpdate, AdaptiveMatchesFixedWhenSurelyRelevantAndStaysWhenSurelyNot) {
  const LearningGains gains{2.0, 1.0, M_PI};
  for (double delta_phi : {-0.4, -0.05, 0.02, 0.3}) {
    const ThetaStep fixed = fixedUpdate(0.1, delta_phi, gains);
    EXPECT_NEAR(adaptiveUpdate(0.1, delta_phi, 1.0 - 1e-15, gains).theta, fixed.theta, 1e-12);
    EXPECT_NEAR(adaptiveUpdate(0.1, delta_phi, 1e-300, gains).theta, 0.1, 1e-12);
    const ThetaStep half = adaptiveUpdate(0.1, delta_phi, 0.5, gains);
    ASSERT_TRUE(half.converged);
    // θ' solves θ' = θ − α w(θ') ΔΦ to 1e-12.
    EXPECT_LE(std::abs(half.theta - 0.1 + gains.alpha * half.weight * delta_phi), 1e-12);
    EXPECT_GT(half.weight, 0.0);
    EXPECT_LT(half.weight, 1.0);
  }
}

TEST(ThetaUpdate, CapsHold) {
  const LearningGains gains{20.0, 1.0, M_PI};
  EXPECT_DOUBLE_EQ(fixedUpdate(0.5, -0.9, gains).theta, 1.0);
  EXPECT_DOUBLE_EQ(fixedUpdate(-0.5, 0.9, gains).theta, -1.0);
  EXPECT_DOUBLE_EQ(adaptiveUpdate(0.5, -0.9, 0.99, gains).theta, 1.0);
  // The authors' recorded example: θ = −1, ΔΦ_table = 0.633, w ≈ 1 stays at the cap −1.
  EXPECT_DOUBLE_EQ(adaptiveUpdate(-1.0, 0.633, 1.0, LearningGains{2.0, 1.0, M_PI}).theta, -1.0);
}

TEST(ThetaLearner, EfficiencyIsNeverLearnedAndUnusableEstimatesChangeNothing) {
  Fixture fx;
  BetaEstimator estimator(fx.features, fx.deformation, fx.config.relevance, fx.config.estimator);
  EXPECT_EQ(std::count(estimator.featureNames().begin(), estimator.featureNames().end(), "efficiency"), 0);
  ThetaLearner learner(estimator.featureNames(), Eigen::VectorXd::Zero(estimator.featureNames().size()),
                       fx.config.learner);
  const ThetaUpdate late = learner.update(estimator.estimate(fx.plan, 19.0, push({3, 3, 3, 3, 3, 3, 3})));
  EXPECT_FALSE(late.changed());
  const ThetaUpdate pushed = learner.update(estimator.estimate(fx.plan, 4.0, push({3, -3, 3, 3, 3, 3, 3})));
  EXPECT_TRUE(pushed.changed());
}

TEST(ChiSquaredFit, RecoversDfAndScaleWithin5PercentFrom5000Samples) {
  std::mt19937 rng(5);
  for (const auto& [df, scale] : std::vector<std::pair<double, double>>{{1.837, 0.1506}, {2.8, 0.4213}, {5.046, 0.25}}) {
    std::chi_squared_distribution<double> chi2(df);
    std::vector<double> samples(5000);
    for (double& x : samples) x = scale * chi2(rng);
    const ChiSquaredFit fit = fitChiSquared(samples);
    EXPECT_NEAR(fit.distribution.df, df, 0.05 * df);
    EXPECT_NEAR(fit.distribution.scale, scale, 0.05 * scale);
    EXPECT_LT(fit.ks_statistic, 0.03);
  }
}

TEST(ChiSquared, CdfMatchesKnownValues) {
  // χ²(2) has CDF 1 − e^{−x/2}; χ²(1) at 3.841459 is 0.95.
  EXPECT_NEAR((ChiSquared{2.0, 1.0}).cdf(3.0), 1 - std::exp(-1.5), 1e-14);
  EXPECT_NEAR((ChiSquared{1.0, 1.0}).cdf(3.841458820694124), 0.95, 1e-12);
  EXPECT_NEAR((ChiSquared{4.0, 2.0}).cdf(2.0 * 9.487729036781154), 0.95, 1e-12);
}

TEST(InferenceConfig, BadConfigsAreNamed) {
  test::TempDir dir;
  const std::string relevance = test::sourcePath("deploy/config/relevance.yaml");
  EXPECT_THROW(loadInferenceConfig(dir.file("a.yaml", "beta: {variant: clever}\nrelevance_model: " + relevance +
                                                         "\nlearning: {gains: {}}\n")),
               InputError);
  try {
    loadInferenceConfig(dir.file("b.yaml", "beta: {variant: authors}\nrelevance_model: " + relevance +
                                               "\nlearning: {method: adaptive, gains: {table: {alpha: -2, cap: 1, lambda: 1}}}\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("table"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RelevanceModel::load(dir.file("r.yaml", "variant: authors\nfeatures: {table: {relevant: {df: 2, scale: 0}}}\n")),
               InputError);
}

}  // namespace
}  // namespace phri
