// Tests of phri's libhsl.so (common/planning/sparse_ldlt_hsl): MA27's interface as Ipopt calls
// it — analyse, factorise, solve, inertia, error codes — and Ipopt itself running on it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <random>
#include <vector>

#include <phri/planning/ipopt_solver.hpp>
#include <phri/planning/planner.hpp>
#include <phri/task/task_file.hpp>
#include "hsl_ma27.h"
#include "test_support.hpp"

namespace phri {
namespace {

/// A symmetric matrix as MA27 takes it: the lower triangle as 1-based triplets.
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> values;
  explicit Triplets(const Eigen::MatrixXd& dense) : n(static_cast<int>(dense.rows())) {
    for (int j = 0; j < n; ++j) {
      for (int i = j; i < n; ++i) {
        if (dense(i, j) == 0.0 && i != j) continue;
        irn.push_back(i + 1), icn.push_back(j + 1), values.push_back(dense(i, j));
      }
    }
  }
  int nz() const { return static_cast<int>(values.size()); }
};

/// Runs MA27A, MA27B and MA27C the way Ipopt's Ma27TSolverInterface does.
struct Ma27Run {
  int info_a[20] = {}, info_b[20] = {};
  Eigen::VectorXd x;
  Ma27Run(Triplets t, const Eigen::VectorXd& rhs, double la_factor = 1.0) {
    int icntl[30];
    double cntl[5];
    ma27id_(icntl, cntl);
    int n = t.n, nz = t.nz(), liw = 2 * (2 * nz + 3 * n + 1), iflag = 0, nsteps = 0, maxfrt = 0;
    std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
    double ops = 0.0;
    ma27ad_(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl,
            cntl, info_a, &ops);
    if (info_a[0] != 0) return;
    liw = info_a[5];
    int la = static_cast<int>(la_factor * info_a[4]);
    iw.assign(liw, 0);
    std::vector<double> a(std::max(la, nz));
    std::copy(t.values.begin(), t.values.end(), a.begin());
    ma27bd_(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
            iw1.data(), icntl, cntl, info_b);
    if (info_b[0] != 0) return;
    x = rhs;
    std::vector<double> w(maxfrt);
    std::vector<int> iw1c(nsteps);
    ma27cd_(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1c.data(), &nsteps, icntl, cntl);
  }
};

/// [H Jᵀ; J −δI] with H positive definite: n positive and m negative eigenvalues.
Eigen::MatrixXd kkt(int n, int m, double delta, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  for (int i = 0; i < n; ++i) {  // tridiagonal, diagonally dominant H
    K(i, i) = 3.0 + u(rng);
    if (i + 1 < n) K(i + 1, i) = K(i, i + 1) = 0.5 * u(rng);
  }
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < 3; ++k) {
      const int c = std::uniform_int_distribution<int>(0, n - 1)(rng);
      K(n + r, c) = K(c, n + r) = u(rng);
    }
    K(n + r, n + r) = -delta;
  }
  return K;
}

TEST(SparseLdltHsl, SolvesAnIndefiniteKktSystemAndCountsItsNegativeEigenvalues) {
  // min ½xᵀHx s.t. x₀ + x₁ = b: the KKT matrix has eigenvalue signs (+, +, −).
  Eigen::Matrix3d K;
  K << 4, 1, 1,
       1, 3, 1,
       1, 1, 0;
  const Eigen::Vector3d rhs(1.0, 2.0, 3.0);
  const Ma27Run run{Triplets(K), rhs};
  ASSERT_EQ(run.info_a[0], 0);
  ASSERT_EQ(run.info_b[0], 0);
  EXPECT_EQ(run.info_b[14], 1);  // INFO(15): one negative eigenvalue
  EXPECT_LT((K * run.x - rhs).norm(), 1e-12);
}

TEST(SparseLdltHsl, QuasiDefiniteKktOfAHundredVariablesHasTheInertiaOfItsBlocks) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::MatrixXd K = kkt(100, 40, 1e-8, seed);
    const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(140, -1.0, 1.0);
    const Ma27Run run{Triplets(K), rhs};
    ASSERT_EQ(run.info_b[0], 0) << "seed " << seed;
    EXPECT_EQ(run.info_b[14], 40) << "seed " << seed;
    const Eigen::VectorXd reference = K.lu().solve(rhs);
    EXPECT_LT((run.x - reference).norm(), 1e-8 * reference.norm()) << "seed " << seed;
    // Sylvester's law against a dense eigen-decomposition.
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
    EXPECT_EQ((eigenvalues.array() < 0.0).count(), 40);
  }
}

