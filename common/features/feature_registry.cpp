#include <phri/features/feature_registry.hpp>

#include <functional>
#include <map>

#include <phri/features/builtin_features.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

using Factory = std::function<std::shared_ptr<const Feature>(const YamlContext&, const Scene&)>;

Eigen::Vector3d objectPosition(const YamlContext& spec, const Scene& scene) {
  if (spec.has("position")) return readVector(spec, "position", 3);
  const std::string name = readString(spec, "object");
  const SceneObject* object = scene.find(name);
  if (!object) throw InputError(spec.where, "scene has no object named '" + name + "'");
  return object->pose.translation();
}

std::shared_ptr<const Feature> makeProximity(const std::string& name, const YamlContext& spec,
                                             const Scene& scene) {
  const double radius = readDouble(spec, "radius");
  const int subdivisions = readInt(spec, "subdivisions", 4);
  if (!(radius > 0.0)) throw InputError(spec.where + ": radius", "must be positive");
  if (subdivisions < 1) throw InputError(spec.where + ": subdivisions", "must be at least 1");
  return std::make_shared<ProximityFeature>(name, objectPosition(spec, scene), radius, subdivisions);
}

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> table = {
      {"efficiency", [](const YamlContext&, const Scene&) { return std::make_shared<EfficiencyFeature>(); }},
      {"table", [](const YamlContext&, const Scene&) { return std::make_shared<TableHeightFeature>(); }},
      {"cup", [](const YamlContext& s, const Scene&) {
         const auto form = CupOrientationFeature::parseForm(readString(s, "form", "pitch"), s.where + ": form");
         if (form == CupOrientationFeature::Form::kUpright && s.has("offset")) {
           throw InputError(s.where + ": offset", "applies to the cup's pitch form only (the upright form is 1 − R₂₀)");
         }
         const double offset = form == CupOrientationFeature::Form::kPitch ? readDouble(s, "offset", 1.5) : 0.0;
         return std::make_shared<CupOrientationFeature>(offset, form);
       }},
      {"human", [](const YamlContext& s, const Scene& scene) { return makeProximity("human", s, scene); }},
      {"laptop", [](const YamlContext& s, const Scene& scene) { return makeProximity("laptop", s, scene); }},
      {"origin", [](const YamlContext&, const Scene&) { return std::make_shared<OriginDistanceFeature>(); }},
  };
  return table;
}

}  // namespace

std::shared_ptr<const Feature> makeFeature(const YamlContext& spec, const Scene& scene) {
  const std::string name = readString(spec, "name");
  const auto it = factories().find(name);
  if (it == factories().end()) {
    std::string known;
    for (const auto& n : registeredFeatureNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(spec.where, "unknown feature '" + name + "' (known: " + known + ")");
  }
  return it->second(spec, scene);
}

std::vector<std::string> registeredFeatureNames() {
  std::vector<std::string> names;
  for (const auto& entry : factories()) names.push_back(entry.first);
  return names;
}

}  // namespace phri
