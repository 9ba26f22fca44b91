// The fixed and adaptive θ̂ updates (eqs. 14 and 13).
#include <gtest/gtest.h>

#include <cmath>

#include <phri/inference/theta_update.hpp>

namespace phri {
namespace {

TEST(ThetaUpdate, AdaptiveMatchesFixedWhenSurelyRelevantAndStaysWhenSurelyNot) {
  const LearningGains gains{2.0, 1.0, M_PI};
  for (double delta_phi : {-0.4, -0.05, 0.02, 0.3}) {
    const ThetaStep fixed = fixedUpdate(0.1, delta_phi, gains);
    EXPECT_NEAR(adaptiveUpdate(0.1, delta_phi, 1.0 - 1e-15, gains).theta, fixed.theta, 1e-12);
    EXPECT_NEAR(adaptiveUpdate(0.1, delta_phi, 1e-300, gains).theta, 0.1, 1e-12);
    const ThetaStep half = adaptiveUpdate(0.1, delta_phi, 0.5, gains);
    ASSERT_TRUE(half.converged);
    // θ' solves θ' = θ − α w(θ') ΔΦ to 1e-12.
    EXPECT_LE(std::abs(half.theta - 0.1 + gains.alpha * half.weight * delta_phi), 1e-12);
    EXPECT_GT(half.weight, 0.0);
    EXPECT_LT(half.weight, 1.0);
  }
}

TEST(ThetaUpdate, CapsHold) {
  const LearningGains gains{20.0, 1.0, M_PI};
  EXPECT_DOUBLE_EQ(fixedUpdate(0.5, -0.9, gains).theta, 1.0);
  EXPECT_DOUBLE_EQ(fixedUpdate(-0.5, 0.9, gains).theta, -1.0);
  EXPECT_DOUBLE_EQ(adaptiveUpdate(0.5, -0.9, 0.99, gains).theta, 1.0);
  // The authors' recorded example: θ = −1, ΔΦ_table = 0.633, w ≈ 1 stays at the cap −1.
  EXPECT_DOUBLE_EQ(adaptiveUpdate(-1.0, 0.633, 1.0, LearningGains{2.0, 1.0, M_PI}).theta, -1.0);
}

}  // namespace
}  // namespace phri