TEST(SparseLdltHsl, ZeroPivotIsReportedSingularSoIpoptPerturbs) {
  // A constraint row with no variable: the (2,2) zero cannot be pivoted on.
  Eigen::Matrix3d K;
  K << 2, 0, 0,
       0, 2, 0,
       0, 0, 0;
  const Ma27Run run{Triplets(K), Eigen::Vector3d::Ones()};
  ASSERT_EQ(run.info_a[0], 0);
  EXPECT_EQ(run.info_b[0], -5);
  EXPECT_GE(run.info_b[1], 1);  // INFO(2): the pivot step, wherever the ordering put the zero
  EXPECT_LE(run.info_b[1], 3);
}

TEST(SparseLdltHsl, ReportsTooSmallWorkspaceWithTheSizeNeeded) {
  const Eigen::MatrixXd K = kkt(20, 5, 1e-6, 7);
  const Ma27Run run{Triplets(K), Eigen::VectorXd::Ones(25), 0.5};
  EXPECT_EQ(run.info_b[0], -4);
  EXPECT_EQ(run.info_b[1], run.info_a[4]);
}

TEST(SparseLdltHsl, OutOfRangeEntriesAreAWarningAndBadSizesAnError) {
  int icntl[30], info[20];
  double cntl[5], ops;
  ma27id_(icntl, cntl);
  int n = 2, nz = 3, liw = 100, iflag = 0, nsteps = 0;
  const int irn[] = {1, 2, 5}, icn[] = {1, 2, 1};
  std::vector<int> iw(liw), ikeep(6), iw1(4);
  ma27ad_(&n, &nz, irn, icn, iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl, cntl, info, &ops);
  EXPECT_EQ(info[0], 1);
  EXPECT_EQ(info[1], 1);
  n = 0;
  ma27ad_(&n, &nz, irn, icn, iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl, cntl, info, &ops);
  EXPECT_EQ(info[0], -1);
  n = 2, iflag = 1, ikeep = {1, 1, 0, 0, 0, 0};  // a given pivot order that is no permutation
  ma27ad_(&n, &nz, irn, icn, iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl, cntl, info, &ops);
  EXPECT_EQ(info[0], -7);
}

TEST(SparseLdltHsl, OutOfRangeEntriesAreLeftOutOfTheFactorWithAWarning) {
  const Eigen::MatrixXd K = kkt(6, 3, 1e-2, 5);
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0);
  Triplets t(K);
  const Ma27Run clean(t, rhs);
  ASSERT_EQ(clean.info_b[0], 0);
  t.irn.push_back(12), t.icn.push_back(1), t.values.push_back(5.0);  // row 12 of a 9 × 9 matrix
  int icntl[30], info_a[20], info_b[20];
  double cntl[5], ops = 0.0;
  ma27id_(icntl, cntl);
  int n = t.n, nz = t.nz(), liw = 2 * (2 * nz + 3 * n + 1), iflag = 0, nsteps = 0, maxfrt = 0;
  std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
  ma27ad_(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl,
          cntl, info_a, &ops);
  ASSERT_EQ(info_a[0], 1);
  liw = info_a[5];
  int la = info_a[4];
  iw.assign(liw, 0);
  std::vector<double> a(std::max(la, nz));
  std::copy(t.values.begin(), t.values.end(), a.begin());
  ma27bd_(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
          iw1.data(), icntl, cntl, info_b);
  EXPECT_EQ(info_b[0], 1) << "a warning, not an error";
  EXPECT_EQ(info_b[1], 1) << "one entry outside";
  Eigen::VectorXd x = rhs;
  std::vector<double> w(maxfrt);
  std::vector<int> iw1c(nsteps);
  ma27cd_(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1c.data(), &nsteps, icntl, cntl);
  EXPECT_LT((x - clean.x).lpNorm<Eigen::Infinity>(), 1e-12) << "the entry outside changed the solution";
}

