#include <phri/experiment/people_calibration.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <phri/inference/windowed_feature.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include <phri/util/log_odds.hpp>

namespace phri {
namespace {

constexpr double kRhoFloor = 1e-4;  // logit(ρ) of a push exactly along or across its feature

double efficiencyLogit(double rho) { return logit(std::clamp(rho, kRhoFloor, 1.0 - kRhoFloor)); }

ResidualDirection meanAndCovariance(const std::vector<Eigen::VectorXd>& vectors, int dof) {
  ResidualDirection r;
  r.samples = static_cast<int>(vectors.size());
  r.mean = Eigen::VectorXd::Zero(dof);
  for (const auto& v : vectors) r.mean += v;
  r.mean /= static_cast<double>(vectors.size());
  r.covariance = Eigen::MatrixXd::Zero(dof, dof);
  for (const auto& v : vectors) r.covariance += (v - r.mean) * (v - r.mean).transpose();
  r.covariance /= static_cast<double>(std::max<size_t>(1, vectors.size() - 1));
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose());
  return r;
}

// Maximum likelihood for a given shift (the mean and sd of ln(v − shift)); values at or below
// the shift are left out (with the shift just under the minimum, only none).
LogNormal fitLogNormal(const std::vector<double>& values, const char* what, double shift = 0.0) {
  std::vector<double> logs;
  for (double v : values) {
    if (v > shift) logs.push_back(std::log(v - shift));
  }
  if (logs.size() < 2) throw InputError("people calibration", std::string("fewer than two ") + what + " to fit");
  const double mean = std::accumulate(logs.begin(), logs.end(), 0.0) / logs.size();
  double ss = 0.0;
  for (double l : logs) ss += (l - mean) * (l - mean);
  return {mean, std::sqrt(ss / logs.size()), shift};  // maximum likelihood: divide by n
}

// Per-feature means of `value` (features with enough pushes) and the pooled "default"; the
// random-effects spread of what is left after removing each push's feature mean.
RandomEffect fitEffect(const std::vector<const ObservedPush*>& pushes, const std::function<double(const ObservedPush&)>& value,
                       int min_pushes) {
  std::map<std::string, std::vector<double>> by_feature;
  std::vector<double> all;
  for (const auto* p : pushes) {
    by_feature[p->corrected].push_back(value(*p));
    all.push_back(value(*p));
  }
  RandomEffect effect;
  effect.mean["default"] = std::accumulate(all.begin(), all.end(), 0.0) / all.size();
  for (const auto& [feature, values] : by_feature) {
    if (static_cast<int>(values.size()) >= min_pushes) {
      effect.mean[feature] = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
    }
  }
  std::vector<double> centred;
  std::vector<int> groups;
  for (const auto* p : pushes) {
    centred.push_back(value(*p) - effect.meanFor(p->corrected));
    groups.push_back(p->participant);
  }
  const RandomEffectFit fit = fitOneWayRandomEffects(centred, groups);
  effect.between_person_sd = fit.between_sd;
  effect.within_person_sd = fit.within_sd;
  // Each feature with its own mean also gets its own within-person spread.
  for (const auto& [feature, mean] : effect.mean) {
    std::vector<double> own;
    std::vector<int> own_groups;
    for (size_t i = 0; i < pushes.size(); ++i) {
      if (pushes[i]->corrected == feature) {
        own.push_back(centred[i]);
        own_groups.push_back(groups[i]);
      }
    }
    if (feature != "default" && static_cast<int>(own.size()) >= min_pushes) {
      effect.within_person_sd_by_feature[feature] = fitOneWayRandomEffects(own, own_groups).within_sd;
    }
  }
  return effect;
}

double logNormalPdf(double z) { return -0.5 * z * z - 0.5 * std::log(2.0 * M_PI); }
// ln P(Z > z) for a standard normal, accurate far into both tails.
double logSurvival(double z) { return std::log(0.5 * std::erfc(z / std::sqrt(2.0))); }

// Maximises Σ ln φ((y − μ_f)/s) − ln s − ln P(Z > (ln c − μ_f)/s) over the per-feature means μ_f
// and the total sd s by coordinate-wise golden-section search (each is unimodal given the
// others); replaces the moment means and splits s² as the ANOVA split the untruncated variance.
void fitTruncatedMagnitude(const std::vector<const ObservedPush*>& pushes, RandomEffect& effect) {
  const auto key = [&](const ObservedPush& p) { return effect.mean.count(p.corrected) ? p.corrected : std::string("default"); };
  double s = std::hypot(effect.between_person_sd, effect.within_person_sd);
  const double between_share = s > 0.0 ? effect.between_person_sd * effect.between_person_sd / (s * s) : 0.0;
  const auto logLikelihood = [&](const std::string& only, double mu, double sd) {
    double sum = 0.0;
    for (const auto* p : pushes) {
      const std::string k = key(*p);
      if (!only.empty() && k != only) continue;
      const double m = only.empty() ? effect.mean.at(k) : mu;
      sum += logNormalPdf((std::log(p->magnitude) - m) / sd) - std::log(sd);
      if (p->detectable > 0.0) sum -= logSurvival((std::log(p->detectable) - m) / sd);
    }
    return sum;
  };
  const auto golden = [](double lo, double hi, const std::function<double(double)>& f) {
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = lo, b = hi, c = b - r * (b - a), d = a + r * (b - a);
    for (int i = 0; i < 80; ++i) {
      if (f(c) > f(d)) b = d; else a = c;
      c = b - r * (b - a);
      d = a + r * (b - a);
    }
    return 0.5 * (a + b);
  };
  for (int sweep = 0; sweep < 20; ++sweep) {
    for (auto& [feature, mean] : effect.mean) {
      const std::string f = feature;
      const bool used = std::any_of(pushes.begin(), pushes.end(), [&](const ObservedPush* p) { return key(*p) == f; });
      if (used) mean = golden(mean - 3.0, mean + 1.0, [&](double mu) { return logLikelihood(f, mu, s); });
    }
    s = golden(0.05, 3.0, [&](double sd) { return logLikelihood("", 0.0, sd); });
  }
  effect.between_person_sd = std::sqrt(between_share) * s;
  effect.within_person_sd = std::sqrt(1.0 - between_share) * s;
  effect.within_person_sd_by_feature.clear();  // one spread: the truncated fit estimates one
}

}  // namespace

