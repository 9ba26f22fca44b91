// The Ipopt adapter: sparse QPs, and the linear solvers it accepts.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <phri/planning/ipopt_solver.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

TEST(IpoptQp, SolvesAnInequalityConstrainedQp) {
  // min ½‖x‖² − x₀ − 2x₁  s.t.  x₀ + x₁ ≤ 1,  x₀ ≥ 0.25: the optimum is (0.25, 0.75).
  SparseQp qp;
  qp.reset(2);
  qp.h_rows = {0, 1}, qp.h_cols = {0, 1}, qp.h_values = {1.0, 1.0};
  qp.c << -1.0, -2.0;
  qp.x_lower[0] = 0.25;
  qp.addRow({{0, 1.0}, {1, 1.0}}, -2e19, 1.0);
  IpoptSolver solver;
  const IpoptOutcome outcome = solver.solve(qp, Eigen::Vector2d(0.5, 0.0));
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_NEAR(outcome.x[0], 0.25, 1e-6);
  EXPECT_NEAR(outcome.x[1], 0.75, 1e-6);
  EXPECT_GT(outcome.iterations, 0);
  EXPECT_EQ(solver.totalIterations(), outcome.iterations);
}

TEST(SparseLdltHsl, UnknownLinearSolverIsAnInputError) {
  IpoptSettings settings;
  settings.linear_solver = "ma57";
  EXPECT_THROW(IpoptSolver{settings}, InputError);
}

}  // namespace
}  // namespace phri
