#pragma once
/// @file
/// A thin adapter from a sparse nonlinear program to Ipopt's TNLP interface (Wächter & Biegler,
/// "On the implementation of an interior-point filter line-search algorithm for large-scale
/// nonlinear programming", Math. Prog. 2006), and a sparse convex QP on top of it.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace phri {

/// A nonlinear program  min f(x)  s.t.  x_l ≤ x ≤ x_u,  g_l ≤ g(x) ≤ g_u  with fixed sparsity.
/// Ipopt calls the evaluation functions in any order; `new_x` says x changed since the last call.
class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual int numVariables() const = 0;
  virtual int numConstraints() const = 0;
  virtual void bounds(Eigen::VectorXd& x_lower, Eigen::VectorXd& x_upper, Eigen::VectorXd& g_lower,
                      Eigen::VectorXd& g_upper) const = 0;
  /// Sparsity of ∂g/∂x (row, column pairs) and of the Lagrangian Hessian's lower triangle.
  virtual void jacobianStructure(std::vector<int>& rows, std::vector<int>& columns) const = 0;
  virtual void hessianStructure(std::vector<int>& rows, std::vector<int>& columns) const = 0;

  virtual double objective(const double* x, bool new_x) = 0;
  virtual void gradient(const double* x, bool new_x, double* gradient) = 0;
  virtual void constraints(const double* x, bool new_x, double* g) = 0;
  virtual void jacobianValues(const double* x, bool new_x, double* values) = 0;
  /// σ ∇²f + Σ λ_i ∇²g_i in hessianStructure() order.
  virtual void hessianValues(const double* x, bool new_x, double sigma, const double* lambda, double* values) = 0;

  /// Flags Ipopt uses to skip re-evaluations and refactorisations of constant parts.
  virtual bool linearConstraints() const { return false; }
  virtual bool constantHessian() const { return false; }
};

/// Whether Ipopt measures the CPU and system time of its tasks (process-wide; default off).
/// Ipopt 3.11 times every task of every iteration with getrusage, two system calls at its start
/// and two at its end, and has no option to stop (3.14's `timing_statistics no`): measured,
/// plans take ×1.5–1.7 the time with it on (docs/benchmarks.md). phri's own executables
/// therefore define Ipopt::CpuTime and Ipopt::SysTime (tools/runtime/ipopt_timing.cpp, linked
/// into each of them, not into phri::common), which the dynamic linker binds Ipopt's own calls
/// to: off, CpuTime reads the monotonic clock (so Ipopt's max_cpu_time limits wall time) and
/// SysTime is 0; on, both are Ipopt's getrusage. In a program that links phri::common alone
/// Ipopt keeps its own timing and this switch has no effect.
void setIpoptTimingStatistics(bool on);
bool ipoptTimingStatistics();

/// Ipopt settings the planner uses (defaults: quiet, MUMPS with the per-call work cut down).
struct IpoptSettings {
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-8;
  int max_iterations = 200;
  bool limited_memory_hessian = false;  ///< quasi-Newton Hessian instead of hessianValues()
  double mu_init = 0.1;                 ///< barrier parameter at the start
  /// How far Ipopt pushes the start inside the bounds (its bound_push and bound_frac): small
  /// for QPs whose start Δ = 0, slacks 0 sits on or near the optimum's active set.
  double bound_push = 1e-2;
  bool least_squares_multipliers = true;  ///< Ipopt's initial y by least squares, else y = 0
  /// > 0: also stop ("acceptable") once, for 10 iterations in a row, the iterate is feasible
  /// and the objective changes by less than this fraction — for nonsmooth rows whose dual
  /// infeasibility cannot vanish.
  double acceptable_objective_change = 0.0;
  int print_level = 0;
  /// "mumps" (Debian's MUMPS 5.5) or "ma27": Ipopt's MA27 interface on phri's libhsl.so, a
  /// sparse LDLᵀ without MUMPS's per-call set-up (common/planning/sparse_ldlt_hsl/).
  std::string linear_solver = "mumps";
};

struct IpoptOutcome {
  bool solved = false;        ///< Solve_Succeeded or Solved_To_Acceptable_Level
  std::string status;         ///< Ipopt's return status by name
  int iterations = 0;
  double objective = 0.0;
  Eigen::VectorXd x;
  Eigen::VectorXd constraint_multipliers;
  Eigen::VectorXd lower_bound_multipliers, upper_bound_multipliers;  ///< z_L, z_U ≥ 0
};

/// Multipliers to start a solve from (Ipopt's warm_start_init_point), e.g. those of a similar
/// problem solved before; sizes as the problem's variables and constraints.
struct IpoptDualStart {
  Eigen::VectorXd lower_bound_multipliers, upper_bound_multipliers, constraint_multipliers;
  /// How far Ipopt pushes the start and these multipliers inside their bounds (warm_start_*_push).
  double push = 1e-4;
  /// Barrier parameter at the start (a start near the optimum wants a small one); ≤ 0: the settings'.
  double mu_init = 0.0;
};

/// Runs Ipopt on NlpProblems. Holds one IpoptApplication, so options are parsed once.
class IpoptSolver {
 public:
  explicit IpoptSolver(IpoptSettings settings = {});
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const IpoptSettings& settings() const { return settings_; }
  /// The linear solver's library as Ipopt sees it (MUMPS, or phri's MA27 backend by name).
  const std::string& backend() const { return backend_; }
  /// Solves from x0 (clipped into the bounds by Ipopt), and from `duals` when given (a
  /// primal-dual warm start). Never throws for solver failures.
  IpoptOutcome solve(NlpProblem& problem, const Eigen::VectorXd& x0, const IpoptDualStart* duals = nullptr);
  /// Ipopt iterations over every solve() so far.
  long totalIterations() const { return total_iterations_; }

 private:
  struct Impl;
  IpoptSettings settings_;
  std::string backend_ = "MUMPS";
  std::unique_ptr<Impl> impl_;
  long total_iterations_ = 0;
};

/// A sparse convex QP  min ½xᵀHx + cᵀx  s.t.  x_l ≤ x ≤ x_u,  a_l ≤ Ax ≤ a_u.
/// Triplets list H's lower triangle (duplicates are summed) and A's entries.
struct SparseQp : NlpProblem {
  int n = 0;
  std::vector<int> h_rows, h_cols;
  std::vector<double> h_values;
  Eigen::VectorXd c;
  Eigen::VectorXd x_lower, x_upper;
  std::vector<int> a_rows, a_cols;
  std::vector<double> a_values;

  /// Clears everything and sizes the problem for n variables, no constraints.
  void reset(int variables);
  /// Appends a constraint row lower ≤ Σ values·x[columns] ≤ upper; returns its index.
  int addRow(const std::vector<std::pair<int, double>>& entries, double lower, double upper);
  double value(const Eigen::VectorXd& x) const;

  int numVariables() const override { return n; }
  int numConstraints() const override { return static_cast<int>(row_lower_.size()); }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override;
  void jacobianStructure(std::vector<int>& rows, std::vector<int>& columns) const override;
  void hessianStructure(std::vector<int>& rows, std::vector<int>& columns) const override;
  double objective(const double* x, bool new_x) override;
  void gradient(const double* x, bool new_x, double* gradient) override;
  void constraints(const double* x, bool new_x, double* g) override;
  void jacobianValues(const double* x, bool new_x, double* values) override;
  void hessianValues(const double* x, bool new_x, double sigma, const double* lambda, double* values) override;
  bool linearConstraints() const override { return true; }
  bool constantHessian() const override { return true; }

 private:
  std::vector<double> row_lower_, row_upper_;
};

}  // namespace phri
