// The optimal correction u*: the smallest push that changes a feature as the human's did.
#include <gtest/gtest.h>

#include <random>

#include <phri/inference/beta.hpp>
#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/optimal_correction.hpp>
#include <phri/inference/windowed_feature.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;
using test::push;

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

}  // namespace
}  // namespace phri
