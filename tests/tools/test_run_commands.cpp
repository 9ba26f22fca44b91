// Black-box tests of `phri run-report` and `phri wait-arrival`.
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace phri {
namespace {

TEST(RunReportCli, BadInputGivesOneLineErrors) {
  const std::string task = test::sourcePath("deploy/tasks/study.yaml");
  test::expectOneLineError(test::runCli("run-report --log /nonexistent.lcmlog --task " + task + " --theta-star table=1"),
                           "/nonexistent.lcmlog");
  test::expectOneLineError(test::runCli("run-report --log /nonexistent.lcmlog --task " + task), "--theta-star");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + " --theta-star table"), "name=weight");
  test::expectOneLineError(test::runCli("wait-arrival --task /nonexistent.yaml"), "/nonexistent.yaml");
  // The person's config takes phri-human-sim's overrides.
  const std::string person = " --person " + test::sourcePath("deploy/config/human_sim.yaml");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + person + " --person-set preset=nobody"),
                           "--set preset=nobody: ");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + " --theta-star table=1 --person-set preset=a"),
                           "--person");
}

}  // namespace
}  // namespace phri
