// The inference config: β̂ variant, relevance model and mode, learning gains.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(InferenceConfig, BadConfigsAreNamed) {
  test::TempDir dir;
  const std::string relevance = test::sourcePath("deploy/config/relevance.yaml");
  EXPECT_THROW(loadInferenceConfig(dir.file("a.yaml", "beta: {variant: clever}\nrelevance_model: " + relevance +
                                                         "\nlearning: {gains: {}}\n")),
               InputError);
  try {
    loadInferenceConfig(dir.file("b.yaml", "beta: {variant: authors}\nrelevance_model: " + relevance +
                                               "\nlearning: {method: adaptive, gains: {table: {alpha: -2, cap: 1, lambda: 1}}}\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("table"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RelevanceModel::load(dir.file("r.yaml", "variant: authors\nfeatures: {table: {relevant: {df: 2, scale: 0}}}\n")),
               InputError);
}

std::string inferenceWith(test::TempDir& dir, const std::string& relevance_block) {
  std::ifstream in(defaultInferenceConfigPath());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("relevance:\n");
  const size_t end = text.find("\nlearning:");
  text = text.substr(0, at) + relevance_block + text.substr(end);
  const std::string model = test::sourcePath("deploy/config/relevance.yaml");
  const size_t key = text.find("relevance_model: ");
  text.replace(key, text.find('\n', key) - key, "relevance_model: " + model);
  return dir.file("inference.yaml", text);
}

TEST(RelevanceConfig, ModeAndFilterOptionsLoadAndBadValuesNameTheInput) {
  EXPECT_EQ(loadInferenceConfig(defaultInferenceConfigPath()).learner.relevance.mode, RelevanceMode::kPerPush);
  test::TempDir dir;
  const auto config = loadInferenceConfig(inferenceWith(dir, "relevance: {mode: sequential, prior: 0.3, switch_probability: 0.1}\n"));
  EXPECT_EQ(config.learner.relevance.mode, RelevanceMode::kSequential);
  EXPECT_EQ(config.learner.relevance.prior, 0.3);
  EXPECT_EQ(config.learner.relevance.switch_probability, 0.1);
  for (const auto& [block, names] : std::vector<std::pair<std::string, std::string>>{
           {"relevance: {mode: bogus}\n", "mode"},
           {"relevance: {switch_probability: 0.7}\n", "switch_probability"},
           {"relevance: {prior: 1.0}\n", "prior"},
           {"relevance: {prior: yes}\n", "prior"},
           {"relevance: sequential\n", "relevance"}}) {
    test::TempDir d;
    const std::string path = inferenceWith(d, block);
    try {
      loadInferenceConfig(path);
      ADD_FAILURE() << "accepted " << block;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(names), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace phri
