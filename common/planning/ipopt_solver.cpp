#include <phri/planning/ipopt_solver.hpp>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpUtils.hpp>

#include <atomic>
#include <cmath>
#include <map>

#include <phri/util/error.hpp>
#include "hsl_ma27.h"

namespace phri {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::string statusName(Ipopt::ApplicationReturnStatus status) {
  static const std::map<int, std::string> names = {
      {Ipopt::Solve_Succeeded, "Solve_Succeeded"},
      {Ipopt::Solved_To_Acceptable_Level, "Solved_To_Acceptable_Level"},
      {Ipopt::Infeasible_Problem_Detected, "Infeasible_Problem_Detected"},
      {Ipopt::Search_Direction_Becomes_Too_Small, "Search_Direction_Becomes_Too_Small"},
      {Ipopt::Diverging_Iterates, "Diverging_Iterates"},
      {Ipopt::User_Requested_Stop, "User_Requested_Stop"},
      {Ipopt::Feasible_Point_Found, "Feasible_Point_Found"},
      {Ipopt::Maximum_Iterations_Exceeded, "Maximum_Iterations_Exceeded"},
      {Ipopt::Restoration_Failed, "Restoration_Failed"},
      {Ipopt::Error_In_Step_Computation, "Error_In_Step_Computation"},
      {Ipopt::Maximum_CpuTime_Exceeded, "Maximum_CpuTime_Exceeded"},
      {Ipopt::Not_Enough_Degrees_Of_Freedom, "Not_Enough_Degrees_Of_Freedom"},
      {Ipopt::Invalid_Problem_Definition, "Invalid_Problem_Definition"},
      {Ipopt::Invalid_Option, "Invalid_Option"},
      {Ipopt::Invalid_Number_Detected, "Invalid_Number_Detected"},
  };
  const auto it = names.find(static_cast<int>(status));
  return it == names.end() ? "Ipopt status " + std::to_string(static_cast<int>(status)) : it->second;
}

/// The TNLP Ipopt sees: forwards to an NlpProblem and keeps the final iterate.
class Adapter : public Ipopt::TNLP {
 public:
  Adapter(NlpProblem& problem, const Eigen::VectorXd& x0, const IpoptDualStart* duals)
      : problem_(problem), x0_(x0), duals_(duals) {
    problem_.bounds(xl_, xu_, gl_, gu_);
    problem_.jacobianStructure(jac_rows_, jac_cols_);
    problem_.hessianStructure(hess_rows_, hess_cols_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_hess, IndexStyleEnum& style) override {
    n = problem_.numVariables();
    m = problem_.numConstraints();
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_hess = static_cast<Index>(hess_rows_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = xl_[i], x_u[i] = xu_[i];
    for (Index i = 0; i < m; ++i) g_l[i] = gl_[i], g_u[i] = gu_[i];
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u, Index m,
                          bool init_lambda, Number* lambda) override {
    if ((init_z || init_lambda) && duals_ == nullptr) return false;
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    }
    if (init_z) {
      for (Index i = 0; i < n; ++i) z_l[i] = duals_->lower_bound_multipliers[i], z_u[i] = duals_->upper_bound_multipliers[i];
    }
    if (init_lambda) {
      for (Index i = 0; i < m; ++i) lambda[i] = duals_->constraint_multipliers[i];
    }
    return true;
  }
  bool eval_f(Index, const Number* x, bool new_x, Number& f) override {
    f = problem_.objective(x, new_x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index, const Number* x, bool new_x, Number* g) override {
    problem_.gradient(x, new_x, g);
    return true;
  }
  bool eval_g(Index, const Number* x, bool new_x, Index, Number* g) override {
    problem_.constraints(x, new_x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      for (size_t k = 0; k < jac_rows_.size(); ++k) rows[k] = jac_rows_[k], cols[k] = jac_cols_[k];
    } else {
      problem_.jacobianValues(x, new_x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool new_x, Number sigma, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (values == nullptr) {
      for (size_t k = 0; k < hess_rows_.size(); ++k) rows[k] = hess_rows_[k], cols[k] = hess_cols_[k];
    } else {
      problem_.hessianValues(x, new_x, sigma, lambda, values);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u, Index m,
                         const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    z_l_ = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    z_u_ = Eigen::Map<const Eigen::VectorXd>(z_u, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj;
  }

  Eigen::VectorXd x_, z_l_, z_u_, lambda_;
  double objective_ = 0.0;

 private:
  NlpProblem& problem_;
  Eigen::VectorXd x0_, xl_, xu_, gl_, gu_;
  const IpoptDualStart* duals_;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
};

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptSolver::IpoptSolver(IpoptSettings settings) : settings_(std::move(settings)), impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& options = *impl_->app->Options();
  options.SetIntegerValue("print_level", settings_.print_level);
  options.SetStringValue("sb", "yes");  // no banner
  options.SetNumericValue("tol", settings_.tolerance);
  options.SetNumericValue("constr_viol_tol", settings_.constraint_tolerance);
  options.SetIntegerValue("max_iter", settings_.max_iterations);
  options.SetNumericValue("mu_init", settings_.mu_init);
  options.SetNumericValue("bound_push", settings_.bound_push);
  options.SetNumericValue("bound_frac", settings_.bound_push);
  if (settings_.linear_solver != "mumps" && settings_.linear_solver != "ma27") {
    throw InputError("linear_solver", "unknown linear solver '" + settings_.linear_solver + "' (mumps, ma27)");
  }
  options.SetStringValue("linear_solver", settings_.linear_solver);
  if (settings_.linear_solver == "ma27") {
    // Ipopt's loader dlopens libhsl.so for MA27; phri's own (sparse_ldlt_hsl/) is linked in and
    // already loaded. Naming it here keeps the linker from dropping that dependency.
    backend_ = phri_hsl_backend();
    options.SetStringValue("linear_system_scaling", "none");  // no MC19 in this libhsl.so
    // The analysis reports exactly what the factorisation needs: no 5× reserve.
    options.SetNumericValue("ma27_liw_init_factor", 1.0);
    options.SetNumericValue("ma27_la_init_factor", 1.0);
  }
  // MUMPS's per-call work dominates small banded systems (docs/reference.md, library facts): cut it.
  if (settings_.linear_solver == "mumps") {
    options.SetIntegerValue("mumps_scaling", 0);
    options.SetIntegerValue("mumps_permuting_scaling", 0);
    // MUMPS's default 1000 % workspace reserve is allocated (and page-faulted) on every call;
    // Ipopt enlarges it by itself if MUMPS reports too little. Measured: −14 % plan CPU time.
    options.SetIntegerValue("mumps_mem_percent", 5);
  }
  options.SetIntegerValue("max_refinement_steps", 0);
  options.SetIntegerValue("min_refinement_steps", 0);
  options.SetStringValue("fixed_variable_treatment", "make_parameter");
  if (settings_.acceptable_objective_change > 0.0) {
    options.SetNumericValue("acceptable_tol", 1e10);
    options.SetNumericValue("acceptable_dual_inf_tol", 1e10);
    options.SetNumericValue("acceptable_compl_inf_tol", 1e-2);
    options.SetNumericValue("acceptable_constr_viol_tol", settings_.constraint_tolerance);
    options.SetNumericValue("acceptable_obj_change_tol", settings_.acceptable_objective_change);
    options.SetIntegerValue("acceptable_iter", 10);
  }
  if (settings_.limited_memory_hessian) options.SetStringValue("hessian_approximation", "limited-memory");
  // Ipopt's least-squares estimate of the constraint multipliers costs one more factorisation
  // per solve (7 % of a plan); QPs start their multipliers at zero instead.
  if (!settings_.least_squares_multipliers) options.SetNumericValue("constr_mult_init_max", 0.0);
  impl_->app->Initialize();
}

IpoptSolver::~IpoptSolver() = default;

IpoptOutcome IpoptSolver::solve(NlpProblem& problem, const Eigen::VectorXd& x0, const IpoptDualStart* duals) {
  Ipopt::OptionsList& options = *impl_->app->Options();
  options.SetStringValue("jac_c_constant", problem.linearConstraints() ? "yes" : "no");
  options.SetStringValue("jac_d_constant", problem.linearConstraints() ? "yes" : "no");
  options.SetStringValue("hessian_constant", problem.constantHessian() ? "yes" : "no");
  if (duals != nullptr) {
    const auto n = static_cast<Eigen::Index>(problem.numVariables()), m = static_cast<Eigen::Index>(problem.numConstraints());
    if (duals->lower_bound_multipliers.size() != n || duals->upper_bound_multipliers.size() != n ||
        duals->constraint_multipliers.size() != m) {
      throw InputError("Ipopt warm start", "multipliers sized for another problem");
    }
    for (const char* name : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                             "warm_start_slack_bound_frac", "warm_start_mult_bound_push"}) {
      options.SetNumericValue(name, duals->push);
    }
  }
  options.SetStringValue("warm_start_init_point", duals != nullptr ? "yes" : "no");
  options.SetNumericValue("mu_init", duals != nullptr && duals->mu_init > 0.0 ? duals->mu_init : settings_.mu_init);
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(problem, x0, duals);
  const Ipopt::ApplicationReturnStatus status = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(adapter)));
  IpoptOutcome outcome;
  outcome.status = statusName(status);
  outcome.solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(impl_->app->Statistics())) outcome.iterations = impl_->app->Statistics()->IterationCount();
  total_iterations_ += outcome.iterations;
  outcome.x = adapter->x_.size() == x0.size() ? adapter->x_ : x0;
  outcome.constraint_multipliers = adapter->lambda_;
  outcome.lower_bound_multipliers = adapter->z_l_;
  outcome.upper_bound_multipliers = adapter->z_u_;
  outcome.objective = adapter->objective_;
  return outcome;
}

// ---- Ipopt's task timing ----

namespace {
std::atomic<bool> timing_statistics{false};
}  // namespace

void setIpoptTimingStatistics(bool on) { timing_statistics = on; }
bool ipoptTimingStatistics() { return timing_statistics; }

}  // namespace phri


namespace phri {

// ---- SparseQp ----

void SparseQp::reset(int variables) {
  n = variables;
  h_rows.clear(), h_cols.clear(), h_values.clear();
  a_rows.clear(), a_cols.clear(), a_values.clear();
  row_lower_.clear(), row_upper_.clear();
  c = Eigen::VectorXd::Zero(n);
  x_lower = Eigen::VectorXd::Constant(n, -2e19);
  x_upper = Eigen::VectorXd::Constant(n, 2e19);
}

int SparseQp::addRow(const std::vector<std::pair<int, double>>& entries, double lower, double upper) {
  const int row = static_cast<int>(row_lower_.size());
  for (const auto& [column, value] : entries) {
    a_rows.push_back(row);
    a_cols.push_back(column);
    a_values.push_back(value);
  }
  row_lower_.push_back(lower);
  row_upper_.push_back(upper);
  return row;
}

double SparseQp::value(const Eigen::VectorXd& x) const {
  double f = c.dot(x);
  for (size_t k = 0; k < h_values.size(); ++k) {
    const double term = h_values[k] * x[h_rows[k]] * x[h_cols[k]];
    f += h_rows[k] == h_cols[k] ? 0.5 * term : term;
  }
  return f;
}

void SparseQp::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const {
  xl = x_lower, xu = x_upper;
  gl = Eigen::Map<const Eigen::VectorXd>(row_lower_.data(), row_lower_.size());
  gu = Eigen::Map<const Eigen::VectorXd>(row_upper_.data(), row_upper_.size());
}
void SparseQp::jacobianStructure(std::vector<int>& rows, std::vector<int>& columns) const { rows = a_rows, columns = a_cols; }
void SparseQp::hessianStructure(std::vector<int>& rows, std::vector<int>& columns) const { rows = h_rows, columns = h_cols; }
double SparseQp::objective(const double* x, bool) { return value(Eigen::Map<const Eigen::VectorXd>(x, n)); }
void SparseQp::gradient(const double* x, bool, double* gradient) {
  Eigen::Map<Eigen::VectorXd> g(gradient, n);
  g = c;
  for (size_t k = 0; k < h_values.size(); ++k) {
    g[h_rows[k]] += h_values[k] * x[h_cols[k]];
    if (h_rows[k] != h_cols[k]) g[h_cols[k]] += h_values[k] * x[h_rows[k]];
  }
}
void SparseQp::constraints(const double* x, bool, double* g) {
  std::fill(g, g + numConstraints(), 0.0);
  for (size_t k = 0; k < a_values.size(); ++k) g[a_rows[k]] += a_values[k] * x[a_cols[k]];
}
void SparseQp::jacobianValues(const double*, bool, double* values) { std::copy(a_values.begin(), a_values.end(), values); }
void SparseQp::hessianValues(const double*, bool, double sigma, const double*, double* values) {
  for (size_t k = 0; k < h_values.size(); ++k) values[k] = sigma * h_values[k];
}

}  // namespace phri
