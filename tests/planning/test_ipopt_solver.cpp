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

TEST(IpoptQp, AWarmStartFromTheSolutionsMultipliersReachesItInFewerIterations) {
  // min ½‖x‖² − Σ (i+1) x_i  s.t.  Σ x ≤ 1,  0 ≤ x ≤ 0.4: two bounds and the row active.
  const int n = 6;
  SparseQp qp;
  qp.reset(n);
  std::vector<std::pair<int, double>> row;
  for (int i = 0; i < n; ++i) {
    qp.h_rows.push_back(i), qp.h_cols.push_back(i), qp.h_values.push_back(1.0);
    qp.c[i] = -(i + 1.0);
    qp.x_lower[i] = 0.0, qp.x_upper[i] = 0.4;
    row.push_back({i, 1.0});
  }
  qp.addRow(row, -2e19, 1.0);
  IpoptSolver solver;
  const IpoptOutcome cold = solver.solve(qp, Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(cold.solved) << cold.status;
  IpoptDualStart duals{cold.lower_bound_multipliers, cold.upper_bound_multipliers, cold.constraint_multipliers, 1e-6, 1e-7};
  const IpoptOutcome warm = solver.solve(qp, cold.x, &duals);
  ASSERT_TRUE(warm.solved) << warm.status;
  EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(warm.iterations, cold.iterations);
  // The next solve without a start is cold again.
  EXPECT_EQ(solver.solve(qp, Eigen::VectorXd::Zero(n)).iterations, cold.iterations);
  duals.constraint_multipliers.resize(2);
  EXPECT_THROW(solver.solve(qp, cold.x, &duals), InputError);
}

TEST(SparseLdltHsl, UnknownLinearSolverIsAnInputError) {
  IpoptSettings settings;
  settings.linear_solver = "ma57";
  EXPECT_THROW(IpoptSolver{settings}, InputError);
}

}  // namespace
}  // namespace phri
