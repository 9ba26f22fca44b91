#pragma once
/// @file
/// Receiver operating characteristic of a score as a detector of a binary label.

#include <vector>

namespace phri {

struct RocPoint {
  double false_positive_rate = 0.0;
  double true_positive_rate = 0.0;
};

/// Area under the ROC curve: P(score of a positive > score of a negative), ties counting ½
/// (the Mann–Whitney U statistic over n₊·n₋). NaN when either class is empty.
double rocAuc(const std::vector<double>& scores, const std::vector<bool>& labels);

/// The ROC curve from (0, 0) to (1, 1), one point per distinct score threshold.
std::vector<RocPoint> rocCurve(const std::vector<double>& scores, const std::vector<bool>& labels);

}  // namespace phri
