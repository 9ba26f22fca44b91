#include <phri/formats/recorded_pushes.hpp>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

using nlohmann::json;

/// Thrown for one bad record; caught per record.
struct RecordError {
  std::string what;
};

const json& field(const json& record, const char* key) {
  if (!record.contains(key)) throw RecordError{std::string("missing '") + key + "'"};
  return record[key];
}

double number(const json& value, const std::string& what) {
  if (!value.is_number()) throw RecordError{what + " is not a number"};
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw RecordError{what + " is not finite"};
  return x;
}

Eigen::VectorXd vector(const json& value, int size, const std::string& what) {
  if (!value.is_array() || static_cast<int>(value.size()) != size) {
    throw RecordError{what + " must be a list of " + std::to_string(size) + " numbers"};
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = number(value[i], what + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::MatrixXd matrix(const json& value, int cols, const std::string& what) {
  if (!value.is_array() || value.size() < 2) throw RecordError{what + " must be a list of at least 2 waypoints"};
  Eigen::MatrixXd m(value.size(), cols);
  for (size_t r = 0; r < value.size(); ++r) m.row(r) = vector(value[r], cols, what + "[" + std::to_string(r) + "]").transpose();
  return m;
}

std::map<std::string, double> perFeature(const json& authors, const char* key) {
  std::map<std::string, double> out;
  if (!authors.contains(key)) return out;
  if (!authors[key].is_object()) throw RecordError{std::string("authors.") + key + " must be an object"};
  for (const auto& [name, value] : authors[key].items()) {
    out[phriFeatureName(name)] = number(value, std::string("authors.") + key + "." + name);
  }
  return out;
}

RecordedPush parseRecord(const json& record, int index, int dof, const TrajectoryDeformation& deformation,
                         double tolerance) {
  if (!record.is_object()) throw RecordError{"is not a JSON object"};
  RecordedPush push;
  push.index = index;
  if (record.contains("run") && record["run"].is_string()) push.run = record["run"].get<std::string>();
  if (record.contains("participant") && record["participant"].is_number_integer()) push.participant = record["participant"].get<int>();
  if (record.contains("index") && record["index"].is_number_integer()) push.run_index = record["index"].get<int>();
  if (record.contains("t_push")) {
    push.push_time = number(record["t_push"], "t_push");
    if (push.push_time < 0.0) throw RecordError{"t_push is negative"};
  }
  push.plan = matrix(field(record, "plan"), dof, "plan");
  push.deformed = matrix(field(record, "deformed"), dof, "deformed");
  if (push.deformed.rows() != push.plan.rows()) throw RecordError{"plan and deformed have different lengths"};
  push.u_h = vector(field(record, "u_h"), dof, "u_h");
  const json& start = field(record, "deform_start_index");
  if (!start.is_number_integer()) throw RecordError{"deform_start_index is not an integer"};
  push.window_start = start.get<int>();
  if (push.window_start < 1 || push.window_start + deformation.window() > push.plan.rows()) {
    throw RecordError{"deform_start_index " + std::to_string(push.window_start) + " leaves no room for " +
                      std::to_string(deformation.window()) + " deformed waypoints"};
  }
  const json& known = field(record, "known");
  if (!known.is_array() || known.empty()) throw RecordError{"known must be a non-empty list of feature names"};
  for (const auto& name : known) {
    if (!name.is_string()) throw RecordError{"known must be a list of feature names"};
    push.known.push_back(phriFeatureName(name.get<std::string>()));
  }
  const json& corrected = field(record, "corrected");
  if (!corrected.is_string()) throw RecordError{"corrected is not a string"};
  push.corrected = phriFeatureName(corrected.get<std::string>());
  const json& authors = field(record, "authors");
  if (!authors.is_object()) throw RecordError{"authors must be an object"};
  push.authors_delta_phi = perFeature(authors, "dPhi");
  push.authors_beta = perFeature(authors, "beta");
  push.authors_weight = perFeature(authors, "beta_u");
  for (const auto& name : push.known) {
    if (!push.authors_delta_phi.count(name) || !push.authors_beta.count(name)) {
      throw RecordError{"authors' dPhi or beta lacks known feature '" + name + "'"};
    }
  }
  Eigen::MatrixXd expected = push.plan;
  deformation.apply(expected, push.window_start, push.u_h);
  const double mismatch = (expected - push.deformed).cwiseAbs().maxCoeff();
  if (!(mismatch <= tolerance)) {
    throw RecordError{"deformed is not plan + mu*H*u_h (max difference " + std::to_string(mismatch) + ")"};
  }
  return push;
}

}  // namespace

std::string phriFeatureName(const std::string& recorded_name) {
  return recorded_name == "coffee" ? "cup" : recorded_name;
}

RecordedPushFile readRecordedPushes(const std::string& path, int dof, int window, double mu, double consistency_tolerance) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "cannot open recorded-pushes file");
  json root;
  try {
    file >> root;
  } catch (const json::exception& e) {
    throw InputError(path, std::string("malformed JSON (") + e.what() + ")");
  }
  if (!root.is_object() || !root.contains("pushes") || !root["pushes"].is_array()) {
    throw InputError(path, "expected an object with a list 'pushes'");
  }
  const TrajectoryDeformation deformation(window, mu);
  RecordedPushFile result;
  const json& pushes = root["pushes"];
  for (size_t i = 0; i < pushes.size(); ++i) {
    try {
      result.pushes.push_back(parseRecord(pushes[i], static_cast<int>(i), dof, deformation, consistency_tolerance));
    } catch (const RecordError& e) {
      result.rejected.push_back("push " + std::to_string(i) + ": " + e.what);
    }
  }
  return result;
}

}  // namespace phri
