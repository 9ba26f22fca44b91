#include <phri/evaluation/run_summary.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include <phri/util/error.hpp>

namespace phri {

double thetaPathLength(const std::vector<Eigen::VectorXd>& path) {
  double length = 0.0;
  for (size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

Eigen::MatrixXd sampleArmPath(const std::vector<ArmStatus>& arm, int64_t t0, int64_t end, double spacing) {
  if (arm.empty() || arm.front().utime > t0) throw InputError("arm path", "no ARM_STATUS sample at or before its start");
  const auto step = static_cast<int64_t>(std::llround(spacing * 1e6));
  const int64_t count = std::max<int64_t>(2, (end - t0 + step - 1) / step + 1);
  Eigen::MatrixXd waypoints(count, arm.front().q.size());
  size_t next = 0;  // first sample after the current one
  for (int64_t k = 0; k < count; ++k) {
    const int64_t t = t0 + k * step;
    while (next < arm.size() && arm[next].utime <= t) ++next;
    waypoints.row(k) = arm[next - 1].q.transpose();
  }
  return waypoints;
}

Regret regret(const std::map<std::string, double>& theta_star, const std::vector<std::string>& names,
              const Eigen::VectorXd& phi_actual, const Eigen::VectorXd& phi_ideal) {
  Regret r;
  for (const auto& [name, weight] : theta_star) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError("θ*", "feature '" + name + "' is not one of the task's");
    if (weight == 0.0) continue;
    const auto i = it - names.begin();
    r.feature[name] = std::abs(phi_ideal[i] - phi_actual[i]);
    r.feature_total += r.feature[name];
    r.cost += weight * (phi_actual[i] - phi_ideal[i]);
  }
  return r;
}

RunSummary summariseRun(const RunLog& run, FeatureSet& features, const Eigen::VectorXd& goal, double duration,
                        double spacing, const std::string& what, ArrivalCriteria criteria) {
  if (run.plans.empty()) throw InputError(what, "holds no TRAJECTORY: the planner never planned");
  if (run.arm.empty()) throw InputError(what, "holds no ARM_STATUS");
  RunSummary s;
  std::set<int64_t> pushes;
  for (const BetaReport& e : run.estimates) pushes.insert(e.interaction_seq);
  s.interactions = static_cast<int>(pushes.size());

  std::set<int64_t> theta_seqs;
  for (const ThetaState& t : run.thetas) {
    if (!theta_seqs.insert(t.seq).second) continue;  // a republication of a θ̂ already seen
    if (s.theta_path.empty()) s.learned_features = t.features;
    s.theta_path.push_back(t.theta);
  }
  s.theta_path_length = thetaPathLength(s.theta_path);

  std::set<int64_t> verdict_seqs;
  bool alarmed = false;
  int last_pushes = 0;
  for (const MisspecificationReport& report : run.verdicts) {
    if (!verdict_seqs.insert(report.interaction_seq).second) continue;  // a copy of a verdict already seen
    const MisspecificationVerdict& v = report.verdict;
    if (v.pushes < last_pushes) alarmed = false;  // the monitor started over with a new task
    last_pushes = v.pushes;
    if (v.alarm && !alarmed) s.alarms.push_back({v.pushes, v.suggestion, std::nullopt});
    if (!v.alarm && alarmed) s.alarms.back().cleared_at_push = v.pushes;
    alarmed = v.alarm;
  }

  s.first_plan_utime = run.plans.front().start_utime;
  ArrivalDetector arrival(goal, criteria);
  for (const ArmStatus& status : run.arm) {
    if (status.utime >= s.first_plan_utime && arrival.observe(status)) break;
  }
  s.arrival_utime = arrival.arrivalUtime();
  const int64_t end = std::max(s.arrival_utime.value_or(run.arm.back().utime),
                               s.first_plan_utime + static_cast<int64_t>(std::llround(duration * 1e6)));
  s.duration = 1e-6 * static_cast<double>(s.arrival_utime.value_or(run.arm.back().utime) - s.first_plan_utime);
  s.executed = sampleArmPath(run.arm, s.first_plan_utime, std::min(end, run.arm.back().utime), spacing);
  s.phi_executed = features.evaluate(s.executed);
  return s;
}

}  // namespace phri
