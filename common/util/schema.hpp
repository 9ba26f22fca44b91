#pragma once
/// @file
/// What a config key may hold. Every config and options struct declares its keys once, in a
///
///   template <class V> void visit(V& v) {
///     v("margin", margin, schema::nonNegative());        // a value with its rule
///     v.parsed("mode", mode, parseMode);                 // text turned into the field
///     v.path("state_file", state_file);                  // relative to the file naming it
///     v.file("task", task, loadTask);                    // a path, and the field loaded from it
///     v.section("relevance", relevance);                 // a nested mapping (its own visit)
///     v.require(a > b, "a", "must exceed b");            // a rule across keys
///   }
///
/// and one reader (formats/config_reader.hpp) walks it over a YAML file. No YAML here, so any
/// floor may declare its keys.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <phri/util/error.hpp>

namespace phri::schema {

/// A key's rule. Numbers (each number of a list) must lie within the bounds; `size`, `non_empty`
/// and `empty_word` apply to lists; `choices` to text.
struct Rule {
  bool required = false;
  bool non_empty = false;
  bool non_zero = false;
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  int size = -1;                     ///< a list's exact length; -1: any
  std::vector<std::string> choices;  ///< text must be one of these; empty: any
  std::string empty_word;            ///< this word in place of a list means an empty list

  /// Both rules at once: `required() & positive()`.
  Rule operator&(const Rule& other) const;
  /// Why `value` breaks the bounds ("must be positive, got -1"), or empty.
  std::string violation(double value) const;
  /// Why `text` is not one of the choices, or empty.
  std::string violation(const std::string& text) const;
};

Rule required();
Rule nonEmpty();
Rule nonZero();
Rule positive();     ///< > 0
Rule nonNegative();  ///< >= 0
Rule atLeast(double bound);
Rule above(double bound);
Rule atMost(double bound);
Rule below(double bound);
Rule size(int count);  ///< a list of exactly `count` (count < 0: any length)
Rule oneOf(std::vector<std::string> choices);
/// A list that may instead be given as `word`, meaning empty (`bias: measure`).
Rule orWord(std::string word);

/// Checks the numbers and number lists (and cross-key rules) a struct's visit() declares against
/// their rules, without a file: for structs a library is handed directly. Throws InputError
/// "where: key: reason".
class RangeCheck {
 public:
  explicit RangeCheck(std::string where) : where_(std::move(where)) {}
  template <class T>
  void operator()(const std::string& key, const T& field, const Rule& rule = {}) const {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      fail(key, rule.violation(static_cast<double>(field)));
    } else if constexpr (std::is_base_of_v<Eigen::DenseBase<T>, T>) {
      if (rule.non_empty && field.size() == 0) fail(key, "must not be empty");
      if (rule.size >= 0 && field.size() != rule.size) {
        fail(key, "expected " + std::to_string(rule.size) + " numbers, got " + std::to_string(field.size()));
      }
      for (Eigen::Index i = 0; i < field.size(); ++i) {
        const std::string element = key + "[" + std::to_string(i) + "]";
        if (!std::isfinite(field[i])) fail(element, "must be finite");
        fail(element, rule.violation(field[i]));
      }
    }
  }
  template <class T, class Parse>
  void parsed(const std::string&, const T&, Parse&&, const Rule& = {}) const {}
  template <class... Args>
  void path(Args&&...) const {}
  template <class... Args>
  void file(Args&&...) const {}
  template <class F>
  void section(const std::string&, F&&, const Rule& = {}) const {}
  void require(bool ok, const std::string& key, const std::string& reason) const {
    if (!ok) fail(key, reason);
  }

 private:
  void fail(const std::string& key, const std::string& reason) const {
    if (!reason.empty()) throw InputError(where_ + ": " + key, reason);
  }

  std::string where_;
};

template <class T>
void check(T config, const std::string& where) {
  RangeCheck checker(where);
  config.visit(checker);
}

}  // namespace phri::schema
