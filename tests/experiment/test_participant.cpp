// The simulated participants: seeded, within their ranges.
#include <gtest/gtest.h>

#include <phri/experiment/participant.hpp>

namespace phri {
namespace {

TEST(ExperimentParticipants, SameSeedSamePeopleWithinTheRanges) {
  const auto a = makeParticipants(5, 9), b = makeParticipants(5, 9), c = makeParticipants(5, 10);
  ASSERT_EQ(a.size(), 5u);
  const ParticipantRanges r;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].skill, b[i].skill);
    EXPECT_GE(a[i].skill, r.skill_min);
    EXPECT_LE(a[i].skill, r.skill_max);
    EXPECT_LE(a[i].grip_offset.norm(), r.grip_offset_max + 1e-12);
  }
  EXPECT_NE(a[0].seed, c[0].seed);
  EXPECT_NE(mixSeed(1, 2, 3), mixSeed(1, 3, 2));
}

}  // namespace
}  // namespace phri
