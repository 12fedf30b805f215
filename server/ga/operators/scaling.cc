#include "server/ga/operators/scaling.h"

#include <cmath>

#include "server/ga/operators/ranking.h"

namespace pumatune::ga {

std::vector<double> RankScaling(absl::Span<const double> scores, int n_parents) {
  const std::vector<int> order = SortByScore(scores);
  std::vector<double> expectation(scores.size());
  double sum = 0.0;
  for (size_t r = 0; r < order.size(); ++r) {
    const double raw = 1.0 / std::sqrt(static_cast<double>(r + 1));
    expectation[order[r]] = raw;
    sum += raw;
  }
  for (double& e : expectation) e = n_parents * e / sum;
  return expectation;
}

}  // namespace pumatune::ga