RandomEffectFit fitOneWayRandomEffects(const std::vector<double>& values, const std::vector<int>& groups) {
  if (values.size() != groups.size() || values.size() < 2) throw InputError("random effects fit", "needs at least two values, one group each");
  std::map<int, std::vector<double>> by_group;
  for (size_t i = 0; i < values.size(); ++i) by_group[groups[i]].push_back(values[i]);
  const double n = static_cast<double>(values.size());
  const double k = static_cast<double>(by_group.size());
  RandomEffectFit fit;
  fit.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double ssw = 0.0, ssb = 0.0, sum_n2 = 0.0;
  for (const auto& [group, v] : by_group) {
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    for (double x : v) ssw += (x - m) * (x - m);
    ssb += v.size() * (m - fit.mean) * (m - fit.mean);
    sum_n2 += static_cast<double>(v.size() * v.size());
  }
  if (n - k < 1.0) {  // one push per person: no within-person information; all spread is within
    fit.within_sd = std::sqrt(ssb / std::max(1.0, k - 1.0));
    return fit;
  }
  const double msw = ssw / (n - k);
  fit.within_sd = std::sqrt(msw);
  if (k >= 2.0) {
    const double msb = ssb / (k - 1.0);
    const double n0 = (n - sum_n2 / n) / (k - 1.0);
    fit.between_sd = std::sqrt(std::max(0.0, (msb - msw) / n0));
  }
  return fit;
}

std::vector<ObservedRun> observeRuns(const RecordedPushFile& data, const std::function<bool(int)>& include) {
  std::map<std::pair<int, std::string>, std::vector<const RecordedPush*>> one_feature_runs;
  for (const RecordedPush& record : data.pushes) {
    if (include && !include(record.participant)) continue;
    if (record.known.size() == 1 && record.run_index >= 0) one_feature_runs[{record.participant, record.run}].push_back(&record);
  }
  std::vector<ObservedRun> runs;
  for (auto& [id, records] : one_feature_runs) {
    std::sort(records.begin(), records.end(), [](const auto* a, const auto* b) { return a->run_index < b->run_index; });
    ObservedRun run;
    run.participant = id.first;
    run.run = id.second;
    run.corrected = records.front()->corrected;
    run.relevant = records.front()->known.front() == run.corrected;
    run.pushes = static_cast<int>(records.size());
    run.first_push_time = records.front()->push_time;
    for (size_t i = 1; i < records.size(); ++i) {
      if (records[i]->push_time >= 0.0 && records[i - 1]->push_time >= 0.0) {
        run.gaps.push_back(records[i]->push_time - records[i - 1]->push_time);
      }
    }
    runs.push_back(run);
  }
  return runs;
}

