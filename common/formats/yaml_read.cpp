#include <phri/formats/yaml_read.hpp>

#include <cmath>
#include <filesystem>

#include <phri/util/error.hpp>

namespace phri {
namespace {

YAML::Node required(const YamlContext& parent, const std::string& key) {
  if (!parent.node.IsMap()) throw InputError(parent.where, "expected a mapping");
  YAML::Node value = parent.node[key];
  if (!value.IsDefined() || value.IsNull()) throw InputError(parent.where, "missing key '" + key + "'");
  return value;
}

template <typename T>
T convert(const YAML::Node& node, const std::string& where, const char* what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(where, std::string("expected ") + what);
  }
}

double finiteDouble(const YAML::Node& node, const std::string& where) {
  const double value = convert<double>(node, where, "a number");
  if (!std::isfinite(value)) throw InputError(where, "must be finite");
  return value;
}

}  // namespace

YamlContext loadYamlFile(const std::string& path) {
  // The error_code form: a path the system cannot even look up (a name too long, a loop of
  // links) is bad input like a missing file, not an exception of another kind.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw InputError(path, "no such file");
  if (ec) throw InputError(path, "cannot be looked up (" + ec.message() + ")");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path, "not a file");
  try {
    return {YAML::LoadFile(path), path};
  } catch (const YAML::Exception& e) {
    throw InputError(path, "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

double readDouble(const YamlContext& parent, const std::string& key) {
  return finiteDouble(required(parent, key), parent.where + ": " + key);
}

double readDouble(const YamlContext& parent, const std::string& key, double fallback) {
  return parent.has(key) ? readDouble(parent, key) : fallback;
}

int readInt(const YamlContext& parent, const std::string& key, int fallback) {
  if (!parent.has(key)) return fallback;
  return convert<int>(parent.node[key], parent.where + ": " + key, "an integer");
}

std::string readString(const YamlContext& parent, const std::string& key) {
  return convert<std::string>(required(parent, key), parent.where + ": " + key, "a string");
}

std::string readString(const YamlContext& parent, const std::string& key, const std::string& fallback) {
  return parent.has(key) ? readString(parent, key) : fallback;
}

bool readBool(const YamlContext& parent, const std::string& key, bool fallback) {
  if (!parent.has(key)) return fallback;
  return convert<bool>(parent.node[key], parent.where + ": " + key, "true or false");
}

namespace {

Eigen::VectorXd vectorFrom(const YAML::Node& list, const std::string& where, int expected_size) {
  if (!list.IsSequence()) throw InputError(where, "expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(list.size()) != expected_size) {
    throw InputError(where, "expected " + std::to_string(expected_size) + " numbers, got " +
                                std::to_string(list.size()));
  }
  Eigen::VectorXd values(list.size());
  for (size_t i = 0; i < list.size(); ++i) values[i] = finiteDouble(list[i], where + "[" + std::to_string(i) + "]");
  return values;
}

}  // namespace

Eigen::VectorXd readVector(const YamlContext& parent, const std::string& key, int expected_size) {
  return vectorFrom(required(parent, key), parent.where + ": " + key, expected_size);
}

Eigen::MatrixXd readMatrix(const YamlContext& parent, const std::string& key, int rows, int cols) {
  const YAML::Node list = required(parent, key);
  const std::string where = parent.where + ": " + key;
  if (!list.IsSequence() || static_cast<int>(list.size()) != rows) {
    throw InputError(where, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) m.row(r) = vectorFrom(list[r], where + "[" + std::to_string(r) + "]", cols).transpose();
  return m;
}

Eigen::Matrix3d rpyToRotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d readPose(const YamlContext& parent, const std::string& key) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!parent.has(key)) return pose;
  const YamlContext node = parent.child(key);
  if (node.has("xyz")) pose.translation() = readVector(node, "xyz", 3);
  if (node.has("rpy")) pose.linear() = rpyToRotation(readVector(node, "rpy", 3));
  return pose;
}

std::string resolvePath(const std::string& path, const std::string& relative_to_file) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(relative_to_file).parent_path() / p).lexically_normal().string();
}

}  // namespace phri
