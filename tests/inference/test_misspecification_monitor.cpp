// The misspecification monitor: alarm when pushes keep looking irrelevant to every known
// feature, and which candidate feature explains them — on pushes made along real features'
// gradients through the production estimator.
#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include <phri/inference/learner_node.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/inference/windowed_feature.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;

constexpr double kPushTime = 4.0;

// A robot that knows only the cup; the task's other features are its candidates.
class MonitorTest : public ::testing::Test {
 protected:
  MonitorTest() : estimator_(fx_.features.subset({"cup"}), fx_.deformation, fx_.config.relevance, fx_.config.estimator) {
    estimator_.setCandidates(fx_.features);
  }

  /// A push of `size` N·m along the steepest descent of `feature` through the deformation.
  Eigen::VectorXd alongFeature(const std::string& feature, double size = 8.0) {
    const int start = *fx_.deformation.windowStart(fx_.plan, kPushTime);
    WindowedFeature w(fx_.features.feature(fx_.features.find(feature)), fx_.features.kinematics(), fx_.plan.waypoints, start,
                      fx_.deformation);
    Eigen::VectorXd g(7);
    w.value(Eigen::VectorXd::Zero(7), g);
    return -size * g.normalized();
  }

  /// The learner's view of a push: the cup's posterior after it, then the monitor.
  const MisspecificationVerdict& feed(MisspecificationMonitor& monitor, RelevanceFilter& filter, const Eigen::VectorXd& u) {
    const PushEstimate e = estimator_.estimate(fx_.plan, kPushTime, u);
    std::map<std::string, double> posteriors;
    for (const auto& f : e.features) {
      posteriors[f.name] = f.usable() ? filter.update(f.name, f.log_likelihood_ratio) : filter.posterior(f.name);
    }
    return monitor.update(posteriors, e.u_h_norm2, e.features, e.candidates);
  }

  Fixture fx_;
  BetaEstimator estimator_;
};

TEST_F(MonitorTest, EstimatesCarryEveryUnknownLearnableFeatureAsACandidate) {
  const PushEstimate e = estimator_.estimate(fx_.plan, kPushTime, alongFeature("table"));
  std::vector<std::string> names;
  for (const auto& c : e.candidates) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"table", "laptop", "human", "origin"}));  // task order
  ASSERT_EQ(e.candidates[0].status(), CorrectionStatus::kConverged);
  // A push straight down the table's gradient is all table: ρ = ‖u*‖²/‖u_H‖² ≈ 1.
  EXPECT_GT(e.candidates[0].u_star_norm2 / e.u_h_norm2, 0.99);
}

TEST_F(MonitorTest, RelevantPushesRaiseNoAlarm) {
  MisspecificationMonitor monitor;
  RelevanceFilter filter(fx_.config.learner.relevance);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(feed(monitor, filter, alongFeature("cup", 4.0 + i)).alarm) << "push " << i;
  EXPECT_EQ(monitor.verdict().pushes, 5);
  EXPECT_EQ(monitor.verdict().pushes_below, 0);
}

TEST_F(MonitorTest, PushesOnAnUnknownFeatureRaiseTheAlarmAfterTheConfiguredPushesAndNameIt) {
  MisspecificationOptions options;
  options.alarm_after = 3;
  MisspecificationMonitor monitor(options);
  RelevanceFilter filter(fx_.config.learner.relevance);
  EXPECT_FALSE(feed(monitor, filter, alongFeature("table", 8.0)).alarm);
  EXPECT_FALSE(feed(monitor, filter, alongFeature("table", 9.0)).alarm);
  const MisspecificationVerdict& v = feed(monitor, filter, alongFeature("table", 10.0));
  EXPECT_TRUE(v.alarm);
  EXPECT_EQ(v.pushes_below, 3);
  EXPECT_EQ(v.suggestion, "table");
  EXPECT_GT(v.candidate_evidence.at("table"), 0.99);
  EXPECT_EQ(v.evidence_pushes, 3);
}

