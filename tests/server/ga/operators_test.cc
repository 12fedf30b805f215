#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "gtest/gtest.h"
#include "server/ga/operators/counts.h"
#include "server/ga/operators/creation.h"
#include "server/ga/operators/crossover.h"
#include "server/ga/operators/mutation.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/operators/scaling.h"
#include "server/ga/operators/selection.h"

namespace pumatune::ga {
namespace {

TEST(GaChildCounts, PaperTable5) {
  const ChildCounts c = CountChildren(70, 10, 0.8);
  EXPECT_EQ(c.elites, 10);
  EXPECT_EQ(c.crossover, 48);
  EXPECT_EQ(c.mutation, 12);
  EXPECT_EQ(c.parents, 108);
}

TEST(GaChildCounts, RoundsHalfAwayFromZero) {
  // 0.5 * (11 - 2) = 4.5 -> 5, as MATLAB's round.
  const ChildCounts c = CountChildren(11, 2, 0.5);
  EXPECT_EQ(c.crossover, 5);
  EXPECT_EQ(c.mutation, 4);
  EXPECT_EQ(c.parents, 14);
}

TEST(GaRanking, TiesByIndex) {
  EXPECT_EQ(SortByScore(std::vector<double>{3.0, 1.0, 3.0, 1.0, 0.5}),
            (std::vector<int>{4, 1, 3, 0, 2}));
}

TEST(GaRankScaling, Table5ParentSlots) {
  // Scores in reverse order of index, so index 69 is rank 1.
  std::vector<double> scores(70);
  for (int i = 0; i < 70; ++i) scores[i] = 70.0 - i;
  const std::vector<double> e = RankScaling(scores, 108);
  EXPECT_NEAR(e[69], 7.04, 0.005);
  EXPECT_NEAR(e[0], 0.84, 0.005);
  double sum = 0.0;
  for (double v : e) sum += v;
  EXPECT_NEAR(sum, 108.0, 1e-9);
  // raw = 1 / sqrt(rank): rank 4 gets half of rank 1.
  EXPECT_DOUBLE_EQ(e[66], e[69] / 2.0);
}

TEST(GaRankScaling, TiedScoresGetConsecutiveRanksInIndexOrder) {
  const std::vector<double> e = RankScaling(std::vector<double>{2.0, 2.0, 1.0}, 3);
  const double sum = 1.0 + 1.0 / std::sqrt(2.0) + 1.0 / std::sqrt(3.0);
  EXPECT_DOUBLE_EQ(e[2], 3.0 / sum);
  EXPECT_DOUBLE_EQ(e[0], 3.0 / std::sqrt(2.0) / sum);
  EXPECT_DOUBLE_EQ(e[1], 3.0 / std::sqrt(3.0) / sum);
}

TEST(GaStochasticUniform, HandComputedPicks) {
  // Wheel 0.3, 1.5, 4.0; positions start + {0, 1, 2, 3}.
  const std::vector<double> e = {0.3, 1.2, 2.5};
  EXPECT_EQ(StochasticUniform(e, 4, 0.5), (std::vector<int>{1, 2, 2, 2}));
  EXPECT_EQ(StochasticUniform(e, 4, 0.2), (std::vector<int>{0, 1, 2, 2}));
  EXPECT_EQ(StochasticUniform(e, 4, 0.0), (std::vector<int>{0, 1, 2, 2}));
  EXPECT_EQ(StochasticUniform(std::vector<double>{1, 1, 1, 1}, 4, 0.999),
            (std::vector<int>{0, 1, 2, 3}));
}

TEST(GaStochasticUniform, StepIsTotalOverParents) {
  // Expectations summing to 2 with 4 parents: step 0.5, positions 0.25, 0.75, 1.25, 1.75.
  EXPECT_EQ(StochasticUniform(std::vector<double>{0.5, 0.5, 1.0}, 4, 0.5),
            (std::vector<int>{0, 1, 2, 2}));
}

TEST(GaStochasticUniform, CountsFollowExpectations) {
  std::vector<double> scores(70);
  std::iota(scores.begin(), scores.end(), 0.0);
  const std::vector<double> e = RankScaling(scores, 108);
  const std::vector<int> parents = StochasticUniform(e, 108, 0.37);
  ASSERT_EQ(parents.size(), 108u);
  for (int i = 0; i < 70; ++i) {
    const auto count = std::count(parents.begin(), parents.end(), i);
    EXPECT_GE(count, std::floor(e[i]) - 1) << i;
    EXPECT_LE(count, std::ceil(e[i]) + 1) << i;
  }
}

TEST(GaScatteredCrossover, EveryGeneFromOneParentAboutHalfEach) {
  std::vector<double> a(1000, 1.0), b(1000, 2.0), child(1000);
  Stream s(5, 0, 1, Purpose::kCrossover);
  ScatteredCrossover(a, b, s, absl::MakeSpan(child));
  const auto from_a = std::count(child.begin(), child.end(), 1.0);
  const auto from_b = std::count(child.begin(), child.end(), 2.0);
  EXPECT_EQ(from_a + from_b, 1000);
  EXPECT_NEAR(from_a, 500, 60);
}

TEST(GaGaussianMutation, StaysWithinBoundsAndShrinks) {
  const std::vector<double> lb = {-1.0, 0.0, 10.0}, ub = {1.0, 0.0, 20.0};
  const std::vector<double> parent = {0.9, 0.0, 19.0};
  std::vector<double> child(3);
  MutationOptions o;
  Stream s(6, 0, 1, Purpose::kMutation);
  double spread = 0.0;
  for (int t = 0; t < 2000; ++t) {
    GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
    for (int j = 0; j < 3; ++j) {
      ASSERT_GE(child[j], lb[j]);
      ASSERT_LE(child[j], ub[j]);
    }
    spread += std::abs(child[2] - parent[2]);
  }
  EXPECT_GT(spread / 2000, 1.0);
  // Generation G with shrink 1: sigma = 0.
  GaussianMutation(parent, lb, ub, o, 10, 10, s, absl::MakeSpan(child));
  EXPECT_EQ(child, parent);
}

TEST(GaGaussianMutation, SigmaIsScaleShrinkRange) {
  // sigma = 0.5 * (1 - 0.5 * 2 / 4) * 4 = 1.5; measure the sample std far from the bounds.
  const std::vector<double> lb = {-1000.0}, ub = {1000.0}, parent = {0.0};
  MutationOptions o{MutationKind::kGaussian, 0.5 * 4.0 / 2000.0, 0.5};
  std::vector<double> child(1);
  Stream s(7, 0, 2, Purpose::kMutation);
  double sum2 = 0.0;
  for (int t = 0; t < 20000; ++t) {
    GaussianMutation(parent, lb, ub, o, 2, 4, s, absl::MakeSpan(child));
    sum2 += child[0] * child[0];
  }
  EXPECT_NEAR(std::sqrt(sum2 / 20000), 1.5, 0.03);
}

// Reflects x at the bounds one fold at a time, the definition that ReflectIntoBounds computes
// in closed form.
double ReflectByFolds(double x, double lb, double ub) {
  while (x < lb || x > ub) x = x < lb ? 2.0 * lb - x : 2.0 * ub - x;
  return x;
}

TEST(GaReflectIntoBounds, HandComputedFolds) {
  // [2, 6], width 4, period 8.
  EXPECT_EQ(ReflectIntoBounds(4.5, 2.0, 6.0), 4.5);
  EXPECT_EQ(ReflectIntoBounds(2.0, 2.0, 6.0), 2.0);
  EXPECT_EQ(ReflectIntoBounds(6.0, 2.0, 6.0), 6.0);
  EXPECT_EQ(ReflectIntoBounds(7.0, 2.0, 6.0), 5.0);    // At 6.
  EXPECT_EQ(ReflectIntoBounds(1.0, 2.0, 6.0), 3.0);    // At 2.
  EXPECT_EQ(ReflectIntoBounds(11.0, 2.0, 6.0), 3.0);   // At 6 to 1, at 2 to 3.
  EXPECT_EQ(ReflectIntoBounds(-13.0, 2.0, 6.0), 3.0);  // 17, -5, 9, 3.
  EXPECT_EQ(ReflectIntoBounds(14.0, 2.0, 6.0), 6.0);   // ub + period.
  EXPECT_EQ(ReflectIntoBounds(10.0, 2.0, 6.0), 2.0);   // ub + width lands on lb.
}

TEST(GaReflectIntoBounds, EqualBoundsGiveLb) {
  EXPECT_EQ(ReflectIntoBounds(7.0, 3.0, 3.0), 3.0);
  EXPECT_EQ(ReflectIntoBounds(-1e300, 3.0, 3.0), 3.0);
  EXPECT_EQ(ReflectIntoBounds(3.0, 3.0, 3.0), 3.0);
}

TEST(GaReflectIntoBounds, MatchesFoldByFold) {
  Stream s(11, 0, 1, Purpose::kMutation);
  for (int t = 0; t < 5000; ++t) {
    const double lb = -3.0 + s.Uniform(), ub = lb + 0.1 + 2.0 * s.Uniform();
    const double x = 40.0 * (s.Uniform() - 0.5);  // Up to about 20 folds.
    const double r = ReflectIntoBounds(x, lb, ub);
    ASSERT_GE(r, lb);
    ASSERT_LE(r, ub);
    ASSERT_NEAR(r, ReflectByFolds(x, lb, ub), 1e-12) << x << " in [" << lb << ", " << ub << "]";
  }
}

// Children of a parent at ub = 1 in [0, 1] with sigma = 0.9: how many land exactly on a bound.
int ChildrenOnBounds(BoundHandling bounds, int n_children) {
  const std::vector<double> lb = {0.0}, ub = {1.0}, parent = {1.0};
  MutationOptions o;
  o.bounds = bounds;
  std::vector<double> child(1);
  Stream s(12, 0, 1, Purpose::kMutation);
  int on_bounds = 0;
  for (int t = 0; t < n_children; ++t) {
    GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
    EXPECT_GE(child[0], 0.0);
    EXPECT_LE(child[0], 1.0);
    on_bounds += child[0] == 0.0 || child[0] == 1.0;
  }
  return on_bounds;
}

TEST(GaGaussianMutationBounds, OnlyClipPinsChildrenToTheBounds) {
  // P(x > 1) = 1/2, P(x < 0) = P(N < -1.11) = 0.13.
  EXPECT_GT(ChildrenOnBounds(BoundHandling::kClip, 2000), 0.55 * 2000);
  EXPECT_EQ(ChildrenOnBounds(BoundHandling::kReflect, 2000), 0);
  EXPECT_EQ(ChildrenOnBounds(BoundHandling::kResample, 2000), 0);
}

TEST(GaGaussianMutationBounds, EveryChildWithinBounds) {
  const std::vector<double> lb = {-1.0, 0.0, 10.0, 5.0}, ub = {1.0, 0.0, 20.0, 5.5};
  const std::vector<double> parent = {0.9, 0.0, 10.0, 5.5};
  std::vector<double> child(4);
  for (BoundHandling bounds : {BoundHandling::kReflect, BoundHandling::kResample}) {
    MutationOptions o{MutationKind::kGaussian, 3.0, 0.0, bounds};
    Stream s(13, 0, 1, Purpose::kMutation);
    double moved = 0.0;
    for (int t = 0; t < 2000; ++t) {
      GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
      for (int j = 0; j < 4; ++j) {
        ASSERT_GE(child[j], lb[j]) << j;
        ASSERT_LE(child[j], ub[j]) << j;
      }
      EXPECT_EQ(child[1], 0.0);  // lb == ub.
      moved += std::abs(child[2] - parent[2]);
    }
    EXPECT_GT(moved / 2000, 2.0);
  }
}

TEST(GaGaussianMutationBounds, ClipIsMatlabBitForBit) {
  const std::vector<double> lb = {-1.0, 0.0}, ub = {1.0, 4.0}, parent = {0.9, 0.5};
  const MutationOptions o;  // Default: clip.
  ASSERT_EQ(o.bounds, BoundHandling::kClip);
  Stream s(14, 0, 3, Purpose::kMutation), replay = s;
  std::vector<double> child(2);
  const double factor = 1.0 * (1.0 - 1.0 * 3.0 / 10.0);
  for (int t = 0; t < 500; ++t) {
    GaussianMutation(parent, lb, ub, o, 3, 10, s, absl::MakeSpan(child));
    for (int j = 0; j < 2; ++j) {
      const double x = parent[j] + factor * (ub[j] - lb[j]) * replay.Normal();
      ASSERT_EQ(child[j], std::clamp(x, lb[j], ub[j]));
    }
  }
}

TEST(GaGaussianMutationBounds, SameSeedSameChild) {
  const std::vector<double> lb = {-1.0, 0.0, 10.0}, ub = {1.0, 1.0, 20.0};
  const std::vector<double> parent = {0.9, 0.0, 19.0};
  for (BoundHandling bounds :
       {BoundHandling::kClip, BoundHandling::kReflect, BoundHandling::kResample}) {
    MutationOptions o{MutationKind::kGaussian, 2.0, 0.5, bounds};
    Stream a(15, 1, 2, Purpose::kMutation), b(15, 1, 2, Purpose::kMutation);
    Stream other(16, 1, 2, Purpose::kMutation);
    std::vector<double> ca(3), cb(3), cother(3);
    int differs = 0;
    for (int t = 0; t < 200; ++t) {
      GaussianMutation(parent, lb, ub, o, 2, 10, a, absl::MakeSpan(ca));
      GaussianMutation(parent, lb, ub, o, 2, 10, b, absl::MakeSpan(cb));
      GaussianMutation(parent, lb, ub, o, 2, 10, other, absl::MakeSpan(cother));
      for (int j = 0; j < 3; ++j)
        ASSERT_EQ(std::bit_cast<uint64_t>(ca[j]), std::bit_cast<uint64_t>(cb[j]));
      differs += ca != cother;
    }
    EXPECT_GT(differs, 190);
  }
}

TEST(GaGaussianMutationBounds, ReflectFoldsTheGaussianDraw) {
  const std::vector<double> lb = {0.0}, ub = {1.0}, parent = {0.8};
  const MutationOptions o{MutationKind::kGaussian, 5.0, 0.0, BoundHandling::kReflect};
  Stream s(17, 0, 1, Purpose::kMutation), replay = s;
  std::vector<double> child(1);
  int folded_twice = 0;
  for (int t = 0; t < 500; ++t) {
    GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
    const double x = 0.8 + 5.0 * replay.Normal();
    ASSERT_EQ(child[0], ReflectIntoBounds(x, 0.0, 1.0));
    folded_twice += x > 2.0 || x < -1.0;
  }
  EXPECT_GT(folded_twice, 100);  // sigma = 5 overshoots by more than a width most of the time.
}

TEST(GaGaussianMutationBounds, ResampleRedrawsThenFallsBackToUniform) {
  // sigma = 1e3 * (1 - 0) * 1: a draw lands in [0, 1] with probability about 4e-4, so almost
  // every gene takes the uniform fallback after kMaxResampleDraws normals.
  const std::vector<double> lb = {0.0}, ub = {1.0}, parent = {0.5};
  const MutationOptions o{MutationKind::kGaussian, 1e3, 0.0, BoundHandling::kResample};
  Stream s(18, 0, 1, Purpose::kMutation), replay = s;
  std::vector<double> child(1);
  int fallbacks = 0;
  double sum = 0.0;
  for (int t = 0; t < 2000; ++t) {
    GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
    double expected = -1.0;
    for (int draw = 0; draw < kMaxResampleDraws && expected < 0.0; ++draw) {
      const double x = 0.5 + 1e3 * replay.Normal();
      if (x >= 0.0 && x <= 1.0) expected = x;
    }
    if (expected < 0.0) {
      expected = replay.Uniform();
      ++fallbacks;
    }
    ASSERT_EQ(child[0], expected) << t;
    sum += child[0];
  }
  EXPECT_GT(fallbacks, 1950);
  EXPECT_NEAR(sum / 2000, 0.5, 0.03);  // Uniform: mean 1/2, sample sd 0.0065.
}

TEST(GaGaussianMutationBounds, ResampleKeepsAnInsideDraw) {
  // Small sigma: the first draw almost always lands inside and is kept as drawn.
  const std::vector<double> lb = {0.0}, ub = {1.0}, parent = {0.5};
  const MutationOptions o{MutationKind::kGaussian, 0.01, 0.0, BoundHandling::kResample};
  Stream s(19, 0, 1, Purpose::kMutation), replay = s;
  std::vector<double> child(1);
  for (int t = 0; t < 500; ++t) {
    GaussianMutation(parent, lb, ub, o, 1, 10, s, absl::MakeSpan(child));
    ASSERT_EQ(child[0], 0.5 + 0.01 * replay.Normal());
  }
}

TEST(GaAdaptiveFeasibleMutation, StepSizeRule) {
  EXPECT_EQ(AdaptiveStepSize(0.25, 2, 1.0, 2.0), 1.0);
  EXPECT_EQ(AdaptiveStepSize(0.0625, 5, 1.0, 2.0), 0.25);
  EXPECT_EQ(AdaptiveStepSize(0.5, 5, 1.0, 2.0), 1.0);
  EXPECT_EQ(AdaptiveStepSize(0.25, 5, 2.0, 2.0), 0.0625);
  EXPECT_EQ(AdaptiveStepSize(1e-9, 5, 2.0, 2.0), std::sqrt(2.220446049250313e-16));
}

TEST(GaAdaptiveFeasibleMutation, ChildrenAreFeasibleAndMove) {
  const std::vector<double> lb = {-5.0, 0.0, 1.0, 3.0}, ub = {5.0, 1.0, 2.0, 3.0};
  const std::vector<double> parent = {0.0, 1.0, 1.3, 3.0};
  std::vector<double> child(4);
  Stream s(8, 0, 4, Purpose::kMutation);
  int moved = 0;
  for (int t = 0; t < 500; ++t) {
    AdaptiveFeasibleMutation(parent, lb, ub, 0.0625, s, absl::MakeSpan(child));
    for (int j = 0; j < 4; ++j) {
      ASSERT_GE(child[j], lb[j]);
      ASSERT_LE(child[j], ub[j]);
    }
    EXPECT_EQ(child[3], 3.0);
    moved += child != parent;
  }
  EXPECT_GT(moved, 450);
}

TEST(GaUniformCreation, WithinBounds) {
  const std::vector<double> lb = {-1.0, 2.0}, ub = {1.0, 2.0};
  std::vector<double> g(2);
  Stream s(9, 0, 0, Purpose::kCreation);
  for (int t = 0; t < 1000; ++t) {
    UniformCreation(lb, ub, s, absl::MakeSpan(g));
    ASSERT_GE(g[0], -1.0);
    ASSERT_LT(g[0], 1.0);
    ASSERT_EQ(g[1], 2.0);
  }
}

}  // namespace
}  // namespace pumatune::ga
