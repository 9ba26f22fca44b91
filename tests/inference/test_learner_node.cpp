// The θ-learner service's logic, in process: which estimates it applies, persistence and
// resuming, θ̂ heard on the bus, and the relevance filter's task boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <phri/inference/learner_node.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::byHand;
using test::kGoalA;
using test::kGoalB;
using test::Nodes;
using test::onePush;
using test::report;
using test::sequentialConfig;

TEST(ThetaLearnerNode, DropsEstimatesThatDoNotNameExactlyItsFeatures) {
  Nodes n;
  const BetaReport report = onePush(n);
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), "");
  BetaReport partial = report;
  partial.estimate.features.pop_back();
  const auto dropped = learner.onEstimate(partial);
  ASSERT_TRUE(dropped.dropped);
  EXPECT_NE(dropped.dropped->find("the learner's are [cup, table]"), std::string::npos) << *dropped.dropped;
  BetaReport foreign = report;
  foreign.estimate.features[1].name = "no_such_feature";
  foreign.interaction_seq = 1'000'000;
  EXPECT_TRUE(learner.onEstimate(foreign).dropped);
  EXPECT_EQ(learner.state().interaction_seq, -1);  // nothing consumed: the genuine one still applies
  EXPECT_TRUE(learner.onEstimate(report).changed);
}

TEST(ThetaLearnerNode, AppliesEachEstimateOncePersistsAndResumes) {
  Nodes n;
  const BetaReport report = onePush(n);
  test::TempDir dir;
  const std::string state = dir.path("theta.json");
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), state);
  EXPECT_FALSE(learner.resumed());
  const auto applied = learner.onEstimate(report);
  ASSERT_TRUE(applied.changed);
  EXPECT_EQ(applied.changed->seq, 1);
  EXPECT_GT(applied.changed->theta[0], 0.0);  // lowering the cup: θ_table grows
  EXPECT_TRUE(learner.onEstimate(report).dropped);  // the same interaction again

  ThetaLearnerNode restarted(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), state);
  EXPECT_TRUE(restarted.resumed());
  EXPECT_EQ(restarted.state().seq, 1);
  EXPECT_EQ(restarted.state().theta, applied.changed->theta);
  EXPECT_TRUE(restarted.onEstimate(report).dropped);  // a restart does not learn twice
}

// THETA goes out through the sink once the file holds the new θ̂ (a learner killed right after
// resumes what it sent), before the fsync; also when the write fails, and never for a push
// that changed nothing.
TEST(ThetaLearnerNode, TheThetaSinkGetsThetaOnceTheFileHoldsIt) {
  Nodes n;
  const BetaReport first = onePush(n);
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), path);
  std::vector<int64_t> sent, on_file;
  learner.setThetaSink([&](const ThetaState& theta) {
    sent.push_back(theta.seq);
    on_file.push_back(loadThetaState(path).seq);
  });
  ASSERT_TRUE(learner.onEstimate(first).changed);
  EXPECT_EQ(sent, (std::vector<int64_t>{1}));
  EXPECT_EQ(on_file, (std::vector<int64_t>{1}));
  EXPECT_TRUE(learner.onEstimate(first).dropped);  // the same push again: nothing sent
  EXPECT_EQ(sent.size(), 1u);
  std::filesystem::create_symlink("/dev/full", path + ".tmp");  // the next write fails
  BetaReport second = first;
  second.utime += 1'000'000;
  second.interaction_seq += 1;
  const auto result = learner.onEstimate(second);
  ASSERT_TRUE(result.changed);
  EXPECT_TRUE(result.save_error);
  EXPECT_EQ(sent, (std::vector<int64_t>{1, 2}));  // θ̂ changed in memory: the planner still gets it
}

