#include <phri/util/data_paths.hpp>

#include <cstdlib>
#include <filesystem>

namespace phri {

std::string dataPath(const std::string& relative) {
  if (const char* env = std::getenv("PHRI_DATA_DIR"); env && *env) return std::string(env) + "/" + relative;
  // The source tree first (a build being developed), then the install location.
  for (const char* dir : {PHRI_SOURCE_DATA_DIR, PHRI_INSTALLED_DATA_DIR}) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / relative;
    std::error_code ec;
    if (std::filesystem::exists(candidate, ec)) return candidate.string();
  }
  return (std::filesystem::path(PHRI_INSTALLED_DATA_DIR) / relative).string();
}

}  // namespace phri
