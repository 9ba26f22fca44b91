#pragma once
/// @file
/// A recorded run (an lcm-logger file of the service graph) read back as typed messages.

#include <string>
#include <vector>

#include <phri/messages/channels.hpp>
#include <phri/messages/run_log.hpp>

namespace phri {

/// Reads `path` (an LCM log); `dof` is the arm's joint count, `channels` the run's channel
/// prefix. Messages on other channels are skipped; malformed ones are counted, not fatal.
/// Throws InputError naming `path` when it cannot be read as an LCM log.
RunLog readRunLog(const std::string& path, int dof, const Channels& channels = {});

}  // namespace phri