/// MA27's arrays kept across calls, as Ipopt keeps them: one IKEEP per analysis, one IW and A
/// for every factorisation after it (sized here for the largest matrix of a test).
struct Ma27Arrays {
  int icntl[30] = {}, info[20] = {};
  double cntl[5] = {};
  std::vector<int> ikeep, iw, iw1;
  std::vector<double> a;
  int maxfrt = 0, nsteps = 0;
  explicit Ma27Arrays(int max_n) : ikeep(3 * max_n), iw(1 << 16), iw1(2 * max_n), a(1 << 16) { ma27id_(icntl, cntl); }
  void analyse(Triplets& t) {
    int n = t.n, nz = t.nz(), liw = static_cast<int>(iw.size()), iflag = 0;
    double ops = 0.0;
    ma27ad_(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl,
            cntl, info, &ops);
  }
  /// INFO(1) of MA27B on the triplets' values.
  int factorise(Triplets& t) {
    int n = t.n, nz = t.nz(), la = static_cast<int>(a.size()), liw = static_cast<int>(iw.size());
    std::copy(t.values.begin(), t.values.end(), a.begin());
    ma27bd_(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
            iw1.data(), icntl, cntl, info);
    return info[0];
  }
  Eigen::VectorXd solve(int n, Eigen::VectorXd rhs) {
    int nn = n, la = static_cast<int>(a.size()), liw = static_cast<int>(iw.size());
    std::vector<double> w(maxfrt);
    std::vector<int> iw1c(nsteps);
    ma27cd_(&nn, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, rhs.data(), iw1c.data(), &nsteps, icntl, cntl);
    return rhs;
  }
};

TEST(SparseLdltHsl, EveryFactorisationAfterOneAnalysisSolvesItsOwnValues) {
  // As in an interior-point solve: one pattern, its values changing at every iteration, and a
  // factorisation that fails on a zero pivot followed by one of the perturbed matrix.
  Eigen::MatrixXd K = kkt(60, 25, 1e-6, 11);
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(85, -1.0, 2.0);
  Ma27Arrays arrays(85);
  Triplets first(K);
  arrays.analyse(first);
  ASSERT_EQ(arrays.info[0], 0);
  ASSERT_EQ(arrays.factorise(first), 0);
  const Eigen::VectorXd x_first = arrays.solve(85, rhs);
  EXPECT_LT((K * x_first - rhs).norm(), 1e-9 * rhs.norm());
  for (int iteration = 1; iteration <= 3; ++iteration) {
    Triplets next = first;  // the same pattern, other values
    for (size_t e = 0; e < next.values.size(); ++e) {
      if (next.irn[e] == next.icn[e]) next.values[e] *= 1.0 + 0.3 * iteration;
    }
    const Eigen::MatrixXd K_next = [&] {
      Eigen::MatrixXd M = K;
      for (int i = 0; i < 85; ++i) M(i, i) *= 1.0 + 0.3 * iteration;
      return M;
    }();
    ASSERT_EQ(arrays.factorise(next), 0) << "iteration " << iteration;
    EXPECT_LT((K_next * arrays.solve(85, rhs) - rhs).norm(), 1e-9 * rhs.norm()) << "iteration " << iteration;
  }
  ASSERT_EQ(arrays.factorise(first), 0);
  const Eigen::VectorXd x_again = arrays.solve(85, rhs);
  EXPECT_EQ(x_again, x_first) << "the same values gave another factor";

  Triplets singular = first;  // a constraint's (2,2) entry at zero, then perturbed
  for (size_t e = 0; e < singular.values.size(); ++e) {
    if (singular.irn[e] == singular.icn[e] && singular.irn[e] > 60) singular.values[e] = 0.0;
  }
  for (int j = 0; j < 60; ++j) {  // and the constraints' columns cleared, so the zero is a pivot
    for (size_t e = 0; e < singular.values.size(); ++e) {
      if (singular.irn[e] == 61 && singular.icn[e] == j + 1) singular.values[e] = 0.0;
    }
  }
  EXPECT_EQ(arrays.factorise(singular), -5);
  ASSERT_EQ(arrays.factorise(first), 0) << "after a singular factorisation";
  EXPECT_EQ(arrays.solve(85, rhs), x_first);
}

