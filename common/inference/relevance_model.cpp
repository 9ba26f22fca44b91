#include <phri/inference/relevance_model.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <vector>

#include <phri/formats/trajectory_file.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

ChiSquared readChiSquared(const YamlContext& node) {
  ChiSquared d;
  d.df = readDouble(node, "df");
  d.scale = readDouble(node, "scale");
  if (!(d.df > 0.0)) throw InputError(node.where + ": df", "must be positive");
  if (!(d.scale > 0.0)) throw InputError(node.where + ": scale", "must be positive");
  return d;
}

FeatureRelevance readFeature(const YamlContext& node) {
  if (!node.has("relevant") || !node.has("irrelevant")) {
    throw InputError(node.where, "needs 'relevant' and 'irrelevant' χ² entries");
  }
  return {readChiSquared(node.child("relevant")), readChiSquared(node.child("irrelevant"))};
}

Normal readNormal(const YamlContext& node) {
  Normal d;
  d.mean = readDouble(node, "mean");
  d.sd = readDouble(node, "sd");
  if (!std::isfinite(d.mean)) throw InputError(node.where + ": mean", "must be finite");
  if (!(d.sd >= Normal::kSmallestRivalSd && std::isfinite(d.sd))) {
    throw InputError(node.where + ": sd", "must be finite and at least " + std::to_string(Normal::kSmallestRivalSd));
  }
  return d;
}

/// Calls read(name, node) for each entry of the mapping of feature names under `key`, if any.
template <class Read>
void forEachFeature(const YamlContext& root, const std::string& key, Read&& read) {
  if (!root.has(key)) return;
  const YamlContext map = root.child(key);
  if (!map.node.IsMap()) throw InputError(map.where, "expected a mapping of feature names");
  for (const auto& entry : map.node) {
    const std::string name = entry.first.as<std::string>();
    read(name, map.child(name));
  }
}

void writeChiSquared(std::ostream& out, const char* key, const ChiSquared& d) {
  out.precision(17);
  out << "    " << key << ": {df: " << d.df << ", scale: " << d.scale << "}\n";
}

}  // namespace

RelevanceModel RelevanceModel::load(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  RelevanceModel model;
  model.variant = parseBetaVariant(readString(root, "variant"), path + ": variant");
  model.prior_relevant = readDouble(root, "prior_relevant", 0.5);
  model.monotone_in_beta = readBool(root, "monotone_in_beta", true);
  if (!(model.prior_relevant > 0.0 && model.prior_relevant < 1.0)) {
    throw InputError(path + ": prior_relevant", "must be strictly between 0 and 1");
  }
  forEachFeature(root, "features", [&](const std::string& name, const YamlContext& fit) { model.features[name] = readFeature(fit); });
  if (root.has("default")) model.fallback = readFeature(root.child("default"));
  forEachFeature(root, "by_k", [&](const std::string& name, const YamlContext& sizes) {
    if (!sizes.node.IsMap()) throw InputError(sizes.where, "expected a mapping of hypothesis-space sizes K");
    for (const auto& size : sizes.node) {
      const std::string key = size.first.as<std::string>();
      const YamlContext fit = sizes.child(key);
      int k = 0;
      try {
        size_t used = 0;
        k = std::stoi(key, &used);
        if (used != key.size()) k = 0;
      } catch (const std::exception&) {
        k = 0;
      }
      if (k < 1) throw InputError(fit.where, "K must be a positive integer, got '" + key + "'");
      model.by_k[name][k] = readFeature(fit);
    }
  });
  if (root.has("chance_efficiency")) {
    const YamlContext chance = root.child("chance_efficiency");
    if (!chance.node.IsMap()) throw InputError(chance.where, "expected a mapping of feature names to push efficiencies");
    for (const auto& entry : chance.node) {
      const std::string name = entry.first.as<std::string>();
      const double rate = readDouble(chance, name);
      if (!(rate > 0.0 && rate <= 1.0)) {
        throw InputError(chance.child(name).where, "must be a push efficiency in (0, 1], got " + std::to_string(rate));
      }
      model.chance_efficiency.rates[name] = rate;
    }
  }
  model.rival_outlier_share = readDouble(root, "rival_outlier_share", model.rival_outlier_share);
  if (!(model.rival_outlier_share >= 0.0 && model.rival_outlier_share < 1.0)) {
    throw InputError(path + ": rival_outlier_share", "must be in [0, 1)");
  }
  forEachFeature(root, "rival_strength", [&](const std::string& name, const YamlContext& fit) {
    if (!fit.has("relevant") || !fit.has("irrelevant")) {
      throw InputError(fit.where, "needs 'relevant' and 'irrelevant' normal entries");
    }
    model.rivals[name] = {readNormal(fit.child("relevant")), readNormal(fit.child("irrelevant"))};
  });
  if (root.has("fitted_on")) {
    YAML::Emitter flow;
    flow << YAML::Flow << root.node["fitted_on"];
    model.fitted_on = flow.c_str();
  }
  if (model.features.empty() && !model.fallback) throw InputError(path, "has no 'features' and no 'default'");
  return model;
}

