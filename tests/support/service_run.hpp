#pragma once
// Running a service or phri-launch with a command line, capturing its exit code and stderr.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "test_support.hpp"

namespace phri::test {

struct ServiceRun {
  int exit_code = -1;
  std::string err;
};

/// Runs `shell` (a command with its arguments) in a fresh directory, so a service's relative
/// state files land there; `after_start`, if given, is shell run once the command has logged a
/// line, with $pid its process; the exit code is the command's.
inline ServiceRun runInDir(const std::string& shell, const std::string& after_start = "") {
  TempDir dir;
  const std::string err = dir.path("err");
  // "cd; command", not "cd && command": `&` must put the command itself in the background,
  // not a subshell, for $pid to be the command's.
  std::string script = "cd " + dir.path("") + "; " + shell + " >/dev/null 2>" + err;
  if (!after_start.empty()) {
    script += " & pid=$!; for i in $(seq 200); do [ -s " + err + " ] && break; sleep 0.05; done; " + after_start +
              "; wait $pid";
  }
  const int status = std::system(script.c_str());
  ServiceRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(err);
  r.err.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return r;
}

inline ServiceRun runService(const std::string& binary, const std::string& arguments) {
  return runInDir(binary + " " + arguments);
}

}  // namespace phri::test
