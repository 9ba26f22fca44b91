#include <phri/util/schema.hpp>

#include <sstream>

namespace phri::schema {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

Rule Rule::operator&(const Rule& other) const {
  Rule r = *this;
  r.required = required || other.required;
  r.non_empty = non_empty || other.non_empty;
  r.non_zero = non_zero || other.non_zero;
  if (other.min) r.min = other.min, r.min_open = other.min_open;
  if (other.max) r.max = other.max, r.max_open = other.max_open;
  if (other.size >= 0) r.size = other.size;
  if (!other.choices.empty()) r.choices = other.choices;
  if (!other.empty_word.empty()) r.empty_word = other.empty_word;
  return r;
}

std::string Rule::violation(double value) const {
  const bool low = min && (min_open ? !(value > *min) : !(value >= *min));
  const bool high = max && (max_open ? !(value < *max) : !(value <= *max));
  if (non_zero && value == 0.0) return "must be non-zero";
  if (!low && !high) return "";
  std::string bound;
  if (min && max) {
    bound = "must be in " + std::string(min_open ? "(" : "[") + number(*min) + ", " + number(*max) + (max_open ? ")" : "]");
  } else if (min && *min == 0.0) {
    bound = min_open ? "must be positive" : "must not be negative";
  } else if (min) {
    bound = (min_open ? "must exceed " : "must be at least ") + number(*min);
  } else {
    bound = (max_open ? "must be below " : "must be at most ") + number(*max);
  }
  return bound + ", got " + number(value);
}

std::string Rule::violation(const std::string& text) const {
  if (choices.empty()) return "";
  std::string list;
  for (const auto& c : choices) {
    if (c == text) return "";
    list += (list.empty() ? "" : ", ") + c;
  }
  return "expected one of " + list + ", got '" + text + "'";
}

Rule required() { Rule r; r.required = true; return r; }
Rule nonEmpty() { Rule r; r.non_empty = true; return r; }
Rule nonZero() { Rule r; r.non_zero = true; return r; }
Rule positive() { return above(0.0); }
Rule nonNegative() { return atLeast(0.0); }
Rule atLeast(double bound) { Rule r; r.min = bound; return r; }
Rule above(double bound) { Rule r; r.min = bound; r.min_open = true; return r; }
Rule atMost(double bound) { Rule r; r.max = bound; return r; }
Rule below(double bound) { Rule r; r.max = bound; r.max_open = true; return r; }
Rule size(int count) { Rule r; r.size = count; return r; }
Rule oneOf(std::vector<std::string> choices) { Rule r; r.choices = std::move(choices); return r; }
Rule orWord(std::string word) { Rule r; r.empty_word = std::move(word); return r; }

}  // namespace phri::schema