TEST(SparseLdltHsl, ArraysReusedOverManyPatternsGiveTheFactorOfFreshArrays) {
  // As over the QPs of one plan: analyses of ever other patterns, each factorised twice, in one
  // IKEEP, IW and A; every solution is the one fresh arrays give, to the bit.
  Ma27Arrays arrays(140);
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 20 + static_cast<int>(seed % 7) * 12, m = 5 + static_cast<int>(seed % 5) * 6;
    Triplets t(kkt(n, m, 1e-6, 100 + seed));
    const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n + m, -2.0, 1.0);
    const Ma27Run fresh(t, rhs);
    ASSERT_EQ(fresh.info_b[0], 0) << "seed " << seed;
    arrays.analyse(t);
    ASSERT_EQ(arrays.info[0], 0) << "seed " << seed;
    for (int time = 0; time < 2; ++time) {
      ASSERT_EQ(arrays.factorise(t), 0) << "seed " << seed;
      EXPECT_EQ(arrays.solve(n + m, rhs), fresh.x) << "seed " << seed << ", factorisation " << time + 1;
    }
  }
}

TEST(SparseLdltHsl, AFactorisationAfterANewAnalysisUsesTheNewPatternNotTheOldOnesStructure) {
  // The same order, entries and fill, another pattern (a path graph, tridiagonal, with its rows
  // and columns shuffled: no fill either way), the same IW: the structure the first
  // factorisation left there belongs to the other analysis.
  Eigen::MatrixXd K1 = Eigen::MatrixXd::Zero(55, 55);
  for (int i = 0; i < 55; ++i) {
    K1(i, i) = i % 3 == 0 ? -4.0 - 0.01 * i : 4.0 + 0.01 * i;
    if (i + 1 < 55) K1(i, i + 1) = K1(i + 1, i) = 1.0 + 0.02 * i;
  }
  Eigen::VectorXi shuffled = Eigen::VectorXi::LinSpaced(55, 0, 54);
  std::shuffle(shuffled.data(), shuffled.data() + 55, std::mt19937(4));
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P(shuffled);
  const Eigen::MatrixXd K2 = P * K1 * P.transpose();
  Triplets t1(K1), t2(K2);
  ASSERT_EQ(t1.nz(), t2.nz());
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(55, 1.0, -1.0);
  Ma27Arrays arrays(55);
  arrays.analyse(t1);
  const int fill = arrays.info[6];
  ASSERT_EQ(arrays.factorise(t1), 0);
  EXPECT_LT((K1 * arrays.solve(55, rhs) - rhs).norm(), 1e-9 * rhs.norm());
  arrays.analyse(t2);
  ASSERT_EQ(arrays.info[0], 0);
  ASSERT_EQ(arrays.info[6], fill) << "the test needs a pattern whose factor has as many entries";
  ASSERT_EQ(arrays.factorise(t2), 0);
  EXPECT_LT((K2 * arrays.solve(55, rhs) - rhs).norm(), 1e-9 * rhs.norm());
  arrays.analyse(t1);  // and back, as after a pattern seen before
  ASSERT_EQ(arrays.factorise(t1), 0);
  EXPECT_LT((K1 * arrays.solve(55, rhs) - rhs).norm(), 1e-9 * rhs.norm());
}

