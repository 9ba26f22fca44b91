// The relevance model: P(relevant | β̂) from the fitted χ² distributions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <phri/inference/relevance_model.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;

TEST(RelevanceModel, PosteriorNeverFallsAsBetaGrows) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human"}) {
    for (int k : {0, 1, 2, 3}) {  // the pooled fits and those per hypothesis-space size K
      double previous = 0.0;
      for (double beta = 1e-6; beta < 1e7; beta *= 1.5) {
        const double p = fx.config.relevance.probabilityRelevant(name, beta, k);
        EXPECT_GE(p, previous - 1e-12) << name << " K " << k << " at β̂ = " << beta;
        previous = p;
      }
    }
  }
  RelevanceModel raw = fx.config.relevance;
  raw.monotone_in_beta = false;
  // Without the hold, the real-data fits invert for very efficient pushes (longer irrelevant tail).
  EXPECT_LT(raw.probabilityRelevant("table", 1e3), 0.01);
}

TEST(RelevanceModel, PosteriorIsFiniteAndBoundedForExtremeBeta) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human", "laptop"}) {
    for (double beta : {0.0, 1e-300, 1e-8, 0.3, 5.0, 1e6, 1e300, std::numeric_limits<double>::infinity()}) {
      const double p = fx.config.relevance.probabilityRelevant(name, beta);
      EXPECT_TRUE(std::isfinite(p)) << name << " " << beta;
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 1.0);
    }
    // Irrelevant corrections have β̂ near 0, relevant ones large (the authors' fits).
    EXPECT_LT(fx.config.relevance.probabilityRelevant(name, 0.01), 0.5) << name;
    EXPECT_GT(fx.config.relevance.probabilityRelevant(name, 3.0), 0.5) << name;
  }
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", std::nan("")), InputError);
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", -1.0), InputError);
}

}  // namespace
}  // namespace phri
