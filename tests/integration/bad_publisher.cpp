// Test helper for bad_messages.sh: waits for a genuine ARM_STATUS and TRAJECTORY on the bus,
// then publishes malformed copies on every channel a phri service reads — truncated bytes,
// NaN, wrong joint counts, stale and far-future utimes, unknown plans and features — three of
// each, and prints how many it sent. Every message is malformed: none may change any state.
//   bad_publisher URL
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include <phri/arm_status_t.hpp>
#include <phri/beta_estimate_t.hpp>
#include <phri/estop_t.hpp>
#include <phri/heartbeat_t.hpp>
#include <phri/human_wrench_t.hpp>
#include <phri/interaction_t.hpp>
#include <phri/task_t.hpp>
#include <phri/theta_t.hpp>
#include <phri/trajectory_t.hpp>

namespace {

constexpr double kNan = std::nan("");
constexpr int64_t kHour = 3'600'000'000;

struct Genuine {
  std::optional<phri::arm_status_t> status;
  std::optional<phri::trajectory_t> plan;
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* m) { status = *m; }
  void onPlan(const lcm::ReceiveBuffer*, const std::string&, const phri::trajectory_t* m) { plan = *m; }
};

/// Drops the last joint everywhere, keeping counts and arrays consistent (encoding a count larger
/// than its arrays is undefined behaviour in LCM).
phri::arm_status_t withSixJoints(phri::arm_status_t m) {
  m.num_joints = 6;
  for (auto* v : {&m.q, &m.dq, &m.tau_measured, &m.tau_external}) v->pop_back();
  m.joint_names.pop_back();
  return m;
}