void RelevanceModel::save(const std::string& path, const std::string& comment) const {
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out.precision(17);
  out << "variant: " << toString(variant) << "\n";
  out << "prior_relevant: " << prior_relevant << "\n";
  out << "monotone_in_beta: " << (monotone_in_beta ? "true" : "false") << "\n";
  out << "features:\n";
  for (const auto& [name, f] : features) {
    out << "  " << name << ":\n";
    writeChiSquared(out, "relevant", f.relevant);
    writeChiSquared(out, "irrelevant", f.irrelevant);
  }
  if (fallback) {
    out << "default:\n";
    writeChiSquared(out, "relevant", fallback->relevant);
    writeChiSquared(out, "irrelevant", fallback->irrelevant);
  }
  if (!by_k.empty()) out << "by_k:\n";
  for (const auto& [name, sizes] : by_k) {
    out << "  " << name << ":\n";
    for (const auto& [k, f] : sizes) {
      out << "    " << k << ":\n";
      writeChiSquared(out, "    relevant", f.relevant);
      writeChiSquared(out, "    irrelevant", f.irrelevant);
    }
  }
  if (!chance_efficiency.rates.empty()) out << "chance_efficiency:\n";
  for (const auto& [name, rate] : chance_efficiency.rates) out << "  " << name << ": " << rate << "\n";
  if (!rivals.empty()) {
    out.precision(6);  // a chosen constant, not a fit
    out << "rival_outlier_share: " << rival_outlier_share << "\n" << "rival_strength:\n";
    out.precision(17);
  }
  for (const auto& [name, fit] : rivals) {
    out << "  " << name << ":\n";
    out << "    relevant: {mean: " << fit.relevant.mean << ", sd: " << fit.relevant.sd << "}\n";
    out << "    irrelevant: {mean: " << fit.irrelevant.mean << ", sd: " << fit.irrelevant.sd << "}\n";
  }
  if (!fitted_on.empty()) out << "fitted_on: " << fitted_on << "\n";
  writeFileAtomically(path, out.str());
}

const FeatureRelevance& RelevanceModel::of(const std::string& feature, int k) const {
  if (k > 0) {
    const auto sizes = by_k.find(feature);
    if (sizes != by_k.end()) {
      const auto fit = sizes->second.find(k);
      if (fit != sizes->second.end()) return fit->second;
    }
  }
  const auto it = features.find(feature);
  if (it != features.end()) return it->second;
  if (fallback) return *fallback;
  throw InputError("relevance model", "has no χ² fits for feature '" + feature + "' and no default");
}

double RelevanceModel::logLikelihoodRatio(const std::string& feature, double beta, int k) const {
  if (std::isnan(beta) || beta < 0.0) {
    throw InputError("β̂ of feature '" + feature + "'", "must be a non-negative number");
  }
  const FeatureRelevance& f = of(feature, k);
  double x = std::min(beta, DBL_MAX);
  if (monotone_in_beta) {
    // d/dx of the log-likelihood ratio: a/x + b.
    const double a = 0.5 * (f.relevant.df - f.irrelevant.df);
    const double b = 0.5 * (1.0 / f.irrelevant.scale - 1.0 / f.relevant.scale);
    if (a > 0.0 && b < 0.0) x = std::min(x, a / -b);  // falls beyond its peak: hold the peak
    if (a < 0.0 && b > 0.0) x = std::max(x, -a / b);  // rises towards β̂ = 0: hold the trough
  }
  // Both log densities are finite (logPdf clamps x/scale to [DBL_MIN, 1e300]), so is their difference.
  return f.relevant.logPdf(x) - f.irrelevant.logPdf(x);
}

double RelevanceModel::probabilityRelevant(const std::string& feature, double beta, int k) const {
  return probabilityRelevantGiven(logLikelihoodRatio(feature, beta, k));
}

double RelevanceModel::probabilityRelevantGiven(double log_likelihood_ratio) const {
  return logistic(log_likelihood_ratio + logit(prior_relevant));
}

