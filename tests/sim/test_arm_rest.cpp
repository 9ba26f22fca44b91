// The simulated arm's rest state: what a restarted phri-arm-sim resumes from.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <phri/sim/arm_rest.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

class ArmRestTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_ = (std::filesystem::temp_directory_path() / ("arm_rest_" + std::to_string(::getpid()) + ".json")).string();
};

TEST_F(ArmRestTest, RoundTripsWhereTheArmWasAndWhen) {
  ArmRest rest{1'766'000'000'123'456, Eigen::VectorXd::LinSpaced(7, 0.5, 3.5)};
  const ArmRest back = readArmRest(write(armRestText(rest)), 7);
  EXPECT_EQ(back.utime, rest.utime);
  EXPECT_EQ(back.q, rest.q);  // exact: JSON keeps every digit of a double
}

TEST_F(ArmRestTest, AFileThatIsNotARestOfThisArmIsRefusedNamingIt) {
  for (const auto& [text, words] : std::vector<std::pair<std::string, std::string>>{
           {R"({"utime": 5, "q": [1, 2, 3]})", "q has 3 joints, the arm 7"},
           {R"({"utime": 5, "q": [1, 2, 3, 4, 5, 6, null]})", "not an arm rest state"},
           {R"({"utime": -5, "q": [1, 2, 3, 4, 5, 6, 7]})", "negative"},
           {R"({"utime": 5, "q": [1, 2, 3)", "not an arm rest state"},
           {"", "not an arm rest state"}}) {
    SCOPED_TRACE(text);
    try {
      readArmRest(write(text), 7);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}

TEST(ArmRest, ARestartedClockNeverGoesBackBehindWhatWasPublished) {
  const ArmRest ahead{10'000'000, Eigen::VectorXd::Zero(7)};  // a 2× clock ran ahead of the wall
  EXPECT_EQ(restartUtime(ahead, 6'000'000, 10'000), 10'010'000);
  const ArmRest behind{4'000'000, Eigen::VectorXd::Zero(7)};  // real time: the wall has moved on
  EXPECT_EQ(restartUtime(behind, 6'000'000, 10'000), 6'000'000);
}

}  // namespace
}  // namespace phri
