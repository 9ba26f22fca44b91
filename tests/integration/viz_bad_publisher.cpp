// Test helper for viz_page.sh: publishes one malformed message of each kind phri-viz must
// refuse (bus/'s fromLcm, and the ARM_STATUS clock gate) on every channel it reads, after a
// genuine ARM_STATUS (to build them from). Prints the number sent, one line per channel.
//   viz_bad_publisher URL
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <thread>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>

namespace {

constexpr double kNan = std::nan("");

struct Genuine {
  std::optional<phri::arm_status_t> status;
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* m) { status = *m; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s URL\n", argv[0]);
    return 2;
  }
  lcm::LCM lcm(argv[1]);
  if (!lcm.good()) return 1;
  Genuine genuine;
  lcm.subscribe("ARM_STATUS", &Genuine::onStatus, &genuine);
  for (const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
       !genuine.status && std::chrono::steady_clock::now() < deadline;) {
    lcm.handleTimeout(100);
  }
  if (!genuine.status) {
    std::fprintf(stderr, "viz_bad_publisher: no ARM_STATUS within 20 s\n");
    return 1;
  }
  std::map<std::string, int> sent;
  const auto send = [&](const std::string& channel, const auto& message) {
    lcm.publish(channel, &message);
    ++sent[channel];
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  const phri::arm_status_t status = *genuine.status;
  phri::arm_status_t s = status;
  s.q[2] = kNan;
  send("ARM_STATUS", s);
  s = status;
  s.mode = 9;
  send("ARM_STATUS", s);
  s = status;
  s.utime += 3'600'000'000;  // an hour ahead: the clock gate
  send("ARM_STATUS", s);

  phri::TimedPlan plan;
  plan.plan_id = 1;
  plan.start_utime = status.utime;
  plan.trajectory = phri::Trajectory::straightLine(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Ones(7), 2.0, 0.5);
  phri::trajectory_t t = phri::lcmio::toLcm(plan, status.utime);
  t.waypoints[1][3] = kNan;
  send("TRAJECTORY", t);
  t = phri::lcmio::toLcm(plan, status.utime);
  t.times[2] = t.times[1];  // not increasing
  send("TRAJECTORY", t);

  phri::InteractionEvent e;
  e.utime = status.utime;
  e.seq = 1'000'000;
  e.u_h = Eigen::VectorXd::Constant(7, 5.0);
  e.q = Eigen::VectorXd::Zero(7);
  phri::interaction_t i = phri::lcmio::toLcm(e);
  i.u_h[0] = kNan;
  send("INTERACTION", i);
  i = phri::lcmio::toLcm(e);
  i.phase = 7;
  send("INTERACTION", i);

  phri::BetaReport report;
  report.utime = status.utime;
  report.interaction_seq = 1'000'000;
  phri::FeatureEstimate f;
  f.name = "table";
  f.beta = kNan;
  report.estimate.features.push_back(f);
  send("BETA_ESTIMATE", phri::lcmio::toLcm(report));

  phri::ThetaState theta;
  theta.utime = status.utime;
  theta.seq = 1'000'000;
  theta.features = {"table"};
  theta.theta = Eigen::VectorXd::Constant(1, kNan);
  theta.p_relevant = theta.p_sequential = Eigen::VectorXd::Constant(1, 0.5);
  send("THETA", phri::lcmio::toLcm(theta));
  phri::theta_t bad_theta = phri::lcmio::toLcm(theta);
  bad_theta.theta[0] = 1.0;
  bad_theta.p_sequential[0] = 1.5;
  send("THETA", bad_theta);

  phri::MisspecificationVerdict verdict;
  verdict.suggestion = "table";
  verdict.pushes = 1;
  verdict.candidate_evidence = {{"table", 0.8}};
  phri::misspecification_t m = phri::lcmio::toLcm(verdict, status.utime, 1'000'000);
  m.candidate_evidence[0] = kNan;
  send("MISSPECIFICATION", m);
  m = phri::lcmio::toLcm(verdict, status.utime, 1'000'000);
  m.candidate_names.push_back("table");  // LCM sends num_candidates entries: the arrays grow
  m.candidate_evidence.push_back(0.1);
  m.candidate_chance.push_back(1.0);
  m.num_candidates = 2;
  send("MISSPECIFICATION", m);

  phri::heartbeat_t h = phri::lcmio::makeHeartbeat(status.utime, "", phri::heartbeat_t::STATE_RUNNING, -1, "");
  send("HEARTBEAT", h);
  h.name = "phri-forged";
  h.state = 9;
  send("HEARTBEAT", h);

  for (const auto& [channel, count] : sent) std::printf("%s %d\n", channel.c_str(), count);
  return 0;
}