// The second clause of the alarm: a known feature whose posterior is in doubt (between
// alarm_below and alarm_below_if_explained) raises it only while a candidate explains the pushes
// better; a push the known feature explains, or that nothing explains, does not.
TEST_F(MonitorTest, AKnownFeatureInDoubtRaisesTheAlarmOnlyWhenACandidateExplainsThePushesBetter) {
  const auto pushWithCupPosterior = [&](MisspecificationMonitor& monitor, const Eigen::VectorXd& u, double posterior) {
    const PushEstimate e = estimator_.estimate(fx_.plan, kPushTime, u);
    return monitor.update({{"cup", posterior}}, e.u_h_norm2, e.features, e.candidates);
  };
  MisspecificationOptions defaults;
  defaults.alarm_below_if_explained = 0.7;  // the value for a relevance model without rival fits
  ASSERT_LT(defaults.alarm_below, 0.5);

  MisspecificationMonitor on_table(defaults);
  const MisspecificationVerdict table = pushWithCupPosterior(on_table, alongFeature("table"), 0.5);
  EXPECT_TRUE(table.alarm);
  EXPECT_EQ(table.suggestion, "table");
  EXPECT_EQ(table.pushes_below, 1);
  // The cup's posterior back above the clause's threshold clears it.
  EXPECT_FALSE(pushWithCupPosterior(on_table, alongFeature("table"), 0.8).alarm);

  MisspecificationMonitor on_cup(defaults);
  EXPECT_FALSE(pushWithCupPosterior(on_cup, alongFeature("cup"), 0.5).alarm);

  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd random(7);
  for (int j = 0; j < 7; ++j) random[j] = normal(rng);
  MisspecificationMonitor on_random(defaults);
  const MisspecificationVerdict unexplained = pushWithCupPosterior(on_random, 8.0 * random.normalized(), 0.5);
  ASSERT_EQ(unexplained.suggestion, MisspecificationMonitor::kUnexplained);
  EXPECT_FALSE(unexplained.alarm);

  MisspecificationOptions without_clause = defaults;
  without_clause.alarm_below_if_explained = 0.0;
  MisspecificationMonitor off(without_clause);
  const MisspecificationVerdict table_off = pushWithCupPosterior(off, alongFeature("table"), 0.5);
  EXPECT_EQ(table_off.suggestion, "table");
  EXPECT_FALSE(table_off.alarm);
  EXPECT_TRUE(pushWithCupPosterior(off, alongFeature("table"), 0.2).alarm);  // the first clause still holds
}

TEST_F(MonitorTest, RandomDirectionPushesAreUnexplained) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  MisspecificationMonitor monitor;
  RelevanceFilter filter(fx_.config.learner.relevance);
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd u(7);
    for (int j = 0; j < 7; ++j) u[j] = normal(rng);
    feed(monitor, filter, 8.0 * u.normalized());
  }
  EXPECT_EQ(monitor.verdict().suggestion, MisspecificationMonitor::kUnexplained);
  for (const auto& [name, rho] : monitor.verdict().candidate_evidence) EXPECT_LT(rho, 0.3) << name;
}

