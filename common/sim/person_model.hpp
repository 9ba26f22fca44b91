#pragma once
/// @file
/// How a population of people push, as distributions estimated from real recorded pushes
/// (`phri calibrate-people`), and the draws a simulated person makes from them.
///
/// A push is described in "displacement space": x = sign(μ)·u_H, the direction the push moves
/// the deformed waypoints (ξ_H − ξ_R = μ·H·u_H), so the same numbers hold for any torque sign.
/// Relative to the steepest-descent direction d of the person's intended feature through the
/// deformation (the direction Bobu et al. 2018, eq. 1, would make most likely), a push is
///   x̂ = κ·d + √(1 − κ²)·e,   e ⊥ d, ‖e‖ = 1,
/// with efficiency ρ = κ² (for a linear feature exactly ‖u*_H‖² / ‖u_H‖², the quantity the
/// authors' β̂ is built from) and e the part of the push the feature ignores.

#include <Eigen/Core>
#include <map>
#include <random>
#include <string>

namespace phri {

/// A normal distribution of a person-level offset plus per-push scatter (a one-way random
/// effects model): value = mean[feature] + person offset + push noise.
struct RandomEffect {
  std::map<std::string, double> mean;  ///< by intended feature ("accident" too); "default" for the rest
  double between_person_sd = 0.0;      ///< sd of the person offset
  double within_person_sd = 0.0;       ///< sd of one push around its person's value (pooled)
  /// Per intended feature where it has its own (people correct some features more evenly).
  std::map<std::string, double> within_person_sd_by_feature;
  double meanFor(const std::string& feature) const;
  double withinSdFor(const std::string& feature) const;
};

/// The direction of the part of a push its feature ignores: e = unit(P⊥ z), z ~ N(mean, covariance)
/// in displacement space, P⊥ removing the intended direction.
struct ResidualDirection {
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  int samples = 0;  ///< pushes it was estimated from
};

/// value = shift + exp(N(log_mean, log_sd²)).
struct LogNormal {
  double log_mean = 0.0;  ///< mean of ln(value − shift)
  double log_sd = 0.0;    ///< sd of ln(value − shift)
  double shift = 0.0;     ///< the smallest possible value
  double median() const;
  double draw(std::mt19937_64& rng) const;
};

/// A population of people, as phri calibrate-people writes it (deploy/config/people.yaml).
struct PersonPopulation {
  int dof = 7;
  RandomEffect efficiency;   ///< of logit(ρ) = ln(ρ / (1 − ρ))
  /// Of ln ‖u‖ (N·m) of the push a person means, before the robot's detection: a push is only
  /// felt (and recorded) when some |u_j| exceeds detection_thresholds_j, so recorded sizes are
  /// this distribution truncated along each push's direction (fitted as such).
  RandomEffect magnitude;
  /// N·m per joint: the torque monitor's thresholds the recordings were made with; a person
  /// pushes at least this hard on some joint (the arm yields only then). Empty: no threshold.
  Eigen::VectorXd detection_thresholds;
  /// By intended feature; "default" (pooled over features) for a feature without its own.
  std::map<std::string, ResidualDirection> residual;
  /// An accidental bump has no intended feature: its whole direction is N(mean, covariance).
  ResidualDirection accident;
  LogNormal first_push;      ///< trajectory time of a task's first push, s
  /// Time between consecutive pushes of a task, s. Its shift is the shortest gap recorded: the
  /// pilot's gaps start at 0.59 s, as no recording system registers pushes closer together.
  LogNormal gap;
  /// After each push, the probability that the person stops correcting for the rest of the task
  /// (gives up, or is done) although the robot still displeases them.
  double stop_probability = 0.4;
  /// s, peak-to-end force profile length; not in the recordings (they hold no durations), so set,
  /// not fitted. A push never lasts longer than its gap minus `release_margin`.
  double push_duration = 0.5;
  double release_margin = 0.2;  ///< s between one push's end and the next's start, at least
  std::string source;           ///< what it was fitted on (data, pushes, people, commit)

  /// The key of `feature`'s residual direction: its own, or "default".
  const std::string& residualKey(const std::string& feature) const;
  const ResidualDirection& residualFor(const std::string& feature) const { return residual.at(residualKey(feature)); }
  /// Throws InputError naming `where` when a size, covariance or probability is invalid.
  void validate(const std::string& where) const;
};

/// One person of a population: their own offsets of efficiency and magnitude.
struct PersonTraits {
  double efficiency_offset = 0.0;  ///< added to logit(ρ)
  double magnitude_offset = 0.0;   ///< added to ln ‖u_H‖
};

/// Draws the calibrated person's pushes. Every draw uses the caller's generator: a seed fixes all.
class PersonModel {
 public:
  PersonModel(PersonPopulation population, PersonTraits traits);
  static PersonTraits drawTraits(const PersonPopulation& population, std::mt19937_64& rng);

  /// Unit push direction in displacement space for a correction of `feature` whose
  /// steepest-descent direction (displacement space, any length > 0) is `descent`.
  Eigen::VectorXd correctionDirection(const std::string& feature, const Eigen::VectorXd& descent,
                                      std::mt19937_64& rng) const;
  /// Unit direction of an accidental bump.
  Eigen::VectorXd accidentDirection(std::mt19937_64& rng) const;
  /// ‖u_H‖ of a push of `feature` ("accident" for a bump) along unit `direction` (u or x space:
  /// only |direction_j| matters), N·m: drawn from the magnitude distribution above the smallest
  /// size the robot detects along that direction.
  double magnitude(const std::string& feature, const Eigen::VectorXd& direction, std::mt19937_64& rng) const;
  double firstPushTime(std::mt19937_64& rng) const;  ///< s of trajectory time
  double gap(std::mt19937_64& rng) const;            ///< s to the next push's start
  bool stopsAfterPush(std::mt19937_64& rng) const;

  const PersonPopulation& population() const { return population_; }
  const PersonTraits& traits() const { return traits_; }

 private:
  Eigen::VectorXd drawResidual(const ResidualDirection& residual, const Eigen::MatrixXd& root,
                               std::mt19937_64& rng) const;

  PersonPopulation population_;
  PersonTraits traits_;
  std::map<std::string, Eigen::MatrixXd> residual_roots_;  // covariance square roots
  Eigen::MatrixXd accident_root_;
};

/// The smallest ‖u‖ at which a push along unit `direction` exceeds some threshold (0 without
/// thresholds; +inf when the direction has no component on any joint).
double detectableMagnitude(const Eigen::VectorXd& thresholds, const Eigen::VectorXd& direction);

/// The symmetric square root of a covariance (negative eigenvalues from rounding clamped to 0).
Eigen::MatrixXd covarianceRoot(const Eigen::MatrixXd& covariance);

}  // namespace phri
