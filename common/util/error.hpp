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

}  // namespace phri
