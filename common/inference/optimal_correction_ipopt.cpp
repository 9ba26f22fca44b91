// IpoptCorrectionSolver: eq. 5 through Ipopt's TNLP interface.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <cmath>

#include <phri/inference/optimal_correction.hpp>

namespace phri {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// minimise ‖u‖² s.t. Φ_i(ξ(u)) = target; one dense constraint row.
class CorrectionNlp : public Ipopt::TNLP {
 public:
  CorrectionNlp(WindowedFeature& feature, double target, const Eigen::VectorXd& start)
      : feature_(feature), target_(target), start_(start), solution_(start) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = feature_.dof();
    m = 1;
    nnz_jac_g = n;
    nnz_h_lag = 0;  // limited-memory Hessian
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    g_l[0] = g_u[0] = target_;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = Eigen::Map<const Eigen::VectorXd>(x, n).squaredNorm();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * Eigen::Map<const Eigen::VectorXd>(x, n);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    ++evaluations;
    g[0] = feature_.value(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(g[0]);
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      for (Index j = 0; j < n; ++j) {
        rows[j] = 0;
        cols[j] = j;
      }
      return true;
    }
    ++evaluations;
    feature_.value(Eigen::Map<const Eigen::VectorXd>(x, n), gradient_);
    Eigen::Map<Eigen::VectorXd>(values, n) = gradient_;
    return gradient_.allFinite();
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    return_status = status;
  }

  const Eigen::VectorXd& solution() const { return solution_; }
  Ipopt::SolverReturn return_status = Ipopt::INTERNAL_ERROR;
  int evaluations = 0;

 private:
  WindowedFeature& feature_;
  double target_;
  Eigen::VectorXd start_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd gradient_;
};

}  // namespace

CorrectionResult IpoptCorrectionSolver::solve(WindowedFeature& feature, double delta_phi,
                                              const Eigen::VectorXd& u_h,
                                              const CorrectionTolerances& tolerances) const {
  if (auto trivial = trivialCorrection(delta_phi, u_h)) return *trivial;
  CorrectionResult result;
  result.u = Eigen::VectorXd::Zero(u_h.size());
  const double target = feature.value(result.u) + delta_phi;
  // Start from the person's push: feasible, and the gradient there is never degenerate.
  Ipopt::SmartPtr<CorrectionNlp> nlp = new CorrectionNlp(feature, target, u_h);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("constr_viol_tol", tolerances.relative_constraint * std::abs(delta_phi));
  app->Options()->SetIntegerValue("max_iter", 200);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = CorrectionStatus::kNotConverged;
    return result;
  }
  app->OptimizeTNLP(nlp);
  result.u = nlp->solution();
  result.evaluations = nlp->evaluations;
  result.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  measureOptimality(feature, target, result);
  result.status = meetsTolerances(result, delta_phi, tolerances) ? CorrectionStatus::kConverged
                                                                 : CorrectionStatus::kNotConverged;
  return result;
}

}  // namespace phri
