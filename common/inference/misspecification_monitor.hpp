#pragma once
/// @file
/// Misspecification alarm: notices when a task's corrections keep looking irrelevant to every
/// feature the robot knows, and names the candidate feature (one the task defines but the
/// robot does not optimise) that explains them best — or says none does.
///
/// Bobu et al. (2018) stop at "learn less from corrections the robot cannot explain"
/// (eq. 13 with P(r | β̂)); their follow-up (FERL, Bobu et al. 2021) asks the person for
/// feature traces to learn a new feature. Between the two: the robot checks the candidates it
/// already has.
///
/// Evidence per feature f and push t is the push's efficiency for that feature,
/// ρ_f = ‖u*_f‖² / ‖u_H‖² ∈ [0, 1]: the share of the push's energy that the smallest push
/// producing the same ΔΦ_f would need (eq. 5's u*). It does not scale with the hypothesis-space
/// size K (β̂ does, through its factor K), so known and candidate features compare on one scale.
///  - Alarm: the relevance posterior P(r_i = 1 | β̂_1..β̂_t) (RelevanceFilter) of every known
///    feature i has been below `alarm_below` for the last `alarm_after` converged pushes of
///    the task (nothing the robot knows explains them); or below `alarm_below_if_explained`
///    for as many pushes while a candidate is suggested (the known features are in doubt and
///    the library has a better explanation: a comparison of hypothesis spaces, not of one
///    feature against noise). With a relevance model of β̂ alone, on the pilot's real pushes the
///    second clause detects 35 instead of 23 of 36 table corrections and 32 instead of 23 of 36
///    cup corrections, with the same false alarms. A model with rival fits already weighs the
///    candidates in the posterior; there the clause adds false alarms only, so it is off by
///    default (docs/misspecification.md). An alarm that names no candidate needs
///    `unexplained_after` such pushes in a row, not `alarm_after`.
///  - Suggestion: of the candidates whose mean ρ over the task's first `evidence_pushes`
///    converged pushes is at least `explain_min`, the one with the largest ratio ρ̄_f / c_f to
///    its chance efficiency c_f (the mean ρ_f of pushes about other features that changed f,
///    fitted with the relevance model: ChanceEfficiency); "unexplained" when there is none, or
///    its ratio is not above every known feature's (a candidate must explain the pushes better
///    than what the robot already knows). Without c_f (a model that has none, c = 1) this is
///    the largest mean ρ. Why the ratio: a feature whose gradient lies along the directions
///    people push in anyway (on the JACO, the distance from the base) takes a large share of
///    every push; on the pilot's real pushes the largest ρ̄ named it in 9 of 36 table
///    corrections, the ratio in none.
/// Both are re-evaluated after every push, so the suggestion can change while the alarm stands.
/// docs/misspecification.md has the thresholds' derivation from the pilot pushes.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <phri/messages/beta_estimate.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/inference/theta_update.hpp>
#include <phri/messages/misspecification.hpp>
#include <phri/util/schema.hpp>

namespace phri {

struct MisspecificationOptions {
  bool enabled = true;
  /// Chosen on the pilot's real pushes and the simulated study (docs/misspecification.md).
  double alarm_below = 0.3;   ///< known posteriors below this count toward the alarm
  /// Known posteriors below this count toward the alarm while a candidate is suggested; 0 turns
  /// that clause off. Off by default: a relevance model with rival fits (the shipped ones) already
  /// lowers a known feature's posterior when a candidate explains the push better
  /// (RelevanceModel::rivalEvidence), and the clause would count that evidence twice. 0.7 suits
  /// a model without rival fits (docs/misspecification.md).
  double alarm_below_if_explained = 0.0;
  int alarm_after = 1;        ///< consecutive such pushes of a task that raise it
  /// Consecutive pushes below `alarm_below` that raise an alarm naming no candidate
  /// ("unexplained"; at least `alarm_after`). One push that nothing explains is most often an
  /// accidental bump or a weak push about a known feature, and the operator can act on no name;
  /// two in a row are a pattern. On the simulated study this removed 5 of 6 false alarms at seed 1
  /// and named the right feature in more of the alarms left (docs/misspecification.md).
  int unexplained_after = 2;
  int evidence_pushes = 3;    ///< the task's first pushes whose ρ names the candidate
  double explain_min = 0.3;   ///< mean ρ a candidate needs to be named

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("enabled", enabled);
    v("alarm_below", alarm_below, above(0.0) & atMost(1.0));
    v("alarm_below_if_explained", alarm_below_if_explained, nonNegative() & atMost(1.0));
    v("alarm_after", alarm_after, atLeast(1));
    v("unexplained_after", unexplained_after, atLeast(1));
    v("evidence_pushes", evidence_pushes, atLeast(1));
    v("explain_min", explain_min, nonNegative() & atMost(1.0));
  }
};

class MisspecificationMonitor {
 public:
  static constexpr const char* kUnexplained = "unexplained";

  /// `chance`: the chance efficiency of each feature (RelevanceModel::chance_efficiency);
  /// `gains`: the learning gains of the candidates that can be accepted (thetaIfAccepted).
  /// Throws InputError naming the option when one is out of range.
  explicit MisspecificationMonitor(MisspecificationOptions options = {}, ChanceEfficiency chance = {},
                                   std::map<std::string, LearningGains> gains = {});

  /// A new task: no pushes, no alarm.
  void reset();

  /// One push. `known_posteriors`: P(r_i = 1 | the task's pushes) of every known feature after
  /// this push; `known` and `candidates`: the push's estimates for the known and the candidate
  /// features (only converged ones count); `known_theta_before`: θ̂ of the known features
  /// before this push's update (kept from the task's first counted push: knownThetaBeforeTask).
  /// A push in which no known feature converged is not counted (like the relevance filter, it
  /// leaves the state as it was).
  const MisspecificationVerdict& update(const std::map<std::string, double>& known_posteriors, double u_h_norm2,
                                        const std::vector<FeatureEstimate>& known,
                                        const std::vector<FeatureEstimate>& candidates,
                                        const std::map<std::string, double>& known_theta_before = {});

  const MisspecificationVerdict& verdict() const { return verdict_; }
  /// θ of `candidate` learned from 0 by eq. 14 (fixedUpdate, with its gains) over the ΔΦ of
  /// each counted push of the task whose solve converged or found no change, in push order:
  /// where an accepted candidate starts (ThetaLearnerNode). 0 without gains or pushes.
  double thetaIfAccepted(const std::string& candidate) const;
  /// θ̂ of the known feature before the task's first counted push; nullopt when the task has
  /// none yet or the caller gave none.
  std::optional<double> knownThetaBeforeTask(const std::string& known) const;
  const MisspecificationOptions& options() const { return options_; }

  /// The task's evidence so far, to persist; restore() resumes it and the verdict it gives.
  const MisspecificationEvidence& evidence() const { return evidence_; }
  /// Throws InputError naming `where` and what is wrong when `evidence` cannot have come from a
  /// monitor with these gains (a count out of order, a share outside [0, 1] per push, a θ that
  /// is not finite, beyond its gains' cap or without gains, a known θ̂ before any push or not
  /// finite); the monitor is then unchanged.
  void restore(MisspecificationEvidence evidence, const std::string& where);

 private:
  void decide();

  MisspecificationOptions options_;
  ChanceEfficiency chance_;
  std::map<std::string, LearningGains> gains_;
  MisspecificationEvidence evidence_;
  MisspecificationVerdict verdict_;
};

}  // namespace phri
