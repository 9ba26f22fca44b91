#include <phri/experiment/people_comparison.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include <phri/evaluation/ks_test.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

const char* relevanceName(bool relevant) { return relevant ? "relevant" : "irrelevant"; }

double weightedMedian(const std::vector<double>& v, const std::vector<double>& w) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  const double half = 0.5 * std::accumulate(w.begin(), w.end(), 0.0);
  double sum = 0.0;
  for (size_t i : order) {
    sum += w[i];
    if (sum >= half) return v[i];
  }
  return v[order.back()];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void addRunValues(std::vector<ComparedValue>& out, const std::string& source, const std::string& feature, bool relevant,
                  int pushes, const std::vector<double>& gaps) {
  out.push_back({source, "pushes_per_task", feature, relevanceName(relevant), static_cast<double>(pushes)});
  out.push_back({source, "pushes_per_task", "all", relevanceName(relevant), static_cast<double>(pushes)});
  if (relevant) {  // a recording's gaps once (its relevant re-scoring), like its pushes
    for (double g : gaps) out.push_back({source, "gap", "all", "all", g});
  }
}

// One (push, space, known feature) row: ρ and ‖u_H‖ once per physical push (`first`), β̂ per
// row; ρ and β̂ only from a converged u*.
void addPushValues(std::vector<ComparedValue>& out, const std::string& source, const std::string& feature,
                   const std::string& relevance, const std::string& condition, bool first, bool converged, double u_h_norm2,
                   double u_star_norm2, double beta_authors, double beta_paper) {
  if (first) {
    out.push_back({source, "u_h_norm", feature, relevance, std::sqrt(u_h_norm2), condition});
    if (converged && u_h_norm2 > 0.0) out.push_back({source, "rho", feature, relevance, u_star_norm2 / u_h_norm2, condition});
  }
  if (converged) {
    out.push_back({source, "beta_authors", feature, relevance, beta_authors, condition});
    out.push_back({source, "beta_paper", feature, relevance, beta_paper, condition});
  }
}

}  // namespace

std::vector<ComparedValue> realValues(const std::vector<ScoredFeature>& scored, const std::vector<ObservedRun>& runs) {
  std::vector<ComparedValue> out;
  std::set<std::tuple<int, double, std::string>> seen;  // (participant, ‖u_H‖², feature): one physical push
  for (const auto& s : scored) {
    const bool converged = s.status == CorrectionStatus::kConverged;
    const std::string relevance = relevanceName(s.relevant);
    addPushValues(out, "real", s.feature, relevance, s.corrected, seen.emplace(s.participant, s.u_h_norm2, s.feature).second,
                  converged, s.u_h_norm2, s.u_star_norm2, s.beta_authors, s.beta_paper);
  }
  for (const auto& run : runs) {
    // Which one-feature robot a run had is its relevance; the known feature is the corrected
    // one when relevant (irrelevant runs are pooled by the known feature: unknown here).
    if (run.relevant) addRunValues(out, "real", run.corrected, true, run.pushes, run.gaps);
    else addRunValues(out, "real", "any", false, run.pushes, run.gaps);
  }
  return out;
}

std::vector<ComparedValue> simulatedValues(const OfflineResult& result) {
  std::vector<ComparedValue> out;
  std::set<std::tuple<int, int, std::string, int, std::string>> seen;
  for (const auto& s : result.samples) {
    const bool converged = s.status == toString(CorrectionStatus::kConverged);
    const std::string relevance = relevanceName(s.relevant);
    addPushValues(out, "simulated", s.feature, relevance, s.corrected,
                  seen.emplace(s.participant, s.trial, s.corrected, s.push, s.feature).second, converged, s.u_h_norm2,
                  s.u_star_norm2, s.beta_authors, s.beta_paper);
  }
  std::set<std::string> features;
  for (const auto& t : result.trials) {
    if (t.corrected != "accident") features.insert(t.corrected);
  }
  for (const auto& t : result.trials) {
    if (t.pushes == 0) continue;  // the pilot holds only runs with a push
    std::vector<double> gaps;
    for (size_t i = 1; i < t.push_times.size(); ++i) gaps.push_back(t.push_times[i] - t.push_times[i - 1]);
    if (features.count(t.corrected)) addRunValues(out, "simulated", t.corrected, true, t.pushes, gaps);
    for (const auto& f : features) {
      if (f != t.corrected) addRunValues(out, "simulated", "any", false, t.pushes, {});
    }
  }
  return out;
}

