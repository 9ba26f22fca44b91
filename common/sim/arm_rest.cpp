#include "phri/sim/arm_rest.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include <phri/util/error.hpp>

namespace phri {

std::string armRestText(const ArmRest& rest) {
  return nlohmann::json{{"utime", rest.utime}, {"q", std::vector<double>(rest.q.data(), rest.q.data() + rest.q.size())}}
      .dump();
}

ArmRest readArmRest(const std::string& path, int dof) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "cannot be read");
  ArmRest rest;
  try {
    const nlohmann::json json = nlohmann::json::parse(file);
    rest.utime = json.at("utime").get<int64_t>();
    const auto q = json.at("q").get<std::vector<double>>();
    rest.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not an arm rest state: ") + e.what());
  }
  if (rest.q.size() != dof) throw InputError(path, "q has " + std::to_string(rest.q.size()) + " joints, the arm " + std::to_string(dof));
  if (!rest.q.allFinite()) throw InputError(path, "q is not finite");
  if (rest.utime < 0) throw InputError(path, "utime is negative");
  return rest;
}

int64_t restartUtime(const ArmRest& rest, int64_t wall_utime, int64_t status_period_us) {
  return std::max(wall_utime, rest.utime + status_period_us);
}

}  // namespace phri
