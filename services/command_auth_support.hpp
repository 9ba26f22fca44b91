#pragma once
// The services' side of command authentication (common/bus/command_auth.hpp, docs/security.md):
// publishing a command with its tag, and the driver's gate that lets through only commands
// with a valid one. Both do nothing without a key.
#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <phri/bus/command_auth.hpp>
#include <phri/bus/command_publish.hpp>
#include <phri/command_auth_t.hpp>
#include "service_support.hpp"

namespace phri::service {

using phri::publishCommand;

/// A signer for `sender` when `key_file` is set (counters from the wall clock), else none.
inline std::unique_ptr<CommandSigner> makeSigner(const std::string& key_file, const std::string& sender) {
  if (key_file.empty()) return nullptr;
  return std::make_unique<CommandSigner>(loadCommandKey(key_file), sender, wallUtime());
}

/// The driver's gate: with a key, hears the tags on `<channel>_AUTH` of `channels` and refuses
/// any command on them without a valid, fresh, new tag.
class CommandGate {
 public:
  CommandGate(lcm::LCM& lcm, const std::string& key_file, double max_age, const std::vector<std::string>& channels,
              std::function<int64_t()> now)
      : now_(std::move(now)) {
    if (key_file.empty()) return;
    verifier_.emplace(loadCommandKey(key_file), max_age);
    for (const std::string& channel : channels) {
      lcm.subscribe(channel + "_AUTH", &CommandGate::onTag, this)->setQueueCapacity(100);
    }
  }
  bool enabled() const { return verifier_.has_value(); }
  /// Why the command in `buffer` on `channel` is refused; nullopt when it may be executed.
  std::optional<std::string> refusal(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    if (!verifier_) return std::nullopt;
    const auto* data = static_cast<const uint8_t*>(buffer->data);
    return verifier_->check(channel, std::vector<uint8_t>(data, data + buffer->data_size), now_());
  }

 private:
  void onTag(const lcm::ReceiveBuffer*, const std::string&, const command_auth_t* tag) { verifier_->onTag(*tag, now_()); }

  std::function<int64_t()> now_;
  std::optional<CommandVerifier> verifier_;
};

}  // namespace phri::service
