// Test helper for inference_services.sh: plays the arm side toward phri-beta-estimator and
// phri-theta-learner. Publishes a plan and one push as the torque monitor would, then bad
// messages on every input channel, and checks what comes back.
//   inference_probe LCM_URL TASK.yaml learn   → exit 0 if a THETA with seq >= 1 arrives and
//                                               both services keep their heartbeats after the
//                                               bad messages; prints "theta SEQ VALUE".
//   inference_probe LCM_URL TASK.yaml listen  → prints the first THETA heard ("theta SEQ VALUE").
//   inference_probe LCM_URL TASK.yaml pushes  → publishes a plan and 6 varied pushes; exit 0
//                                               once all 6 were estimated (for replay tests).
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <cstdio>
#include <limits>
#include <set>
#include <string>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/task/task_file.hpp>

namespace {

struct Heard {
  int64_t theta_seq = -1;
  double theta = 0.0;
  int estimates = 0;
  std::set<std::string> alive;
  void onTheta(const lcm::ReceiveBuffer*, const std::string&, const phri::theta_t* m) {
    // Our own bad THETA comes back to us too: only well-formed ones count.
    if (m->seq > theta_seq && m->theta.size() == 1 && std::isfinite(m->theta[0])) {
      theta_seq = m->seq;
      theta = m->theta[0];
    }
  }
  void onEstimate(const lcm::ReceiveBuffer*, const std::string&, const phri::beta_estimate_t*) { ++estimates; }
  void onHeartbeat(const lcm::ReceiveBuffer*, const std::string&, const phri::heartbeat_t* m) { alive.insert(m->name); }
};

bool spin(lcm::LCM& bus, double seconds, const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    bus.handleTimeout(20);
    if (done()) return true;
  }
  return false;
}

/// Publishes the task's straight line as TRAJECTORY `plan_id`, anchored at `start_utime`.
phri::trajectory_t publishPlan(lcm::LCM& bus, const phri::Task& task, int64_t plan_id, int64_t start_utime) {
  phri::TimedPlan plan;
  plan.plan_id = plan_id;
  plan.start_utime = start_utime;
  plan.trajectory = task.straightLine();
  const phri::trajectory_t msg = phri::lcmio::toLcm(plan, start_utime);
  bus.publish("TRAJECTORY", &msg);
  return msg;
}

