#include <phri/config/planner_options_file.hpp>

#include <set>

#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {

PlannerOptions loadPlannerOptions(const std::string& task_path) {
  PlannerOptions o;
  const YamlContext root = loadYamlFile(task_path);
  if (!root.has("planner")) return o;
  const YamlContext p = root.child("planner");
  if (!p.node.IsMap()) throw InputError(p.where, "expected a mapping");
  static const std::set<std::string> known = {
      "mode", "margin", "self_margin", "margin_buffer", "check_distance", "self_check_distance", "substep_length", "postcheck_length",
      "self_collision", "efficiency_weight", "trust_box", "warm_trust_box", "min_trust_box", "trust_shrink", "trust_expand",
      "improve_ratio_threshold", "min_approx_improve", "min_approx_improve_frac", "qp_tolerance", "linear_solver", "qp_mu_init", "qp_bound_push", "qp_presolve", "initial_penalty",
      "penalty_scale", "max_penalty_increases", "max_sqp_iterations", "constraint_tolerance",
      "nlp_max_iterations", "nlp_limited_memory", "nlp_check_distance", "nlp_acceptable_change", "goal_tolerance", "num_inits", "seed", "init_perturbation"};
  for (const auto& entry : p.node) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) throw InputError(p.where + ": " + key, "unknown planner option");
  }
  o.mode = parseMode(readString(p, "mode", modeName(o.mode)), p.where + ": mode");
  const auto positive = [&](const std::string& key, double& value) {
    value = readDouble(p, key, value);
    if (!(value > 0.0)) throw InputError(p.where + ": " + key, "must be positive");
  };
  const auto nonnegative = [&](const std::string& key, double& value) {
    value = readDouble(p, key, value);
    if (!(value >= 0.0)) throw InputError(p.where + ": " + key, "must not be negative");
  };
  nonnegative("margin", o.margin);
  nonnegative("self_margin", o.self_margin);
  nonnegative("margin_buffer", o.margin_buffer);
  positive("check_distance", o.check_distance);
  positive("self_check_distance", o.self_check_distance);
  positive("substep_length", o.substep_length);
  positive("postcheck_length", o.postcheck_length);
  o.self_collision = readBool(p, "self_collision", o.self_collision);
  nonnegative("efficiency_weight", o.efficiency_weight);
  positive("trust_box", o.trust_box);
  positive("warm_trust_box", o.warm_trust_box);
  positive("min_trust_box", o.min_trust_box);
  positive("trust_shrink", o.trust_shrink);
  positive("trust_expand", o.trust_expand);
  positive("improve_ratio_threshold", o.improve_ratio_threshold);
  nonnegative("min_approx_improve", o.min_approx_improve);
  nonnegative("min_approx_improve_frac", o.min_approx_improve_frac);
  positive("qp_tolerance", o.qp_tolerance);
  positive("qp_mu_init", o.qp_mu_init);
  positive("qp_bound_push", o.qp_bound_push);
  o.qp_presolve = readBool(p, "qp_presolve", o.qp_presolve);
  if (o.qp_bound_push >= 0.5) throw InputError(p.where + ": qp_bound_push", "must be below 0.5");
  o.linear_solver = readString(p, "linear_solver", o.linear_solver);
  if (o.linear_solver != "ma27" && o.linear_solver != "mumps") {
    throw InputError(p.where + ": linear_solver", "unknown linear solver '" + o.linear_solver + "' (ma27, mumps)");
  }
  positive("initial_penalty", o.initial_penalty);
  positive("penalty_scale", o.penalty_scale);
  o.max_penalty_increases = readInt(p, "max_penalty_increases", o.max_penalty_increases);
  o.max_sqp_iterations = readInt(p, "max_sqp_iterations", o.max_sqp_iterations);
  positive("constraint_tolerance", o.constraint_tolerance);
  o.nlp_max_iterations = readInt(p, "nlp_max_iterations", o.nlp_max_iterations);
  o.nlp_limited_memory = readBool(p, "nlp_limited_memory", o.nlp_limited_memory);
  positive("nlp_check_distance", o.nlp_check_distance);
  nonnegative("nlp_acceptable_change", o.nlp_acceptable_change);
  positive("goal_tolerance", o.goal_tolerance);
  o.num_inits = readInt(p, "num_inits", o.num_inits);
  o.seed = static_cast<unsigned>(readInt(p, "seed", static_cast<int>(o.seed)));
  nonnegative("init_perturbation", o.init_perturbation);
  if (o.trust_shrink >= 1.0) throw InputError(p.where + ": trust_shrink", "must be below 1");
  if (o.trust_expand < 1.0) throw InputError(p.where + ": trust_expand", "must be at least 1");
  if (o.penalty_scale <= 1.0) throw InputError(p.where + ": penalty_scale", "must exceed 1");
  if (o.max_penalty_increases < 0 || o.max_sqp_iterations < 1 || o.nlp_max_iterations < 1 || o.num_inits < 1) {
    throw InputError(p.where, "iteration counts must be positive (max_penalty_increases may be 0)");
  }
  if (o.check_distance <= o.margin + o.margin_buffer) {
    throw InputError(p.where + ": check_distance", "must exceed margin plus margin_buffer");
  }
  if (o.self_check_distance <= o.self_margin + o.margin_buffer) {
    throw InputError(p.where + ": self_check_distance", "must exceed self_margin plus margin_buffer");
  }
  return o;
}

}  // namespace phri
