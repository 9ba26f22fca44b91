// tools/report/experiment_report.py: its statistics on hand-computed examples.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "test_support.hpp"

namespace phri {
namespace {

TEST(ExperimentReport, AnovaAndHolmMatchHandComputedExamples) {
  const std::string command = std::string("/usr/bin/python3 ") + test::sourcePath("tools/report/experiment_report.py") +
                              " selftest > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << "run it by hand to see which value differs";
}

}  // namespace
}  // namespace phri
