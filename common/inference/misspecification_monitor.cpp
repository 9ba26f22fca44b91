#include <phri/inference/misspecification_monitor.hpp>

#include <algorithm>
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

std::optional<double> pushEfficiency(const FeatureEstimate& f, double u_h_norm2) {
  switch (f.status()) {
    case CorrectionStatus::kConverged:
      return std::clamp(f.u_star_norm2 / u_h_norm2, 0.0, 1.0);
    case CorrectionStatus::kNoFeatureChange:
    case CorrectionStatus::kUnreachable:
      return 0.0;
    case CorrectionStatus::kNotConverged:
    case CorrectionStatus::kNoPush:
      return std::nullopt;
  }
  return std::nullopt;
}

MisspecificationMonitor::MisspecificationMonitor(MisspecificationOptions options, ChanceEfficiency chance)
    : options_(options), chance_(std::move(chance)) {
  schema::check(options_, "misspecification monitor");
}

void MisspecificationMonitor::reset() {
  known_sums_.clear();
  candidate_sums_.clear();
  candidate_changes_.clear();
  verdict_ = MisspecificationVerdict{};
}

const MisspecificationVerdict& MisspecificationMonitor::update(const std::map<std::string, double>& known_posteriors,
                                                               double u_h_norm2, const std::vector<FeatureEstimate>& known,
                                                               const std::vector<FeatureEstimate>& candidates) {
  const bool counted = u_h_norm2 > 0.0 && std::any_of(known.begin(), known.end(), [](const FeatureEstimate& f) { return f.usable(); });
  if (!counted) return verdict_;
  ++verdict_.pushes;
  const bool all_below = !known_posteriors.empty() &&
                         std::all_of(known_posteriors.begin(), known_posteriors.end(),
                                     [&](const auto& p) { return p.second < options_.alarm_below; });
  verdict_.pushes_below = all_below ? verdict_.pushes_below + 1 : 0;
  for (const FeatureEstimate& f : candidates) {
    if (pushEfficiency(f, u_h_norm2)) candidate_changes_[f.name].push_back(f.delta_phi);
  }
  if (verdict_.evidence_pushes < options_.evidence_pushes) {
    accumulate(known_sums_, known, u_h_norm2);
    accumulate(candidate_sums_, candidates, u_h_norm2);
    ++verdict_.evidence_pushes;
  }
  decide();
  return verdict_;
}

std::vector<double> MisspecificationMonitor::candidateChanges(const std::string& candidate) const {
  const auto it = candidate_changes_.find(candidate);
  return it == candidate_changes_.end() ? std::vector<double>{} : it->second;
}

void MisspecificationMonitor::decide() {
  verdict_.alarm = options_.enabled && verdict_.pushes_below >= options_.alarm_after;
  verdict_.candidate_evidence = means(candidate_sums_);
  verdict_.known_evidence = means(known_sums_);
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
}

}  // namespace phri