TEST(SparseLdltHsl, OrdersAsEigensAmdOnTheSymmetrisedPattern) {
  // Entries in either triangle, some twice, a few diagonals missing: the order is AMD's on A + Aᵀ.
  const int n = 80;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> index(1, n);
  std::vector<int> irn, icn;
  for (int i = 1; i <= n; i += 2) irn.push_back(i), icn.push_back(i);
  for (int e = 0; e < 300; ++e) {
    const int i = index(rng), j = std::clamp(i + std::uniform_int_distribution<int>(-6, 6)(rng), 1, n);
    irn.push_back(i), icn.push_back(j);
    if (e % 7 == 0) irn.push_back(j), icn.push_back(i);
  }
  std::vector<Eigen::Triplet<double, int>> entries;
  for (size_t e = 0; e < irn.size(); ++e) entries.emplace_back(irn[e] - 1, icn[e] - 1, 1.0);
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(n, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> eigen_order;
  Eigen::AMDOrdering<int>()(pattern, eigen_order);

  int icntl[30], info[20];
  double cntl[5], ops = 0.0;
  ma27id_(icntl, cntl);
  int nn = n, nz = static_cast<int>(irn.size()), liw = 2 * (2 * nz + 3 * n + 1), iflag = 0, nsteps = 0;
  std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
  ma27ad_(&nn, &nz, irn.data(), icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl, cntl,
          info, &ops);
  ASSERT_EQ(info[0], 0);
  for (int k = 0; k < n; ++k) EXPECT_EQ(ikeep[k], eigen_order.indices()[k] + 1) << "pivot " << k;
}

TEST(SparseLdltHsl, ArrowMatrixIsOrderedWithoutFill) {
  // A dense first row and column: eliminating the hub first fills everything; AMD puts it last.
  const int n = 60;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) * 4.0;
  A.row(0).setConstant(0.1);
  A.col(0).setConstant(0.1);
  A(0, 0) = 10.0;
  const Triplets t(A);
  int icntl[30], info[20];
  double cntl[5], ops;
  ma27id_(icntl, cntl);
  int nn = n, nz = t.nz(), liw = 2 * (2 * nz + 3 * n + 1), iflag = 0, nsteps = 0;
  std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
  ma27ad_(&nn, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl,
          cntl, info, &ops);
  ASSERT_EQ(info[0], 0);
  EXPECT_EQ(info[6], (n - 1) + n);  // factor reals: n − 1 below the diagonal plus D
}

TEST(SparseLdltHsl, IpoptWithMa27SolvesAQpLikeMumps) {
  // min ½‖x‖² − Σ (i+1) x_i  s.t.  Σ x ≤ 10,  x_0 − x_1 = 0.5,  0 ≤ x ≤ 4 over 30 variables.
  SparseQp qp;
  qp.reset(30);
  for (int i = 0; i < 30; ++i) {
    qp.h_rows.push_back(i), qp.h_cols.push_back(i), qp.h_values.push_back(1.0);
    qp.c[i] = -(i + 1.0);
  }
  qp.x_lower.setZero();
  qp.x_upper.setConstant(4.0);
  std::vector<std::pair<int, double>> all;
  for (int i = 0; i < 30; ++i) all.push_back({i, 1.0});
  qp.addRow(all, -2e19, 10.0);
  qp.addRow({{0, 1.0}, {1, -1.0}}, 0.5, 0.5);
  IpoptSettings settings;
  settings.linear_solver = "ma27";
  IpoptSolver ma27(settings);
  EXPECT_EQ(ma27.backend(), phri_hsl_backend());
  settings.linear_solver = "mumps";
  IpoptSolver mumps(settings);
  const IpoptOutcome a = ma27.solve(qp, Eigen::VectorXd::Zero(30));
  const IpoptOutcome b = mumps.solve(qp, Eigen::VectorXd::Zero(30));
  ASSERT_TRUE(a.solved) << a.status;
  ASSERT_TRUE(b.solved) << b.status;
  EXPECT_LT((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_NEAR(a.x.sum(), 10.0, 1e-6);
  EXPECT_NEAR(a.x[0] - a.x[1], 0.5, 1e-8);
}

TEST(SparseLdltHsl, PlansThePapersTaskAsWellAsMumps) {
  const Task task = loadTask(test::defaultTask());
  std::vector<PlanResult> results;
  for (const char* solver : {"ma27", "mumps"}) {
    PlannerOptions options;
    options.linear_solver = solver;
    Planner planner(task, options);
    PlanRequest request = planner.defaultRequest();
    request.theta[task.featureSet().find("table")] = 0.5;
    results.push_back(planner.plan(request));
    ASSERT_TRUE(results.back().usable) << solver << ": " << results.back().message;
  }
  EXPECT_NEAR(results[0].cost, results[1].cost, 1e-3 * std::abs(results[1].cost));
  EXPECT_LT((results[0].trajectory.waypoints - results[1].trajectory.waypoints).lpNorm<Eigen::Infinity>(), 0.05);
  EXPECT_GE(results[0].min_clearance, PlannerOptions().self_margin);
}

}  // namespace
}  // namespace phri
