// The planner options of a task file.
#include <gtest/gtest.h>

#include <string>

#include <phri/config/planner_options_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(SparseLdltHsl, TaskFilesChooseTheLinearSolverAndUnknownOnesAreNamed) {
  const test::TempDir dir;
  EXPECT_EQ(loadPlannerOptions(dir.file("a.yaml", "planner: {linear_solver: mumps}\n")).linear_solver, "mumps");
  EXPECT_EQ(loadPlannerOptions(dir.file("b.yaml", "planner: {mode: sqp}\n")).linear_solver, "ma27");
  try {
    loadPlannerOptions(dir.file("c.yaml", "planner: {linear_solver: pardiso}\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("linear_solver"), std::string::npos) << what;
    EXPECT_NE(what.find("pardiso"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace phri
