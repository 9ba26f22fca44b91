#include <cmath>
#include <sstream>

#include <phri/util/error.hpp>
#include "commands.hpp"

namespace phri::cli {

Eigen::VectorXd parseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos) {
      throw InputError(option, "'" + item + "' is not a number");
    }
    if (!std::isfinite(value)) throw InputError(option, "'" + item + "' is not finite");
    values.push_back(value);
  }
  if (values.empty()) throw InputError(option, "expected a comma-separated list of numbers");
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::vector<std::string> parseNameList(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) names.push_back(item);
  }
  return names;
}

}  // namespace phri::cli
