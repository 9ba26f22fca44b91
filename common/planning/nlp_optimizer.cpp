// The whole trajectory problem as one Ipopt NLP (the "direct" alternative to TrajOpt's SQP).
#include <algorithm>
#include <map>

#include <phri/planning/optimizers.hpp>

namespace phri {
namespace {

/// Rows: velocity limits, then goal position, then one collision row per (segment, group), a
/// group being a link's scene pairs or its robot–robot pairs: c = min over the group's pairs and
/// the segment's sub-steps of sd − margin − buffer, clipped at the group's check distance so
/// rows of distant pairs are constant and inactive (c ≥ 0).
class TrajectoryNlp : public NlpProblem {
 public:
  TrajectoryNlp(TrajectoryProblem& problem, bool constant_hessian) : p_(problem), constant_hessian_(constant_hessian) {
    const int N = p_.numWaypoints(), dof = p_.dof();
    const auto& pairs = p_.checker().pairs();
    const auto& shapes = p_.checker().shapes();
    const PlannerOptions& o = p_.options();
    const CollisionOptions& c = p_.checker().options();
    std::map<int, int> group_of_key;  // 2·link + (1 for robot–robot)
    for (const CollisionPair& pair : pairs) {
      const int link = pair.self() ? std::max(shapes[pair.shape].link, shapes[pair.other_shape].link) : shapes[pair.shape].link;
      const int key = 2 * link + (pair.self() ? 1 : 0);
      if (!group_of_key.count(key)) {
        group_of_key.emplace(key, static_cast<int>(group_of_key.size()));
        group_clip_.push_back(pair.self() ? c.self_check_distance - o.self_margin - o.margin_buffer
                                          : c.check_distance - o.margin - o.margin_buffer);
      }
      pair_group_.push_back(group_of_key[key]);
    }
    num_groups_ = static_cast<int>(group_of_key.size());
    for (int t = 0; t + 1 < N; ++t) {
      for (int j = 0; j < dof; ++j) {
        if (p_.maxStep()[j] < 1e19) velocity_.push_back({t, j});
      }
    }
    goal_rows_ = p_.goal().position ? (p_.goal().orientation ? 12 : 3) : 0;
    collision_offset_ = static_cast<int>(velocity_.size()) + goal_rows_;
    num_constraints_ = collision_offset_ + (N - 1) * num_groups_;
    p_.efficiencyHessian(hess_rows_, hess_cols_, hess_values_);
  }

  int numVariables() const override { return p_.numVariables(); }
  int numConstraints() const override { return num_constraints_; }
  bool constantHessian() const override { return constant_hessian_; }

  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    p_.bounds(xl, xu);
    gl.setZero(num_constraints_);
    gu.setConstant(num_constraints_, 2e19);
    for (size_t r = 0; r < velocity_.size(); ++r) {
      const auto [t, j] = velocity_[r];
      const double step = p_.maxStep()[j], offset = t == 0 ? p_.start()[j] : 0.0;
      gl[r] = -step + offset;
      gu[r] = step + offset;
    }
    for (int r = 0; r < goal_rows_; ++r) gu[velocity_.size() + r] = 0.0;
  }

  void jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const override {
    rows.clear(), cols.clear();
    for (size_t r = 0; r < velocity_.size(); ++r) {
      const auto [t, j] = velocity_[r];
      if (t > 0) rows.push_back(r), cols.push_back(p_.index(t, j));
      rows.push_back(r), cols.push_back(p_.index(t + 1, j));
    }
    const int N = p_.numWaypoints(), dof = p_.dof();
    for (int r = 0; r < goal_rows_; ++r) {
      for (int j = 0; j < dof; ++j) rows.push_back(velocity_.size() + r), cols.push_back(p_.index(N - 1, j));
    }
    for (int t = 0; t + 1 < N; ++t) {
      for (int g = 0; g < num_groups_; ++g) {
        const int row = collisionRow(t, g);
        for (int j = 0; j < dof; ++j) {
          if (t > 0) rows.push_back(row), cols.push_back(p_.index(t, j));
          rows.push_back(row), cols.push_back(p_.index(t + 1, j));
        }
      }
    }
  }
  void hessianStructure(std::vector<int>& rows, std::vector<int>& cols) const override { rows = hess_rows_, cols = hess_cols_; }

