#pragma once
/// @file
/// The rationality estimate β̂ of a push for one feature (Bobu et al. 2018, eq. 8).

#include <string>

namespace phri {

enum class BetaVariant {
  /// The authors' code: β̂ = K‖u*‖² / (2|‖u_H‖² − ‖u*‖²|), K the number of features the robot
  /// knows (efficiency not counted). A ratio of push efforts, so it does not fall with how
  /// hard the person pushes. The default: on the authors' 554 real pilot pushes it separates
  /// relevant from irrelevant table corrections with ROC AUC 0.84 against 0.64 (docs/reference.md).
  kAuthors,
  /// The paper's eq. 8: β̂ = k / (2(‖u_H‖² − ‖u*‖²)), k the action dimension.
  kPaper,
};

/// "authors" or "paper"; throws InputError naming `where` for anything else.
BetaVariant parseBetaVariant(const std::string& text, const std::string& where);
const char* toString(BetaVariant variant);

/// β̂ from ‖u_H‖² and ‖u*‖². `dimension` is K (authors) or k (paper).
///
/// Edge case: u_H itself is feasible, so ‖u*‖² <= ‖u_H‖² holds up to the solver's tolerance.
/// When ‖u_H‖² − ‖u*‖² <= 1e-12·‖u_H‖² the push was already (numerically) optimal; the
/// difference is floored at 1e-12·‖u_H‖², giving a large finite β̂ instead of ±∞ or a
/// negative value. The authors' variant takes the absolute difference as their code did.
double betaHat(BetaVariant variant, double u_h_norm2, double u_star_norm2, int dimension);

}  // namespace phri
