#include <phri/inference/relevance_fit.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <phri/util/error.hpp>

namespace phri {
namespace {

nlohmann::json fitJson(const ChiSquaredFit& fit) {
  return {{"df", fit.distribution.df},
          {"scale", fit.distribution.scale},
          {"log_likelihood", fit.log_likelihood},
          {"ks_statistic", fit.ks_statistic},
          {"samples", fit.samples}};
}

/// Throws InputError naming `source` for a ρ outside [0, 1].
void checkEfficiency(const EfficiencySample& s, const std::string& source) {
  if (!(s.rho >= 0.0 && s.rho <= 1.0)) {
    throw InputError(source, "a push efficiency of '" + s.feature + "' is " + std::to_string(s.rho) + ", outside [0, 1]");
  }
}

}  // namespace

RelevanceFitResult fitRelevance(const std::vector<RelevanceSample>& samples, const RelevanceFitOptions& options) {
  if (options.min_samples_per_k < 2) throw InputError("min_samples_per_k", "must be at least 2");
  // [feature][k][r] → β̂; k = 0 collects every sample (the pooled fit).
  std::map<std::string, std::map<int, std::array<std::vector<double>, 2>>> groups;
  for (const auto& s : samples) {
    if (!(s.beta > 0.0)) throw InputError(options.source, "a β̂ sample of '" + s.feature + "' is not positive");
    if (s.k < 0) throw InputError(options.source, "a sample of '" + s.feature + "' has a negative K");
    groups[s.feature][0][s.relevant].push_back(s.beta);
    if (s.k > 0) groups[s.feature][s.k][s.relevant].push_back(s.beta);
  }
  if (groups.empty()) throw InputError(options.source, "has no samples");
  RelevanceFitResult result;
  result.model.variant = options.variant;
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& [feature, by_k] : groups) {
    for (const auto& [k, classes] : by_k) {
      counts[feature][k == 0 ? "all" : std::to_string(k)] = {classes[0].size(), classes[1].size()};
      const bool pooled = k == 0;
      const size_t needed = pooled ? 2 : static_cast<size_t>(options.min_samples_per_k);
      if (classes[0].size() < needed || classes[1].size() < needed) {
        if (pooled) {
          throw InputError(options.source, "feature '" + feature + "' needs at least 2 samples with relevant = " +
                                               std::string(classes[0].size() < 2 ? "0" : "1"));
        }
        result.report[feature]["k_pooled"].push_back(k);
        continue;
      }
      const ChiSquaredFit relevant = fitChiSquared(classes[1]), irrelevant = fitChiSquared(classes[0]);
      const FeatureRelevance fits{relevant.distribution, irrelevant.distribution};
      nlohmann::json& entry = pooled ? result.report[feature] : result.report[feature]["k"][std::to_string(k)];
      entry["relevant"] = fitJson(relevant);
      entry["irrelevant"] = fitJson(irrelevant);
      if (pooled) {
        result.model.features[feature] = fits;
      } else {
        result.model.by_k[feature][k] = fits;
      }
    }
  }
  // One line of YAML flow (JSON is YAML): what the fits were made from.
  result.model.fitted_on = nlohmann::json{{"samples", options.source},
                                          {"variant", toString(options.variant)},
                                          {"min_samples_per_k", options.min_samples_per_k},
                                          {"counts_irrelevant_relevant", counts}}
                               .dump();
  return result;
}

std::map<std::string, double> fitChanceEfficiency(const std::vector<EfficiencySample>& samples, const std::string& source,
                                                  int min_samples, bool skip_sparse) {
  std::map<std::string, std::pair<double, int>> sums;  // Σρ, pushes about another feature
  for (const EfficiencySample& s : samples) {
    checkEfficiency(s, source);
    auto& [sum, count] = sums[s.feature];
    if (s.corrected == s.feature || s.corrected == "accident" || s.rho == 0.0) continue;
    sum += s.rho;
    ++count;
  }
  std::map<std::string, double> chance;
  for (const auto& [feature, sum_count] : sums) {
    const auto [sum, count] = sum_count;
    if (count < min_samples) {
      if (skip_sparse) continue;
      throw InputError(source, "feature '" + feature + "' changed in " + std::to_string(count) +
                                   " pushes about another feature, fewer than the " + std::to_string(min_samples) +
                                   " a chance efficiency needs");
    }
    chance[feature] = sum / count;
  }
  if (chance.empty() && !skip_sparse) {
    throw InputError(source, "has no pushes: no chance efficiency to fit");
  }
  return chance;
}

std::map<std::string, RivalRelevance> fitRivalStrength(const std::vector<EfficiencySample>& samples,
                                                       const RelevanceModel& model, const std::string& source,
                                                       int min_samples) {
  std::map<int, std::map<std::string, double>> efficiencies;  // by push
  std::map<int, std::string> corrected;
  for (const EfficiencySample& s : samples) {
    checkEfficiency(s, source);
    efficiencies[s.push][s.feature] = s.rho;
    corrected[s.push] = s.corrected;
  }
  std::map<std::string, std::array<std::vector<double>, 2>> strengths;  // feature → [r = 0, r = 1]
  for (const auto& [push, rho] : efficiencies) {
    for (const auto& [feature, _] : rho) {
      if (const auto s = model.rivalStrength(feature, rho)) strengths[feature][corrected[push] == feature].push_back(*s);
    }
  }
  const auto fitNormal = [](const std::vector<double>& v) {
    Normal d;
    for (double x : v) d.mean += x / static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - d.mean) * (x - d.mean);
    d.sd = std::max(std::sqrt(ss / static_cast<double>(v.size())), Normal::kSmallestRivalSd);
    return d;
  };
  std::map<std::string, RivalRelevance> fits;
  for (const auto& [feature, by_r] : strengths) {
    if (static_cast<int>(std::min(by_r[0].size(), by_r[1].size())) < min_samples) continue;
    fits[feature] = {fitNormal(by_r[1]), fitNormal(by_r[0])};
  }
  return fits;
}

}  // namespace phri
