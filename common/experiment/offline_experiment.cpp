#include <phri/experiment/offline_experiment.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <random>

#include <phri/experiment/closed_loop.hpp>
#include <phri/inference/beta.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/util/error.hpp>

namespace phri {

std::vector<std::string> offlineConditions(const OfflineOptions& options, bool calibrated) {
  std::vector<std::string> conditions = options.features;
  if (calibrated && options.accidents) conditions.push_back("accident");
  return conditions;
}

OfflineResult runOfflineExperiment(const ExperimentSetup& setup, const OfflineOptions& options,
                                   const std::function<void(int, int)>& progress) {
  if (options.participants < 1 || options.trials < 1) throw InputError("offline experiment", "needs at least one participant and trial");
  for (const auto& f : options.features) setup.featureIndex(f, "offline experiment");
  // Every non-empty subset of the corrected features, as recorded_scoring scores real pushes.
  std::vector<std::vector<std::string>> spaces;
  for (unsigned mask = 1; mask < (1u << options.features.size()); ++mask) {
    std::vector<std::string> space;
    for (size_t i = 0; i < options.features.size(); ++i) {
      if (mask & (1u << i)) space.push_back(options.features[i]);
    }
    spaces.push_back(space);
  }
  OfflineResult result;
  const bool calibrated = setup.calibratedPopulation() != nullptr;
  result.participants = makeParticipants(options.participants, options.seed, options.ranges, setup.calibratedPopulation());
  const std::vector<std::string> conditions = offlineConditions(options, calibrated);
  const int dof = setup.task.robot->dof();
  const int total = options.participants * static_cast<int>(conditions.size()) * options.trials;
  int done = 0;
  int pushes_scored = 0;  // over every trial: the efficiencies' push index
  for (const Participant& person : result.participants) {
    for (size_t f = 0; f < conditions.size(); ++f) {
      const std::string& corrected = conditions[f];
      for (int trial = 1; trial <= options.trials; ++trial) {
        const uint64_t trial_seed = mixSeed(person.seed, f, static_cast<uint64_t>(trial));
        std::mt19937_64 rng(trial_seed);
        const double end = corrected == "human" ? options.human_window_end : options.window_end;
        ClosedLoopConfig loop;
        loop.estimators = spaces;
        loop.suggest = true;  // the other task features' ρ too, for the chance efficiencies
        loop.learn = false;
        // Asked to correct this feature once: they push at the first moment they choose to look
        // (acceptable cost 0: any table height, tilt or closeness is worth correcting).
        SimulatedHumanConfig human = setup.human;
        human.theta_star = {{corrected, 1.0}};
        human.acceptable_cost = 0.0;
        human.max_pushes_per_plan = 1;
        if (corrected == "accident") {
          human.theta_star.clear();
          human.accidental = true;
        }
        loop.human = person.apply(human, trial_seed);
        loop.human_from = std::uniform_real_distribution<double>(options.window_start, end)(rng);
        loop.sensor_seed = rng();
        loop.stop_after_estimates = 1;
        if (calibrated) {  // they choose when to start, how often to push and when to stop
          loop.human_from = 0.0;
          loop.stop_after_estimates = 0;
          loop.stop_when_person_stops = true;
        }
        loop.max_sim_time = setup.planner.start_delay + setup.task.duration + 3.0;
        ClosedLoop system(setup, loop);
        const LoopRecord record = system.run();

        OfflineTrial t;
        t.participant = person.id;
        t.trial = trial;
        t.corrected = corrected;
        t.judge_from = loop.human_from;
        t.wall_time = record.wall_time;
        if (!record.human_pushes.empty()) t.peak_force = record.human_pushes.front().force.norm();
        t.pushes = static_cast<int>(record.pushes.size());
        for (const LoopPush& push : record.pushes) t.push_times.push_back(push.reports.front().trajectory_time);
        if (!record.pushes.empty()) {
          const LoopPush& first = record.pushes.front();
          t.detected = true;
          t.push_time = first.reports.front().trajectory_time;
          t.push_duration = first.duration;
          t.u_h_norm2 = first.reports.front().estimate.u_h_norm2;
        }
        for (size_t k = 0; k < record.pushes.size(); ++k) {
          const LoopPush& push = record.pushes[k];
          const PushEstimate& first_space = push.reports.front().estimate;  // its known features and candidates: all
          for (const auto* estimates : {&first_space.features, &first_space.candidates}) {
            for (const FeatureEstimate& e : *estimates) {
              if (const auto rho = pushEfficiency(e, first_space.u_h_norm2)) {
                result.efficiencies.push_back({pushes_scored, e.name, corrected, *rho});
              }
            }
          }
          ++pushes_scored;
          for (size_t s = 0; s < spaces.size(); ++s) {
            for (const FeatureEstimate& e : push.reports[s].estimate.features) {
              OfflineSample sample;
              sample.participant = person.id;
              sample.trial = trial;
              sample.push = static_cast<int>(k);
              sample.corrected = corrected;
              sample.known = fmt::format("{}", fmt::join(spaces[s], "+"));
              sample.known_count = static_cast<int>(spaces[s].size());
              sample.feature = e.name;
              sample.relevant = e.name == corrected;
              sample.delta_phi = e.delta_phi;
              sample.u_h_norm2 = push.reports[s].estimate.u_h_norm2;
              sample.u_star_norm2 = e.u_star_norm2;
              sample.beta = e.beta;
              sample.status = toString(e.status());
              if (e.usable()) {
                sample.beta_authors = betaHat(BetaVariant::kAuthors, sample.u_h_norm2, sample.u_star_norm2, sample.known_count);
                sample.beta_paper = betaHat(BetaVariant::kPaper, sample.u_h_norm2, sample.u_star_norm2, dof);
              }
              result.samples.push_back(sample);
            }
          }
        }
        result.trials.push_back(t);
        if (progress) progress(++done, total);
      }
    }
  }

  // P(β̂ | r) per feature and relevance, from the converged samples (β̂ = 0 means no estimate).
  std::map<std::string, std::vector<double>> by_class[2];
  for (const auto& s : result.samples) {
    if (s.status == toString(CorrectionStatus::kConverged) && s.beta > 0.0) by_class[s.relevant][s.feature].push_back(s.beta);
  }
  result.model.variant = setup.inference.estimator.variant;
  result.model.prior_relevant = 0.5;
  result.model.monotone_in_beta = setup.inference.relevance.monotone_in_beta;
  for (const auto& feature : options.features) {
    FeatureRelevance relevance;
    for (int r = 1; r >= 0; --r) {
      const auto& values = by_class[r][feature];
      if (values.size() < 2) {
        throw InputError("offline experiment", "fewer than two " + std::string(r ? "relevant" : "irrelevant") +
                                                   " samples of '" + feature + "' to fit: run more participants or trials");
      }
      const ChiSquaredFit fit = fitChiSquared(values);
      (r ? relevance.relevant : relevance.irrelevant) = fit.distribution;
      result.fits.push_back({feature, r == 1, fit});
    }
    result.model.features[feature] = relevance;
  }
  const std::string fallback = result.model.features.count("table") ? "table" : options.features.front();
  result.model.fallback = result.model.features.at(fallback);
  // A small experiment leaves some features without a rate (they fall back to the largest).
  result.model.chance_efficiency.rates = fitChanceEfficiency(result.efficiencies, "offline experiment", 20, true);
  return result;
}

}  // namespace phri
