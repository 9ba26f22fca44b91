#pragma once
/// @file
/// Typed reads from YAML with errors that name the file and the key.

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace phri {

/// A YAML node and where it came from ("deploy/tasks/default.yaml: features[2]").
struct YamlContext {
  YAML::Node node;
  std::string where;
  YamlContext child(const std::string& key) const { return {node[key], where + ": " + key}; }
  YamlContext child(size_t index) const { return {node[index], where + "[" + std::to_string(index) + "]"}; }
  bool has(const std::string& key) const { return node.IsMap() && node[key].IsDefined() && !node[key].IsNull(); }
};

/// Loads a YAML file; throws InputError naming it when it cannot be read or parsed.
YamlContext loadYamlFile(const std::string& path);

double readDouble(const YamlContext& parent, const std::string& key);
double readDouble(const YamlContext& parent, const std::string& key, double fallback);
int readInt(const YamlContext& parent, const std::string& key, int fallback);
std::string readString(const YamlContext& parent, const std::string& key);
std::string readString(const YamlContext& parent, const std::string& key, const std::string& fallback);
bool readBool(const YamlContext& parent, const std::string& key, bool fallback);
/// A list of finite numbers; with `expected_size` >= 0 its length must match.
Eigen::VectorXd readVector(const YamlContext& parent, const std::string& key, int expected_size = -1);
/// A list of `rows` lists of `cols` finite numbers each.
Eigen::MatrixXd readMatrix(const YamlContext& parent, const std::string& key, int rows, int cols);
/// {xyz: [..], rpy: [..]} (both optional, default zero) as a pose.
Eigen::Isometry3d readPose(const YamlContext& parent, const std::string& key);
/// Roll-pitch-yaw (fixed axes x, y, z, as URDF) to a rotation.
Eigen::Matrix3d rpyToRotation(const Eigen::Vector3d& rpy);

/// Resolves `path` relative to the directory of `relative_to_file` unless it is absolute.
std::string resolvePath(const std::string& path, const std::string& relative_to_file);

}  // namespace phri
