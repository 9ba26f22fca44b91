#pragma once
/// @file
/// The one reader of phri's config files. A struct's visit() names each key with its field and
/// rule (util/schema.hpp); ConfigReader walks it over the YAML and rejects unknown keys, wrong
/// types and values out of range with one line, "FILE: section.key: reason". `--set`
/// overrides are merged into the document before it is read, so they pass the same checks.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <phri/util/error.hpp>
#include <phri/util/schema.hpp>

namespace phri {

/// A config file's YAML with the `--set` overrides merged in.
class ConfigDocument {
 public:
  /// Loads `path` and merges each "key=value" of `overrides` into it (applyOverride). Throws
  /// InputError naming the file or the override.
  static ConfigDocument load(const std::string& path, const std::vector<std::string>& overrides = {});

  const std::string& file() const { return file_; }
  const YAML::Node& root() const { return root_; }
  /// "FILE: key: reason" for `key` (dotted, lists as [i]); led by "--set ASSIGNMENT: " when an
  /// override set that key or a section holding it.
  InputError error(const std::string& key, const std::string& reason) const;
  /// A path read at `key`: relative to the file, or, when an override gave it, as given (a
  /// command line's paths are relative to the working directory). Empty stays empty.
  std::string resolve(const std::string& key, const std::string& path) const;

 private:
  const std::string* overrideOf(const std::string& key) const;

  std::string file_;
  YAML::Node root_;
  std::vector<std::pair<std::string, std::string>> overrides_;  // dotted key, the assignment as given
};

/// Merges one "key=value" into `root`: the dotted key names nested sections (a number indexes a
/// list), created when absent; the value is YAML ("[1, 2]", "{a: 1}", "" for the default).
/// Returns the key. Throws InputError naming the override when it is not key=value or a part of
/// the key is not a section.
std::string applyOverride(YAML::Node& root, const std::string& assignment);

/// The visitor that reads a mapping of a ConfigDocument (see util/schema.hpp for the calls).
class ConfigReader {
 public:
  /// `prefix`: the mapping's dotted key in the document ("" for the root).
  ConfigReader(const ConfigDocument& doc, const YAML::Node& node, std::string prefix);

  template <class T>
  void operator()(const std::string& key, T& field, const schema::Rule& rule = {}) {
    if (const auto node = take(key, rule)) decode(*node, qualified(key), field, rule);
  }

  /// Text turned into the field by `parse(text, where)` (which throws InputError).
  template <class T, class Parse>
  void parsed(const std::string& key, T& field, Parse&& parse, const schema::Rule& rule = {}) {
    const auto node = take(key, rule);
    if (!node) return;
    const std::string where = qualified(key), text = scalar(*node, where, rule);
    try {
      field = parse(text, doc_.file() + ": " + where);
    } catch (const InputError& e) {
      throw doc_.error(where, e.problem());
    }
  }

  /// A path, resolved relative to the file (ConfigDocument::resolve).
  void path(const std::string& key, std::string& field, const schema::Rule& rule = {});
  /// A file the field is loaded from, `load(resolved path)`; its errors are led by this key.
  template <class T, class Load>
  void file(const std::string& key, T& field, Load&& load, const schema::Rule& rule = {}) {
    std::string resolved;
    path(key, resolved, rule);
    if (resolved.empty()) return;
    try {
      field = load(resolved);
    } catch (const InputError& e) {
      throw doc_.error(qualified(key), e.what());
    }
  }

  /// A nested mapping, read by `fill(reader)` or by `fill.visit(reader)`; absent: defaults.
  template <class F>
  void section(const std::string& key, F&& fill, const schema::Rule& rule = {}) {
    if (const auto node = take(key, rule)) readSection(*node, qualified(key), fill);
  }

  /// A rule across keys, checked with the values read so far.
  void require(bool ok, const std::string& key, const std::string& reason) const;

  /// Throws for a key of the mapping that no call named.
  void finish() const;

