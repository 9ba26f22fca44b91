#pragma once
/// @file
/// The one error type phri throws for bad input: a message that names the input and what is
/// wrong with it, fit to print as one line.

#include <stdexcept>
#include <string>

namespace phri {

/// Bad input from outside the program (file, message, command line). `what()` is one line:
/// "<input>: <problem>".
class InputError : public std::runtime_error {
 public:
  /// Control characters in either (a newline in a feature name of a message, say) are written
  /// as escapes (\n, \x1b), so the error stays one line and cannot forge lines of a log.
  InputError(const std::string& input, const std::string& problem)
      : std::runtime_error(oneLine(input) + ": " + oneLine(problem)), input_(oneLine(input)), problem_(oneLine(problem)) {}
  /// The input that was wrong (a path, a message channel, an option).
  const std::string& input() const { return input_; }
  /// What is wrong with it.
  const std::string& problem() const { return problem_; }

 private:
  static std::string oneLine(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\t') {
        out += "\\t";
      } else if (u < 0x20 || u == 0x7f) {
        static const char* const kHex = "0123456789abcdef";
        out += "\\x";
        out += kHex[u >> 4];
        out += kHex[u & 0xf];
      } else {
        out += c;
      }
    }
    return out;
  }

  std::string input_;
  std::string problem_;
};

/// A precondition broken by the caller: a bug, not bad input. Bad input is turned into an
/// InputError once, at the edge (the message adapters of bus/, the file readers, the command
/// lines); inside, a function states what it requires and checks it with PHRI_EXPECT.
class PreconditionError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] inline void preconditionFailed(const char* file, int line, const std::string& requirement) {
  throw PreconditionError(std::string(file) + ":" + std::to_string(line) + ": precondition failed: " + requirement);
}

}  // namespace phri

/// Checks a stated precondition; throws PreconditionError naming it and the place.
#define PHRI_EXPECT(condition, requirement) \
  do {                                       \
    if (!(condition)) ::phri::preconditionFailed(__FILE__, __LINE__, requirement); \
  } while (false)
