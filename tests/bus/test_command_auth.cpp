// Command authentication: a signed command passes once; forged, tampered, replayed, stale,
// unsigned and mislabelled ones are refused with the reason; the key file is checked.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <phri/bus/command_auth.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

const std::vector<uint8_t> kKey(32, 0x5a);
const std::vector<uint8_t> kPlan{1, 2, 3, 4, 5};
constexpr int64_t kNow = 100'000'000;

TEST(CommandAuth, ASignedCommandPassesOnceAndOnlyWithItsOwnBytes) {
  CommandSigner signer(kKey, "phri-planner", 1000);
  CommandVerifier driver(kKey, 1.0);
  EXPECT_EQ(*driver.check("TRAJECTORY", kPlan, kNow), "TRAJECTORY: unsigned (no TRAJECTORY_AUTH tag for these bytes)");
  driver.onTag(signer.sign("TRAJECTORY", kPlan, kNow), kNow);
  EXPECT_EQ(driver.check("TRAJECTORY", kPlan, kNow + 1000), std::nullopt);
  // The same bytes again (a recorded command replayed, with its tag): refused.
  std::vector<uint8_t> tampered = kPlan;
  tampered[2] ^= 1;
  EXPECT_NE(driver.check("TRAJECTORY", tampered, kNow)->find("unsigned"), std::string::npos);  // tampered: no tag matches
  EXPECT_NE(driver.check("TRAJECTORY", kPlan, kNow)->find("unsigned"), std::string::npos);     // the tag was used up
}

TEST(CommandAuth, ForgedReplayedStaleAndMislabelledTagsAreRefused) {
  CommandSigner signer(kKey, "phri-planner", 1000);
  CommandVerifier driver(kKey, 1.0);
  // Forged: signed with another key.
  CommandSigner intruder(std::vector<uint8_t>(32, 0x11), "phri-planner", 5000);
  driver.onTag(intruder.sign("TRAJECTORY", kPlan, kNow), kNow);
  EXPECT_EQ(*driver.check("TRAJECTORY", kPlan, kNow), "TRAJECTORY: forged (the tag's HMAC does not verify under the key)");
  // Tampered tag: a genuine tag with its counter raised (to get past the replay check).
  command_auth_t raised = signer.sign("TRAJECTORY", kPlan, kNow);
  raised.counter += 10;
  driver.onTag(raised, kNow);
  EXPECT_NE(driver.check("TRAJECTORY", kPlan, kNow)->find("forged"), std::string::npos);
  // Replayed: a genuine tag and command recorded and sent again.
  const command_auth_t first = signer.sign("TRAJECTORY", kPlan, kNow);
  driver.onTag(first, kNow);
  ASSERT_EQ(driver.check("TRAJECTORY", kPlan, kNow), std::nullopt);
  driver.onTag(first, kNow + 10);
  EXPECT_NE(driver.check("TRAJECTORY", kPlan, kNow + 10)->find("replayed (counter 1001 from phri-planner, 1001 already seen)"),
            std::string::npos);
  // Stale: a recording played into a freshly started driver (counters unknown to it).
  CommandVerifier fresh(kKey, 1.0);
  fresh.onTag(first, kNow + 5'000'000);
  EXPECT_NE(fresh.check("TRAJECTORY", kPlan, kNow + 5'000'000)->find("stale"), std::string::npos);
  // A tag for ESTOP does not authorise the same bytes as a TRAJECTORY.
  driver.onTag(signer.sign("ESTOP", kPlan, kNow), kNow);
  EXPECT_EQ(*driver.check("TRAJECTORY", kPlan, kNow), "TRAJECTORY: its tag is for ESTOP");
  // Still works for the genuine next command.
  driver.onTag(signer.sign("TRAJECTORY", kPlan, kNow + 20), kNow + 20);
  EXPECT_EQ(driver.check("TRAJECTORY", kPlan, kNow + 20), std::nullopt);
}

TEST(CommandAuth, KeyFilesMustBeLongAndPrivate) {
  test::TempDir dir;
  const std::string hex = dir.file("key.hex", std::string(64, 'a') + "\n");
  ::chmod(hex.c_str(), 0600);
  EXPECT_EQ(loadCommandKey(hex), std::vector<uint8_t>(32, 0xaa));
  const std::string shared = dir.file("shared.key", std::string(64, 'b'));
  ::chmod(shared.c_str(), 0644);
  test::expectInputError([&] { loadCommandKey(shared); }, shared, "readable by others (chmod 600 it)");
  const std::string shorter = dir.file("short.key", "0123456789");
  ::chmod(shorter.c_str(), 0600);
  test::expectInputError([&] { loadCommandKey(shorter); }, shorter, "at least 32 needed");
  test::expectInputError([&] { loadCommandKey(dir.path("none")); }, dir.path("none"), "no such key file");
}

}  // namespace
}  // namespace phri
