#include "server/ga/nsga2/sorting.h"

#include <algorithm>
#include <cassert>
#include <limits>

namespace pumatune::ga {
namespace {

bool Dominates(absl::Span<const double> p, absl::Span<const double> q) {
  bool strictly = false;
  for (size_t j = 0; j < p.size(); ++j) {
    if (p[j] > q[j]) return false;
    strictly = strictly || p[j] < q[j];
  }
  return strictly;
}

}  // namespace

Fronts NonDominatedSort(absl::Span<const double> objectives, int n_objectives,
                        absl::Span<const double> violations) {
  assert(n_objectives >= 1 && objectives.size() % n_objectives == 0);
  const size_t m = static_cast<size_t>(n_objectives);
  const int k = static_cast<int>(objectives.size() / m);
  assert(violations.empty() || violations.size() == static_cast<size_t>(k));
  auto row = [&](int i) { return objectives.subspan(i * m, m); };
  auto violation = [&](int i) { return violations.empty() ? 0.0 : violations[i]; };
  // Constrained domination (NSGA-II sec. V).
  auto dominates = [&](int p, int q) {
    const double vp = violation(p), vq = violation(q);
    if (vp > 0.0 || vq > 0.0) return vp < vq;
    return Dominates(row(p), row(q));
  };

  // dominated[p] = S_p, the points p dominates; count[q] = n_q, how many points dominate q.
  std::vector<std::vector<int>> dominated(k);
  std::vector<int> count(k, 0);
  for (int p = 0; p < k; ++p) {
    for (int q = p + 1; q < k; ++q) {
      if (dominates(p, q)) {
        dominated[p].push_back(q);
        ++count[q];
      } else if (dominates(q, p)) {
        dominated[q].push_back(p);
        ++count[p];
      }
    }
  }

  Fronts out;
  out.rank.assign(k, 0);
  std::vector<int> current;
  for (int p = 0; p < k; ++p) {
    if (count[p] == 0) current.push_back(p);
  }
  while (!current.empty()) {
    std::vector<int> next;
    for (int p : current) {
      for (int q : dominated[p]) {
        if (--count[q] == 0) {
          out.rank[q] = static_cast<int>(out.fronts.size()) + 1;
          next.push_back(q);
        }
      }
    }
    std::sort(next.begin(), next.end());
    out.fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return out;
}

std::vector<double> CrowdingDistance(absl::Span<const double> objectives, int n_objectives,
                                     absl::Span<const int> front) {
  assert(n_objectives >= 1);
  const size_t m = static_cast<size_t>(n_objectives);
  const int l = static_cast<int>(front.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> distance(l, 0.0);
  if (l <= 2) {
    std::fill(distance.begin(), distance.end(), kInf);
    return distance;
  }
  // order holds positions in `front`.
  std::vector<int> order(l);
  for (size_t j = 0; j < m; ++j) {
    auto f = [&](int position) { return objectives[front[position] * m + j]; };
    for (int a = 0; a < l; ++a) order[a] = a;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f(a) < f(b); });
    distance[order.front()] = kInf;
    distance[order.back()] = kInf;
    const double range = f(order.back()) - f(order.front());
    if (range <= 0.0) continue;
    for (int a = 1; a + 1 < l; ++a) {
      distance[order[a]] += (f(order[a + 1]) - f(order[a - 1])) / range;
    }
  }
  return distance;
}

Ranking RankAndCrowd(absl::Span<const double> objectives, int n_objectives,
                     absl::Span<const double> violations) {
  Fronts sorted = NonDominatedSort(objectives, n_objectives, violations);
  Ranking out;
  out.rank = std::move(sorted.rank);
  out.crowding.assign(out.rank.size(), 0.0);
  for (const std::vector<int>& front : sorted.fronts) {
    const std::vector<double> d = CrowdingDistance(objectives, n_objectives, front);
    for (size_t a = 0; a < front.size(); ++a) out.crowding[front[a]] = d[a];
  }
  return out;
}

}  // namespace pumatune::ga
