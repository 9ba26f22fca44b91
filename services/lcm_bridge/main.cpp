// phri-lcm-bridge: relays chosen channels between two LCM URLs (two networks, or two buses on
// one machine), each direction with the faults its config names (phri::LossyLink: independent
// or burst loss, delay, duplicates, reordering; seeded). Logic: phri::LossyLink, phri::EchoFilter;
// this file wires the two LCMs, the config and the command line.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <regex>

#include <phri/config/bridge_config.hpp>
#include <phri/util/lossy_link.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-lcm-bridge";

double monotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// One direction: what `from` hears on the chosen channels goes through `link` to `to`.
class Relay {
 public:
  Relay(std::string name, lcm::LCM& from, lcm::LCM& to, const BridgeDirection& config, uint64_t seed, double start,
        EchoFilter& from_echoes, EchoFilter& to_echoes)
      : name_(std::move(name)),
        to_(to),
        link_(config.faults, seed, start),
        clean_({}, seed, start),
        from_echoes_(from_echoes),
        to_echoes_(to_echoes) {
    for (const std::string& pattern : config.faults_on) faults_on_.emplace_back(pattern);
    for (const std::string& pattern : config.log_lost) log_lost_.emplace_back(pattern);
    for (const std::string& pattern : config.channels) {
      from.subscribe(pattern, &Relay::onMessage, this)->setQueueCapacity(10000);
    }
  }

  void flush(double now) {
    for (LossyLink* link : {&link_, &clean_}) {
      for (LossyLink::Message& m : link->due(now)) {
        to_echoes_.sent(m.channel, m.data, now);
        to_.publish(m.channel, m.data.data(), static_cast<unsigned>(m.data.size()));
      }
    }
  }
  double nextDue() const { return std::min(link_.nextDue(), clean_.nextDue()); }

  void logStats() const {
    const auto& s = link_.stats();
    spdlog::info("{}: {} untouched; with faults {} received, {} delivered, {} lost ({} independently, {} in bursts), "
                 "{} duplicated, {} reordered",
                 name_, clean_.stats().received, s.received, s.delivered, s.dropped + s.burst_dropped, s.dropped,
                 s.burst_dropped, s.duplicated, s.reordered);
  }

 private:
  void onMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const double now = monotonicSeconds();
    const auto* bytes = static_cast<const uint8_t*>(buffer->data);
    std::vector<uint8_t> data(bytes, bytes + buffer->data_size);
    // Our own publication on this side, looped back by multicast: it has already crossed.
    if (from_echoes_.isEcho(channel, data, now)) return;
    const size_t size = data.size();
    const bool faulty = faults_on_.empty() || std::any_of(faults_on_.begin(), faults_on_.end(), [&](const std::regex& r) {
                          return std::regex_match(channel, r);
                        });
    if (!faulty) {
      clean_.push({channel, std::move(data)}, now);
      return;
    }
    const LossyLink::Fate fate = link_.push({channel, std::move(data)}, now);
    if (fate == LossyLink::Fate::kDelivered) return;
    for (const std::regex& pattern : log_lost_) {
      if (std::regex_match(channel, pattern)) {
        spdlog::info("{}: lost a {} message ({} bytes, {})", name_, channel, size,
                     fate == LossyLink::Fate::kLost ? "independent loss" : "in a burst");
        break;
      }
    }
  }

  std::string name_;
  lcm::LCM& to_;
  LossyLink link_;   // the channels the faults apply to
  LossyLink clean_;  // the others: no faults, the same queue discipline
  std::vector<std::regex> faults_on_;
  EchoFilter& from_echoes_;
  EchoFilter& to_echoes_;
  std::vector<std::regex> log_lost_;
};

std::string describe(const BridgeDirection& d) {
  const LinkFaults& f = d.faults;
  return fmt::format("channels [{}], faults on [{}]: drop {}, bursts {} s every {} s, delay {} s, duplicate {}, reorder {} (by {} s)",
                     fmt::join(d.channels, ", "), d.faults_on.empty() ? "all" : fmt::format("{}", fmt::join(d.faults_on, ", ")), f.drop, f.burst_duration, f.burst_period, f.delay, f.duplicate, f.reorder,
                     f.reorder_delay);
}

int run(const BridgeServiceConfig& config) {
  if (config.local_url == config.remote_url) {
    spdlog::error("{}: local_url and remote_url are the same bus ({}): nothing to bridge", config.source, config.local_url);
    return 2;
  }
  lcm::LCM local(config.local_url), remote(config.remote_url);
  for (const auto& [lcm, url] : {std::pair<lcm::LCM*, std::string>{&local, config.local_url}, {&remote, config.remote_url}}) {
    if (!lcm->good()) {
      spdlog::error("{}: cannot open LCM", url.empty() ? "default LCM URL" : url);
      return 1;
    }
  }
  const double start = monotonicSeconds();
  EchoFilter local_echoes, remote_echoes;
  Relay to_remote("to remote", local, remote, config.to_remote, config.seed, start, local_echoes, remote_echoes);
  Relay to_local("to local", remote, local, config.to_local, config.seed + 1, start, remote_echoes, local_echoes);
  spdlog::info("bridging {} ⇄ {}, seed {}", config.local_url, config.remote_url, config.seed);
  spdlog::info("to remote: {}", describe(config.to_remote));
  spdlog::info("to local: {}", describe(config.to_local));
  std::optional<service::Every> stats;
  if (config.stats_period > 0) stats.emplace(std::chrono::milliseconds(static_cast<int64_t>(1000 * config.stats_period)));
  pollfd fds[2] = {{local.getFileno(), POLLIN, 0}, {remote.getFileno(), POLLIN, 0}};
  while (!service::stopRequested()) {
    const double now = monotonicSeconds();
    to_remote.flush(now);
    to_local.flush(now);
    // Wake for the next message due, at most 50 ms later (to see a stop request).
    const double wait = std::min({to_remote.nextDue() - now, to_local.nextDue() - now, 0.05});
    const int timeout_ms = std::max(0, static_cast<int>(std::ceil(1000 * wait)));
    if (::poll(fds, 2, timeout_ms) > 0) {
      if (fds[0].revents & POLLIN) local.handleTimeout(0);
      if (fds[1].revents & POLLIN) remote.handleTimeout(0);
    }
    if (stats && stats->due()) {
      to_remote.logStats();
      to_local.logStats();
    }
  }
  to_remote.logStats();
  to_local.logStats();
  return 0;
}

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  CLI::App app{std::string(phri::kName) +
               ": relays LCM channels between two URLs, with configured loss, delay, duplicates and reordering"};
  std::string config_path, local_url, remote_url;
  std::vector<std::string> overrides;
  app.add_option("--config", config_path, "YAML config (deploy/config/lcm_bridge.yaml)")->required();
  app.add_option("--set", overrides, "KEY=VALUE over the config's key (dotted KEY for a nested section, VALUE as YAML); repeatable")
      ->allow_extra_args(false);
  app.add_option("--lcm-url", local_url, "the local side's LCM URL (overrides local_url)");
  app.add_option("--remote-url", remote_url, "the remote side's LCM URL (overrides remote_url)");
  if (const auto exit_code = phri::cli::parseCommandLine(app, argc, argv, phri::kName)) return *exit_code;
  phri::service::setUp(phri::kName);
  try {
    phri::BridgeServiceConfig config = phri::loadBridgeServiceConfig(config_path, overrides);
    if (!local_url.empty()) config.local_url = local_url;
    if (!remote_url.empty()) config.remote_url = remote_url;
    return phri::run(config);
  } catch (const phri::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
