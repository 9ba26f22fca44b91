#include <gtest/gtest.h>

#include <cmath>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/viz/view_state.hpp>
#include "arm_status_support.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using nlohmann::json;

class VizViewState : public ::testing::Test {
 protected:
  Task task = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  viz::ViewState state{task, "/robot.urdf"};
  ArmStatus at(int64_t utime) const { return test::sample(utime, task.start); }
};

TEST_F(VizViewState, SnapshotDescribesTheTaskScene) {
  const json s = state.snapshot();
  EXPECT_EQ(s["type"], "snapshot");
  EXPECT_EQ(s["scene"]["urdf"], "/robot.urdf");
  EXPECT_EQ(s["scene"]["feature_frame"], "j2s7s300_link_7");
  EXPECT_EQ(s["scene"]["joint_names"].size(), 7u);
  ASSERT_EQ(s["scene"]["objects"].size(), task.scene.objects.size());
  const json& table = s["scene"]["objects"][0];
  EXPECT_EQ(table["name"], "table");
  EXPECT_EQ(table["shape"], "box");
  EXPECT_NEAR(table["position"][2].get<double>(), -0.1143, 1e-12);
  EXPECT_NEAR(table["quaternion"][3].get<double>(), std::cos(M_PI / 4), 1e-12);  // yaw π/2
  EXPECT_EQ(s["scene"]["features"][1], "table");
  EXPECT_TRUE(s["arm"].is_null());
}

