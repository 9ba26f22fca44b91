#pragma once
/// @file
/// Config file of phri-lcm-bridge (deploy/config/lcm_bridge.yaml): the two LCM URLs it joins,
/// which channels cross in each direction and the faults each direction adds (LossyLink).
/// Errors name the file and key.

#include <cstdint>
#include <string>
#include <vector>

#include <phri/util/lossy_link.hpp>
#include <phri/util/schema.hpp>

namespace phri {

/// One direction of the bridge.
struct BridgeDirection {
  /// LCM channel regular expressions (whole names, as lcm subscribe takes them) relayed this way.
  std::vector<std::string> channels{".*"};
  /// Regular expressions: the channels the faults apply to (empty: every channel relayed);
  /// the others cross untouched.
  std::vector<std::string> faults_on;
  /// Regular expressions: every message lost on a matching channel is logged (one line each),
  /// to see which commands a lossy link cost.
  std::vector<std::string> log_lost;
  LinkFaults faults;

  template <class V>
  void visit(V& v) {
    v("channels", channels);
    v("faults_on", faults_on);
    v("log_lost", log_lost);
    faults.visit(v);
  }
};

struct BridgeServiceConfig {
  std::string source;
  std::string local_url;   ///< `local_url:` side A (--lcm-url overrides it; empty: LCM's default)
  std::string remote_url;  ///< `remote_url:` side B (--remote-url overrides it)
  uint64_t seed = 1;       ///< the faults' generator; the two directions draw from seed and seed + 1
  BridgeDirection to_remote, to_local;
  double stats_period = 10.0;  ///< s between the log lines counting what each direction did (0: at stop only)

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("local_url", local_url);
    v("remote_url", remote_url);
    v("seed", seed);
    v.section("to_remote", to_remote);
    v.section("to_local", to_local);
    v("stats_period", stats_period, nonNegative());
  }
};

/// `overrides`: "key=value" merged into the file first (ConfigDocument).
BridgeServiceConfig loadBridgeServiceConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