// A state file the learner cannot use must not stop it at every start (a crash loop under
// phri-launch): it is moved aside, kept, and the learner starts from its initial θ̂.
TEST(ThetaLearnerNode, AnUnusableStateFileIsSetAsideNotFatal) {
  Nodes n;
  const BetaReport report = onePush(n);
  std::string good;
  {
    test::TempDir dir;
    ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), dir.path("t.json"));
    learner.onEstimate(report);
    good = thetaStateText(learner.state());
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated", good.substr(0, good.size() / 2)},
      {"empty", ""},
      {"wrong schema", R"({"seq": "one", "theta": {}})"},
      {"not JSON", "\x7f\x45\x4c\x46 binary"},
      {"other features", R"({"utime": 5, "seq": 2, "interaction_seq": 3, "features": ["cup"], "theta": [0.25], "method": "adaptive"})"},
      {"bad relevance", R"({"utime": 5, "seq": 2, "interaction_seq": 3, "features": ["table", "cup"], "theta": [0.1, 0.2],
                            "method": "adaptive", "p_sequential": [1.5, 0.5]})"},
  };
  for (const auto& [what, text] : cases) {
    SCOPED_TRACE(what);
    test::TempDir dir;
    const std::string path = dir.file("theta.json", text);
    ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::Vector2d(0.5, -0.5), n.config.learner), path);
    EXPECT_FALSE(learner.resumed());
    EXPECT_EQ(learner.state().theta, Eigen::Vector2d(0.5, -0.5));  // the configured initial θ̂
    EXPECT_EQ(learner.state().seq, 0);
    ASSERT_TRUE(learner.stateProblem());
    const std::string& aside = learner.stateFile().setAsidePath();
    ASSERT_FALSE(aside.empty());
    EXPECT_NE(learner.stateProblem()->find("moved to " + aside), std::string::npos) << *learner.stateProblem();
    EXPECT_NE(learner.stateProblem()->find(path), std::string::npos) << *learner.stateProblem();
    EXPECT_EQ(learner.stateProblem()->find('\n'), std::string::npos);
    EXPECT_NE(aside.find(path + ".corrupt-"), std::string::npos);
    EXPECT_EQ(test::readFile(aside), text);  // kept for inspection, as it was
    EXPECT_FALSE(std::filesystem::exists(path));
    // It learns and persists again; the next start resumes from the new file.
    ASSERT_TRUE(learner.onEstimate(report).changed);
    ThetaLearnerNode restarted(ThetaLearner({"table", "cup"}, Eigen::Vector2d(0.5, -0.5), n.config.learner), path);
    EXPECT_TRUE(restarted.resumed());
    EXPECT_FALSE(restarted.stateProblem());
    EXPECT_EQ(restarted.state().theta, learner.state().theta);
  }
  // A directory where the file should be: unreadable, moved aside too.
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  std::filesystem::create_directory(path);
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), path);
  ASSERT_TRUE(learner.stateProblem());
  EXPECT_TRUE(std::filesystem::is_directory(learner.stateFile().setAsidePath()));
}

// Misspecification evidence the monitor cannot take (here: more pushes below the threshold than
// pushes) costs the evidence, not θ̂: the learner resumes θ̂ and says why the evidence went.
TEST(ThetaLearnerNode, EvidenceTheMonitorCannotTakeIsDroppedAndThetaResumed) {
  Nodes n;
  test::TempDir dir;
  const std::string path = dir.file("theta.json", R"({"utime": 5, "seq": 2, "interaction_seq": 3, "features": ["table", "cup"],
      "theta": [0.1, 0.2], "method": "adaptive", "misspecification": {"pushes": 1, "pushes_below": 4,
      "evidence_pushes": 1, "known_sums": {}, "candidate_sums": {}, "candidate_theta": {}}})");
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), path);
  EXPECT_TRUE(learner.resumed());
  EXPECT_FALSE(learner.stateProblem());
  EXPECT_EQ(learner.state().theta, Eigen::Vector2d(0.1, 0.2));
  EXPECT_EQ(learner.state().seq, 2);
  ASSERT_TRUE(learner.evidenceProblem());
  const std::string& problem = *learner.evidenceProblem();
  EXPECT_NE(problem.find(path), std::string::npos) << problem;
  EXPECT_NE(problem.find("more pushes below the threshold"), std::string::npos) << problem;
  EXPECT_EQ(problem.find('\n'), std::string::npos);
  EXPECT_EQ(learner.monitor().verdict().pushes, 0);
  EXPECT_EQ(learner.state().misspecification.pushes, 0);  // the next save holds the fresh evidence
}

