#include <phri/experiment/recorded_scoring.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include <phri/inference/relevance_filter.hpp>

namespace phri {
namespace {

/// The plan a recorded push deformed, on the task's waypoint clock.
Trajectory recordedPlan(const RecordedPush& push, const Task& task) {
  Trajectory plan;
  plan.waypoints = push.plan;
  plan.times = Eigen::VectorXd::LinSpaced(push.plan.rows(), 0.0, task.waypoint_spacing * (push.plan.rows() - 1));
  return plan;
}

/// A scored row as the monitor sees a known feature's estimate: its ‖u*‖² and solver outcome.
FeatureEstimate scoredEstimate(const ScoredFeature& row) {
  FeatureEstimate f;
  f.name = row.feature;
  f.u_star_norm2 = row.u_star_norm2;
  f.correction.status = row.status;
  return f;
}

/// Each row's sequential posterior: one filter per (participant, run), pushes in index order.
void applySequentialRelevance(std::vector<ScoredFeature>& rows, const RelevanceFilterOptions& options) {
  std::vector<size_t> order(rows.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::tie(rows[a].participant, rows[a].run, rows[a].push) < std::tie(rows[b].participant, rows[b].run, rows[b].push);
  });
  std::map<std::pair<int, std::string>, RelevanceFilter> filters;
  std::map<std::pair<int, std::string>, std::pair<int, int>> seen;  // run → (last push, pushes before it)
  for (size_t i : order) {
    ScoredFeature& row = rows[i];
    auto [place, fresh] = seen.try_emplace({row.participant, row.run}, row.push, 0);
    if (!fresh && place->second.first != row.push) place->second = {row.push, place->second.second + 1};
    row.run_position = place->second.second;
    auto it = filters.try_emplace({row.participant, row.run}, options).first;
    row.p_relevant_sequential = row.status == CorrectionStatus::kConverged ? it->second.update(row.feature, row.log_likelihood_ratio)
                                                                           : it->second.posterior(row.feature);
  }
}

}  // namespace

std::vector<ScoredFeature> scoreRecordedPushes(const RecordedPushFile& data, const Task& task,
                                               const InferenceConfig& config) {
  const FeatureSet all = task.featureSet();
  const TrajectoryDeformation deformation(task.deformation_window, task.deformation_mu);
  std::map<std::vector<std::string>, BetaEstimator> estimators;  // one per hypothesis space
  std::vector<ScoredFeature> rows;
  for (const RecordedPush& push : data.pushes) {
    auto it = estimators.find(push.known);
    if (it == estimators.end()) {
      it = estimators.emplace(push.known, BetaEstimator(all.subset(push.known), deformation, config.relevance,
                                                        config.estimator)).first;
      it->second.setCandidatesWhenNeeded(all, /*for_monitor=*/false);  // the monitor runs in suggestForRecordedRuns
    }
    BetaEstimator& estimator = it->second;
    const Trajectory plan = recordedPlan(push, task);
    const PushEstimate estimate = estimator.estimateWithWindow(plan, push.window_start, push.u_h);
    const int k = static_cast<int>(estimate.features.size());
    const std::map<std::string, double> efficiencies = pushEfficiencies(estimate);
    for (const FeatureEstimate& f : estimate.features) {
      ScoredFeature row;
      row.push = push.index;
      row.participant = push.participant;
      row.run = push.run;
      row.feature = f.name;
      row.relevant = push.corrected == f.name;
      row.corrected = push.corrected;
      row.known_count = k;
      row.delta_phi = f.delta_phi;
      row.authors_delta_phi = push.authors_delta_phi.at(f.name);
      row.u_h_norm2 = estimate.u_h_norm2;
      row.u_star_norm2 = f.u_star_norm2;
      row.status = f.status();
      if (f.usable()) {
        row.beta_authors = betaHat(BetaVariant::kAuthors, estimate.u_h_norm2, f.u_star_norm2, k);
        row.beta_paper = betaHat(BetaVariant::kPaper, estimate.u_h_norm2, f.u_star_norm2, static_cast<int>(push.u_h.size()));
      }
      row.authors_beta = push.authors_beta.at(f.name);
      const auto w = push.authors_weight.find(f.name);
      row.authors_weight = w == push.authors_weight.end() ? 0.0 : w->second;
      row.p_relevant = f.p_relevant;
      row.log_likelihood_ratio = f.log_likelihood_ratio;
      row.push_efficiencies = efficiencies;
      rows.push_back(row);
    }
  }
  applySequentialRelevance(rows, config.learner.relevance);
  return rows;
}

