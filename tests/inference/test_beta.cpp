// β̂ from the human's push and the optimal correction.
#include <gtest/gtest.h>

#include <cmath>

#include <phri/inference/beta.hpp>

namespace phri {
namespace {

TEST(Beta, AnAlreadyOptimalPushGivesALargeFiniteBeta) {
  // ‖u*‖² = ‖u_H‖² (the push was optimal) or a hair above it (solver tolerance).
  for (double u_star2 : {25.0, 25.0 + 1e-13}) {
    for (BetaVariant variant : {BetaVariant::kAuthors, BetaVariant::kPaper}) {
      const double beta = betaHat(variant, 25.0, u_star2, 3);
      EXPECT_TRUE(std::isfinite(beta));
      EXPECT_GT(beta, 1e9);
    }
  }
}

}  // namespace
}  // namespace phri
