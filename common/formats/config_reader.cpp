#include <phri/formats/config_reader.hpp>

#include <cmath>

#include <phri/formats/yaml_read.hpp>

namespace phri {
namespace {

// "services[2].exec" as an override names it: "services.2.exec".
std::string dotted(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '[') {
      out += '.';
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> split(const std::string& key, const std::string& assignment) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (parts.back().empty()) throw InputError("--set " + assignment, "empty part in key '" + key + "'");
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

const char* kind(const YAML::Node& node) {
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return node.IsScalar() ? "a value" : "nothing";
}

std::optional<size_t> index(const std::string& part) {
  if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoul(part);
}

}  // namespace

std::string applyOverride(YAML::Node& root, const std::string& assignment) {
  const std::string input = "--set " + assignment;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw InputError(input, "expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  if (key.empty()) throw InputError(input, "expected KEY=VALUE");
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError(input, "malformed value: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const std::vector<std::string> parts = split(key, assignment);
  YAML::Node at = root;  // yaml-cpp nodes are handles: reset() moves one, `=` would assign through it
  std::string so_far;
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    YAML::Node next;
    if (at.IsSequence()) {
      const auto n = index(parts[i]);
      if (!n || *n >= at.size()) throw InputError(input, "'" + so_far + "' has no element " + parts[i]);
      if (last) {
        at[*n] = value;
        break;
      }
      next.reset(at[*n]);
    } else if (at.IsMap()) {
      if (last) {
        at[parts[i]] = value;
        break;
      }
      next.reset(at[parts[i]]);
      if (!next.IsDefined() || next.IsNull()) {
        at[parts[i]] = YAML::Node(YAML::NodeType::Map);
        next.reset(at[parts[i]]);
      }
    } else {
      throw InputError(input, "'" + so_far + "' is not a section");
    }
    so_far += (i ? "." : "") + parts[i];
    at.reset(next);
  }
  return key;
}

ConfigDocument ConfigDocument::load(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigDocument doc;
  doc.file_ = path;
  doc.root_ = loadYamlFile(path).node;
  for (const std::string& assignment : overrides) {
    if (!doc.root_.IsNull() && !doc.root_.IsMap()) throw InputError(path, "expected a mapping");
    doc.overrides_.emplace_back(applyOverride(doc.root_, assignment), assignment);
  }
  return doc;
}

const std::string* ConfigDocument::overrideOf(const std::string& key) const {
  const std::string k = dotted(key);
  const auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 && inner[outer.size()] == '.';
  };
  // The last override in force: one of the key, of a section holding it, or one that made or
  // wrote into the section the key is.
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    const std::string& set = it->first;
    if (k == set || within(k, set) || within(set, k)) return &it->second;
  }
  return nullptr;
}

InputError ConfigDocument::error(const std::string& key, const std::string& reason) const {
  const std::string located = key.empty() ? file_ : file_ + ": " + key;
  if (const std::string* assignment = overrideOf(key)) return InputError("--set " + *assignment, located + ": " + reason);
  return InputError(located, reason);
}

std::string ConfigDocument::resolve(const std::string& key, const std::string& path) const {
  if (path.empty() || overrideOf(key)) return path;
  return resolvePath(path, file_);
}

ConfigReader::ConfigReader(const ConfigDocument& doc, const YAML::Node& node, std::string prefix)
    : doc_(doc), node_(node), prefix_(std::move(prefix)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) throw doc_.error(prefix_, "expected a mapping");
}

std::optional<YAML::Node> ConfigReader::take(const std::string& key, const schema::Rule& rule) {
  known_.insert(key);
  const YAML::Node& map = node_;  // const: a lookup must not insert the key
  if (map.IsMap()) {
    const YAML::Node value = map[key];
    if (value.IsDefined() && !value.IsNull()) return value;
  }
  if (rule.required) throw doc_.error(qualified(key), "missing key");
  return std::nullopt;
}

void ConfigReader::path(const std::string& key, std::string& field, const schema::Rule& rule) {
  std::string text;
  (*this)(key, text, rule);
  if (!text.empty()) field = doc_.resolve(qualified(key), text);
}

void ConfigReader::require(bool ok, const std::string& key, const std::string& reason) const {
  if (!ok) throw doc_.error(qualified(key), reason);
}

void ConfigReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (!known_.count(key)) throw doc_.error(qualified(key), "unknown key");
  }
}

std::string ConfigReader::scalar(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const {
  if (!node.IsScalar()) throw doc_.error(where, std::string("expected text, got ") + kind(node));
  const std::string text = node.Scalar();
  if (rule.non_empty && text.empty()) throw doc_.error(where, "must not be empty");
  if (const std::string why = rule.violation(text); !why.empty()) throw doc_.error(where, why);
  return text;
}

double ConfigReader::number(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) throw doc_.error(where, "expected a number");
  if (!std::isfinite(value)) throw doc_.error(where, "must be finite");
  if (const std::string why = rule.violation(value); !why.empty()) throw doc_.error(where, why);
  return value;
}

long long ConfigReader::integer(const YAML::Node& node, const std::string& where, const schema::Rule& rule, long long lo,
                                unsigned long long hi) const {
  long long value = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, value)) throw doc_.error(where, "expected an integer");
  if (value < lo || (value > 0 && static_cast<unsigned long long>(value) > hi)) {
    throw doc_.error(where, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(value));
  }
  if (const std::string why = rule.violation(static_cast<double>(value)); !why.empty()) throw doc_.error(where, why);
  return value;
}

bool ConfigReader::boolean(const YAML::Node& node, const std::string& where) const {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) throw doc_.error(where, "expected true or false");
  return value;
}

Eigen::VectorXd ConfigReader::vector(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const {
  if (!rule.empty_word.empty() && node.IsScalar() && node.Scalar() == rule.empty_word) return Eigen::VectorXd();
  if (!node.IsSequence()) {
    throw doc_.error(where, "expected a list of numbers" + (rule.empty_word.empty() ? "" : " or '" + rule.empty_word + "'"));
  }
  expectSequence(node, where, rule, "numbers");
  Eigen::VectorXd values(node.size());
  for (size_t i = 0; i < node.size(); ++i) values[i] = number(node[i], where + "[" + std::to_string(i) + "]", rule);
  return values;
}

void ConfigReader::expectSequence(const YAML::Node& node, const std::string& where, const schema::Rule& rule,
                                  const char* what) const {
  if (!node.IsSequence()) throw doc_.error(where, std::string("expected a list, got ") + kind(node));
  if (rule.non_empty && node.size() == 0) throw doc_.error(where, "must not be empty");
  if (rule.size >= 0 && static_cast<int>(node.size()) != rule.size) {
    throw doc_.error(where, "expected " + std::to_string(rule.size) + " " + what + ", got " + std::to_string(node.size()));
  }
}

void ConfigReader::expectMapping(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const {
  if (!node.IsMap()) throw doc_.error(where, std::string("expected a mapping, got ") + kind(node));
  if (rule.non_empty && node.size() == 0) throw doc_.error(where, "must not be empty");
}

schema::Rule ConfigReader::elementRule(const schema::Rule& rule) {
  schema::Rule element;
  element.min = rule.min;
  element.max = rule.max;
  element.min_open = rule.min_open;
  element.max_open = rule.max_open;
  element.non_zero = rule.non_zero;
  element.choices = rule.choices;
  return element;
}

}  // namespace phri
