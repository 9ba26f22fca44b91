#include <phri/config/people_file.hpp>

#include <sstream>

#include <phri/formats/trajectory_file.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

RandomEffect readEffect(const YamlContext& c) {
  RandomEffect e;
  const YamlContext means = c.child("mean");
  if (!means.node.IsMap()) throw InputError(means.where, "expected {feature: value, ...}");
  for (const auto& kv : means.node) e.mean[kv.first.as<std::string>()] = readDouble(means, kv.first.as<std::string>());
  e.between_person_sd = readDouble(c, "between_person_sd");
  e.within_person_sd = readDouble(c, "within_person_sd");
  if (c.has("within_person_sd_by_feature")) {
    const YamlContext by = c.child("within_person_sd_by_feature");
    if (!by.node.IsMap()) throw InputError(by.where, "expected {feature: sd, ...}");
    for (const auto& kv : by.node) e.within_person_sd_by_feature[kv.first.as<std::string>()] = readDouble(by, kv.first.as<std::string>());
  }
  return e;
}

ResidualDirection readResidual(const YamlContext& c, int dof) {
  ResidualDirection r;
  r.mean = readVector(c, "mean", dof);
  r.covariance = readMatrix(c, "covariance", dof, dof);
  r.samples = readInt(c, "samples", 0);
  return r;
}

LogNormal readLogNormal(const YamlContext& c) {
  return {readDouble(c, "log_mean"), readDouble(c, "log_sd"), readDouble(c, "shift", 0.0)};
}

void writeVector(std::ostream& out, const Eigen::VectorXd& v) {
  out << "[";
  for (int i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << "]";
}

void writeEffect(std::ostream& out, const char* key, const RandomEffect& e, const char* unit) {
  out << key << ":   # " << unit << "\n  mean: {";
  bool first = true;
  for (const auto& [feature, value] : e.mean) {
    out << (first ? "" : ", ") << feature << ": " << value;
    first = false;
  }
  out << "}\n  between_person_sd: " << e.between_person_sd << "\n  within_person_sd: " << e.within_person_sd << "\n";
  if (!e.within_person_sd_by_feature.empty()) {
    out << "  within_person_sd_by_feature: {";
    bool first_sd = true;
    for (const auto& [feature, sd] : e.within_person_sd_by_feature) {
      out << (first_sd ? "" : ", ") << feature << ": " << sd;
      first_sd = false;
    }
    out << "}\n";
  }
}

void writeResidual(std::ostream& out, const std::string& indent, const ResidualDirection& r) {
  out << indent << "samples: " << r.samples << "\n" << indent << "mean: ";
  writeVector(out, r.mean);
  out << "\n" << indent << "covariance:\n";
  for (int i = 0; i < r.covariance.rows(); ++i) {
    out << indent << "  - ";
    writeVector(out, r.covariance.row(i).transpose());
    out << "\n";
  }
}

PersonPopulation loadPeopleUnchecked(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  PersonPopulation p;
  p.dof = readInt(root, "dof", 7);
  if (p.dof < 1) throw InputError(path + ": dof", "must be at least 1");
  p.source = readString(root, "source", "");
  p.efficiency = readEffect(root.child("efficiency"));
  p.magnitude = readEffect(root.child("magnitude"));
  const YamlContext residual = root.child("residual");
  if (!residual.node.IsMap()) throw InputError(residual.where, "expected {feature: {mean, covariance}, ...}");
  for (const auto& kv : residual.node) {
    const std::string feature = kv.first.as<std::string>();
    p.residual[feature] = readResidual(residual.child(feature), p.dof);
  }
  p.accident = readResidual(root.child("accident"), p.dof);
  if (root.has("detection_thresholds")) p.detection_thresholds = readVector(root, "detection_thresholds", p.dof);
  const YamlContext timing = root.child("timing");
  p.first_push = readLogNormal(timing.child("first_push"));
  p.gap = readLogNormal(timing.child("gap"));
  p.stop_probability = readDouble(timing, "stop_probability");
  p.push_duration = readDouble(timing, "push_duration", p.push_duration);
  p.release_margin = readDouble(timing, "release_margin", p.release_margin);
  p.validate(path);
  return p;
}

}  // namespace

PersonPopulation loadPeople(const std::string& path) {
  try {
    return loadPeopleUnchecked(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, std::string("unexpected YAML shape: ") + e.what());
  }
}

void savePeople(const std::string& path, const PersonPopulation& p, const std::string& comment) {
  p.validate(path);
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out.precision(10);
  out << "dof: " << p.dof << "\n";
  out << "source: \"" << p.source << "\"\n";
  writeEffect(out, "efficiency", p.efficiency, "logit(rho), rho = cos^2(push, steepest descent of the intended feature)");
  writeEffect(out, "magnitude", p.magnitude, "ln |u| (N m) meant, before truncation at detection");
  if (p.detection_thresholds.size()) {
    out << "detection_thresholds: ";
    writeVector(out, p.detection_thresholds);
    out << "   # N m per joint: the recordings' torque monitor; a push is felt above these\n";
  }
  out << "residual:   # direction of the part of a push its feature ignores, displacement space sign(mu) u\n";
  for (const auto& [feature, r] : p.residual) {
    out << "  " << feature << ":\n";
    writeResidual(out, "    ", r);
  }
  out << "accident:   # direction of an accidental bump\n";
  writeResidual(out, "  ", p.accident);
  out << "timing:\n";
  out << "  first_push: {log_mean: " << p.first_push.log_mean << ", log_sd: " << p.first_push.log_sd
      << "}   # trajectory time of a task's first push, s (median " << p.first_push.median() << ")\n";
  out << "  gap: {log_mean: " << p.gap.log_mean << ", log_sd: " << p.gap.log_sd << ", shift: " << p.gap.shift
      << "}   # s between pushes (median "
      << p.gap.median() << ")\n";
  out << "  stop_probability: " << p.stop_probability << "   # per push: stops correcting for the rest of the task\n";
  out << "  push_duration: " << p.push_duration << "   # s, set (the recordings hold no durations)\n";
  out << "  release_margin: " << p.release_margin << "   # s between a push's end and the next start\n";
  writeFileAtomically(path, out.str());
}

}  // namespace phri