TEST_F(VizViewState, ArmFrameCarriesTheLatestStatusAndTheNewExecutedPoints) {
  EXPECT_FALSE(state.armPending());
  for (int i = 0; i < 10; ++i) state.onArmStatus(at(10'000 * i));  // 0.09 s at 100 Hz
  ASSERT_TRUE(state.armPending());
  const json frame = state.takeArmFrame();
  EXPECT_FALSE(state.armPending());
  EXPECT_EQ(frame["arm"]["utime"], 90'000);
  EXPECT_EQ(frame["executed"].size(), 2u);  // at 0 and 0.05 s (executed_spacing)
  ForwardKinematics fk(*task.robot);
  fk.update(task.start);
  const Eigen::Vector3d link7 = fk.linkPose(task.frame.link).translation();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(frame["executed"][0][k].get<double>(), link7[k], 1e-12);
  state.onArmStatus(at(100'000));
  EXPECT_EQ(state.takeArmFrame()["executed"].size(), 1u);  // only what is new
  EXPECT_EQ(state.snapshot()["executed"].size(), 3u);
}

TEST_F(VizViewState, TheArmFrameSaysWhyTheArmIsStopped) {
  ArmStatus stopped = at(10'000);
  stopped.mode = ArmMode::kEstop;
  stopped.reason = "emergency stop: overspeed, joint j2s7s300_joint_7 at -15.70 rad/s (limit 0.84, stop above 1.5 × for 0.01 s)";
  state.onArmStatus(stopped);
  const json frame = state.takeArmFrame();
  EXPECT_EQ(frame["arm"]["mode"], "estop");
  EXPECT_EQ(frame["arm"]["reason"], stopped.reason);
}

TEST_F(VizViewState, ANewTimelineResetsEverythingAndABadUtimeIsRefused) {
  state.onArmStatus(at(50'000'000));
  state.onTheta(ThetaState{});
  state.onPlan(TimedPlan{1, 0, task.straightLine()});
  // One status an hour ahead, a repeat, one from the past: refused, nothing forgotten.
  test::expectInputError([&] { state.onArmStatus(at(50'000'000 + 3'600'000'000)); }, "utime", "");
  test::expectInputError([&] { state.onArmStatus(at(50'000'000)); }, "utime", "");
  test::expectInputError([&] { state.onArmStatus(at(49'990'000)); }, "utime", "");
  EXPECT_EQ(state.snapshot()["thetas"].size(), 1u);
  // A replay started again: older statuses that agree with each other are a new timeline.
  viz::ViewState::Frames frames;
  for (int i = 0; i < 5 && frames.empty(); ++i) {
    try {
      frames = state.onArmStatus(at(1'000'000 + 10'000 * i));
    } catch (const InputError&) {  // until the gate has seen enough of the new timeline
    }
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0]["type"], "reset");
  const json s = state.snapshot();
  EXPECT_TRUE(s["thetas"].empty());
  EXPECT_TRUE(s["plan"].is_null());
  EXPECT_LT(s["arm"]["utime"].get<int64_t>(), 1'100'000);
}

TEST_F(VizViewState, PlanPathIsTheFeatureFrameAlongThePlan) {
  const Trajectory line = task.straightLine();
  const auto frames = state.onPlan(TimedPlan{7, 123, line});
  ASSERT_EQ(frames.size(), 1u);
  const json& path = frames[0]["plan"]["path"];
  EXPECT_EQ(frames[0]["plan"]["plan_id"], 7);
  ASSERT_EQ(path.size(), 201u);  // 20 s at 0.1 s
  ForwardKinematics fk(*task.robot);
  for (const int i : {0, 100, 200}) {
    fk.update(line.positionAt(0.1 * i));
    const Eigen::Vector3d p = fk.linkPose(task.frame.link).translation();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(path[i][k].get<double>(), p[k], 1e-9) << i;
  }
  // The planner sends its current plan again every second: the page has it, nothing is sent.
  EXPECT_TRUE(state.onPlan(TimedPlan{7, 123, line}).empty());
  EXPECT_EQ(state.onPlan(TimedPlan{8, 456, line}).size(), 1u);
}

TEST_F(VizViewState, OneArrowPerPushAtItsPeakWithTheForceThatExplainsIt) {
  ForwardKinematics fk(*task.robot);
  fk.update(task.start);
  Jacobian j;
  fk.pointJacobian(task.frame.link, Eigen::Vector3d::Zero(), j);
  const Eigen::Vector3d force(0.0, 0.0, -10.0);  // pressing down on the hand
  InteractionEvent e;
  e.seq = 3;
  e.q = task.start;
  e.u_h = 0.5 * j.topRows<3>().transpose() * force;
  e.phase = InteractionEvent::Phase::kStart;
  ASSERT_EQ(state.onInteraction(e).size(), 1u);
  e.phase = InteractionEvent::Phase::kOngoing;
  e.u_h *= 2.0;  // the peak
  EXPECT_TRUE(state.onInteraction(e).empty());  // ongoing samples update the arrow silently
  e.phase = InteractionEvent::Phase::kEnd;
  e.u_h *= 0.1;
  const auto frames = state.onInteraction(e);
  ASSERT_EQ(frames.size(), 1u);
  const json& arrow = frames[0]["push"];
  EXPECT_EQ(arrow["seq"], 3);
  EXPECT_TRUE(arrow["ended"].get<bool>());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(arrow["force"][k].get<double>(), force[k], 1e-6) << k;
  e.seq = 4;
  e.phase = InteractionEvent::Phase::kStart;
  state.onInteraction(e);
  EXPECT_EQ(state.snapshot()["pushes"].size(), 2u);
}

TEST_F(VizViewState, ThetaOnlyWhenItChangesAndNaNAsNull) {
  ThetaState t;
  t.seq = 1;
  t.features = {"table"};
  t.theta = Eigen::VectorXd::Constant(1, 0.25);
  t.p_relevant = Eigen::VectorXd::Constant(1, std::nan(""));
  t.p_sequential = Eigen::VectorXd::Constant(1, 0.5);
  const auto frames = state.onTheta(t);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(json::parse(frames[0].dump())["theta"]["p_relevant"][0].is_null());
  EXPECT_TRUE(state.onTheta(t).empty());  // republished, unchanged
  t.seq = 2;
  EXPECT_EQ(state.onTheta(t).size(), 1u);
  EXPECT_EQ(state.snapshot()["thetas"].size(), 2u);
}

TEST_F(VizViewState, HistoryIsBounded) {
  viz::ViewOptions options;
  options.max_history = 3;
  options.max_executed_points = 10;
  viz::ViewState small(task, "/robot.urdf", options);
  for (int i = 0; i < 10; ++i) {
    ThetaState t;
    t.seq = i;
    small.onTheta(t);
    BetaReport b;
    b.interaction_seq = i;
    small.onBeta(b);
  }
  for (int i = 0; i < 100; ++i) small.onArmStatus(at(100'000 * i));
  small.takeArmFrame();
  const json s = small.snapshot();
  EXPECT_EQ(s["thetas"].size(), 3u);
  EXPECT_EQ(s["thetas"][0]["seq"], 7);
  EXPECT_EQ(s["estimates"].size(), 3u);
  EXPECT_LE(s["executed"].size(), 10u);
}

TEST_F(VizViewState, HealthKeepsTheLatestBeatPerService) {
  ServiceHeartbeat h;
  h.name = "phri-planner";
  h.state = ServiceHeartbeat::State::kRunning;
  h.detail = "idle";
  state.onHeartbeat(h);
  h.state = ServiceHeartbeat::State::kStopping;
  const auto frames = state.onHeartbeat(h);
  EXPECT_EQ(frames[0]["health"]["state"], "stopping");
  ASSERT_EQ(state.snapshot()["health"].size(), 1u);
  EXPECT_EQ(state.snapshot()["health"][0]["state"], "stopping");
}

// The monitor's latest verdict goes to the page as it came (through LCM), is in the snapshot
// for a page that connects later, and goes with the timeline on a reset.
TEST_F(VizViewState, TheLatestMisspecificationVerdictIsShownUntilTheTimelineResets) {
  EXPECT_TRUE(state.snapshot()["misspecification"].is_null());
  MisspecificationVerdict verdict;
  verdict.alarm = true;
  verdict.suggestion = "table";
  verdict.pushes = verdict.pushes_below = verdict.evidence_pushes = 2;
  verdict.candidate_evidence = {{"table", 0.81}, {"human", 0.12}};
  verdict.known_evidence = {{"cup", 0.04}};
  verdict.chance = {{"table", 0.14}, {"human", 0.27}, {"cup", 0.047}};
  const MisspecificationReport heard = lcmio::fromLcm(lcmio::toLcm(verdict, 5'000'000, 4), "MISSPECIFICATION");
  const auto frames = state.onMisspecification(heard);
  ASSERT_EQ(frames.size(), 1u);
  const json& shown = frames[0]["misspecification"];
  EXPECT_EQ(frames[0]["type"], "misspecification");
  EXPECT_EQ(shown["alarm"], true);
  EXPECT_EQ(shown["suggestion"], "table");
  EXPECT_EQ(shown["interaction_seq"], 4);
  EXPECT_EQ(shown["candidates"]["table"], 0.81);
  EXPECT_EQ(shown["known"]["cup"], 0.04);
  EXPECT_EQ(shown["chance"]["human"], 0.27);  // the page weighs each evidence against it
  EXPECT_EQ(state.snapshot()["misspecification"], shown);
  state.onArmStatus(at(10'000'000));
  bool reset = false;  // an older timeline (a replay started again), once the gate follows it
  for (int i = 0; i < 5 && !reset; ++i) {
    try {
      reset = !state.onArmStatus(at(1'000'000 + 10'000 * i)).empty();
    } catch (const InputError&) {
    }
  }
  ASSERT_TRUE(reset);
  EXPECT_TRUE(state.snapshot()["misspecification"].is_null());
}

// phri-viz validates every message with bus/'s fromLcm before the state sees it: a bad one is
// an InputError with one line (the service drops it and logs the line).
TEST(VizInput, BadMessagesAreRefusedBeforeTheState) {
  phri::arm_status_t arm{};
  arm.num_joints = 6;
  test::expectInputError([&] { lcmio::fromLcm(arm, 7, "ARM_STATUS"); }, "ARM_STATUS", "num_joints");
  phri::heartbeat_t beat{};
  beat.name = "";
  test::expectInputError([&] { lcmio::fromLcm(beat, "HEARTBEAT"); }, "HEARTBEAT", "name");
  beat.name = "phri-planner";
  beat.state = 9;
  test::expectInputError([&] { lcmio::fromLcm(beat, "HEARTBEAT"); }, "HEARTBEAT", "unknown state 9");
  beat.state = phri::heartbeat_t::STATE_RUNNING;
  beat.utime = 5;
  EXPECT_EQ(lcmio::fromLcm(beat, "HEARTBEAT").state, ServiceHeartbeat::State::kRunning);

  MisspecificationVerdict verdict;
  verdict.suggestion = "table";
  verdict.pushes = 1;
  verdict.candidate_evidence = {{"table", 0.8}};
  const phri::misspecification_t good = lcmio::toLcm(verdict, 10, 3);
  phri::misspecification_t bad = good;
  bad.candidate_evidence[0] = std::nan("");
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION", "evidence of 'table' is nan");
  bad = good;
  bad.candidate_chance[0] = 0.0;
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION",
                         "chance efficiency of 'table' is 0, not in (0, 1]");
  bad = good;
  bad.num_candidates = 3;
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION", "num_candidates is 3");
  bad = good;
  bad.suggestion.clear();
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION", "no suggestion");
  bad = good;
  bad.pushes_below = 2;
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION", "inconsistent");
  bad = good;
  bad.candidate_names.push_back("table");
  bad.candidate_evidence.push_back(0.1);
  bad.candidate_chance.push_back(1.0);
  bad.num_candidates = 2;
  test::expectInputError([&] { lcmio::fromLcm(bad, "MISSPECIFICATION"); }, "MISSPECIFICATION", "named twice");
}

}  // namespace
}  // namespace phri
