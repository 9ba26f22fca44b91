// phri-launch: starts the services a stack file names for this host, restarts crashed ones
// with backoff, forwards SIGINT/SIGTERM and stops them all cleanly; or writes systemd units.
// --set KEY=VALUE overrides the stack file; --set SERVICE:KEY=VALUE is that service's --set.
#include <CLI/CLI.hpp>

#include "command_line.hpp"
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <vector>

#include <phri/config/stack_file.hpp>
#include <yaml-cpp/yaml.h>

#include <phri/util/error.hpp>

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

/// Where the service executables are: --bin-dir, else beside phri-launch (installed), else the
/// build tree's services/ directory.
std::string findExecutable(const std::string& name, const std::string& bin_dir) {
  namespace fs = std::filesystem;
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  std::vector<fs::path> dirs;
  if (!bin_dir.empty()) dirs.push_back(bin_dir);
  dirs.push_back(self);
  dirs.push_back(self / ".." / ".." / "services");
  for (const auto& dir : dirs) {
    const fs::path candidate = dir / name;
    if (fs::exists(candidate)) return fs::canonical(candidate).string();
  }
  throw phri::InputError(name, "executable not found (looked in --bin-dir, beside phri-launch and in the build tree)");
}

/// What the units need beyond the stack file: the service user and, when given, the network
/// interface the multicast route goes on.
struct SystemdOptions {
  std::string user = "phri";
  std::string multicast_dev;
};

/// True when `config` (a service's YAML file) has a top-level `state_file` key: that service
/// keeps state, which in a unit goes into its StateDirectory instead of beside the config.
bool keepsState(const std::vector<std::string>& args) {
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--set" && args[i + 1].rfind("state_file=", 0) == 0) return false;  // set explicitly
  }
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] != "--config") continue;
    try {
      return static_cast<bool>(YAML::LoadFile(args[i + 1])["state_file"]);
    } catch (const YAML::Exception&) {
      return false;  // the service itself reports a bad config, with its own exit code 2
    }
  }
  return false;
}

void writeSystemdUnits(const phri::Stack& stack, const std::vector<phri::ServiceSpec>& specs, const std::string& dir,
                       const std::string& host, const SystemdOptions& options) {
  std::filesystem::create_directories(dir);
  const std::string target = "phri-" + (host.empty() ? std::string("stack") : host) + ".target";
  const std::string route = "phri-multicast-route.service";
  std::ofstream(dir + "/" + target) << "[Unit]\nDescription=phri services (" << stack.source << ")\n"
                                    << "Wants=network-online.target\nAfter=network-online.target\n\n"
                                    << "[Install]\nWantedBy=multi-user.target\n";
  if (!options.multicast_dev.empty()) {
    // LCM is UDP multicast: without a route for 224.0.0.0/4 on the link to the other host the
    // services only hear themselves (docs/hardware.md).
    std::ofstream(dir + "/" + route) << "[Unit]\nDescription=multicast route for phri's LCM on " << options.multicast_dev
                                     << "\nWants=network-online.target\nAfter=network-online.target\n\n"
                                     << "[Service]\nType=oneshot\nRemainAfterExit=yes\n"
                                     << "ExecStart=/sbin/ip route replace 224.0.0.0/4 dev " << options.multicast_dev
                                     << "\n\n[Install]\nWantedBy=" << target << "\n";
    std::cout << dir << "/" << route << "\n";
  }
  for (const auto& spec : specs) {
    std::ofstream unit(dir + "/" + spec.name + ".service");
    unit << "[Unit]\nDescription=" << spec.name << " (phri)\nPartOf=" << target
         << "\nWants=network-online.target\nAfter=network-online.target\n";
    if (!options.multicast_dev.empty()) unit << "Requires=" << route << "\nAfter=" << route << "\n";
    // State and working directory /var/lib/phri (created for the user by systemd), so state
    // files never land in / or in a read-only config directory.
    unit << "\n[Service]\nUser=" << options.user << "\nStateDirectory=phri\nWorkingDirectory=%S/phri\nExecStart="
         << spec.executable;
    for (size_t i = 0; i < spec.args.size(); ++i) {
      // The unit runs in its WorkingDirectory: a config path relative to where phri-launch ran
      // would name nothing there.
      const bool config = i > 0 && spec.args[i - 1] == "--config";
      unit << " '" << (config ? std::filesystem::absolute(spec.args[i]).lexically_normal().string() : spec.args[i]) << "'";
    }
    if (keepsState(spec.args)) unit << " '--set' 'state_file=%S/phri/" << spec.name << "-state.json'";
    // Exit code 2 is a bad config or command line: restarting cannot fix it.
    unit << "\nRestart=on-failure\nRestartPreventExitStatus=2\nRestartSec=" << stack.restart.initial_backoff
         << "\nKillSignal=SIGTERM\nTimeoutStopSec=" << stack.restart.stop_grace << "\n\n[Install]\nWantedBy=" << target
         << "\n";
    std::cout << dir << "/" << spec.name << ".service\n";
  }
  std::cout << dir << "/" << target << "\n";
}

