#pragma once
/// @file
/// Publishing a command that moves or stops the arm (TRAJECTORY, ESTOP, TASK) with its
/// authentication tag (command_auth.hpp, docs/security.md): for the services and the tools.

#include <lcm/lcm-cpp.hpp>

#include <string>
#include <vector>

#include <phri/bus/command_auth.hpp>

namespace phri {

/// Publishes `msg` on `channel`, preceded by its tag on `<channel>_AUTH` when `signer` is set.
template <class Message>
void publishCommand(lcm::LCM& lcm, CommandSigner* signer, const std::string& channel, const Message& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  if (signer) {
    const command_auth_t tag = signer->sign(channel, bytes, msg.utime);
    lcm.publish(channel + "_AUTH", &tag);
  }
  lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

}  // namespace phri
