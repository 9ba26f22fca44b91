// The driver's gate for signed commands (common/bus/command_auth.hpp) against what anyone on
// the bus can send: a command_auth_t datagram on <CHANNEL>_AUTH (decoded as lcm-cpp does) and
// the bytes of a command, checked at a driver time the input chooses. Then the same command
// signed with the key: it must be accepted exactly once (a second check is a replay), whatever
// its utime, counter and bytes; a violation aborts (a finding).
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <phri/bus/command_auth.hpp>
#include "fuzz_support.hpp"

namespace {

const std::vector<uint8_t>& key() {
  static const std::vector<uint8_t> k(32, 0x5a);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider input(data, size);
  const double max_age = input.ConsumeFloatingPointInRange<double>(0.0, 1e4);
  const int64_t now = input.ConsumeIntegral<int64_t>();
  const std::string channel = input.ConsumeBool() ? "TRAJECTORY" : input.ConsumeRandomLengthString(16);
  const std::vector<uint8_t> tag_bytes = input.ConsumeBytes<uint8_t>(input.ConsumeIntegralInRange<size_t>(0, 512));
  const int64_t utime = input.ConsumeIntegral<int64_t>();
  const int64_t counter = input.ConsumeIntegral<int64_t>();
  const std::vector<uint8_t> command = input.ConsumeRemainingBytes<uint8_t>();

  phri::CommandVerifier verifier(key(), max_age);
  // A tag from the bus: whatever it claims, the command it names must not pass without the key.
  phri::command_auth_t heard;
  if (heard.decode(tag_bytes.data(), 0, static_cast<int>(tag_bytes.size())) >= 0) {
    verifier.onTag(heard, now);
    if (!verifier.check(channel, command, now)) {
      // Accepted: only possible when the heard tag carries the key's own HMAC.
      phri::CommandSigner signer(key(), heard.sender, heard.counter);
      const phri::command_auth_t genuine = signer.sign(heard.channel, command, heard.utime);
      if (!std::equal(genuine.mac, genuine.mac + 32, heard.mac)) std::abort();
    }
  }
  // The command signed with the key, at the input's utime and counter.
  phri::CommandVerifier fresh(key(), max_age);
  phri::CommandSigner signer(key(), "fuzz", counter);
  fresh.onTag(signer.sign(channel, command, utime), now);
  const auto first = fresh.check(channel, command, now);
  const auto second = fresh.check(channel, command, now);
  if (!second.has_value()) std::abort();  // the same tag twice: a replay must be refused
  // Fresh (1 µs inside the window, clear of max_age's rounding to µs): it must pass.
  const long double age = std::fabs(static_cast<long double>(now) - static_cast<long double>(utime));
  if (age + 1.0L < 1e6L * static_cast<long double>(max_age) && first.has_value()) std::abort();
  return 0;
}
