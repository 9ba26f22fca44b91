#pragma once
/// @file
/// LCM channel names: every service's channels carry one configured prefix, so several arms
/// can share a bus.

#include <string>

namespace phri {

/// Channel names with the configured prefix ("ROBOT2_" + "ARM_STATUS").
struct Channels {
  std::string prefix;
  std::string operator()(const std::string& base) const { return prefix + base; }
};

}  // namespace phri
