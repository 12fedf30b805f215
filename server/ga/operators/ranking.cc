#include "server/ga/operators/ranking.h"

#include <algorithm>
#include <numeric>

namespace pumatune::ga {

std::vector<int> SortByScore(absl::Span<const double> scores) {
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] < scores[b]; });
  return order;
}

}  // namespace pumatune::ga
