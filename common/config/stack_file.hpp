#pragma once
/// @file
/// Stack files (deploy/config/stack_*.yaml): which services run, on which host, with which
/// config and LCM URL, and how crashed ones are restarted. Read by phri-launch.
///
///   lcm_url: udpm://239.255.76.67:7667?ttl=0
///   restart: {initial_backoff: 0.5, max_backoff: 8, stable_after: 10, max_restarts: 20, stop_grace: 5}
///   services:
///     - {exec: phri-arm-sim, config: arm_sim.yaml, host: robot}   # host optional: every host

#include <string>
#include <vector>

#include <phri/launch/supervisor.hpp>
#include <phri/util/schema.hpp>

namespace phri {

struct StackService {
  std::string exec;    ///< executable name
  std::string config;  ///< resolved relative to the stack file
  std::string host;    ///< empty: runs on every host

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("exec", exec, required());
    v.require(!exec.empty() && exec.find('/') == std::string::npos, "exec", "must be an executable name, not a path");
    v.path("config", config, required());
    v("host", host);
  }
};

struct Stack {
  std::string source;
  std::string lcm_url;
  RestartPolicy restart;
  std::vector<StackService> services;

  template <class V>
  void visit(V& v) {
    v("lcm_url", lcm_url);
    v.section("restart", restart);
    v("services", services, schema::required());
  }
};

/// Loads a stack file with `overrides` ("key=value", ConfigDocument) merged in; throws
/// InputError naming the file and key.
Stack loadStack(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
