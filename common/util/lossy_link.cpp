#include <phri/util/lossy_link.hpp>

#include <cmath>
#include <limits>

namespace phri {

LossyLink::LossyLink(LinkFaults faults, uint64_t seed, double start) : faults_(faults), start_(start), rng_(seed) {}

bool LossyLink::chance(double p) {
  // Every message draws the same number of variates whatever the rates, so changing one rate
  // does not reshuffle the others' outcomes.
  return uniform_(rng_) < p;
}

bool LossyLink::inBurst(double now) const {
  if (faults_.burst_period <= 0.0 || faults_.burst_duration <= 0.0 || now < start_) return false;
  return std::fmod(now - start_, faults_.burst_period) < faults_.burst_duration;
}

LossyLink::Fate LossyLink::push(Message message, double now) {
  ++stats_.received;
  const bool lost = chance(faults_.drop);
  const bool twice = chance(faults_.duplicate);
  const bool late = chance(faults_.reorder);
  if (inBurst(now)) {
    ++stats_.burst_dropped;
    return Fate::kLostInBurst;
  }
  if (lost) {
    ++stats_.dropped;
    return Fate::kLost;
  }
  const double at = now + faults_.delay + (late ? faults_.reorder_delay : 0.0);
  if (late) ++stats_.reordered;
  if (twice) {
    ++stats_.duplicated;
    queue_.emplace(std::make_pair(at + faults_.duplicate_gap, arrivals_++), message);
  }
  queue_.emplace(std::make_pair(at, arrivals_++), std::move(message));
  return Fate::kDelivered;
}

std::vector<LossyLink::Message> LossyLink::due(double now) {
  std::vector<Message> out;
  while (!queue_.empty() && queue_.begin()->first.first <= now) {
    out.push_back(std::move(queue_.begin()->second));
    queue_.erase(queue_.begin());
  }
  stats_.delivered += static_cast<int64_t>(out.size());
  return out;
}

double LossyLink::nextDue() const {
  return queue_.empty() ? std::numeric_limits<double>::infinity() : queue_.begin()->first.first;
}

void EchoFilter::expire(double now) {
  if (now - last_expiry_ < ttl_ / 4) return;  // a sweep now and then: echoes come back in ms
  last_expiry_ = now;
  for (auto it = entries_.begin(); it != entries_.end();) {
    it = now - it->second > ttl_ ? entries_.erase(it) : std::next(it);
  }
}

void EchoFilter::sent(const std::string& channel, const std::vector<uint8_t>& data, double now) {
  entries_.emplace(std::make_pair(channel, data), now);
}

bool EchoFilter::isEcho(const std::string& channel, const std::vector<uint8_t>& data, double now) {
  expire(now);
  const auto it = entries_.find(std::make_pair(channel, data));
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

}  // namespace phri
