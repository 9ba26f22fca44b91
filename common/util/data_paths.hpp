#pragma once
/// @file
/// Where phri's shipped files (deploy/: robots, scenes, tasks, configs) are: the source tree
/// when running from a build, the install prefix's share/phri when installed, or $PHRI_DATA_DIR.

#include <string>

namespace phri {

/// The absolute path of `relative` (e.g. "tasks/default.yaml") under the data directory.
std::string dataPath(const std::string& relative);

}  // namespace phri
