#pragma once
/// @file
/// One direction of a network link with faults, for phri-lcm-bridge (services/lcm_bridge):
/// messages go in with the time they arrived and come out when due — dropped independently or
/// in periodic bursts of total loss, delayed, duplicated, reordered. All randomness comes from
/// one seeded generator, so a run's faults are the same every time. No LCM here: messages are a
/// channel name and bytes, times are seconds on any monotonic clock.

#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <phri/util/schema.hpp>

namespace phri {

/// What the link does to each message. Rates are probabilities per message; times in s.
struct LinkFaults {
  double drop = 0.0;            ///< P(lost), independently of every other message
  double burst_period = 0.0;    ///< s from one burst of total loss to the next (0: no bursts)
  double burst_duration = 0.0;  ///< s each burst lasts: every message arriving in it is lost
  double delay = 0.0;           ///< s added to every message
  double duplicate = 0.0;       ///< P(delivered twice; the copy `duplicate_gap` s after)
  double duplicate_gap = 0.005;
  double reorder = 0.0;         ///< P(held back `reorder_delay` s, so later messages overtake it)
  double reorder_delay = 0.05;

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("drop", drop, atLeast(0.0) & atMost(1.0));
    v("burst_period", burst_period, nonNegative());
    v("burst_duration", burst_duration, nonNegative());
    v("delay", delay, nonNegative());
    v("duplicate", duplicate, atLeast(0.0) & atMost(1.0));
    v("duplicate_gap", duplicate_gap, nonNegative());
    v("reorder", reorder, atLeast(0.0) & atMost(1.0));
    v("reorder_delay", reorder_delay, nonNegative());
    v.require(burst_period == 0.0 || burst_duration < burst_period, "burst_duration", "must be shorter than burst_period");
  }
};

class LossyLink {
 public:
  struct Message {
    std::string channel;
    std::vector<uint8_t> data;
  };
  struct Stats {
    int64_t received = 0;
    int64_t dropped = 0;        ///< independent loss
    int64_t burst_dropped = 0;  ///< lost in a burst
    int64_t duplicated = 0;
    int64_t reordered = 0;
    int64_t delivered = 0;      ///< copies handed out by due()
  };

  /// Bursts are timed from `start` (s): the first covers [start, start + burst_duration).
  LossyLink(LinkFaults faults, uint64_t seed, double start);

  enum class Fate { kDelivered, kLost, kLostInBurst };
  /// A message that arrived at `now`; schedules its copies (none if it is lost).
  Fate push(Message message, double now);
  /// The messages due by `now`, in the order they are due (arrival order among equal times).
  std::vector<Message> due(double now);
  /// When the next message is due (s); +∞ with nothing queued.
  double nextDue() const;
  /// True when a message arriving at `now` falls in a burst of total loss.
  bool inBurst(double now) const;

  const Stats& stats() const { return stats_; }
  const LinkFaults& faults() const { return faults_; }

 private:
  bool chance(double p);

  LinkFaults faults_;
  double start_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  // (due time, arrival number) → message: ordered by due time, then arrival.
  std::multimap<std::pair<double, int64_t>, Message> queue_;
  int64_t arrivals_ = 0;
  Stats stats_;
};

/// What a bridge publishes on one side comes back to its own subscription there (multicast
/// loops back): EchoFilter remembers each message it sent (by channel and bytes) so that copy
/// is not relayed back across — a message bridged A→B must not return B→A, or forever.
class EchoFilter {
 public:
  /// `ttl`: s after which a sent message that never came back is forgotten.
  explicit EchoFilter(double ttl = 2.0) : ttl_(ttl) {}
  void sent(const std::string& channel, const std::vector<uint8_t>& data, double now);
  /// True (and the entry used up) when this message is one this side sent.
  bool isEcho(const std::string& channel, const std::vector<uint8_t>& data, double now);
  size_t pending() const { return entries_.size(); }

 private:
  void expire(double now);
  double ttl_;
  double last_expiry_ = -std::numeric_limits<double>::infinity();
  std::multimap<std::pair<std::string, std::vector<uint8_t>>, double> entries_;  // → when sent
};

}  // namespace phri