double RelevanceModel::strengthAgainstChance(const std::string& feature, double rho) const {
  return std::log(std::max(rho, kRivalFloor) / chance_efficiency.of(feature));
}

double Normal::logPdf(double x) const {
  const double z = (x - mean) / sd;
  return -0.5 * z * z - std::log(sd) - 0.5 * std::log(2.0 * M_PI);
}

std::optional<double> RelevanceModel::rivalStrength(const std::string& feature,
                                                    const std::map<std::string, double>& efficiencies) const {
  std::optional<double> strongest;
  for (const auto& [name, rho] : efficiencies) {
    if (name == feature) continue;
    const double s = strengthAgainstChance(name, rho);
    if (!strongest || s > *strongest) strongest = s;
  }
  return strongest;
}

std::pair<double, double> RelevanceModel::rivalStrengthRange() const {
  double smallest = 1.0, largest = 1.0;  // ChanceEfficiency::of gives 1 without rates
  if (!chance_efficiency.rates.empty()) {
    smallest = largest = chance_efficiency.rates.begin()->second;
    for (const auto& [name, rate] : chance_efficiency.rates) {
      smallest = std::min(smallest, rate);
      largest = std::max(largest, rate);
    }
  }
  return {std::log(kRivalFloor / largest), std::log(1.0 / smallest)};
}

double RelevanceModel::rivalLogLikelihoodRatio(const std::string& feature, double strength) const {
  if (!std::isfinite(strength)) {
    throw InputError("rival strength of feature '" + feature + "'", "must be a finite number");
  }
  const auto it = rivals.find(feature);
  if (it == rivals.end()) return 0.0;
  const std::pair<double, double> range = rivalStrengthRange();
  const double low = range.first, high = range.second;
  const double outlier = rival_outlier_share / std::max(high - low, 1e-9);
  const double kept = 1.0 - rival_outlier_share;
  const auto ratio = [&](double s) {
    return std::log(kept * std::exp(it->second.relevant.logPdf(s)) + outlier) -
           std::log(kept * std::exp(it->second.irrelevant.logPdf(s)) + outlier);
  };
  // Non-increasing: the ratio's largest value, wherever it lies, holds below it (as
  // monotone_in_beta holds β̂'s peak), and above it the ratio never rises again; linear
  // between the grid's points, which keeps it so.
  // A quarter of the narrowest sd per step (at least 256 steps) resolves both normals.
  const double narrowest = std::min(it->second.relevant.sd, it->second.irrelevant.sd);
  const int kSteps = std::max(256, static_cast<int>(std::ceil((high - low) / (0.25 * narrowest))));
  const auto at = [&](int i) { return low + (high - low) * i / kSteps; };
  std::vector<double> grid(static_cast<size_t>(kSteps) + 1);
  for (int i = 0; i <= kSteps; ++i) grid[static_cast<size_t>(i)] = ratio(at(i));
  const int peak = static_cast<int>(std::max_element(grid.begin(), grid.end()) - grid.begin());
  for (int i = 0; i < peak; ++i) grid[static_cast<size_t>(i)] = grid[static_cast<size_t>(peak)];
  for (int i = peak + 1; i <= kSteps; ++i) grid[static_cast<size_t>(i)] = std::min(grid[static_cast<size_t>(i)], grid[static_cast<size_t>(i) - 1]);
  const double position = (std::clamp(strength, low, high) - low) / (high - low) * kSteps;
  const int below = std::min(static_cast<int>(position), kSteps - 1);
  const double along = position - below;
  return (1.0 - along) * grid[static_cast<size_t>(below)] + along * grid[static_cast<size_t>(below) + 1];
}

double RelevanceModel::rivalEvidence(const std::string& feature, const std::map<std::string, double>& efficiencies) const {
  const auto own = efficiencies.find(feature);
  const std::optional<double> strength = rivalStrength(feature, efficiencies);
  if (own == efficiencies.end() || !strength || !rivals.count(feature)) return 0.0;
  const double llr = rivalLogLikelihoodRatio(feature, *strength);
  const double own_strength = strengthAgainstChance(feature, own->second);
  const bool best_explanation = own_strength > 0.0 && own_strength >= *strength;  // above its chance, and ahead
  return llr > 0.0 && !best_explanation ? 0.0 : llr;
}

double ChanceEfficiency::of(const std::string& feature) const {
  if (const auto it = rates.find(feature); it != rates.end()) return it->second;
  double largest = 0.0;
  for (const auto& [name, rate] : rates) largest = std::max(largest, rate);
  return largest > 0.0 ? largest : 1.0;
}

}  // namespace phri
