#pragma once
/// @file
/// Simulated study participants: each a person with their own skill, noise and bias, drawn
/// from one seed.

#include <cstdint>
#include <vector>

#include <phri/sim/simulated_human.hpp>

namespace phri {

/// How the simulated people of an experiment vary (Bobu et al. 2018 recruited 12 people who
/// had never used the robot; these ranges give each simulated one a personality).
struct ParticipantRanges {
  double skill_min = 0.4, skill_max = 0.9;           ///< direction accuracy (SimulatedHumanConfig::skill)
  double noise_min = 0.05, noise_max = 0.25;          ///< relative std of the push force
  double force_min = 12.0, force_max = 20.0;          ///< N, typical peak force
  /// m: the person's bias — where they hold the hand, off its centre in a direction of their
  /// own. The off-centre force adds a moment they do not mean, on every push.
  double grip_offset_max = 0.04;
  /// Their tolerance: the preset's acceptable cost times a factor in this range.
  double tolerance_min = 0.8, tolerance_max = 1.25;
};

struct Participant {
  int id = 0;
  double skill = 0.9;
  double magnitude_noise = 0.1;
  double force = 15.0;
  Eigen::Vector3d grip_offset = Eigen::Vector3d::Zero();
  double tolerance = 1.0;
  PersonTraits traits;  ///< a calibrated person's own offsets (PersonStyle::kCalibrated)
  uint64_t seed = 0;  ///< the person's own randomness; trial seeds derive from it

  /// `base` (human_sim.yaml's person) with this participant's traits; the acceptable cost is
  /// scaled by the tolerance, and the push noise is seeded by `trial_seed`. A calibrated base
  /// keeps its population and takes this participant's PersonTraits; the wrench person's
  /// skill, noise, force and grip offset apply to the wrench style only.
  SimulatedHumanConfig apply(SimulatedHumanConfig base, uint64_t trial_seed) const;
};

/// `count` participants drawn with std::mt19937_64 from `seed`: the same seed, the same people.
/// With a `population`, each also draws PersonTraits from it (after the ranges' draws, so the
/// wrench traits of a seed are the same with and without one).
std::vector<Participant> makeParticipants(int count, uint64_t seed, const ParticipantRanges& ranges = {},
                                          const PersonPopulation* population = nullptr);

/// A well-mixed seed for (seed, a, b, c, d) (SplitMix64 finaliser chained over the values), so
/// runs seeded from one experiment seed are independent yet reproducible.
uint64_t mixSeed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0, uint64_t d = 0);

}  // namespace phri
