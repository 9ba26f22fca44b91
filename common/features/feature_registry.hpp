#pragma once
/// @file
/// Builds features from config by name. A new feature is one class and one line in
/// feature_registry.cpp.

#include <memory>
#include <string>
#include <vector>

#include <phri/features/feature.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/robot/scene.hpp>

namespace phri {

/// Builds the feature a config entry describes, e.g. {name: human, object: human, radius: 0.7}.
/// Positions come from `position:` or from the scene object named by `object:`.
/// Throws InputError naming the entry for an unknown name or bad parameters.
std::shared_ptr<const Feature> makeFeature(const YamlContext& spec, const Scene& scene);

/// Names of every registered feature.
std::vector<std::string> registeredFeatureNames();

}  // namespace phri
