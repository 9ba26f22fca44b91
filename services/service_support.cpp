#include "service_support.hpp"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <phri/bus/lcm_arm.hpp>

namespace phri::service {

bool runOnIdleCpu() {
  sched_param idle{};
  idle.sched_priority = 0;
  // sched_setscheduler acts on one thread; the process may already have several (LCM, logging).
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (sched_setscheduler(tid, SCHED_IDLE, &idle) != 0) {
      spdlog::warn("cpu_priority idle: the kernel refused SCHED_IDLE for thread {} ({}); it and the threads it starts "
                   "run at normal priority", tid, std::strerror(errno));
      return false;
    }
  }
  if (ec) {
    spdlog::warn("cpu_priority idle: cannot list /proc/self/task ({}); running at normal priority", ec.message());
    return false;
  }
  return true;
}

DropLog::DropLog(std::function<void(const std::string&)> warn, Limits limits)
    : warn_(std::move(warn)), limits_(limits) {}

void DropLog::record(const std::string& channel, const std::string& verb, const std::string& reason,
                     Clock::time_point now) {
  Channel& c = channels_[channel];
  if (c.count > 0 && now - c.last_drop >= limits_.period) {  // a quiet period ends the episode
    summarize(channel, c);
    c.in_full = 0;
  }
  ++c.count;
  ++total_;
  c.last_drop = now;
  if (c.in_full < limits_.burst) {
    ++c.in_full;
    warn_(fmt::format("{} ({} so far on {}): {}", verb, c.count, channel, reason));
    return;
  }
  if (c.held++ == 0) c.held_since = now;
  c.verb = verb;
  c.last_reason = reason;
}

void DropLog::flush(Clock::time_point now) {
  for (auto& [name, c] : channels_) {
    if (c.held > 0 && now - c.held_since >= limits_.period) summarize(name, c);
  }
}

void DropLog::flushAll() {
  for (auto& [name, c] : channels_) summarize(name, c);
}

void DropLog::summarize(const std::string& name, Channel& c) {
  if (c.held == 0) return;
  warn_(fmt::format("{} more {} on {} ({} so far), the last: {}", c.held, c.verb, name, c.count, c.last_reason));
  c.held = 0;
}

ServiceLoop::ServiceLoop(lcm::LCM& lcm, std::string name, std::string heartbeat_channel, std::function<Status()> status)
    : lcm_(lcm),
      name_(std::move(name)),
      heartbeat_channel_(std::move(heartbeat_channel)),
      status_(std::move(status)),
      drops_([](const std::string& line) { spdlog::warn("{}", line); }) {}

void ServiceLoop::run(std::chrono::milliseconds timeout, const std::function<void()>& between) {
  while (!stopRequested()) {
    lcm_.handleTimeout(static_cast<int>(timeout.count()));
    if (between) between();
    tick();
  }
  finish();
}

void ServiceLoop::tick() {
  if (!heartbeat_.due()) return;
  publishHeartbeat(phri::heartbeat_t::STATE_RUNNING);
  drops_.flush(DropLog::Clock::now());
}

void ServiceLoop::finish() {
  drops_.flushAll();
  publishHeartbeat(phri::heartbeat_t::STATE_STOPPING);
}

void ServiceLoop::record(const std::string& channel, const std::string& verb, const std::string& reason) {
  drops_.record(channel, verb, reason, DropLog::Clock::now());
}

void ServiceLoop::publishHeartbeat(int8_t state) {
  const Status s = status_();
  const phri::heartbeat_t hb = lcmio::makeHeartbeat(s.utime, name_, state, s.last_seq, s.detail);
  lcm_.publish(heartbeat_channel_, &hb);
}

}  // namespace phri::service
