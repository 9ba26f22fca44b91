#include <phri/formats/trajectory_file.hpp>

#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <phri/util/error.hpp>

namespace phri {

Trajectory trajectoryFromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object()) throw InputError(source, "expected a JSON object");
  for (const char* key : {"times", "waypoints"}) {
    if (!json.contains(key) || !json[key].is_array()) throw InputError(source, std::string("missing array '") + key + "'");
  }
  Trajectory trajectory;
  if (json.contains("joint_names")) {
    if (!json["joint_names"].is_array()) throw InputError(source, "'joint_names' must be an array of strings");
    for (const auto& name : json["joint_names"]) {
      if (!name.is_string()) throw InputError(source, "'joint_names' must be an array of strings");
      trajectory.joint_names.push_back(name.get<std::string>());
    }
  }
  const auto number = [&](const nlohmann::json& value, const std::string& where) {
    // JSON has no NaN; nlohmann reads "NaN"-like text as a parse error, and null as null.
    if (!value.is_number()) throw InputError(source, where + " is not a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) throw InputError(source, where + " is not finite");
    return x;
  };
  const auto& times = json["times"];
  trajectory.times.resize(times.size());
  for (size_t i = 0; i < times.size(); ++i) trajectory.times[i] = number(times[i], "times[" + std::to_string(i) + "]");
  const auto& rows = json["waypoints"];
  const size_t dof = rows.empty() || !rows[0].is_array() ? 0 : rows[0].size();
  trajectory.waypoints.resize(rows.size(), dof);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_array() || rows[i].size() != dof) {
      throw InputError(source, "waypoints[" + std::to_string(i) + "] does not have " + std::to_string(dof) + " joint values");
    }
    for (size_t j = 0; j < dof; ++j) {
      trajectory.waypoints(i, j) = number(rows[i][j], "waypoints[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  trajectory.validate(source);
  return trajectory;
}

Trajectory readTrajectoryFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "cannot open trajectory file");
  nlohmann::json json;
  try {
    file >> json;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed JSON (") + e.what() + ")");
  }
  return trajectoryFromJson(json, path);
}

nlohmann::json trajectoryToJson(const Trajectory& trajectory) {
  nlohmann::json json;
  json["joint_names"] = trajectory.joint_names;
  json["times"] = std::vector<double>(trajectory.times.data(), trajectory.times.data() + trajectory.times.size());
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < trajectory.numWaypoints(); ++i) {
    std::vector<double> row(trajectory.dof());
    for (int j = 0; j < trajectory.dof(); ++j) row[j] = trajectory.waypoints(i, j);
    rows.push_back(row);
  }
  json["waypoints"] = rows;
  return json;
}

void writeFileAtomically(const std::string& path, const std::string& text, const std::function<void()>& meanwhile) {
  const std::string temporary = path + ".tmp";
  const auto failed = [&](const std::string& what, int error) {
    // A partial temporary file would only hold the disk space a full disk lacks.
    struct stat st {};
    if (::lstat(temporary.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(temporary.c_str());
    throw InputError(path, what + " (" + std::strerror(error) + ")");
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) failed("cannot write file", errno);
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      failed("write failed", error);
    }
    written += static_cast<size_t>(n);
  }
  // After the rename the temporary file is gone, so `failed` removes nothing of it.
  const auto syncAndClose = [&](const char* what) {
    if (::fsync(fd) != 0 && errno != EINVAL) {
      const int error = errno;
      ::close(fd);
      failed(what, error);
    }
    if (::close(fd) != 0) failed("write failed", errno);
  };
  if (!meanwhile) {
    // On disk before the rename: after a power cut the file is the old one or the new one,
    // never a truncated new one.
    syncAndClose("write failed");
    if (std::rename(temporary.c_str(), path.c_str()) != 0) failed("cannot replace file", errno);
    return;
  }
  // The new file in place first, `meanwhile`, then its fsync (see the header).
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::close(fd);
    failed("cannot replace file", error);
  }
  try {
    meanwhile();
  } catch (...) {
    ::close(fd);
    throw;
  }
  syncAndClose("written, but not synced to disk");
}

void writeTrajectoryFile(const Trajectory& trajectory, const std::string& path) {
  writeFileAtomically(path, trajectoryToJson(trajectory).dump(1) + "\n");
}

}  // namespace phri
