// Test helper for physical_loop.sh: stands in for the planner. Waits for ARM_STATUS, publishes
// the task's straight line as TRAJECTORY anchored at the arm's utime, sends the commander's
// HEARTBEAT at 1 Hz, sends ESTOP in the last second, and counts what comes back. Exits 0 only
// if the loop closed: statuses at the configured rate, the plan tracked, the person pushed, the
// monitor reported it, every service's heartbeat, and the arm latched the emergency stop.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <phri/bus/lcm_arm.hpp>
#include <phri/task/task_file.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s LCM_URL TASK.yaml SECONDS\n", argv[0]);
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) return 2;
  const phri::Task task = phri::loadTask(argv[2]);
  const double seconds = std::stod(argv[3]);
  struct Counts {
    int statuses = 0, tracking = 0, wrenches = 0, pushes = 0, starts = 0, ends = 0;
    std::map<std::string, int> heartbeats;
    int64_t first_utime = -1, plan_id = 7;
    int estopped = 0;  // statuses in MODE_ESTOP
    double max_force = 0.0;
  } n;
  struct Handler {
    Counts* n;
    void status(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* m) {
      ++n->statuses;
      if (n->first_utime < 0) n->first_utime = m->utime;
      if (m->mode == phri::arm_status_t::MODE_TRACKING && m->plan_id == n->plan_id) ++n->tracking;
      if (m->mode == phri::arm_status_t::MODE_ESTOP) ++n->estopped;
    }
    void wrench(const lcm::ReceiveBuffer*, const std::string&, const phri::human_wrench_t* m) {
      ++n->wrenches;
      const double f = std::sqrt(m->force[0] * m->force[0] + m->force[1] * m->force[1] + m->force[2] * m->force[2]);
      n->max_force = std::max(n->max_force, f);
    }
    void heartbeat(const lcm::ReceiveBuffer*, const std::string&, const phri::heartbeat_t* m) {
      if (m->state == phri::heartbeat_t::STATE_RUNNING) ++n->heartbeats[m->name];
    }
    void interaction(const lcm::ReceiveBuffer*, const std::string&, const phri::interaction_t* m) {
      if (m->plan_id != n->plan_id) return;
      if (m->phase == phri::interaction_t::PHASE_START) ++n->starts;
      if (m->phase == phri::interaction_t::PHASE_END) ++n->ends;
    }
  } handler{&n};
  bus.subscribe("ARM_STATUS", &Handler::status, &handler)->setQueueCapacity(1000);
  bus.subscribe("HUMAN_WRENCH", &Handler::wrench, &handler)->setQueueCapacity(1000);
  bus.subscribe("INTERACTION", &Handler::interaction, &handler)->setQueueCapacity(1000);
  bus.subscribe("HEARTBEAT", &Handler::heartbeat, &handler)->setQueueCapacity(1000);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  bool sent = false, stopped = false;
  double next_heartbeat = 0.0;
  while (elapsed() < seconds) {  // bounded by the wall clock
    bus.handleTimeout(20);
    // 0.7 s of stillness first: the monitor measures its bias, and the arm refuses plans for
    // its start guard (0.5 s after its first status).
    if (!sent && n.statuses > 70) {
      const phri::TimedPlan plan{n.plan_id, n.first_utime + 700'000, task.straightLine()};
      const phri::trajectory_t msg = phri::lcmio::toLcm(plan, n.first_utime);
      bus.publish("TRAJECTORY", &msg);
      sent = true;
    }
    if (!stopped && elapsed() > seconds - 1.0) {  // the last second: emergency stop
      phri::estop_t estop;
      estop.utime = 0;
      estop.source = "loop_commander";
      estop.engage = true;
      estop.reason = "test";
      bus.publish("ESTOP", &estop);
      stopped = true;
    }
    if (elapsed() >= next_heartbeat) {
      const auto hb = phri::lcmio::makeHeartbeat(0, "phri-planner", phri::heartbeat_t::STATE_RUNNING, -1, "test");
      bus.publish("HEARTBEAT", &hb);
      next_heartbeat += 1.0;
    }
  }
  std::printf("statuses %d (%.1f Hz), tracking %d, estop %d, wrenches %d (max %.1f N), interaction starts %d ends %d\n",
              n.statuses, n.statuses / seconds, n.tracking, n.estopped, n.wrenches, n.max_force, n.starts, n.ends);
  bool ok = n.statuses > 0.8 * 100 * seconds && n.tracking > 100 && n.max_force > 5.0 && n.starts >= 1 && n.ends >= 1 &&
            n.estopped > 50;
  for (const char* name : {"phri-arm-sim", "phri-torque-monitor", "phri-human-sim"}) {
    const int beats = n.heartbeats[name];  // 1 Hz each
    std::printf("heartbeats from %s: %d\n", name, beats);
    ok = ok && beats >= seconds - 2 && beats <= seconds + 2;
  }
  return ok ? 0 : 1;
}