// A push that nothing explains is not yet an alarm: an accidental bump looks the same. Two in a
// row are (unexplained_after); a push a candidate explains is one at once (alarm_after), and a
// push the known feature explains in between starts the count again.
TEST_F(MonitorTest, AnAlarmThatNamesNoCandidateNeedsTwoPushesInARow) {
  const auto pushWithCupPosterior = [&](MisspecificationMonitor& monitor, const Eigen::VectorXd& u, double posterior) {
    const PushEstimate e = estimator_.estimate(fx_.plan, kPushTime, u);
    return monitor.update({{"cup", posterior}}, e.u_h_norm2, e.features, e.candidates);
  };
  const MisspecificationOptions defaults;
  ASSERT_EQ(defaults.alarm_after, 1);
  ASSERT_EQ(defaults.unexplained_after, 2);
  // One push in a random direction, which no candidate explains (asserted below), as a bump.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd bump(7);
  for (int j = 0; j < 7; ++j) bump[j] = normal(rng);
  bump = 8.0 * bump.normalized();

  MisspecificationMonitor bumped(defaults);
  const MisspecificationVerdict once = pushWithCupPosterior(bumped, bump, 0.1);
  ASSERT_EQ(once.suggestion, MisspecificationMonitor::kUnexplained);
  EXPECT_FALSE(once.alarm);
  const MisspecificationVerdict twice = pushWithCupPosterior(bumped, bump, 0.05);
  ASSERT_EQ(twice.suggestion, MisspecificationMonitor::kUnexplained);
  EXPECT_TRUE(twice.alarm);
  EXPECT_EQ(twice.pushes_below, 2);

  MisspecificationMonitor interrupted(defaults);
  EXPECT_FALSE(pushWithCupPosterior(interrupted, bump, 0.1).alarm);
  EXPECT_FALSE(pushWithCupPosterior(interrupted, alongFeature("cup"), 0.6).alarm);
  const MisspecificationVerdict after_gap = pushWithCupPosterior(interrupted, bump, 0.1);
  ASSERT_EQ(after_gap.suggestion, MisspecificationMonitor::kUnexplained);
  EXPECT_EQ(after_gap.pushes_below, 1);
  EXPECT_FALSE(after_gap.alarm);

  MisspecificationMonitor on_table(defaults);
  const MisspecificationVerdict named = pushWithCupPosterior(on_table, alongFeature("table"), 0.1);
  EXPECT_EQ(named.suggestion, "table");
  EXPECT_TRUE(named.alarm);

  MisspecificationOptions at_once = defaults;
  at_once.unexplained_after = 1;
  MisspecificationMonitor eager(at_once);
  EXPECT_TRUE(pushWithCupPosterior(eager, bump, 0.1).alarm);
}

TEST_F(MonitorTest, ACandidateMustExplainThePushesBetterThanTheKnownFeature) {
  MisspecificationMonitor monitor;
  RelevanceFilter filter(fx_.config.learner.relevance);
  feed(monitor, filter, alongFeature("cup"));
  // Cup pushes are explained by the cup itself, whatever a candidate gets.
  EXPECT_EQ(monitor.verdict().suggestion, MisspecificationMonitor::kUnexplained);
  EXPECT_GT(monitor.verdict().known_evidence.at("cup"), 0.99);
}

// In the fixture's posture the table's and the origin's gradients are nearly parallel (lowering
// the hand also brings it nearer the base): a push along both gives each a share near 1, the
// origin's the larger. The origin takes a large share of pushes about anything (chance 0.5
// here; the pilot's: origin 0.24, table 0.14), so against each feature's chance the table is
// named.
TEST_F(MonitorTest, TheCandidateNamedIsTheOneMostAboveItsChanceNotTheLargestShare) {
  const Eigen::VectorXd u = 8.0 * (0.3 * alongFeature("table", 1.0) + alongFeature("origin", 1.0)).normalized();
  ChanceEfficiency chance;
  chance.rates = {{"table", 0.1}, {"origin", 0.5}, {"human", 0.3}, {"laptop", 0.3}};
  MisspecificationMonitor raw, against_chance(MisspecificationOptions{}, chance);
  RelevanceFilter filter_raw(fx_.config.learner.relevance), filter_chance(fx_.config.learner.relevance);
  const MisspecificationVerdict& by_share = feed(raw, filter_raw, u);
  ASSERT_GT(by_share.candidate_evidence.at("origin"), by_share.candidate_evidence.at("table"));
  ASSERT_GE(by_share.candidate_evidence.at("table"), MisspecificationOptions{}.explain_min);
  EXPECT_EQ(by_share.suggestion, "origin");
  const MisspecificationVerdict& by_chance = feed(against_chance, filter_chance, u);
  EXPECT_EQ(by_chance.suggestion, "table");
  // The evidence reported stays the share of the push, whatever the chance.
  EXPECT_EQ(by_chance.candidate_evidence, by_share.candidate_evidence);
}