  double objective(const double* x, bool new_x) override {
    update(x, new_x);
    return cost_;
  }
  void gradient(const double* x, bool new_x, double* g) override {
    update(x, new_x);
    if (!have_gradient_) {
      p_.cost(w_, &gradient_);
      have_gradient_ = true;
    }
    std::copy(gradient_.data(), gradient_.data() + gradient_.size(), g);
  }
  void constraints(const double* x, bool new_x, double* g) override {
    update(x, new_x);
    for (size_t r = 0; r < velocity_.size(); ++r) {
      const auto [t, j] = velocity_[r];
      g[r] = w_(t + 1, j) - (t > 0 ? w_(t, j) : 0.0);
    }
    for (int r = 0; r < goal_rows_; ++r) g[velocity_.size() + r] = goal_[r];
    std::copy(collision_value_.begin(), collision_value_.end(), g + collision_offset_);
  }
  void jacobianValues(const double* x, bool new_x, double* values) override {
    update(x, new_x);
    size_t k = 0;
    for (size_t r = 0; r < velocity_.size(); ++r) {
      if (velocity_[r].first > 0) values[k++] = -1.0;
      values[k++] = 1.0;
    }
    const int N = p_.numWaypoints(), dof = p_.dof();
    for (int r = 0; r < goal_rows_; ++r) {
      for (int j = 0; j < dof; ++j) values[k++] = goal_jacobian_(r, j);
    }
    for (int t = 0; t + 1 < N; ++t) {
      for (int g = 0; g < num_groups_; ++g) {
        const int slot = t * num_groups_ + g;
        const CollisionTerm* term = active_[slot] >= 0 ? &terms_[active_[slot]] : nullptr;
        for (int j = 0; j < dof; ++j) {
          // c = −value, so ∂c/∂q = −term.gradient.
          if (t > 0) values[k++] = term ? -(1.0 - term->s) * term->gradient[j] : 0.0;
          values[k++] = term ? -term->s * term->gradient[j] : 0.0;
        }
      }
    }
  }
  void hessianValues(const double*, bool, double sigma, const double*, double* values) override {
    for (size_t k = 0; k < hess_values_.size(); ++k) values[k] = sigma * hess_values_[k];
  }

  int evaluations() const { return evaluations_; }

 private:
  int collisionRow(int t, int g) const { return collision_offset_ + t * num_groups_ + g; }

  void update(const double* x, bool new_x) {
    if (!new_x && evaluated_) return;
    evaluated_ = true;
    ++evaluations_;
    have_gradient_ = false;
    w_ = p_.waypoints(Eigen::Map<const Eigen::VectorXd>(x, p_.numVariables()));
    cost_ = p_.cost(w_, nullptr);
    p_.goalResidual(w_, goal_, goal_rows_ ? &goal_jacobian_ : nullptr);
    p_.collisionTerms(w_, terms_, true);
    const int slots = (p_.numWaypoints() - 1) * num_groups_;
    collision_value_.resize(slots);
    for (int slot = 0; slot < slots; ++slot) collision_value_[slot] = group_clip_[slot % num_groups_];
    active_.assign(slots, -1);
    for (size_t i = 0; i < terms_.size(); ++i) {
      const CollisionTerm& term = terms_[i];
      const int slot = term.segment * num_groups_ + pair_group_[term.pair];
      const double c = -term.value;
      if (c < collision_value_[slot]) {
        collision_value_[slot] = c;
        active_[slot] = static_cast<int>(i);
      }
    }
  }

  TrajectoryProblem& p_;
  bool constant_hessian_;
  std::vector<int> pair_group_;
  int num_groups_ = 0;
  std::vector<double> group_clip_;
  std::vector<std::pair<int, int>> velocity_;
  int goal_rows_ = 0, collision_offset_ = 0, num_constraints_ = 0;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<double> hess_values_;

  bool evaluated_ = false, have_gradient_ = false;
  int evaluations_ = 0;
  Eigen::MatrixXd w_;
  double cost_ = 0.0;
  Eigen::VectorXd gradient_, goal_;
  Eigen::MatrixXd goal_jacobian_;
  std::vector<CollisionTerm> terms_;
  std::vector<double> collision_value_;
  std::vector<int> active_;
};

}  // namespace

OptimizerOutcome optimizeNlp(TrajectoryProblem& problem, const Eigen::MatrixXd& seed, IpoptSolver& nlp_solver) {
  // Ipopt's line search needs continuous rows: a sub-step count that follows x would make
  // them jump, so it is frozen at twice what the seed needs (the post-check is exact anyway).
  problem.freezeSubsteps(seed, 2.0, 3);
  TrajectoryNlp nlp(problem, !nlp_solver.settings().limited_memory_hessian);
  const IpoptOutcome solved = nlp_solver.solve(nlp, problem.variables(seed));
  problem.unfreezeSubsteps();
  OptimizerOutcome outcome;
  outcome.waypoints = problem.waypoints(solved.x);
  outcome.iterations = solved.iterations;
  outcome.subproblems = 1;
  outcome.ipopt_iterations = solved.iterations;
  outcome.cost = problem.cost(outcome.waypoints, nullptr);
  outcome.max_violation = maxViolation(problem, outcome.waypoints);
  const bool feasible = outcome.max_violation <= problem.options().constraint_tolerance;
  if (solved.status == "Maximum_Iterations_Exceeded" || solved.status == "Maximum_CpuTime_Exceeded") {
    outcome.status = OptimizerStatus::kIterationLimit;
  } else if (solved.solved && feasible) {
    outcome.status = OptimizerStatus::kConverged;
  } else {
    outcome.status = OptimizerStatus::kInfeasible;
  }
  outcome.message = "Ipopt: " + solved.status;
  return outcome;
}

}  // namespace phri
