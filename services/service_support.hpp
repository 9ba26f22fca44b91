#pragma once
// What every phri service main shares: logging with timestamps and the service's name,
// SIGINT/SIGTERM to a flag, the wall clock in µs, a 1 Hz heartbeat timer, and the start-up
// (command line, config, LCM) with its exit codes.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <functional>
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

inline int64_t wallUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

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
  }
}

}  // namespace phri::service
