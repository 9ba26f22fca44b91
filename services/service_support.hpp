#pragma once
// What every phri service main shares: logging with timestamps and the service's name,
// SIGINT/SIGTERM to a flag, the wall clock in µs, the loop with its 1 Hz HEARTBEAT and its log
// of dropped messages (ServiceLoop, service_support.cpp), and the start-up (command line,
// config, LCM) with its exit codes.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <phri/util/error.hpp>
#include "command_line.hpp"

namespace phri::service {

inline std::atomic<bool>& stopRequested() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void handleSignal(int) { stopRequested().store(true); }

/// Named stderr logger as the default, and SIGINT/SIGTERM ask the loop to stop.
inline void setUp(const std::string& name) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e [%n] %^%l%$ %v");
  spdlog::set_default_logger(logger);
  struct sigaction action {};
  action.sa_handler = handleSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// Puts every thread of this process under SCHED_IDLE: it runs only on CPU time no other
/// runnable process wants. For services off the control loop (phri-viz) on a machine they share
/// with it. Threads started later inherit it. Returns false (errno's reason logged) if the
/// kernel refused; the service then runs at its normal priority.
bool runOnIdleCpu();

/// For tests only: PHRI_TEST_CLOCK_OFFSET (s, e.g. 0.5 or -0.5) shifts this process's wall clock,
/// as a host whose clock is off by that much (tests/integration/multi_host.sh runs the compute
/// host so; docs/hardware.md, "Clocks"). Read once; unset or unparsable: 0.
inline int64_t testClockOffsetUs() {
  static const int64_t offset = [] {
    const char* text = std::getenv("PHRI_TEST_CLOCK_OFFSET");
    char* end = nullptr;
    const double seconds = text ? std::strtod(text, &end) : 0.0;
    return (text && end != text && std::isfinite(seconds)) ? static_cast<int64_t>(std::llround(1e6 * seconds)) : int64_t{0};
  }();
  return offset;
}

inline int64_t wallUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count() +
         testClockOffsetUs();
}

/// `utime`, or the wall clock before the service has a time of its own (no message yet).
inline int64_t utimeOrWall(int64_t utime) { return utime ? utime : wallUtime(); }

/// True once per `period` of wall time (liveness is a wall-clock matter even in lockstep).
class Every {
 public:
  explicit Every(std::chrono::milliseconds period) : period_(period), next_(std::chrono::steady_clock::now()) {}
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return false;
    next_ = now + period_;
    return true;
  }

 private:
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point next_;
};

/// A service's whole main: `--config FILE` (required), `--set KEY=VALUE` (repeatable) and
/// `--lcm-url URL` plus whatever `add_options` adds, the logger, the config from
/// `load(path, overrides)`, then `run(config, lcm)`. `adjust` applies the added options to the
/// config. Exit codes: run's; 2 for a bad command line, config or override (one line naming the
/// input); 1 when LCM cannot be opened.
template <typename Config>
int serviceMain(int argc, char** argv, const std::string& name, const std::string& description,
                const std::string& default_config,
                const std::function<Config(const std::string&, const std::vector<std::string>&)>& load,
                const std::function<int(Config&, lcm::LCM&)>& run,
                const std::function<void(CLI::App&)>& add_options = {},
                const std::function<void(Config&)>& adjust = {}) {
  CLI::App app{name + ": " + description};
  std::string config_path, lcm_url;
  std::vector<std::string> overrides;
  app.add_option("--config", config_path, "YAML config (" + default_config + ")")->required();
  app.add_option("--set", overrides, "KEY=VALUE over the config's key (dotted KEY for a nested section, VALUE as YAML); repeatable")
      ->allow_extra_args(false);
  app.add_option("--lcm-url", lcm_url, "LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0 (default: LCM's)");
  if (add_options) add_options(app);
  if (const auto exit_code = cli::parseCommandLine(app, argc, argv, name)) return *exit_code;
  setUp(name);
  if (const int64_t offset = testClockOffsetUs()) {
    spdlog::warn("wall clock shifted by {:+.3f} s (PHRI_TEST_CLOCK_OFFSET, for tests only)", 1e-6 * static_cast<double>(offset));
  }
  try {
    Config config = load(config_path, overrides);
    if (adjust) adjust(config);
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) {
      spdlog::error("{}: cannot open LCM", lcm_url.empty() ? "default LCM URL" : lcm_url);
      return 1;
    }
    return run(config, lcm);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {  // a runtime failure: 1 and a line, not an abort
    spdlog::error("{}", e.what());
    return 1;
  }
}

/// The drop-log policy of every service (docs/services.md), per channel: the first `burst`
/// drops of an episode are logged in full with the channel's count so far; after that one
/// summary line per `period` while drops go on, with their number and the last reason. An
/// episode ends after a `period` without drops, so a new fault after a quiet spell is logged
/// in full again, while a flood (a broken driver at 100 Hz) costs one line per period.
class DropLog {
 public:
  using Clock = std::chrono::steady_clock;
  struct Limits {
    int burst = 20;
    Clock::duration period = std::chrono::seconds(10);
  };
  explicit DropLog(std::function<void(const std::string&)> warn, Limits limits);
  explicit DropLog(std::function<void(const std::string&)> warn) : DropLog(std::move(warn), Limits{}) {}

  /// One message on `channel` not acted on; `verb` says how ("dropped", "rejected").
  void record(const std::string& channel, const std::string& verb, const std::string& reason, Clock::time_point now);
  /// The summaries whose period has passed.
  void flush(Clock::time_point now);
  /// Every pending summary (at stop).
  void flushAll();
  int64_t total() const { return total_; }

 private:
  struct Channel {
    int64_t count = 0;
    int in_full = 0;  // lines logged in full this episode
    int64_t held = 0;  // drops since the last line, for the next summary
    Clock::time_point last_drop, held_since;
    std::string verb, last_reason;
  };
  void summarize(const std::string& name, Channel& c);

  std::function<void(const std::string&)> warn_;
  Limits limits_;
  std::map<std::string, Channel> channels_;
  int64_t total_ = 0;
};

/// The part of a service's run every service shares: handling LCM until a stop is requested,
/// HEARTBEAT at 1 Hz (RUNNING, then STOPPING) and the DropLog of what its handlers drop.
class ServiceLoop {
 public:
  /// What a heartbeat reports; `status` is asked at each one.
  struct Status {
    int64_t utime = 0;
    int64_t last_seq = -1;
    std::string detail;
  };
  ServiceLoop(lcm::LCM& lcm, std::string name, std::string heartbeat_channel, std::function<Status()> status);

  /// Handles LCM, waiting up to `timeout` each time, then `between` and the heartbeat, until
  /// a stop is requested; then finish().
  void run(std::chrono::milliseconds timeout, const std::function<void()>& between = {});
  /// For a loop of the service's own (the simulator's physics): the heartbeat and the drop
  /// summaries when due.
  void tick();
  /// The drops' pending summaries and the STOPPING heartbeat.
  void finish();

  void drop(const std::string& channel, const std::string& reason) { record(channel, "dropped", reason); }
  /// A message refused after reading it (a plan the arm will not track).
  void reject(const std::string& channel, const std::string& reason) { record(channel, "rejected", reason); }
  int64_t dropped() const { return drops_.total(); }

 private:
  void record(const std::string& channel, const std::string& verb, const std::string& reason);
  void publishHeartbeat(int8_t state);

  lcm::LCM& lcm_;
  std::string name_, heartbeat_channel_;
  std::function<Status()> status_;
  Every heartbeat_{std::chrono::milliseconds(1000)};
  DropLog drops_;
};

}  // namespace phri::service
