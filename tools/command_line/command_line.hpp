#pragma once
/// @file
/// Command-line parsing for phri's executables with the documented exit codes: 0 after
/// --help, 2 and one line naming the program for a bad command line (CLI11's own codes, e.g.
/// 106 for a missing required option, are not phri's).

#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>
#include <string>

namespace phri::cli {

/// Parses `argv` into `app`. Returns the exit code to stop with, or std::nullopt to go on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv, const std::string& program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": command line: " << e.what() << " (see " << program << " --help)\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace phri::cli
