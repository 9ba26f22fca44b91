#pragma once
// Running a service or phri-launch with a command line, capturing its exit code and stderr.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>

#include "test_support.hpp"

namespace phri::test {

struct ServiceRun {
  int exit_code = -1;
  std::string err;
};

inline ServiceRun runService(const std::string& binary, const std::string& arguments) {
  test::TempDir dir;
  const std::string err = dir.path("err");
  const int status = std::system((binary + " " + arguments + " >/dev/null 2>" + err).c_str());
  ServiceRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(err);
  r.err.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return r;
}

}  // namespace phri::test
