#include <phri/experiment/participant.hpp>

#include <random>

namespace phri {

SimulatedHumanConfig Participant::apply(SimulatedHumanConfig base, uint64_t trial_seed) const {
  base.seed = trial_seed;
  base.acceptable_cost *= tolerance;
  if (base.style == PersonStyle::kCalibrated && base.person) {
    base.person = PersonModel(base.person->population(), traits);
    return base;
  }
  base.skill = skill;
  base.magnitude_noise = magnitude_noise;
  base.force = force;
  base.point = base.point + grip_offset;
  return base;
}

std::vector<Participant> makeParticipants(int count, uint64_t seed, const ParticipantRanges& r,
                                          const PersonPopulation* population) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Participant> people;
  for (int i = 0; i < count; ++i) {
    Participant p;
    p.id = i + 1;
    p.skill = uniform(r.skill_min, r.skill_max);
    p.magnitude_noise = uniform(r.noise_min, r.noise_max);
    p.force = uniform(r.force_min, r.force_max);
    Eigen::Vector3d direction(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    if (direction.norm() < 1e-9) direction = Eigen::Vector3d::UnitX();
    p.grip_offset = direction.normalized() * uniform(0.0, r.grip_offset_max);
    p.tolerance = uniform(r.tolerance_min, r.tolerance_max);
    p.seed = rng();
    if (population) {
      std::mt19937_64 traits_rng(mixSeed(p.seed, 0x7EA1));
      p.traits = PersonModel::drawTraits(*population, traits_rng);
    }
    people.push_back(p);
  }
  return people;
}

uint64_t mixSeed(uint64_t seed, uint64_t a, uint64_t b, uint64_t c, uint64_t d) {
  uint64_t h = seed;
  for (uint64_t v : {a, b, c, d}) {
    h += 0x9E3779B97F4A7C15ULL + v;
    uint64_t z = h;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    h = z ^ (z >> 31);
  }
  return h;
}

}  // namespace phri