 private:
  template <class T, class = void>
  struct Visitable : std::false_type {};
  template <class T>
  struct Visitable<T, std::void_t<decltype(std::declval<T&>().visit(std::declval<ConfigReader&>()))>> : std::true_type {};
  template <class T>
  struct IsOptional : std::false_type {};
  template <class T>
  struct IsOptional<std::optional<T>> : std::true_type {};
  template <class T>
  struct IsList : std::false_type {};
  template <class T>
  struct IsList<std::vector<T>> : std::true_type {};
  template <class T>
  struct IsMap : std::false_type {};
  template <class T>
  struct IsMap<std::map<std::string, T>> : std::true_type {};

  std::string qualified(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  /// The value at `key`, marked as known; nullopt when absent (or null), unless required.
  std::optional<YAML::Node> take(const std::string& key, const schema::Rule& rule);

  // Checked conversions; `where` is the value's dotted key.
  std::string scalar(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const;
  double number(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const;
  long long integer(const YAML::Node& node, const std::string& where, const schema::Rule& rule, long long lo,
                    unsigned long long hi) const;
  bool boolean(const YAML::Node& node, const std::string& where) const;
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const;
  /// A sequence (or mapping) of elements, with the rule's size and non-emptiness.
  void expectSequence(const YAML::Node& node, const std::string& where, const schema::Rule& rule,
                      const char* what = "entries") const;
  void expectMapping(const YAML::Node& node, const std::string& where, const schema::Rule& rule) const;

  template <class F>
  void readSection(const YAML::Node& node, const std::string& where, F& fill) {
    expectMapping(node, where, {});
    ConfigReader reader(doc_, node, where);
    if constexpr (std::is_invocable_v<F&, ConfigReader&>) {
      fill(reader);
    } else {
      fill.visit(reader);
    }
    reader.finish();
  }

  template <class T>
  void decode(const YAML::Node& node, const std::string& where, T& out, const schema::Rule& rule) {
    if constexpr (std::is_same_v<T, bool>) {
      out = boolean(node, where);
    } else if constexpr (std::is_integral_v<T>) {
      out = static_cast<T>(integer(node, where, rule, static_cast<long long>(std::numeric_limits<T>::min()),
                                   static_cast<unsigned long long>(std::numeric_limits<T>::max())));
    } else if constexpr (std::is_floating_point_v<T>) {
      out = number(node, where, rule);
    } else if constexpr (std::is_same_v<T, std::string>) {
      out = scalar(node, where, rule);
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      out = vector(node, where, rule);
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      out = vector(node, where, rule & schema::size(3));
    } else if constexpr (IsOptional<T>::value) {
      typename T::value_type value{};
      decode(node, where, value, rule);
      out = std::move(value);
    } else if constexpr (IsList<T>::value) {
      expectSequence(node, where, rule);
      T list(node.size());
      for (size_t i = 0; i < node.size(); ++i) decode(node[i], where + "[" + std::to_string(i) + "]", list[i], elementRule(rule));
      out = std::move(list);
    } else if constexpr (IsMap<T>::value) {
      expectMapping(node, where, rule);
      T map;
      for (const auto& entry : node) {
        const std::string name = scalar(entry.first, where, {});
        decode(entry.second, where + "." + name, map[name], elementRule(rule));
      }
      out = std::move(map);
    } else {
      static_assert(Visitable<T>::value, "a config field must be a number, bool, text, list, map or a struct with visit()");
      readSection(node, where, out);
    }
  }

  /// A list's or map's rule as it applies to each element: the bounds and choices.
  static schema::Rule elementRule(const schema::Rule& rule);

  const ConfigDocument& doc_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> known_;
};

/// Reads the whole document into `config` through its visit(): every key checked, none unknown.
template <class T>
void readConfig(const ConfigDocument& doc, T& config) {
  ConfigReader reader(doc, doc.root(), "");
  config.visit(reader);
  reader.finish();
}

}  // namespace phri