TEST_F(MonitorTest, ACandidateBelowExplainMinIsNotNamedHoweverLowItsChance) {
  // Random pushes leave every candidate a small share; a tiny chance must not turn one into a
  // suggestion (the laptop's, fitted over every push, would be near 0: it rarely changes).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  ChanceEfficiency chance;
  chance.rates = {{"table", 1e-3}, {"origin", 1e-3}, {"human", 1e-3}, {"laptop", 1e-3}, {"cup", 0.5}};
  MisspecificationMonitor monitor(MisspecificationOptions{}, chance);
  RelevanceFilter filter(fx_.config.learner.relevance);
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd u(7);
    for (int j = 0; j < 7; ++j) u[j] = normal(rng);
    feed(monitor, filter, 8.0 * u.normalized());
  }
  for (const auto& [name, rho] : monitor.verdict().candidate_evidence) ASSERT_LT(rho, 0.3) << name;
  EXPECT_EQ(monitor.verdict().suggestion, MisspecificationMonitor::kUnexplained);
}

TEST_F(MonitorTest, ResetStartsATaskAfresh) {
  MisspecificationMonitor monitor;
  RelevanceFilter filter(fx_.config.learner.relevance);
  for (int i = 0; i < 3; ++i) feed(monitor, filter, alongFeature("table"));
  ASSERT_TRUE(monitor.verdict().alarm);
  monitor.reset();
  EXPECT_FALSE(monitor.verdict().alarm);
  EXPECT_EQ(monitor.verdict().pushes, 0);
  EXPECT_TRUE(monitor.verdict().candidate_evidence.empty());
}

// Eq. 14 over the task's pushes, each clipped to the cap as the learner's own updates are.
TEST_F(MonitorTest, ItLearnsEachCandidateWithGainsFromTheTasksPushesUntilTheTaskEnds) {
  LearningGains table;
  table.alpha = 0.5;
  table.cap = 10.0;
  LearningGains capped = table;
  capped.cap = 1e-3;
  MisspecificationMonitor monitor(MisspecificationOptions{}, ChanceEfficiency{}, {{"table", table}});
  MisspecificationMonitor clipped(MisspecificationOptions{}, ChanceEfficiency{}, {{"table", capped}});
  RelevanceFilter filter(fx_.config.learner.relevance), filter_clipped(fx_.config.learner.relevance);
  double sum = 0.0;
  for (double size : {6.0, 8.0}) {
    const Eigen::VectorXd u = alongFeature("table", size);
    const PushEstimate e = estimator_.estimate(fx_.plan, kPushTime, u);
    ASSERT_LT(e.candidates[0].delta_phi, 0.0);  // table, the first candidate: down its gradient, the hand lower
    sum += e.candidates[0].delta_phi;
    feed(monitor, filter, u);
    feed(clipped, filter_clipped, u);
  }
  EXPECT_NEAR(monitor.thetaIfAccepted("table"), -table.alpha * sum, 1e-12);  // θ_table up
  EXPECT_GT(-table.alpha * sum, 2 * capped.cap);
  EXPECT_EQ(clipped.thetaIfAccepted("table"), capped.cap);
  EXPECT_EQ(monitor.thetaIfAccepted("laptop"), 0.0);  // no gains: not learnable
  EXPECT_EQ(monitor.thetaIfAccepted("no_such_feature"), 0.0);
  monitor.reset();
  EXPECT_EQ(monitor.thetaIfAccepted("table"), 0.0);
}

TEST_F(MonitorTest, APushWithNothingConvergedChangesNothing) {
  MisspecificationMonitor monitor;
  RelevanceFilter filter(fx_.config.learner.relevance);
  feed(monitor, filter, alongFeature("table"));
  const MisspecificationVerdict before = monitor.verdict();
  // Too late in the plan to deform: no feature converges.
  const PushEstimate late = estimator_.estimate(fx_.plan, 19.5, alongFeature("table"));
  monitor.update({{"cup", 0.1}}, late.u_h_norm2, late.features, late.candidates);
  EXPECT_EQ(monitor.verdict().pushes, before.pushes);
  EXPECT_EQ(monitor.verdict().pushes_below, before.pushes_below);
}