/// Splits --set values into the stack file's overrides and, per service, theirs
/// ("phri-planner:state_file=x": keys have no ':', so the first one before '=' names a service).
std::map<std::string, std::vector<std::string>> serviceOverrides(const std::vector<std::string>& sets,
                                                                 std::vector<std::string>& stack_sets) {
  std::map<std::string, std::vector<std::string>> by_service;
  for (const std::string& set : sets) {
    const size_t colon = set.find(':');
    if (colon == std::string::npos || colon > set.find('=')) {
      stack_sets.push_back(set);
    } else {
      by_service[set.substr(0, colon)].push_back(set.substr(colon + 1));
    }
  }
  return by_service;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phri-launch: runs a host's phri services and keeps them running"};
  std::string stack_path, host, lcm_url, bin_dir, systemd_dir;
  double run_for = 0.0;
  std::vector<std::string> sets;
  app.add_option("--stack", stack_path, "stack YAML (deploy/config/stack_sim.yaml)")->required();
  app.add_option("--set", sets, "KEY=VALUE over the stack file, or SERVICE:KEY=VALUE passed to that service's --set; repeatable")
      ->allow_extra_args(false);
  app.add_option("--host", host, "run only the services for this host (and those without a host)");
  app.add_option("--lcm-url", lcm_url, "override the stack's LCM URL");
  app.add_option("--bin-dir", bin_dir, "directory of the service executables");
  app.add_option("--run-for", run_for, "stop everything after this many seconds (0: until a signal)");
  app.add_option("--systemd", systemd_dir, "write systemd units into this directory instead of running");
  SystemdOptions systemd;
  app.add_option("--service-user", systemd.user, "--systemd: the user the services run as (default phri)");
  app.add_option("--multicast-dev", systemd.multicast_dev,
                 "--systemd: the network interface to route multicast (224.0.0.0/4) on, by a oneshot unit");
  if (const auto exit_code = phri::cli::parseCommandLine(app, argc, argv, "phri-launch")) return *exit_code;
  spdlog::set_default_logger(spdlog::stderr_color_mt("phri-launch"));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e [%n] %^%l%$ %v");
  try {
    std::vector<std::string> stack_sets;
    const auto service_sets = serviceOverrides(sets, stack_sets);
    const phri::Stack stack = phri::loadStack(stack_path, stack_sets);
    for (const auto& [name, values] : service_sets) {
      const bool named = std::any_of(stack.services.begin(), stack.services.end(), [&](const auto& s) { return s.exec == name; });
      if (!named) throw phri::InputError("--set " + name + ":" + values.front(), "the stack runs no service '" + name + "'");
      for (const auto& value : values) {
        if (value.find('=') == std::string::npos) throw phri::InputError("--set " + name + ":" + value, "expected SERVICE:KEY=VALUE");
      }
    }
    const std::string url = lcm_url.empty() ? stack.lcm_url : lcm_url;
    std::vector<phri::ServiceSpec> specs;
    for (const auto& s : stack.services) {
      if (!host.empty() && !s.host.empty() && s.host != host) continue;
      phri::ServiceSpec spec{s.exec, findExecutable(s.exec, bin_dir), {"--config", s.config}};
      if (!url.empty()) spec.args.insert(spec.args.end(), {"--lcm-url", url});
      if (const auto it = service_sets.find(s.exec); it != service_sets.end()) {
        for (const auto& value : it->second) spec.args.insert(spec.args.end(), {"--set", value});
      }
      specs.push_back(spec);
    }
    if (specs.empty()) throw phri::InputError(stack_path, "names no service for host '" + host + "'");
    if (!systemd_dir.empty()) {
      writeSystemdUnits(stack, specs, systemd_dir, host, systemd);
      return 0;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    phri::Supervisor supervisor(specs, stack.restart, [](const std::string& line) { spdlog::info("{}", line); });
    return supervisor.run([] { return g_stop.load(); }, run_for);
  } catch (const phri::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {  // a runtime failure (e.g. a unit file not written): 1, not an abort
    spdlog::error("{}", e.what());
    return 1;
  }
}
