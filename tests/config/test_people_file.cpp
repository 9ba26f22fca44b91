// The people file: round trip and one-line errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <phri/config/people_file.hpp>
#include <phri/util/error.hpp>
#include "people_support.hpp"

namespace phri {
namespace {

using test::knownPopulation;
using test::temporaryPath;

TEST(PeopleFile, RoundTripsAndNamesWhatIsWrong) {
  const std::string path = temporaryPath("round.yaml");
  const PersonPopulation p = knownPopulation();
  savePeople(path, p, "test");
  const PersonPopulation q = loadPeople(path);
  EXPECT_DOUBLE_EQ(q.efficiency.mean.at("table"), 0.8);
  EXPECT_DOUBLE_EQ(q.gap.shift, 0.5);
  EXPECT_DOUBLE_EQ(q.stop_probability, 0.35);
  EXPECT_TRUE(q.residual.at("default").covariance.isApprox(p.residual.at("default").covariance));
  EXPECT_TRUE(q.detection_thresholds.isApprox(p.detection_thresholds));

  const auto expectError = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      loadPeople(path);
      FAIL() << "expected InputError for: " << needle;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  std::ifstream in(path);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  expectError("dof: 7\n", "efficiency");
  expectError("[not, a, mapping", "malformed YAML");
  std::string bad = good;
  bad.replace(bad.find("stop_probability: 0.35"), 22, "stop_probability: 1.5");
  expectError(bad, "stop_probability");
  bad = good;
  bad.replace(bad.find("- [0.04"), 7, "- [nan");
  expectError(bad, "covariance");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace phri