void expectSameVerdict(const MisspecificationVerdict& a, const MisspecificationVerdict& b) {
  EXPECT_EQ(a.alarm, b.alarm);
  EXPECT_EQ(a.suggestion, b.suggestion);
  EXPECT_EQ(a.candidate_evidence, b.candidate_evidence);
  EXPECT_EQ(a.known_evidence, b.known_evidence);
  EXPECT_EQ(a.chance, b.chance);
  EXPECT_EQ(a.pushes, b.pushes);
  EXPECT_EQ(a.pushes_below, b.pushes_below);
  EXPECT_EQ(a.evidence_pushes, b.evidence_pushes);
}

// What a restarted θ-learner resumes: the same verdict now, and the same after the next push.
TEST_F(MonitorTest, RestoredEvidenceGivesTheSameVerdictNowAndAfterTheNextPush) {
  MisspecificationOptions options;
  options.alarm_after = 3;
  MisspecificationMonitor running(options, ChanceEfficiency{}, fx_.config.learner.gains);
  RelevanceFilter filter(fx_.config.learner.relevance);
  feed(running, filter, alongFeature("table", 8.0));
  feed(running, filter, alongFeature("table", 9.0));
  ASSERT_FALSE(running.verdict().alarm);

  MisspecificationMonitor restarted(options, ChanceEfficiency{}, fx_.config.learner.gains);
  restarted.restore(running.evidence(), "theta.json");
  expectSameVerdict(restarted.verdict(), running.verdict());
  ASSERT_GT(running.thetaIfAccepted("table"), 0.0);
  EXPECT_EQ(restarted.thetaIfAccepted("table"), running.thetaIfAccepted("table"));
  RelevanceFilter filter_copy = filter;
  feed(running, filter, alongFeature("table", 10.0));
  feed(restarted, filter_copy, alongFeature("table", 10.0));
  ASSERT_TRUE(running.verdict().alarm);  // the third push in a row: counted across the restart
  expectSameVerdict(restarted.verdict(), running.verdict());

  MisspecificationMonitor fresh(options);
  fresh.restore(MisspecificationEvidence{}, "theta.json");
  expectSameVerdict(fresh.verdict(), MisspecificationVerdict{});  // nothing yet: no suggestion either
}

TEST_F(MonitorTest, EvidenceNoMonitorCouldHaveGatheredIsRefusedByWhatIsWrong) {
  MisspecificationMonitor monitor(MisspecificationOptions{}, ChanceEfficiency{}, fx_.config.learner.gains);
  RelevanceFilter filter(fx_.config.learner.relevance);
  feed(monitor, filter, alongFeature("table"));
  const MisspecificationVerdict before = monitor.verdict();
  const double table_cap = fx_.config.learner.gains.at("table").cap;
  const MisspecificationEvidence good = monitor.evidence();
  const auto refused = [&](const std::string& what, const std::function<void(MisspecificationEvidence&)>& spoil) {
    SCOPED_TRACE(what);
    MisspecificationEvidence bad = good;
    spoil(bad);
    const std::string error = test::errorOf([&] { monitor.restore(bad, "theta.json"); });
    EXPECT_NE(error.find("theta.json"), std::string::npos) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
    expectSameVerdict(monitor.verdict(), before);  // unchanged
  };
  refused("negative push count", [](auto& e) { e.pushes = -1; });
  refused("more pushes below the threshold", [](auto& e) { e.pushes_below = e.pushes + 1; });
  refused("more pushes below the threshold", [](auto& e) { e.pushes_in_doubt = e.pushes + 1; });
  refused("'table' summed over more pushes", [](auto& e) { e.candidate_sums["table"].second = e.evidence_pushes + 1; });
  refused("'cup' has a share outside [0, 1]", [](auto& e) { e.known_sums["cup"].first = 1.5; });
  refused("'table' has a share outside [0, 1]", [](auto& e) { e.candidate_sums["table"].first = std::nan(""); });
  refused("'table' has a non-finite θ", [](auto& e) { e.candidate_theta["table"] = INFINITY; });
  refused("'table' has a θ beyond its cap", [&](auto& e) { e.candidate_theta["table"] = 1.5 * table_cap; });
  refused("'chair' has a θ but no learning gains", [](auto& e) { e.candidate_theta["chair"] = 0.1; });
  refused("'cup' has a non-finite θ̂ before the task", [](auto& e) { e.known_theta_before["cup"] = std::nan(""); });
  refused("a known θ̂ before the task's pushes, and no push", [](auto& e) {
    e = MisspecificationEvidence{};
    e.known_theta_before["cup"] = 0.1;
  });
}

