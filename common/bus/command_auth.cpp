#include <phri/bus/command_auth.hpp>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>

#include <phri/util/error.hpp>

namespace phri {

namespace {

constexpr int64_t kTagLifetimeUs = 2'000'000;

/// |now − utime| in µs, saturated at INT64_MAX: a tag's utime may be anything (its signer's
/// clock, or a value chosen to overflow the difference).
int64_t distanceUs(int64_t now, int64_t utime) {
  int64_t difference = 0;
  if (__builtin_sub_overflow(now, utime, &difference) || difference == INT64_MIN) return INT64_MAX;
  return std::llabs(difference);
}

void appendField(std::vector<uint8_t>& out, const std::string& text) {
  const uint64_t n = text.size();  // length-prefixed: no two field lists encode alike
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<uint8_t>(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
}

void appendInt(std::vector<uint8_t>& out, int64_t value) {
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<uint8_t>(static_cast<uint64_t>(value) >> (8 * i)));
}

std::vector<uint8_t> macOf(const std::vector<uint8_t>& key, const command_auth_t& tag) {
  std::vector<uint8_t> text;
  appendField(text, tag.channel);
  appendField(text, tag.sender);
  appendInt(text, tag.counter);
  appendInt(text, tag.utime);
  text.insert(text.end(), tag.digest, tag.digest + 32);
  std::vector<uint8_t> mac(EVP_MAX_MD_SIZE);
  unsigned length = 0;
  HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), text.data(), text.size(), mac.data(), &length);
  mac.resize(length);
  return mac;
}

}  // namespace

std::vector<uint8_t> sha256(const uint8_t* bytes, size_t size) {
  std::vector<uint8_t> out(32);
  unsigned length = 0;
  EVP_Digest(bytes, size, out.data(), &length, EVP_sha256(), nullptr);
  return out;
}

std::vector<uint8_t> loadCommandKey(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "no such key file");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) throw InputError(path, "key file is readable by others (chmod 600 it)");
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::vector<uint8_t> key;
  const bool hex = !text.empty() && text.size() % 2 == 0 &&
                   text.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
  if (hex) {
    for (size_t i = 0; i < text.size(); i += 2) key.push_back(static_cast<uint8_t>(std::stoi(text.substr(i, 2), nullptr, 16)));
  } else {
    key.assign(text.begin(), text.end());
  }
  if (key.size() < 32) throw InputError(path, "key has " + std::to_string(key.size()) + " bytes, at least 32 needed");
  return key;
}

CommandSigner::CommandSigner(std::vector<uint8_t> key, std::string sender, int64_t first_counter)
    : key_(std::move(key)), sender_(std::move(sender)), counter_(first_counter) {}

command_auth_t CommandSigner::sign(const std::string& channel, const std::vector<uint8_t>& bytes, int64_t utime) {
  command_auth_t tag;
  tag.utime = utime;
  tag.channel = channel;
  tag.sender = sender_;
  tag.counter = counter_;
  if (counter_ < INT64_MAX) ++counter_;  // at the end the counter stays: the driver refuses repeats
  const std::vector<uint8_t> digest = sha256(bytes.data(), bytes.size());
  std::copy(digest.begin(), digest.end(), tag.digest);
  const std::vector<uint8_t> mac = macOf(key_, tag);
  std::copy(mac.begin(), mac.end(), tag.mac);
  return tag;
}

CommandVerifier::CommandVerifier(std::vector<uint8_t> key, double max_age)
    : key_(std::move(key)), max_age_us_(static_cast<int64_t>(std::llround(1e6 * max_age))) {}

void CommandVerifier::onTag(const command_auth_t& tag, int64_t now) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    it = now - it->second.second > kTagLifetimeUs ? pending_.erase(it) : std::next(it);
  }
  if (pending_.size() >= 64) return;  // a flood of tags cannot grow memory; genuine ones come one by one
  pending_.emplace(std::vector<uint8_t>(tag.digest, tag.digest + 32), std::make_pair(tag, now));
}

std::optional<std::string> CommandVerifier::check(const std::string& channel, const std::vector<uint8_t>& bytes, int64_t now) {
  const std::vector<uint8_t> digest = sha256(bytes.data(), bytes.size());
  const auto [first, last] = pending_.equal_range(digest);
  if (first == last) return channel + ": unsigned (no " + channel + "_AUTH tag for these bytes)";
  std::string why;
  for (auto it = first; it != last; ++it) {
    const command_auth_t& tag = it->second.first;
    const std::vector<uint8_t> expected = macOf(key_, tag);
    if (tag.channel != channel) {
      why = channel + ": its tag is for " + tag.channel;
    } else if (CRYPTO_memcmp(expected.data(), tag.mac, 32) != 0) {
      why = channel + ": forged (the tag's HMAC does not verify under the key)";
    } else if (const auto seen = last_counter_.find(tag.sender); seen != last_counter_.end() && tag.counter <= seen->second) {
      why = channel + ": replayed (counter " + std::to_string(tag.counter) + " from " + tag.sender + ", " +
            std::to_string(seen->second) + " already seen)";
    } else if (distanceUs(now, tag.utime) > max_age_us_) {
      why = channel + ": stale (signed for utime " + std::to_string(tag.utime) + ", " +
            std::to_string(1e-6 * (static_cast<double>(now) - static_cast<double>(tag.utime))) +
            " s from the driver's clock)";
    } else {
      last_counter_[tag.sender] = tag.counter;
      pending_.erase(it);
      return std::nullopt;
    }
  }
  return why;
}

}  // namespace phri
