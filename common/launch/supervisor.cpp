#include <phri/launch/supervisor.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <thread>

namespace phri {

double restartDelay(const RestartPolicy& policy, int restarts) {
  return std::min(policy.max_backoff, policy.initial_backoff * std::pow(2.0, restarts));
}

Supervisor::Supervisor(std::vector<ServiceSpec> services, RestartPolicy policy, Log log)
    : policy_(policy), log_(std::move(log)) {
  for (auto& spec : services) {
    Child child;
    child.spec = std::move(spec);
    children_.push_back(std::move(child));
  }
}

Supervisor::~Supervisor() { stopAll(); }

void Supervisor::start(Child& child) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(child.spec.executable.c_str()));
  for (auto& a : child.spec.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: a terminal's Ctrl-C reaches the supervisor only
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "phri-launch: cannot start %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  child.pid = pid;
  child.started = Clock::now();
  log_("started " + child.spec.name + " (pid " + std::to_string(pid) + ")");
}

void Supervisor::reap() {
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    for (Child& child : children_) {
      if (child.pid != pid) continue;
      child.pid = -1;
      const std::string how = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                  : "exited with code " + std::to_string(WEXITSTATUS(status));
      const double ran = std::chrono::duration<double>(Clock::now() - child.started).count();
      if (ran >= policy_.stable_after) child.restarts = 0;
      if (child.restarts >= policy_.max_restarts) {
        child.given_up = true;
        log_(child.spec.name + " " + how + "; restarted " + std::to_string(child.restarts) + " times already: giving up");
        continue;
      }
      const double delay = restartDelay(policy_, child.restarts);
      child.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay));
      ++child.restarts;
      log_(child.spec.name + " " + how + " after " + std::to_string(ran).substr(0, 5) + " s; restarting in " +
           std::to_string(delay).substr(0, 4) + " s");
    }
  }
}

int Supervisor::run(const std::function<bool()>& stop, double run_for) {
  for (Child& child : children_) start(child);
  const Clock::time_point until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(run_for));
  while (!stop() && (run_for <= 0.0 || Clock::now() < until)) {
    reap();
    for (Child& child : children_) {
      if (child.pid < 0 && !child.given_up && Clock::now() >= child.restart_at) start(child);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stopAll();
  const bool failed = std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.given_up; });
  return failed ? 1 : 0;
}

void Supervisor::stopAll() {
  bool any = false;
  for (Child& child : children_) {
    if (child.pid > 0) {
      ::kill(child.pid, SIGTERM);
      any = true;
    }
  }
  if (!any) return;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(policy_.stop_grace));
  while (Clock::now() < deadline) {
    int status = 0;
    pid_t pid;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      for (Child& child : children_) {
        if (child.pid == pid) {
          child.pid = -1;
          log_("stopped " + child.spec.name);
        }
      }
    }
    if (std::none_of(children_.begin(), children_.end(), [](const Child& c) { return c.pid > 0; })) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Child& child : children_) {
    if (child.pid > 0) {
      log_(child.spec.name + " ignored SIGTERM for " + std::to_string(policy_.stop_grace) + " s: SIGKILL");
      ::kill(child.pid, SIGKILL);
      ::waitpid(child.pid, nullptr, 0);
      child.pid = -1;
    }
  }
}

}  // namespace phri