/// One push as the torque monitor reports it: start, peak and end samples 10 ms apart from
/// `utime`, the peak carrying `peak`, start and end `edge` × `peak`. Returns the end event.
phri::InteractionEvent publishPush(lcm::LCM& bus, int64_t plan_id, int64_t plan_start_utime, int64_t seq, int64_t utime,
                                   const Eigen::VectorXd& peak, double edge) {
  phri::InteractionEvent e;
  e.plan_id = plan_id;
  e.seq = seq;
  e.q = Eigen::VectorXd::Zero(peak.size());
  const phri::InteractionEvent::Phase phases[] = {phri::InteractionEvent::Phase::kStart,
                                                  phri::InteractionEvent::Phase::kOngoing,
                                                  phri::InteractionEvent::Phase::kEnd};
  for (int k = 0; k < 3; ++k) {
    e.utime = utime + 10'000 * k;
    e.trajectory_time = 1e-6 * static_cast<double>(e.utime - plan_start_utime);
    e.phase = phases[k];
    e.u_h = (k == 1 ? 1.0 : edge) * peak;
    const phri::interaction_t msg = phri::lcmio::toLcm(e);
    bus.publish("INTERACTION", &msg);
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s LCM_URL TASK.yaml learn|listen\n", argv[0]);
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) return 2;
  const phri::Task task = phri::loadTask(argv[2]);
  const std::string mode = argv[3];
  Heard heard;
  bus.subscribe("THETA", &Heard::onTheta, &heard);
  bus.subscribe("BETA_ESTIMATE", &Heard::onEstimate, &heard);
  bus.subscribe("HEARTBEAT", &Heard::onHeartbeat, &heard);
  if (!spin(bus, 10, [&] { return heard.alive.count("phri-theta-learner") && heard.alive.count("phri-beta-estimator"); })) {
    std::fprintf(stderr, "inference_probe: no heartbeat from both services\n");
    return 1;
  }
  if (mode == "pushes") {
    publishPlan(bus, task, 21, 2'000'000);
    spin(bus, 0.3, [] { return false; });
    const int pushes = 6;
    for (int p = 0; p < pushes; ++p) {
      Eigen::VectorXd u(7);
      for (int j = 0; j < 7; ++j) u[j] = std::sin(1.7 * (p + 1) * (j + 1)) * (j < 4 ? 5.0 : 1.0);
      publishPush(bus, 21, 2'000'000, p + 1, 3'000'000 + 2'000'000 * p, u, 0.4);
      spin(bus, 0.05, [] { return false; });
    }
    if (!spin(bus, 5, [&] { return heard.estimates >= pushes; })) {
      std::fprintf(stderr, "inference_probe: %d of %d pushes estimated\n", heard.estimates, pushes);
      return 1;
    }
    spin(bus, 0.5, [] { return false; });  // let the last THETA reach the logger
    return 0;
  }
  if (mode == "listen") {
    if (!spin(bus, 5, [&] { return heard.theta_seq >= 0; })) return 1;
    std::printf("theta %lld %.17g\n", static_cast<long long>(heard.theta_seq), heard.theta);
    return 0;
  }

  const phri::trajectory_t plan_msg = publishPlan(bus, task, 11, 1'000'000);
  spin(bus, 0.3, [] { return false; });
  const Eigen::VectorXd down = (Eigen::VectorXd(7) << 0.5, 6.0, -0.3, 5.0, -0.2, 1.0, -0.1).finished();
  const phri::InteractionEvent push = publishPush(bus, 11, 1'000'000, 1, 5'100'000, down, 0.5);
  if (!spin(bus, 5, [&] { return heard.theta_seq >= 1; })) {
    std::fprintf(stderr, "inference_probe: no THETA change after the push (%d estimates)\n", heard.estimates);
    return 1;
  }
  const int64_t learned_seq = heard.theta_seq;
  const double learned = heard.theta;

  // Bad messages on every input channel: NaN, wrong sizes, unknown plan, stale utime.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  phri::interaction_t bad_interaction = phri::lcmio::toLcm(push);
  bad_interaction.seq = 2;
  bad_interaction.utime = 9'000'000;
  bad_interaction.u_h[2] = nan;
  bus.publish("INTERACTION", &bad_interaction);
  bad_interaction = phri::lcmio::toLcm(push);
  bad_interaction.seq = 3;
  bad_interaction.num_joints = 6;
  bus.publish("INTERACTION", &bad_interaction);
  bad_interaction = phri::lcmio::toLcm(push);
  bad_interaction.seq = 4;
  bad_interaction.plan_id = 999;
  bad_interaction.utime = 9'100'000;
  bus.publish("INTERACTION", &bad_interaction);
  phri::trajectory_t bad_plan = plan_msg;
  bad_plan.plan_id = 12;
  bad_plan.waypoints[3][1] = nan;
  bus.publish("TRAJECTORY", &bad_plan);
  bad_plan = plan_msg;
  bad_plan.plan_id = 13;
  bad_plan.num_joints = 6;  // each row still holds 7, so the message encodes; it claims 6
  bus.publish("TRAJECTORY", &bad_plan);
  phri::beta_estimate_t bad_estimate;
  bad_estimate.utime = 1;
  bad_estimate.interaction_seq = 1000;
  bad_estimate.u_h_norm2 = nan;
  bad_estimate.num_features = 0;
  bad_estimate.num_joints = 0;
  bus.publish("BETA_ESTIMATE", &bad_estimate);
  phri::theta_t bad_theta;
  bad_theta.num_features = 1;
  bad_theta.seq = 1000;
  bad_theta.feature_names = {"table"};
  bad_theta.theta = {nan};
  bad_theta.method = "adaptive";
  bad_theta.relevance_mode = "per_push";
  bad_theta.p_relevant = {nan};
  bad_theta.p_sequential = {0.5};
  bus.publish("THETA", &bad_theta);

  heard.alive.clear();
  if (!spin(bus, 3, [&] { return heard.alive.count("phri-theta-learner") && heard.alive.count("phri-beta-estimator"); })) {
    std::fprintf(stderr, "inference_probe: a service stopped after the bad messages\n");
    return 1;
  }
  if (heard.theta_seq != learned_seq || heard.theta != learned) {
    std::fprintf(stderr, "inference_probe: a bad message changed θ̂\n");
    return 1;
  }
  std::printf("theta %lld %.17g\n", static_cast<long long>(heard.theta_seq), heard.theta);
  return 0;
}