TEST(MisspecificationOptions, OutOfRangeOptionsAreRefusedByName) {
  MisspecificationOptions options;
  options.alarm_after = 0;
  EXPECT_NE(test::errorOf([&] { MisspecificationMonitor m(options); }).find("alarm_after"), std::string::npos);
  options = MisspecificationOptions{};
  options.unexplained_after = 0;
  EXPECT_NE(test::errorOf([&] { MisspecificationMonitor m(options); }).find("unexplained_after"), std::string::npos);
  options = {};
  options.explain_min = 1.5;
  EXPECT_NE(test::errorOf([&] { MisspecificationMonitor m(options); }).find("explain_min"), std::string::npos);
  options = {};
  options.alarm_below_if_explained = -0.1;
  EXPECT_NE(test::errorOf([&] { MisspecificationMonitor m(options); }).find("alarm_below_if_explained"), std::string::npos);
}

// In the θ-learner: the monitor follows the learner's task boundary, and an accepted feature
// joins θ̂ (at 0 when the task's pushes say nothing about it) and survives a restart.
TEST(LearnerMonitor, TaskBoundaryResetsTheMonitorAndAcceptedFeaturesPersist) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  LearnerConfig config = test::sequentialConfig();
  config.misspecification.alarm_after = 1;
  config.misspecification.unexplained_after = 1;  // these pushes have no candidates: an alarm at the first
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), config), path);
  Eigen::VectorXd goal = Eigen::VectorXd::Zero(7);
  // Strong evidence against the table: every push counts toward the alarm.
  auto pushed = [](int64_t utime, double llr, const Eigen::VectorXd& goal) {
    BetaReport r = test::report(utime, llr, goal);
    r.estimate.u_h_norm2 = 16.0;
    return r;
  };
  auto r1 = node.onEstimate(pushed(1000, -5.0, goal));
  ASSERT_TRUE(r1.verdict);
  EXPECT_TRUE(r1.verdict->alarm);
  goal[0] = 0.5;  // another goal: another task
  auto r2 = node.onEstimate(pushed(2000, 5.0, goal));
  ASSERT_TRUE(r2.verdict);
  EXPECT_FALSE(r2.verdict->alarm);
  EXPECT_EQ(r2.verdict->pushes, 1);

  const ThetaState accepted = node.acceptFeature("cup");
  EXPECT_EQ(accepted.features, (std::vector<std::string>{"table", "cup"}));
  EXPECT_EQ(accepted.theta[1], 0.0);
  EXPECT_EQ(node.monitor().verdict().pushes, 0);
  EXPECT_THROW(node.acceptFeature("cup"), InputError);
  EXPECT_THROW(node.acceptFeature("no_such_feature"), InputError);

  ThetaLearnerNode restarted(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), config), path);
  EXPECT_TRUE(restarted.resumed());
  EXPECT_EQ(restarted.state().features, (std::vector<std::string>{"table", "cup"}));
  EXPECT_EQ(restarted.learner().featureNames(), (std::vector<std::string>{"table", "cup"}));
}

/// A push the known cup cannot explain (log-likelihood ratio −5) that moved the table
/// feature by `table_change`, at ρ_table = 0.75.
BetaReport tablePushOnACupRobot(int64_t utime, double table_change) {
  BetaReport r;
  r.utime = r.interaction_seq = utime;
  r.estimate.goal = test::kGoalA;
  r.estimate.u_h_norm2 = 16.0;
  r.estimate.features = {test::feature("cup", 0.0, -5.0, CorrectionStatus::kConverged)};
  FeatureEstimate table = test::feature("table", table_change, 0.0, CorrectionStatus::kConverged);
  table.u_star_norm2 = 12.0;
  r.estimate.candidates = {table};
  return r;
}