class Publisher {
 public:
  explicit Publisher(lcm::LCM& lcm) : lcm_(lcm) {}
  template <typename Message>
  void send(const std::string& channel, const Message& m) {
    for (int k = 0; k < 3; ++k) {
      lcm_.publish(channel, &m);
      pause();
    }
    ++kinds_;
  }
  /// The first half of a valid encoding.
  template <typename Message>
  void truncated(const std::string& channel, const Message& m) {
    std::vector<uint8_t> bytes(m.getEncodedSize());
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    for (int k = 0; k < 3; ++k) {
      lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size() / 2));
      pause();
    }
    ++kinds_;
  }
  int kinds() const { return kinds_; }

 private:
  void pause() {
    lcm_.handleTimeout(0);  // our own messages come back: keep the queue short
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  lcm::LCM& lcm_;
  int kinds_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s URL\n", argv[0]);
    return 2;
  }
  lcm::LCM lcm(argv[1]);
  if (!lcm.good()) return 2;
  Genuine genuine;
  lcm.subscribe("ARM_STATUS", &Genuine::onStatus, &genuine);
  lcm.subscribe("TRAJECTORY", &Genuine::onPlan, &genuine);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while ((!genuine.status || !genuine.plan) && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
  if (!genuine.status || !genuine.plan) {
    std::fprintf(stderr, "bad_publisher: no ARM_STATUS and TRAJECTORY within 20 s\n");
    return 1;
  }
  const phri::arm_status_t status = *genuine.status;
  const phri::trajectory_t plan = *genuine.plan;
  Publisher out(lcm);

  // ARM_STATUS → torque monitor, person, planner.
  phri::arm_status_t s = status;
  s.q[2] = kNan;
  out.send("ARM_STATUS", s);
  out.send("ARM_STATUS", withSixJoints(status));
  s = status;
  s.utime += kHour;
  out.send("ARM_STATUS", s);
  s = status;
  s.utime -= kHour;
  out.send("ARM_STATUS", s);
  out.truncated("ARM_STATUS", status);

  // TRAJECTORY → arm, β-estimator, person.
  phri::trajectory_t p = plan;
  p.plan_id += 1;
  p.waypoints[3][1] = kNan;
  out.send("TRAJECTORY", p);
  p = plan;
  p.plan_id += 2;
  p.times[2] = p.times[1];  // not increasing
  out.send("TRAJECTORY", p);
  p = plan;
  p.plan_id = 1;  // older than the plans already running
  out.send("TRAJECTORY", p);
  p = plan;
  p.plan_id += 3;
  p.num_joints = 6;
  p.joint_names.pop_back();
  for (auto& w : p.waypoints) w.pop_back();
  out.send("TRAJECTORY", p);
  out.truncated("TRAJECTORY", plan);

  // HUMAN_WRENCH → arm.
  phri::human_wrench_t w{};
  w.utime = status.utime;
  w.seq = 1'000'000;
  w.link = "j2s7s300_end_effector";
  w.duration = 0.05;
  w.force[2] = kNan;
  out.send("HUMAN_WRENCH", w);
  w.force[2] = 1.0;
  w.link = "no_such_link";
  out.send("HUMAN_WRENCH", w);
  w.link = "j2s7s300_end_effector";
  w.duration = -1.0;
  out.send("HUMAN_WRENCH", w);
  out.truncated("HUMAN_WRENCH", w);

  // INTERACTION → β-estimator.
  phri::interaction_t i{};
  i.utime = status.utime;
  i.seq = 1'000'000;
  i.plan_id = plan.plan_id;
  i.trajectory_time = 1e-6 * static_cast<double>(status.utime - plan.start_utime);
  i.num_joints = status.num_joints;
  i.u_h.assign(status.num_joints, 5.0);
  i.q = status.q;
  i.phase = phri::interaction_t::PHASE_START;
  phri::interaction_t bad = i;
  bad.u_h[0] = kNan;
  out.send("INTERACTION", bad);
  bad = i;
  bad.plan_id = 42;
  out.send("INTERACTION", bad);
  bad = i;
  bad.utime += kHour;  // an hour off its own time on the plan
  out.send("INTERACTION", bad);
  bad = i;
  bad.num_joints = 6;
  bad.u_h.pop_back();
  bad.q.pop_back();
  out.send("INTERACTION", bad);
  out.truncated("INTERACTION", i);

  // BETA_ESTIMATE → θ-learner.
  phri::beta_estimate_t b{};
  b.utime = status.utime;
  b.interaction_seq = 1'000'000;
  b.plan_id = plan.plan_id;
  b.u_h_norm2 = 1.0;
  b.num_features = 1;
  b.features.resize(1);
  b.features[0].name = "no_such_feature";
  b.features[0].beta = 1.0;
  b.features[0].p_relevant = 0.5;
  b.features[0].delta_phi = 0.1;
  out.send("BETA_ESTIMATE", b);
  phri::beta_estimate_t nan_beta = b;
  for (const auto& name : plan.feature_names) {
    if (name == "efficiency") continue;
    nan_beta.features[0].name = name;  // a feature the robot knows, with a NaN estimate
    break;
  }
  nan_beta.features[0].beta = kNan;
  nan_beta.features[0].delta_phi = kNan;
  out.send("BETA_ESTIMATE", nan_beta);
  out.truncated("BETA_ESTIMATE", b);

  // THETA → planner (and the learner hears it too).
  phri::theta_t t{};
  t.utime = status.utime;
  t.seq = 1'000'000;
  t.interaction_seq = 1'000'000;
  t.num_features = static_cast<int32_t>(plan.feature_names.size());
  t.feature_names = plan.feature_names;
  t.theta.assign(plan.feature_names.size(), kNan);
  t.method = "adaptive";
  t.relevance_mode = "per_push";
  t.p_relevant.assign(plan.feature_names.size(), kNan);
  t.p_sequential.assign(plan.feature_names.size(), 0.5);
  out.send("THETA", t);
  t.feature_names.assign(plan.feature_names.size(), "no_such_feature");
  t.theta.assign(plan.feature_names.size(), 0.5);
  out.send("THETA", t);
  out.truncated("THETA", t);

  // TASK → planner, learner, estimator: a goal to go back to the start, made bad.
  phri::task_t task{};
  task.utime = status.utime;
  task.task_id = 1'000'000;
  task.name = "bad_publisher";
  task.goal_type = phri::task_t::GOAL_JOINTS;
  task.num_joints = status.num_joints;
  task.goal_joints = status.q;
  task.duration = 20.0;
  task.waypoint_spacing = 0.5;
  task.num_known = static_cast<int32_t>(plan.feature_names.size());
  task.known = plan.feature_names;
  task.initial_theta.assign(plan.feature_names.size(), 0.0);
  phri::task_t nan_goal = task;
  nan_goal.goal_joints[2] = kNan;
  out.send("TASK", nan_goal);
  phri::task_t six_joints = task;
  six_joints.num_joints = 6;
  six_joints.goal_joints.pop_back();
  out.send("TASK", six_joints);
  phri::task_t unknown_feature = task;
  unknown_feature.known.assign(task.known.size(), "no_such_feature");
  out.send("TASK", unknown_feature);
  phri::task_t no_goal_type = task;
  no_goal_type.goal_type = 7;
  out.send("TASK", no_goal_type);
  out.truncated("TASK", task);

  // HEARTBEAT and ESTOP → arm: only truncated (a valid ESTOP would rightly stop the arm).
  phri::heartbeat_t h{};
  h.utime = status.utime;
  h.name = "phri-planner";
  out.truncated("HEARTBEAT", h);
  phri::estop_t e{};
  e.utime = status.utime;
  e.engage = 1;
  e.source = "bad_publisher";
  e.reason = "truncated";
  out.truncated("ESTOP", e);

  std::printf("%d kinds of bad message, 3 of each\n", out.kinds());
  return 0;
}
