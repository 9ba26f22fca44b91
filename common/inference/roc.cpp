#include <phri/inference/roc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace phri {
namespace {

std::vector<size_t> descendingOrder(const std::vector<double>& scores) {
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  return order;
}

}  // namespace

double rocAuc(const std::vector<double>& scores, const std::vector<bool>& labels) {
  const std::vector<RocPoint> curve = rocCurve(scores, labels);
  if (curve.empty()) return std::nan("");
  double area = 0.0;  // trapezoids: exactly the tie-corrected Mann–Whitney statistic
  for (size_t i = 1; i < curve.size(); ++i) {
    area += (curve[i].false_positive_rate - curve[i - 1].false_positive_rate) *
            0.5 * (curve[i].true_positive_rate + curve[i - 1].true_positive_rate);
  }
  return area;
}

std::vector<RocPoint> rocCurve(const std::vector<double>& scores, const std::vector<bool>& labels) {
  const double positives = static_cast<double>(std::count(labels.begin(), labels.end(), true));
  const double negatives = static_cast<double>(labels.size()) - positives;
  if (positives == 0 || negatives == 0) return {};
  const std::vector<size_t> order = descendingOrder(scores);
  std::vector<RocPoint> curve{{0.0, 0.0}};
  double tp = 0, fp = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    (labels[order[k]] ? tp : fp) += 1;
    if (k + 1 == order.size() || scores[order[k + 1]] != scores[order[k]]) curve.push_back({fp / negatives, tp / positives});
  }
  return curve;
}

}  // namespace phri
