// Test helper for estop.sh: stands in for the planner while `phri estop` latches and releases
// the arm's emergency stop from outside. Sends the task's straight line once the start guard is
// over, heartbeats at 1 Hz, and watches ARM_STATUS:
//   - engage: the status after the ESTOP message already shows MODE_ESTOP (the driver handles
//     messages every 1 ms control period; at most one status can be in flight); from then on the set point is frozen: the arm settles where
//     it was (drift printed) and a new plan sent while latched is refused (refused_plan_id);
//   - release: the arm goes to MODE_HOLDING (the old plan is not resumed) and does not move
//     until a new plan is accepted, which it then tracks.
// Exit 0 when all of that held; prints the figures.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <phri/bus/lcm_arm.hpp>
#include <phri/task/task_file.hpp>

namespace {

struct Probe {
  int statuses = 0;
  int64_t first_utime = -1;
  std::optional<int64_t> estop_msg_utime, release_msg_utime;
  // Wall clock (the sim's utime falls behind it when ticks are skipped under load).
  std::chrono::steady_clock::time_point estop_seen, latch_seen;
  int statuses_before_latch = 0;  // statuses received after the ESTOP message, before MODE_ESTOP
  std::optional<phri::arm_status_t> latched, released, last;
  bool tracked_first = false, tracked_after_release = false, refused_while_latched = false;
  bool moved_while_held = false;   // a released arm left its position before a new plan
  double latch_drift = 0.0;        // max |q - q at latch| while latched after 0.5 s
  double latched_speed = 0.0;      // max |q̇| while latched after 0.5 s
  int64_t latched_plan_probe = -1, resume_plan = -1;
  void status(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* m) {
    ++statuses;
    if (first_utime < 0) first_utime = m->utime;
    last = *m;
    if (m->mode == phri::arm_status_t::MODE_TRACKING && m->plan_id == 7) tracked_first = true;
    if (estop_msg_utime && !latched && m->mode != phri::arm_status_t::MODE_ESTOP) ++statuses_before_latch;
    if (m->mode == phri::arm_status_t::MODE_ESTOP) {
      if (!latched) {
        latched = *m;
        latch_seen = std::chrono::steady_clock::now();
      }
      if (m->utime - latched->utime > 500'000) {
        for (int j = 0; j < m->num_joints; ++j) {
          latch_drift = std::max(latch_drift, std::abs(m->q[j] - latched->q[j]));
          latched_speed = std::max(latched_speed, std::abs(m->dq[j]));
        }
      }
      if (latched_plan_probe >= 0 && m->refused_plan_id == latched_plan_probe) refused_while_latched = true;
    }
    if (latched && !released && m->mode != phri::arm_status_t::MODE_ESTOP) released = *m;
    if (released && resume_plan < 0) {
      for (int j = 0; j < m->num_joints; ++j) moved_while_held |= std::abs(m->q[j] - released->q[j]) > 2e-3;
      moved_while_held |= m->mode == phri::arm_status_t::MODE_TRACKING;
    }
    if (resume_plan >= 0 && m->mode == phri::arm_status_t::MODE_TRACKING && m->plan_id == resume_plan) {
      tracked_after_release = true;
    }
  }
  void estop(const lcm::ReceiveBuffer*, const std::string&, const phri::estop_t* m) {
    if (m->engage && !estop_msg_utime) {
      estop_msg_utime = m->utime;
      estop_seen = std::chrono::steady_clock::now();
    }
    if (!m->engage && !release_msg_utime) release_msg_utime = m->utime;
  }
};

phri::trajectory_t planFrom(const phri::arm_status_t& s, int64_t id, double dq0) {
  phri::Trajectory t;
  t.times = Eigen::Vector2d(0.0, 2.0);
  t.waypoints.resize(2, s.num_joints);
  for (int j = 0; j < s.num_joints; ++j) t.waypoints(0, j) = t.waypoints(1, j) = s.q[j];
  t.waypoints(1, 0) += dq0;
  return phri::lcmio::toLcm(phri::TimedPlan{id, s.utime, t}, s.utime);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s LCM_URL TASK.yaml SECONDS\n", argv[0]);
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) return 2;
  const phri::Task task = phri::loadTask(argv[2]);
  const double seconds = std::stod(argv[3]);
  Probe p;
  bus.subscribe("ARM_STATUS", &Probe::status, &p)->setQueueCapacity(1000);
  bus.subscribe("ESTOP", &Probe::estop, &p)->setQueueCapacity(100);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  bool sent = false;
  double next_heartbeat = 0.0, resume_at = -1.0;
  while (elapsed() < seconds) {  // bounded by the wall clock
    bus.handleTimeout(20);
    if (!sent && p.statuses > 70) {  // after the 0.5 s start guard
      const phri::trajectory_t msg = phri::lcmio::toLcm(phri::TimedPlan{7, p.last->utime, task.straightLine()}, p.last->utime);
      bus.publish("TRAJECTORY", &msg);
      sent = true;
    }
    if (p.latched && p.latched_plan_probe < 0 && p.last->utime - p.latched->utime > 300'000) {
      p.latched_plan_probe = 8;  // a new plan while latched: must be refused
      const phri::trajectory_t msg = planFrom(*p.last, 8, 0.1);
      bus.publish("TRAJECTORY", &msg);
    }
    if (p.released && resume_at < 0) resume_at = elapsed() + 1.0;  // held still for a second first
    if (resume_at > 0 && p.resume_plan < 0 && elapsed() > resume_at) {
      p.resume_plan = 9;
      const phri::trajectory_t msg = planFrom(*p.last, 9, 0.1);
      bus.publish("TRAJECTORY", &msg);
    }
    if (elapsed() >= next_heartbeat) {
      const auto hb = phri::lcmio::makeHeartbeat(0, "phri-planner", phri::heartbeat_t::STATE_RUNNING, -1, "test");
      bus.publish("HEARTBEAT", &hb);
      next_heartbeat += 1.0;
    }
  }
  const double latency = p.latched && p.estop_msg_utime ? 1e3 * std::chrono::duration<double>(p.latch_seen - p.estop_seen).count() : -1;
  std::printf("statuses %d; tracked plan 7 %d; ESTOP message to first MODE_ESTOP status %.1f ms wall, %d statuses "
              "between; drift while latched "
              "%.5f rad, max |dq| %.5f rad/s; plan 8 refused while latched %d; released to mode %d; moved before a new "
              "plan %d; tracked plan 9 after release %d\n",
              p.statuses, p.tracked_first, latency, p.statuses_before_latch, p.latch_drift, p.latched_speed, p.refused_while_latched,
              p.released ? p.released->mode : -1, p.moved_while_held, p.tracked_after_release);
  const bool ok = p.tracked_first && p.latched && latency >= 0 && p.statuses_before_latch <= 1 && p.latch_drift < 0.02 &&
                  p.latched_speed < 0.01 && p.refused_while_latched && p.released &&
                  p.released->mode == phri::arm_status_t::MODE_HOLDING && !p.moved_while_held && p.tracked_after_release;
  return ok ? 0 : 1;
}