// The θ-learner killed between two pushes of a task: restarted from its state file, it names
// the same feature after the task's next push as one that kept running, and an accepted
// feature is learned from the pushes before the restart too.
TEST(LearnerMonitor, ARestartedLearnerJudgesTheTasksPushesAsOneThatKeptRunning) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  LearnerConfig config = test::sequentialConfig();
  config.misspecification.alarm_after = 2;
  const auto push = tablePushOnACupRobot;
  ThetaLearnerNode running(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), "");
  std::optional<MisspecificationVerdict> before_restart;
  {
    ThetaLearnerNode killed(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), path);
    running.onEstimate(push(1000, -0.10));
    before_restart = killed.onEstimate(push(1000, -0.10)).verdict;
  }
  ASSERT_TRUE(before_restart);
  EXPECT_FALSE(before_restart->alarm);  // one push below: alarm_after is 2
  ThetaLearnerNode restarted(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), path);
  ASSERT_TRUE(restarted.resumed());
  expectSameVerdict(restarted.monitor().verdict(), *before_restart);
  const auto kept_running = running.onEstimate(push(2000, -0.05)).verdict;
  const auto after_restart = restarted.onEstimate(push(2000, -0.05)).verdict;
  ASSERT_TRUE(kept_running && after_restart);
  EXPECT_TRUE(after_restart->alarm);
  EXPECT_EQ(after_restart->suggestion, "table");
  expectSameVerdict(*after_restart, *kept_running);
  EXPECT_EQ(restarted.acceptFeature("table").theta, running.acceptFeature("table").theta);
  EXPECT_GT(restarted.state().theta[1], 0.0);  // both pushes lowered the hand, one before the restart
}

// A state file written before the alarm had its second clause has no count of pushes in doubt;
// every push it counted below alarm_below was in doubt too, so it resumes with that count.
TEST(LearnerMonitor, AStateFileWithoutPushesInDoubtResumesWithItsPushesBelow) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  LearnerConfig config = test::sequentialConfig();
  config.misspecification.alarm_after = 3;
  std::optional<MisspecificationVerdict> saved;
  {
    ThetaLearnerNode killed(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), path);
    killed.onEstimate(tablePushOnACupRobot(1000, -0.10));
    saved = killed.onEstimate(tablePushOnACupRobot(2000, -0.10)).verdict;
  }
  ASSERT_TRUE(saved);
  nlohmann::json file = nlohmann::json::parse(test::readFile(path));
  const int below = file["misspecification"]["pushes_below"].get<int>();
  ASSERT_GT(below, 0);
  ASSERT_EQ(file["misspecification"].erase("pushes_in_doubt"), 1u);
  dir.file("theta.json", file.dump());
  ThetaLearnerNode restarted(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), path);
  ASSERT_TRUE(restarted.resumed());
  EXPECT_EQ(restarted.monitor().evidence().pushes_in_doubt, below);
  expectSameVerdict(restarted.monitor().verdict(), *saved);
}

// Accepting a feature confirms that the task's pushes were about it: its θ̂ is learned from
// them at once (eq. 14 on their ΔΦ), not only from the pushes that come after.
TEST(LearnerMonitor, AnAcceptedFeatureIsLearnedFromTheTasksPushesSoFar) {
  LearnerConfig config = test::sequentialConfig();
  ThetaLearnerNode node(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), "");
  const std::vector<double> table_changes = {-0.10, -0.05};
  int64_t utime = 1000;
  for (double change : table_changes) ASSERT_TRUE(node.onEstimate(tablePushOnACupRobot(utime += 1000, change)).verdict);
  ASSERT_TRUE(node.monitor().verdict().alarm);
  ASSERT_EQ(node.monitor().verdict().suggestion, "table");
  const double alpha = config.gains.at("table").alpha;
  const ThetaState accepted = node.acceptFeature("table");
  ASSERT_EQ(accepted.features, (std::vector<std::string>{"cup", "table"}));
  EXPECT_NEAR(accepted.theta[1], alpha * 0.15, 1e-12);  // both pushes lowered the hand: θ_table up
  EXPECT_EQ(node.learner().theta()[1], accepted.theta[1]);
}

