#pragma once
/// @file
/// The people file (deploy/config/people.yaml): a PersonPopulation as YAML.

#include <string>

#include <phri/sim/person_model.hpp>

namespace phri {

/// Reads and validates a people file; throws InputError naming the file and the key.
PersonPopulation loadPeople(const std::string& path);

/// Writes `population` with `comment` as the header (each line behind "# "), atomically.
void savePeople(const std::string& path, const PersonPopulation& population, const std::string& comment);

}  // namespace phri
