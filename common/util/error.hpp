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
  InputError(const std::string& input, const std::string& problem)
      : std::runtime_error(input + ": " + problem), input_(input), problem_(problem) {}
  /// The input that was wrong (a path, a message channel, an option).
  const std::string& input() const { return input_; }
  /// What is wrong with it.
  const std::string& problem() const { return problem_; }

 private:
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
