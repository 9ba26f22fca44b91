// Interaction-to-trajectory latency of a recorded run (issue: services). For each push the
// β-estimator estimated: from the ARM_STATUS sample that ended it (the sample that triggers the
// estimate) to the TRAJECTORY planned for the θ̂ it produced, with the share of each stage
// (monitor → estimator → learner → planner). All times are the logger's receive times, one
// clock: the sample is found in the log by its utime.
//   phri_latency_from_log RUN.lcmlog...   (logs of deploy/run-system.sh; pushes pooled)
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include <phri/arm_status_t.hpp>
#include <phri/beta_estimate_t.hpp>
#include <phri/interaction_t.hpp>
#include <phri/theta_t.hpp>
#include <phri/trajectory_t.hpp>

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RUN.lcmlog...\n", argv[0]);
    return 2;
  }
  std::vector<double> total, monitor, estimator, learner, planner;
  size_t ended = 0;
  for (int arg = 1; arg < argc; ++arg) {
  lcm::LogFile log(argv[arg], "r");
  if (!log.good()) {
    std::fprintf(stderr, "%s: cannot read LCM log\n", argv[arg]);
    return 2;
  }
  struct Push {
    int64_t end_utime = -1, end_seen = -1, estimate_seen = -1, theta_seen = -1, plan_seen = -1;
    int64_t theta_seq = -1;
  };
  std::map<int64_t, Push> pushes;        // by interaction seq
  std::map<int64_t, int64_t> theta_push; // θ̂ seq → interaction seq
  std::map<int64_t, int64_t> status_seen; // ARM_STATUS utime → logger receive time
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "ARM_STATUS") {
      phri::arm_status_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) status_seen[m.utime] = e->timestamp;
    } else if (e->channel == "INTERACTION") {
      phri::interaction_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0 && m.phase == phri::interaction_t::PHASE_END) {
        pushes[m.seq].end_utime = m.utime;
        pushes[m.seq].end_seen = e->timestamp;
      }
    } else if (e->channel == "BETA_ESTIMATE") {
      phri::beta_estimate_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0 && pushes.count(m.interaction_seq)) pushes[m.interaction_seq].estimate_seen = e->timestamp;
    } else if (e->channel == "THETA") {
      phri::theta_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0 && pushes.count(m.interaction_seq) && !theta_push.count(m.seq)) {
        theta_push[m.seq] = m.interaction_seq;
        pushes[m.interaction_seq].theta_seen = e->timestamp;
        pushes[m.interaction_seq].theta_seq = m.seq;
      }
    } else if (e->channel == "TRAJECTORY") {
      phri::trajectory_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0 && theta_push.count(m.theta_seq)) {
        Push& p = pushes[theta_push[m.theta_seq]];
        if (p.plan_seen < 0) p.plan_seen = e->timestamp;
      }
    }
  }
  ended += pushes.size();
  for (const auto& [seq, p] : pushes) {
    const auto sample = status_seen.find(p.end_utime);
    if (sample == status_seen.end() || p.estimate_seen < 0 || p.theta_seen < 0 || p.plan_seen < 0) continue;
    total.push_back(1e-3 * (p.plan_seen - sample->second));
    monitor.push_back(1e-3 * (p.end_seen - sample->second));
    estimator.push_back(1e-3 * (p.estimate_seen - p.end_seen));
    learner.push_back(1e-3 * (p.theta_seen - p.estimate_seen));
    planner.push_back(1e-3 * (p.plan_seen - p.theta_seen));
  }
  }
  std::printf("%zu pushes with a new plan (of %zu ended pushes, %d logs)\n", total.size(), ended, argc - 1);
  if (total.empty()) return 1;
  std::printf("%-32s %10s %10s\n", "stage", "p50 ms", "p99 ms");
  const auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("%-32s %10.2f %10.2f\n", name, percentile(v, 0.5), percentile(v, 0.99));
  };
  row("sample → INTERACTION (monitor)", monitor);
  row("→ BETA_ESTIMATE (estimator)", estimator);
  row("→ THETA (learner)", learner);
  row("→ TRAJECTORY (planner)", planner);
  row("total", total);
  return 0;
}
