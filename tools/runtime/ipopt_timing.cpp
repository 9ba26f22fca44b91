// Ipopt 3.11's task timing for phri's own executables (linked into each by the phri_runtime
// object library, never into phri::common): Ipopt's definitions (IpUtils.cpp) call getrusage
// about 80 times per interior-point iteration, with no option to stop; these take their place
// for every caller in the process, Ipopt included (it calls them through its PLT, and an
// executable's definition comes first). setIpoptTimingStatistics(true) restores the real times.
// A program that links phri::common alone keeps Ipopt's own (tests/package_consumer checks it).
#include <sys/resource.h>

#include <coin/IpTypes.hpp>
#include <ctime>

#include <phri/planning/ipopt_solver.hpp>

namespace Ipopt {
namespace {
rusage processUsage() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage;
}
Number seconds(const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }
}  // namespace

Number CpuTime() {
  if (phri::ipoptTimingStatistics()) return seconds(processUsage().ru_utime);
  timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}
Number SysTime() { return phri::ipoptTimingStatistics() ? seconds(processUsage().ru_stime) : 0.0; }
}  // namespace Ipopt
