// UtimeGate: message order on a periodic stream, robust to one bad timestamp.
#include <gtest/gtest.h>

#include <phri/util/utime_gate.hpp>

namespace phri {
namespace {

TEST(UtimeGate, AdmitsInOrderAndDropsRepeatsOlderAndFarFuture) {
  UtimeGate gate(1'000'000, 3);
  EXPECT_FALSE(gate.admit(5'000'000));
  EXPECT_FALSE(gate.admit(5'010'000));
  const auto repeat = gate.admit(5'010'000);
  ASSERT_TRUE(repeat);
  EXPECT_NE(repeat->find("not after"), std::string::npos) << *repeat;
  EXPECT_TRUE(gate.admit(4'000'000));
  const auto future = gate.admit(3'600'000'000);  // an hour ahead
  ASSERT_TRUE(future);
  EXPECT_NE(future->find("jump"), std::string::npos) << *future;
  EXPECT_FALSE(gate.admit(5'020'000));  // the genuine stream goes on untouched
  EXPECT_EQ(gate.last(), 5'020'000);
}

TEST(UtimeGate, FollowsAClockThatReallyJumpedOnceConfirmed) {
  UtimeGate gate(1'000'000, 3);
  EXPECT_FALSE(gate.admit(50'000'000));
  EXPECT_TRUE(gate.admit(0));       // a driver restarted in lockstep: from 0 again
  EXPECT_TRUE(gate.admit(10'000));
  EXPECT_FALSE(gate.admit(20'000));  // third agreeing sample: followed
  EXPECT_TRUE(gate.jumped());
  EXPECT_FALSE(gate.admit(30'000));
  EXPECT_FALSE(gate.jumped());
}

TEST(UtimeGate, HealsAfterAnAdmittedBadTimestamp) {
  UtimeGate gate(10'000'000, 3);
  EXPECT_FALSE(gate.admit(1'000'000));
  EXPECT_FALSE(gate.admit(9'000'000));   // bogus but within the allowed jump: admitted
  EXPECT_TRUE(gate.admit(1'010'000));    // the genuine ones now look stale...
  EXPECT_TRUE(gate.admit(1'020'000));
  EXPECT_FALSE(gate.admit(1'030'000));   // ...until three agree
  EXPECT_FALSE(gate.admit(1'040'000));
}

TEST(UtimeGate, ScatteredBadTimestampsNeverConfirmEachOther) {
  UtimeGate gate(1'000'000, 3);
  EXPECT_FALSE(gate.admit(1'000'000));
  for (int k = 0; k < 10; ++k) {
    EXPECT_TRUE(gate.admit(k % 2 ? 0 : 900'000'000'000));  // alternating far past and far future
    EXPECT_FALSE(gate.admit(1'000'000 + (k + 1) * 10'000));
  }
  EXPECT_EQ(gate.last(), 1'100'000);
}

}  // namespace
}  // namespace phri