// After an unusable file, θ̂ comes from the bus when a newer one is heard there.
TEST(ThetaLearnerNode, AfterAnUnusableFileThetaIsRecoveredFromTheBus) {
  Nodes n;
  test::TempDir dir;
  const std::string path = dir.file("theta.json", "{\"utime\": 12, \"seq\"");
  ThetaLearnerNode learner(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), n.config.learner), path);
  ASSERT_TRUE(learner.stateProblem());
  ThetaState heard = learner.state();
  heard.seq = 4;
  heard.theta[0] = 0.3;
  ASSERT_TRUE(learner.adopt(heard));
  EXPECT_EQ(loadThetaState(path).theta[0], 0.3);  // and persisted
}

// A state write that fails (a full disk) keeps the learner learning, reports it, and leaves
// the previous file intact.
TEST(ThetaLearnerNode, AFailedStateWriteKeepsThePreviousFile) {
  Nodes n;
  const BetaReport first = onePush(n);
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), path);
  ASSERT_TRUE(learner.onEstimate(first).changed);
  const std::string before = test::readFile(path);
  // The temporary file the write goes through is /dev/full: every write fails with ENOSPC.
  std::filesystem::create_symlink("/dev/full", path + ".tmp");
  BetaReport second = first;
  second.utime += 1'000'000;
  second.interaction_seq += 1;
  const auto result = learner.onEstimate(second);
  EXPECT_FALSE(result.dropped);
  ASSERT_TRUE(result.save_error);
  EXPECT_NE(result.save_error->find("No space left on device"), std::string::npos) << *result.save_error;
  EXPECT_NE(result.save_error->find(path), std::string::npos) << *result.save_error;
  EXPECT_EQ(test::readFile(path), before);
  EXPECT_EQ(learner.state().interaction_seq, second.interaction_seq);  // applied in memory
  EXPECT_TRUE(learner.onEstimate(second).dropped);  // and still only once
  // Space again: the next write succeeds and clears the error.
  std::filesystem::remove(path + ".tmp");
  BetaReport third = second;
  third.utime += 1'000'000;
  third.interaction_seq += 1;
  EXPECT_FALSE(learner.onEstimate(third).save_error);
  EXPECT_FALSE(learner.stateFile().writeError());
  EXPECT_EQ(loadThetaState(path).interaction_seq, third.interaction_seq);
}

TEST(ThetaLearnerNode, AdoptsANewerThetaFromTheBus) {
  Nodes n;
  ThetaLearnerNode learner(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), n.config.learner), "");
  ThetaState heard = learner.state();
  heard.seq = 7;
  heard.theta[0] = 0.4;
  EXPECT_TRUE(learner.adopt(heard));
  EXPECT_DOUBLE_EQ(learner.state().theta[0], 0.4);
  heard.seq = 5;
  EXPECT_FALSE(learner.adopt(heard));
  heard.seq = 9;
  heard.features = {"cup"};
  EXPECT_FALSE(learner.adopt(heard));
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
  ThetaLearnerNode from_bad(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), bad);
  EXPECT_FALSE(from_bad.resumed());
  ASSERT_TRUE(from_bad.stateProblem());
  EXPECT_NE(from_bad.stateProblem()->find("outside [0, 1]"), std::string::npos) << *from_bad.stateProblem();
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

TaskSwitch taskTo(const Eigen::VectorXd& goal, int64_t utime, std::vector<std::string> known = {}, double initial = 0.0) {
  TaskSwitch task;
  task.utime = utime;
  task.task_id = utime;
  task.name = "test task";
  task.goal_joints = goal;
  task.initial_theta = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(known.size()), initial);
  task.known = std::move(known);
  return task;
}

BetaReport cupReport(int64_t utime, double llr, const Eigen::VectorXd& goal) {
  BetaReport r = report(utime, llr, goal);
  r.estimate.features[0].name = "cup";
  return r;
}

