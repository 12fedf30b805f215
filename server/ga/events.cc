#include "server/ga/events.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pumatune::ga {

IslandStats ComputeIslandStats(absl::Span<const double> scores, int evaluations) {
  assert(!scores.empty());
  IslandStats s;
  s.evaluations = evaluations;
  s.best = *std::min_element(scores.begin(), scores.end());
  s.worst = *std::max_element(scores.begin(), scores.end());
  double sum = 0.0;
  for (double v : scores) sum += v;
  s.mean = sum / scores.size();
  if (scores.size() > 1) {
    double ss = 0.0;
    for (double v : scores) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / (scores.size() - 1));
  }
  return s;
}

}  // namespace pumatune::ga
