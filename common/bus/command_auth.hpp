#pragma once
/// @file
/// Optional authentication of the commands that move or stop the arm (TRAJECTORY, ESTOP, TASK):
/// LCM has none, so anyone on the multicast group can send a well-formed plan. With a shared key
/// (a file only the services read), the sender publishes a command_auth_t tag on
/// `<CHANNEL>_AUTH` before each command; the driver accepts a command only with a tag that
/// (1) carries a valid HMAC-SHA256 under the key, (2) matches the command's bytes (SHA-256),
/// (3) has a counter above every counter seen from that sender (no replay within a run), and
/// (4) a utime within `max_age` of the driver's clock (no replay of a recording into a freshly
/// started driver). Threat model: docs/security.md.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <phri/command_auth_t.hpp>

namespace phri {

/// The key in a file: at least 32 bytes (raw, or hex text of them). Throws InputError naming the
/// file when it is missing, too short, or readable by other users than its owner (chmod 600).
std::vector<uint8_t> loadCommandKey(const std::string& path);

/// SHA-256 of `bytes`.
std::vector<uint8_t> sha256(const uint8_t* bytes, size_t size);

class CommandSigner {
 public:
  /// `first_counter`: where this sender's counters start; pass the wall clock in µs so a
  /// restarted sender continues above what it sent before.
  CommandSigner(std::vector<uint8_t> key, std::string sender, int64_t first_counter);
  /// The tag for the encoded command `bytes` on `channel` with the command's `utime`.
  command_auth_t sign(const std::string& channel, const std::vector<uint8_t>& bytes, int64_t utime);

 private:
  std::vector<uint8_t> key_;
  std::string sender_;
  int64_t counter_;
};

class CommandVerifier {
 public:
  /// `max_age`: s a command's utime may be behind (or ahead of) the driver's clock.
  CommandVerifier(std::vector<uint8_t> key, double max_age);
  /// A tag heard on `<CHANNEL>_AUTH`: kept (2 s of `now`) for the command it announces.
  void onTag(const command_auth_t& tag, int64_t now);
  /// The command `bytes` heard on `channel` at the driver's time `now`: nullopt when it is
  /// authentic, fresh and new (its tag is used up), else why it is refused (one line).
  std::optional<std::string> check(const std::string& channel, const std::vector<uint8_t>& bytes, int64_t now);

 private:
  std::vector<uint8_t> key_;
  int64_t max_age_us_;
  std::multimap<std::vector<uint8_t>, std::pair<command_auth_t, int64_t>> pending_;  // digest → (tag, heard at)
  std::map<std::string, int64_t> last_counter_;                                      // per sender
};

}  // namespace phri
