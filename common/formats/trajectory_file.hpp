#pragma once
/// @file
/// Trajectory files (JSON): {"joint_names": [...], "times": [...], "waypoints": [[...], ...]}.

#include <nlohmann/json.hpp>
#include <functional>
#include <string>

#include <phri/trajectory/trajectory.hpp>

namespace phri {

/// Reads and validates a trajectory file; throws InputError naming the file.
Trajectory readTrajectoryFile(const std::string& path);
/// Parses a trajectory from JSON; `source` names it in errors.
Trajectory trajectoryFromJson(const nlohmann::json& json, const std::string& source);
nlohmann::json trajectoryToJson(const Trajectory& trajectory);
/// Writes atomically (temporary file, then rename).
void writeTrajectoryFile(const Trajectory& trajectory, const std::string& path);

/// Writes `text` to `path` atomically: a crash leaves the old file or the new one, never half.
/// `meanwhile`, if given, runs once the new file is in place and before its fsync: a killed
/// process has left the new file by then, and only a power cut within `meanwhile` and the
/// fsync could lose it (the file then reads as the old one or is unusable, never half new).
void writeFileAtomically(const std::string& path, const std::string& text, const std::function<void()>& meanwhile = {});

}  // namespace phri