// TASK starts at the first push on a plan to its goal: θ̂ and the relevance state reset, then
// that push is learned; estimates from before it or on the old task's plans are not; a copy
// changes nothing; a pending or started task survives a restart.
TEST(ThetaLearnerNode, ATaskStartsLearningOverAtItsFirstPush) {
  test::TempDir dir;
  const std::string path = dir.path("theta.json");
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), path);
  node.onEstimate(report(10, 3.0, test::kGoalA));
  node.onEstimate(report(20, 3.0, test::kGoalA));
  const double learned = node.state().theta[0];
  ASSERT_GT(learned, 0.0);
  const int64_t seq = node.state().seq;

  EXPECT_TRUE(node.onTask(taskTo(test::kGoalB, 25)));
  EXPECT_FALSE(node.onTask(taskTo(test::kGoalB, 25)));  // a copy
  EXPECT_EQ(node.state().theta[0], learned);            // pending: nothing reset yet
  ASSERT_TRUE(node.state().pending_task);
  // A push on the old plan while the new one is on its way: still the old task.
  EXPECT_FALSE(node.onEstimate(report(30, 3.0, test::kGoalA)).started_task);
  EXPECT_TRUE(node.state().pending_task);

  const auto first = node.onEstimate(report(40, 3.0, test::kGoalB));
  ASSERT_EQ(first.started_task, 25);
  ASSERT_TRUE(first.changed);
  EXPECT_GT(first.update.after[0], 0.0);
  EXPECT_EQ(first.update.before[0], 0.0);  // learned from the reset θ̂, not from the old one
  EXPECT_EQ(node.state().seq, seq + 3);     // the old plan's push, the reset, this push
  EXPECT_NEAR(node.state().p_sequential[0], byHand(0.5, 0.05, {std::exp(3.0)}), 1e-12);  // one push since the prior
  EXPECT_FALSE(node.state().pending_task);
  const auto old_plan = node.onEstimate(report(45, 3.0, test::kGoalA));
  ASSERT_TRUE(old_plan.dropped);
  EXPECT_NE(old_plan.dropped->find("another goal"), std::string::npos) << *old_plan.dropped;
  const auto before = node.onEstimate(report(24, 3.0, test::kGoalB));
  ASSERT_TRUE(before.dropped);

  // A task with its own features, pending across a restart, then started: cup from 0.3.
  EXPECT_THROW(node.onTask(taskTo(test::kGoalA, 48, {"no_such_feature"})), InputError);
  EXPECT_FALSE(node.state().pending_task);
  ASSERT_TRUE(node.onTask(taskTo(test::kGoalA, 50, {"cup"}, 0.3)));
  ThetaLearnerNode restarted(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), path);
  EXPECT_FALSE(restarted.stateProblem());
  ASSERT_TRUE(restarted.state().pending_task);
  EXPECT_EQ(restarted.state().pending_task->task_id, 50);
  const auto cup = restarted.onEstimate(cupReport(60, 3.0, test::kGoalA));
  ASSERT_EQ(cup.started_task, 50);
  EXPECT_EQ(restarted.state().features, std::vector<std::string>{"cup"});
  EXPECT_EQ(cup.update.before[0], 0.3);
  ThetaLearnerNode again(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), path);
  EXPECT_FALSE(again.stateProblem());
  EXPECT_EQ(again.state().features, std::vector<std::string>{"cup"});
  EXPECT_EQ(again.state().task_id, 50);
  EXPECT_TRUE(again.onEstimate(cupReport(60, 3.0, test::kGoalA)).dropped);  // applied before the restart

  // A goal no plan goes to (the planner refused the task): it never starts.
  ASSERT_TRUE(again.onTask(taskTo(Eigen::VectorXd::Constant(6, 1.0), 70)));
  EXPECT_FALSE(again.onEstimate(cupReport(80, 3.0, test::kGoalA)).started_task);
  EXPECT_EQ(again.state().features, std::vector<std::string>{"cup"});
}

}  // namespace
}  // namespace phri
