// Feature sets: subsets by name.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <phri/features/feature_set.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(Features, SubsetKeepsOrderAndRejectsUnknownNames) {
  const Task task = loadTask(test::defaultTask());
  const FeatureSet all = task.featureSet();
  const FeatureSet some = all.subset({"human", "table"});
  EXPECT_EQ(some.names(), (std::vector<std::string>{"human", "table"}));
  EXPECT_THROW(all.subset({"elbow_height"}), InputError);
}

}  // namespace
}  // namespace phri