std::vector<ScoredFeature> rescoreHeldOut(const std::vector<ScoredFeature>& rows, const InferenceConfig& config,
                                          RelevanceFitOptions fit) {
  const BetaVariant variant = config.estimator.variant;  // the β̂ the rows' P(r | β̂) was computed with
  fit.variant = variant;
  std::map<int, RelevanceModel> models;  // by held-out participant
  for (const ScoredFeature& row : rows) models.emplace(row.participant, RelevanceModel{});
  for (auto& [participant, model] : models) {
    std::vector<RelevanceSample> samples;
    for (const ScoredFeature& row : rows) {
      const double beta = row.beta(variant);
      if (row.participant == participant || row.status != CorrectionStatus::kConverged || !(beta > 0.0)) continue;
      samples.push_back({row.feature, row.relevant, beta, row.known_count});
    }
    fit.source = "recorded pushes without participant " + std::to_string(participant);
    model = fitRelevance(samples, fit).model;
    model.prior_relevant = config.relevance.prior_relevant;
    model.monotone_in_beta = config.relevance.monotone_in_beta;
    model.fallback = config.relevance.fallback;
    model.rival_outlier_share = config.relevance.rival_outlier_share;
    // Rows scored with rival evidence carry every feature's ρ: refit the chance and the rivals
    // on the others too (a feature too sparse for either takes no rival evidence).
    if (config.relevance.usesRivals()) {
      std::vector<EfficiencySample> others;
      std::set<int> seen;
      for (const ScoredFeature& row : rows) {
        if (row.participant == participant || !seen.insert(row.push).second) continue;
        for (const auto& [feature, rho] : row.push_efficiencies) others.push_back({row.push, feature, row.corrected, rho});
      }
      if (!others.empty()) {
        model.chance_efficiency.rates = fitChanceEfficiency(others, fit.source, 20, true);
        model.rivals = fitRivalStrength(others, model, fit.source);
      }
    }
  }
  std::vector<ScoredFeature> out = rows;
  for (ScoredFeature& row : out) {
    if (row.status != CorrectionStatus::kConverged) continue;
    const RelevanceModel& model = models.at(row.participant);
    const double beta = row.beta(variant);
    row.log_likelihood_ratio = model.logLikelihoodRatio(row.feature, beta, row.known_count);
    row.log_likelihood_ratio += model.rivalEvidence(row.feature, row.push_efficiencies);
    row.p_relevant = model.probabilityRelevantGiven(row.log_likelihood_ratio);
  }
  applySequentialRelevance(out, config.learner.relevance);
  return out;
}

RecordedSuggestions suggestForRecordedRuns(const RecordedPushFile& data, const Task& task, const InferenceConfig& config,
                                           const std::vector<ScoredFeature>& rows, const MisspecificationOptions& options,
                                           bool hold_out_participant) {
  const FeatureSet all = task.featureSet();
  const TrajectoryDeformation deformation(task.deformation_window, task.deformation_mu);
  RecordedSuggestions out;
  std::map<std::vector<std::string>, BetaEstimator> estimators;  // candidates, per hypothesis space
  std::map<int, std::vector<FeatureEstimate>> candidates_of;      // by push
  std::map<int, const RecordedPush*> push_of;
  std::vector<EfficiencySample> candidate_efficiencies;
  for (const RecordedPush& push : data.pushes) {
    push_of[push.index] = &push;
    auto it = estimators.find(push.known);
    if (it == estimators.end()) {
      std::vector<std::string> others;
      for (const std::string& name : all.learnableNames()) {
        if (std::find(push.known.begin(), push.known.end(), name) == push.known.end()) others.push_back(name);
      }
      it = estimators.emplace(push.known, BetaEstimator(all.subset(others), deformation, config.relevance, config.estimator)).first;
    }
    const Trajectory plan = recordedPlan(push, task);
    const PushEstimate estimate = it->second.estimateWithWindow(plan, push.window_start, push.u_h);
    for (const FeatureEstimate& f : estimate.features) {
      out.candidates.push_back({push.index, f.name, f.status(), f.usable() ? f.u_star_norm2 / estimate.u_h_norm2 : 0.0});
      if (const auto rho = pushEfficiency(f, estimate.u_h_norm2)) {
        candidate_efficiencies.push_back({push.index, f.name, push.corrected, *rho});
      }
    }
    candidates_of[push.index] = estimate.features;
  }
  // Every feature's share of every push: the known ones' (rows) first, then the candidates'.
  for (const ScoredFeature& row : rows) {
    if (const auto rho = pushEfficiency(scoredEstimate(row), row.u_h_norm2)) {
      out.efficiencies.push_back({row.push, row.feature, row.corrected, *rho});
    }
  }
  out.efficiencies.insert(out.efficiencies.end(), candidate_efficiencies.begin(), candidate_efficiencies.end());
  // The known features' rows of each push, runs in order, pushes in index order.
  std::map<std::pair<int, std::string>, std::map<int, std::vector<const ScoredFeature*>>> runs;
  for (const ScoredFeature& row : rows) runs[{row.participant, row.run}][row.push].push_back(&row);
  std::map<int, ChanceEfficiency> held_out;  // by participant
  if (hold_out_participant) {
    for (const auto& [key, _] : runs) {
      if (held_out.count(key.first)) continue;
      std::vector<EfficiencySample> others;
      for (const EfficiencySample& s : out.efficiencies) {
        if (push_of.at(s.push)->participant != key.first) others.push_back(s);
      }
      held_out[key.first].rates = fitChanceEfficiency(others, "recorded pushes without participant " + std::to_string(key.first));
    }
  }
  for (const auto& [key, pushes] : runs) {
    MisspecificationMonitor monitor(options, hold_out_participant ? held_out.at(key.first) : config.relevance.chance_efficiency);
    RunSuggestion run;
    run.participant = key.first;
    run.run = key.second;
    const RecordedPush& first = *push_of.at(pushes.begin()->first);
    run.known = first.known;
    run.corrected = first.corrected;
    for (const auto& [index, features] : pushes) {
      std::map<std::string, double> posteriors;
      std::vector<FeatureEstimate> known;
      double u_h_norm2 = 0.0;
      for (const ScoredFeature* row : features) {
        posteriors[row->feature] = row->p_relevant_sequential;
        known.push_back(scoredEstimate(*row));
        u_h_norm2 = row->u_h_norm2;
      }
      ++run.pushes;
      if (monitor.update(posteriors, u_h_norm2, known, candidates_of.at(index)).alarm && run.first_alarm_push < 0) {
        run.first_alarm_push = run.pushes;
      }
    }
    run.verdict = monitor.verdict();
    out.runs.push_back(std::move(run));
  }
  return out;
}

}  // namespace phri
