#include <phri/inference/misspecification_monitor.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include <phri/util/error.hpp>

namespace phri {
namespace {

void accumulate(std::map<std::string, std::pair<double, int>>& sums, const std::vector<FeatureEstimate>& estimates,
                double u_h_norm2) {
  for (const FeatureEstimate& f : estimates) {
    if (const auto rho = pushEfficiency(f, u_h_norm2)) {
      auto& [sum, count] = sums[f.name];
      sum += *rho;
      ++count;
    }
  }
}

std::map<std::string, double> means(const std::map<std::string, std::pair<double, int>>& sums) {
  std::map<std::string, double> out;
  for (const auto& [name, s] : sums) {
    if (s.second > 0) out[name] = s.first / s.second;
  }
  return out;
}

}  // namespace

MisspecificationMonitor::MisspecificationMonitor(MisspecificationOptions options, ChanceEfficiency chance,
                                                 std::map<std::string, LearningGains> gains)
    : options_(options), chance_(std::move(chance)), gains_(std::move(gains)) {
  schema::check(options_, "misspecification monitor");
}

void MisspecificationMonitor::reset() {
  evidence_ = MisspecificationEvidence{};
  verdict_ = MisspecificationVerdict{};
}

void MisspecificationMonitor::restore(MisspecificationEvidence evidence, const std::string& where) {
  const MisspecificationEvidence& e = evidence;
  const auto fail = [&](const std::string& what) { throw InputError(where, "misspecification evidence: " + what); };
  if (e.pushes < 0 || e.pushes_below < 0 || e.pushes_in_doubt < 0 || e.evidence_pushes < 0) fail("a negative push count");
  if (e.pushes_below > e.pushes || e.pushes_in_doubt > e.pushes || e.evidence_pushes > e.pushes) {
    fail("more pushes below the threshold or as evidence than pushes counted");
  }
  for (const auto* sums : {&e.known_sums, &e.candidate_sums}) {
    for (const auto& [name, s] : *sums) {
      if (s.second < 1 || s.second > e.evidence_pushes) fail("'" + name + "' summed over more pushes than the evidence's, or none");
      if (!(s.first >= 0.0 && s.first <= s.second)) fail("'" + name + "' has a share outside [0, 1] per push");
    }
  }
  for (const auto& [name, theta] : e.candidate_theta) {
    if (!std::isfinite(theta)) fail("'" + name + "' has a non-finite θ");
    const auto gains = gains_.find(name);
    if (gains == gains_.end()) fail("'" + name + "' has a θ but no learning gains");
    if (std::abs(theta) > gains->second.cap) fail("'" + name + "' has a θ beyond its cap");
  }
  if (e.pushes == 0 && !e.known_theta_before.empty()) fail("a known θ̂ before the task's pushes, and no push");
  for (const auto& [name, theta] : e.known_theta_before) {
    if (!std::isfinite(theta)) fail("'" + name + "' has a non-finite θ̂ before the task");
  }
  evidence_ = std::move(evidence);
  verdict_ = MisspecificationVerdict{};
  if (evidence_.pushes > 0) decide();
}

const MisspecificationVerdict& MisspecificationMonitor::update(const std::map<std::string, double>& known_posteriors,
                                                               double u_h_norm2, const std::vector<FeatureEstimate>& known,
                                                               const std::vector<FeatureEstimate>& candidates,
                                                               const std::map<std::string, double>& known_theta_before) {
  const bool counted = u_h_norm2 > 0.0 && std::any_of(known.begin(), known.end(), [](const FeatureEstimate& f) { return f.usable(); });
  if (!counted) return verdict_;
  MisspecificationEvidence& e = evidence_;
  if (e.pushes == 0) e.known_theta_before = known_theta_before;
  ++e.pushes;
  const auto all_below = [&](double threshold) {
    return !known_posteriors.empty() && std::all_of(known_posteriors.begin(), known_posteriors.end(),
                                                    [&](const auto& p) { return p.second < threshold; });
  };
  e.pushes_below = all_below(options_.alarm_below) ? e.pushes_below + 1 : 0;
  e.pushes_in_doubt = all_below(options_.alarm_below_if_explained) ? e.pushes_in_doubt + 1 : 0;
  for (const FeatureEstimate& f : candidates) {
    const auto gains = gains_.find(f.name);
    if (gains == gains_.end() || !pushEfficiency(f, u_h_norm2)) continue;
    double& theta = e.candidate_theta[f.name];
    theta = fixedUpdate(theta, f.delta_phi, gains->second).theta;
  }
  if (e.evidence_pushes < options_.evidence_pushes) {
    accumulate(e.known_sums, known, u_h_norm2);
    accumulate(e.candidate_sums, candidates, u_h_norm2);
    ++e.evidence_pushes;
  }
  decide();
  return verdict_;
}

double MisspecificationMonitor::thetaIfAccepted(const std::string& candidate) const {
  const auto it = evidence_.candidate_theta.find(candidate);
  return it == evidence_.candidate_theta.end() ? 0.0 : it->second;
}

std::optional<double> MisspecificationMonitor::knownThetaBeforeTask(const std::string& known) const {
  const auto it = evidence_.known_theta_before.find(known);
  if (it == evidence_.known_theta_before.end()) return std::nullopt;
  return it->second;
}

void MisspecificationMonitor::decide() {
  verdict_.pushes = evidence_.pushes;
  verdict_.evidence_pushes = evidence_.evidence_pushes;
  verdict_.candidate_evidence = means(evidence_.candidate_sums);
  verdict_.known_evidence = means(evidence_.known_sums);
  verdict_.chance.clear();
  for (const auto* evidence : {&verdict_.candidate_evidence, &verdict_.known_evidence}) {
    for (const auto& [name, _] : *evidence) verdict_.chance[name] = chance_.of(name);
  }
  const auto above_chance = [&](const std::string& feature, double rho) { return rho / verdict_.chance.at(feature); };
  double best_known = 0.0;
  for (const auto& [name, rho] : verdict_.known_evidence) best_known = std::max(best_known, above_chance(name, rho));
  verdict_.suggestion = kUnexplained;
  double best = best_known;
  for (const auto& [name, rho] : verdict_.candidate_evidence) {
    const double ratio = above_chance(name, rho);
    if (rho >= options_.explain_min && ratio > best) {
      best = ratio;
      verdict_.suggestion = name;
    }
  }
  const bool explained = verdict_.suggestion != kUnexplained;
  verdict_.pushes_below = explained ? std::max(evidence_.pushes_in_doubt, evidence_.pushes_below) : evidence_.pushes_below;
  const int below_needed = explained ? options_.alarm_after : std::max(options_.alarm_after, options_.unexplained_after);
  verdict_.alarm = options_.enabled && (evidence_.pushes_below >= below_needed ||
                                        (explained && evidence_.pushes_in_doubt >= options_.alarm_after));
}

}  // namespace phri