// The same confirmation says the pushes were not about the features the robot knew: what they
// taught the cup is undone, here and in a learner restarted between the pushes.
TEST(LearnerMonitor, AcceptingAFeatureUndoesWhatTheTasksPushesTaughtTheKnownFeatures) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  const LearnerConfig config = test::sequentialConfig();
  const Eigen::VectorXd initial = Eigen::VectorXd::Constant(1, 0.2);
  const auto push = [](int64_t utime) {
    BetaReport r = tablePushOnACupRobot(utime, -0.10);
    r.estimate.features = {test::feature("cup", 0.3, -1.0, CorrectionStatus::kConverged)};  // moves the cup too
    return r;
  };
  ThetaLearnerNode running(ThetaLearner({"cup"}, initial, config), "");
  {
    ThetaLearnerNode killed(ThetaLearner({"cup"}, initial, config), path);
    running.onEstimate(push(1000));
    killed.onEstimate(push(1000));
  }
  ThetaLearnerNode restarted(ThetaLearner({"cup"}, initial, config), path);
  ASSERT_TRUE(restarted.resumed());
  for (ThetaLearnerNode* node : {&running, &restarted}) {
    node->onEstimate(push(2000));
    ASSERT_NE(node->learner().theta()[0], 0.2);  // the cup learned from the table pushes
    ASSERT_TRUE(node->monitor().verdict().alarm);
    ASSERT_EQ(node->monitor().verdict().suggestion, "table");
    const Eigen::VectorXd learned = node->learner().theta();
    EXPECT_THROW(node->acceptFeature("chair"), InputError);  // no gains: refused, and nothing undone
    EXPECT_EQ(node->learner().theta(), learned);
    EXPECT_EQ(node->state().theta, learned);
    const ThetaState accepted = node->acceptFeature("table");
    EXPECT_EQ(accepted.theta[0], 0.2);  // back to where the task's first push found it
    EXPECT_NEAR(accepted.theta[1], config.gains.at("table").alpha * 0.2, 1e-12);
  }
  // The relevance filter is told the same: the accepted table starts the next push from
  // r = 1 and the cup from r = 0, here and after a restart (the state file keeps it).
  for (ThetaLearnerNode* node : {&running, &restarted}) {
    EXPECT_GT(node->learner().filter().posterior("table"), 1.0 - 1e-12);
    EXPECT_LT(node->learner().filter().posterior("cup"), 1e-12);
  }
  ThetaLearnerNode resumed(ThetaLearner({"cup"}, initial, config), path);
  ASSERT_TRUE(resumed.resumed());
  EXPECT_GT(resumed.learner().filter().posterior("table"), 1.0 - 1e-12);
  EXPECT_LT(resumed.learner().filter().posterior("cup"), 1e-12);
  // From the next push on, every feature learns again (the estimator now reports both).
  BetaReport next_push = push(3000);
  next_push.estimate.features.push_back(next_push.estimate.candidates.front());
  next_push.estimate.candidates.clear();
  const ThetaLearnerNode::Result next = running.onEstimate(next_push);
  ASSERT_TRUE(next.changed);
  EXPECT_NE(next.changed->theta[0], 0.2);
  // The table push's weight comes from r = 1 through the switch, not from the prior.
  const double s = config.relevance.switch_probability;
  EXPECT_NEAR(running.learner().filter().posterior("table"), 1.0 - s, 1e-9);  // its log-likelihood ratio is 0
}

// Accepted before any push of the task, a feature confirms nothing about pushes: the filter
// keeps its prior for it and for the known features.
TEST(LearnerMonitor, AFeatureAcceptedBeforeAnyPushLeavesTheRelevancePriors) {
  const LearnerConfig config = test::sequentialConfig();
  ThetaLearnerNode node(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), config), "");
  node.acceptFeature("table");
  EXPECT_EQ(node.learner().filter().posterior("table"), config.relevance.prior);
  EXPECT_EQ(node.learner().filter().posterior("cup"), config.relevance.prior);
}

}  // namespace
}  // namespace phri
