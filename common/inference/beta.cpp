#include <phri/inference/beta.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

BetaVariant parseBetaVariant(const std::string& text, const std::string& where) {
  if (text == "authors") return BetaVariant::kAuthors;
  if (text == "paper") return BetaVariant::kPaper;
  throw InputError(where, "unknown β̂ variant '" + text + "' (authors, paper)");
}

const char* toString(BetaVariant variant) { return variant == BetaVariant::kAuthors ? "authors" : "paper"; }

double betaHat(BetaVariant variant, double u_h_norm2, double u_star_norm2, int dimension) {
  const double floor = 1e-12 * u_h_norm2;
  const double gap = u_h_norm2 - u_star_norm2;
  if (variant == BetaVariant::kAuthors) {
    return dimension * u_star_norm2 / (2.0 * std::max(std::abs(gap), floor));
  }
  return dimension / (2.0 * std::max(gap, floor));
}

}  // namespace phri
