#pragma once
/// @file
/// What the `phri` sub-commands that talk to a running graph share: opening the bus, and the
/// signer of the commands they send when a key is given.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include <phri/bus/command_auth.hpp>

namespace phri::cli {

/// Exits 1 with one line when `lcm` (opened on `url`) is not usable: the machine's network,
/// not the command line, so a runtime failure rather than bad input.
inline void exitUnlessOpen(const lcm::LCM& lcm, const std::string& url) {
  if (lcm.good()) return;
  std::cerr << "phri: " << (url.empty() ? "default LCM URL" : url) << ": cannot open LCM\n";
  std::exit(1);
}

/// A signer named `sender` with the key in `key_file`, counting from the wall clock in µs;
/// none when `key_file` is empty.
inline std::unique_ptr<CommandSigner> signerFromKeyFile(const std::string& key_file, const std::string& sender) {
  if (key_file.empty()) return nullptr;
  return std::make_unique<CommandSigner>(loadCommandKey(key_file), sender,
                                         std::chrono::duration_cast<std::chrono::microseconds>(
                                             std::chrono::system_clock::now().time_since_epoch()).count());
}

}  // namespace phri::cli