std::vector<ComparisonRow> compareValues(const std::vector<ComparedValue>& values) {
  using Key = std::tuple<std::string, std::string, std::string>;
  std::map<Key, std::vector<const ComparedValue*>> real, sim;
  for (const auto& v : values) (v.source == "real" ? real : sim)[{v.quantity, v.feature, v.relevance}].push_back(&v);
  std::vector<ComparisonRow> rows;
  for (const auto& [key, r] : real) {
    const auto it = sim.find(key);
    if (it == sim.end()) continue;
    // Weights that give the simulated values the real class's mix of conditions.
    std::map<std::string, double> real_share, sim_count;
    for (const auto* v : r) real_share[v->condition] += 1.0 / r.size();
    for (const auto* v : it->second) sim_count[v->condition] += 1.0;
    std::vector<double> real_values, sim_values, weights;
    for (const auto* v : r) real_values.push_back(v->value);
    for (const auto* v : it->second) {
      sim_values.push_back(v->value);
      const auto share = real_share.find(v->condition);
      weights.push_back(share == real_share.end() ? 0.0 : share->second / sim_count[v->condition]);
    }
    ComparisonRow row;
    std::tie(row.quantity, row.feature, row.relevance) = key;
    row.real_samples = static_cast<int>(r.size());
    row.simulated_samples = static_cast<int>(sim_values.size());
    row.real_median = median(real_values);
    const bool weighted = std::accumulate(weights.begin(), weights.end(), 0.0) > 0.0;
    row.simulated_median = weighted ? weightedMedian(sim_values, weights) : median(sim_values);
    const KsResult ks = weighted ? twoSampleKs(real_values, sim_values, weights) : twoSampleKs(real_values, sim_values);
    row.ks = ks.statistic;
    row.p_value = ks.p_value;
    row.ks_unweighted = twoSampleKs(real_values, sim_values).statistic;
    rows.push_back(row);
  }
  return rows;
}

void writeComparison(const std::vector<ComparedValue>& values, const std::vector<ComparisonRow>& rows,
                     const std::string& dir, const std::string& title) {
  std::ofstream all(dir + "/distributions.csv");
  if (!all) throw InputError(dir, "cannot write distributions.csv");
  all.precision(12);
  all << "source,quantity,feature,relevance,value\n";
  for (const auto& v : values) all << v.source << "," << v.quantity << "," << v.feature << "," << v.relevance << "," << v.value << "\n";
  std::ofstream csv(dir + "/comparison.csv");
  csv.precision(6);
  csv << "quantity,feature,relevance,real_samples,simulated_samples,real_median,simulated_median,ks,p_value,ks_unweighted\n";
  for (const auto& r : rows) {
    csv << r.quantity << "," << r.feature << "," << r.relevance << "," << r.real_samples << "," << r.simulated_samples << ","
        << r.real_median << "," << r.simulated_median << "," << r.ks << "," << r.p_value << "," << r.ks_unweighted << "\n";
  }
  std::ofstream md(dir + "/comparison.md");
  md.precision(3);
  md << "# " << title << "\n\n"
     << "Two-sample Kolmogorov–Smirnov statistic D per quantity, feature and relevance (D ≤ 0.15: the\n"
     << "calibration target where the real class has ≥ 30 samples). ρ = ‖u*‖²/‖u_H‖², ‖u_H‖ in N·m.\n"
     << "Simulated values are weighted to the real class's mix of what people were correcting\n"
     << "(the experiment runs each condition equally often); D unweighted beside it.\n\n"
     << "| quantity | feature | relevance | real n | sim n | real median | sim median | KS D | p | D unweighted |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    md << "| " << r.quantity << " | " << r.feature << " | " << r.relevance << " | " << r.real_samples << " | "
       << r.simulated_samples << " | " << r.real_median << " | " << r.simulated_median << " | " << r.ks << " | "
       << r.p_value << " | " << r.ks_unweighted << " |\n";
  }
}

}  // namespace phri
