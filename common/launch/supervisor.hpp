#pragma once
/// @file
/// Starts a host's services as child processes, restarts a crashed one with exponential
/// backoff, forwards stop signals and stops them all cleanly. POSIX processes; no LCM.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <phri/util/schema.hpp>

namespace phri {

struct ServiceSpec {
  std::string name;               ///< e.g. "phri-planner"
  std::string executable;         ///< absolute path
  std::vector<std::string> args;  ///< after the executable
};

struct RestartPolicy {
  double initial_backoff = 0.5;   ///< s before the first restart
  double max_backoff = 8.0;       ///< s, the doubling stops here
  double stable_after = 10.0;     ///< s of running that resets the backoff
  int max_restarts = 20;          ///< per service; then it stays down and the supervisor says so
  double stop_grace = 5.0;        ///< s between SIGTERM and SIGKILL when stopping

  /// The keys of a stack file's `restart:` section (util/schema.hpp).
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("initial_backoff", initial_backoff, positive());
    v("max_backoff", max_backoff, positive());
    v.require(max_backoff >= initial_backoff, "max_backoff", "must be at least initial_backoff");
    v("stable_after", stable_after, nonNegative());
    v("max_restarts", max_restarts, nonNegative());
    v("stop_grace", stop_grace, positive());
  }
};

/// The delay before restart number `restarts` (0-based) of a service under `policy`.
double restartDelay(const RestartPolicy& policy, int restarts);

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  using Log = std::function<void(const std::string&)>;

  Supervisor(std::vector<ServiceSpec> services, RestartPolicy policy, Log log);
  ~Supervisor();

  /// Starts every service, then supervises until `stop()` is true or `run_for` seconds pass
  /// (0: no limit), then stops them all. Returns 0, or 1 if a service exhausted its restarts.
  int run(const std::function<bool()>& stop, double run_for);

  /// Number of restarts so far of service `index`.
  int restarts(size_t index) const { return children_.at(index).restarts; }

 private:
  struct Child {
    ServiceSpec spec;
    pid_t pid = -1;
    int restarts = 0;
    Clock::time_point started, restart_at;
    bool given_up = false;
  };
  void start(Child& child);
  void reap();
  void stopAll();

  std::vector<Child> children_;
  RestartPolicy policy_;
  Log log_;
};

}  // namespace phri