CalibrationData observePushes(const RecordedPushFile& data, const Task& task, const std::function<bool(int)>& include,
                              const Eigen::VectorXd& thresholds) {
  CalibrationData out;
  FeatureSet features = task.featureSet();
  const TrajectoryDeformation deformation(task.deformation_window, task.deformation_mu);
  const double sign = task.deformation_mu > 0.0 ? 1.0 : -1.0;
  const int dof = task.robot->dof();
  // The same physical push appears once per hypothesis space it was re-scored for.
  std::map<std::pair<int, std::vector<double>>, bool> seen;
  std::vector<int> people;
  for (const RecordedPush& record : data.pushes) {
    if (include && !include(record.participant)) continue;
    ++out.records;
    const std::vector<double> key(record.u_h.data(), record.u_h.data() + record.u_h.size());
    if (!seen.emplace(std::make_pair(record.participant, key), true).second) continue;
    const double norm = record.u_h.norm();
    const std::string where = "push " + std::to_string(record.index);
    if (!(norm > 0.0)) {
      out.skipped.push_back(where + ": zero push");
      continue;
    }
    ObservedPush push;
    push.participant = record.participant;
    push.corrected = record.corrected;
    push.magnitude = norm;
    const Eigen::VectorXd x = sign * record.u_h / norm;
    push.detectable = std::min(norm, detectableMagnitude(thresholds, x));
    if (record.corrected == "accident") {
      push.direction = x;
    } else {
      const int f = features.find(record.corrected);
      if (f < 0) {
        out.skipped.push_back(where + ": corrected feature '" + record.corrected + "' is not the task's");
        continue;
      }
      Eigen::VectorXd g(dof);
      WindowedFeature windowed(features.feature(f), features.kinematics(), record.plan, record.window_start, deformation);
      windowed.value(Eigen::VectorXd::Zero(dof), g);
      if (!(g.norm() > 1e-12)) {
        out.skipped.push_back(where + ": the corrected feature does not respond to the push's window");
        continue;
      }
      // Displacement space: ∂Φ/∂x = sign(μ)·∂Φ/∂u. The intended direction is along ±g, the way
      // the person pushed; e is what is left.
      Eigen::VectorXd d = sign * g.normalized();
      if (x.dot(d) < 0.0) d = -d;
      const double kappa = std::min(1.0, x.dot(d));
      push.rho = kappa * kappa;
      const Eigen::VectorXd rest = x - kappa * d;
      if (!(rest.norm() > 1e-9)) {
        out.skipped.push_back(where + ": exactly along its feature (no ignored part to measure)");
        continue;
      }
      push.direction = rest.normalized();
    }
    out.pushes.push_back(push);
    if (std::find(people.begin(), people.end(), push.participant) == people.end()) people.push_back(push.participant);
  }
  out.participants = static_cast<int>(people.size());
  out.runs = observeRuns(data, include);
  return out;
}

PersonPopulation fitPopulation(const CalibrationData& data, const CalibrationOptions& options) {
  const char* where = "people calibration";
  std::vector<const ObservedPush*> corrections, accidents;
  for (const auto& p : data.pushes) (p.corrected == "accident" ? accidents : corrections).push_back(&p);
  if (static_cast<int>(corrections.size()) < options.min_residual_pushes) {
    throw InputError(where, "only " + std::to_string(corrections.size()) + " corrections; at least " +
                                std::to_string(options.min_residual_pushes) + " are needed");
  }
  const int dof = static_cast<int>(corrections.front()->direction.size());
  PersonPopulation p;
  p.dof = dof;
  p.efficiency = fitEffect(corrections, [](const ObservedPush& o) { return efficiencyLogit(o.rho); }, options.min_feature_pushes);
  std::vector<const ObservedPush*> all(corrections);
  all.insert(all.end(), accidents.begin(), accidents.end());
  p.magnitude = fitEffect(all, [](const ObservedPush& o) { return std::log(o.magnitude); }, options.min_feature_pushes);
  fitTruncatedMagnitude(all, p.magnitude);
  p.detection_thresholds = options.detection_thresholds;

  std::map<std::string, std::vector<Eigen::VectorXd>> residuals;
  std::vector<Eigen::VectorXd> pooled;
  for (const auto* c : corrections) {
    residuals[c->corrected].push_back(c->direction);
    pooled.push_back(c->direction);
  }
  p.residual["default"] = meanAndCovariance(pooled, dof);
  for (const auto& [feature, vectors] : residuals) {
    if (static_cast<int>(vectors.size()) >= options.min_residual_pushes) p.residual[feature] = meanAndCovariance(vectors, dof);
  }
  // Without enough recorded bumps, a bump is a push in no particular direction of the corrections'.
  if (static_cast<int>(accidents.size()) >= options.min_residual_pushes) {
    std::vector<Eigen::VectorXd> directions;
    for (const auto* a : accidents) directions.push_back(a->direction);
    p.accident = meanAndCovariance(directions, dof);
  } else {
    p.accident = p.residual["default"];
    p.accident.mean.setZero();
  }

  std::vector<double> first, gaps;
  int runs = 0, pushes = 0;
  for (const auto& run : data.runs) {
    ++runs;
    pushes += run.pushes;
    if (run.first_push_time > 0.0) first.push_back(run.first_push_time);
    gaps.insert(gaps.end(), run.gaps.begin(), run.gaps.end());
  }
  if (runs < 2) throw InputError(where, "fewer than two one-feature runs with push order ('index') to fit timing");
  p.first_push = fitLogNormal(first, "first-push times ('t_push')");
  // The gaps' floor: 95 % of the shortest (a shift at the minimum itself puts ln 0 in the fit).
  const double shortest = gaps.empty() ? 0.0 : *std::min_element(gaps.begin(), gaps.end());
  p.gap = fitLogNormal(gaps, "gaps between pushes", 0.95 * std::max(0.0, shortest));
  p.stop_probability = static_cast<double>(runs) / pushes;
  p.push_duration = options.push_duration;
  p.release_margin = options.release_margin;
  p.validate(where);
  return p;
}

}  // namespace phri
