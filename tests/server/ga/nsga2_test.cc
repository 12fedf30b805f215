#include "server/ga/nsga2/nsga2.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/types/span.h"
#include "gtest/gtest.h"
#include "server/ga/nsga2/front.h"
#include "server/ga/nsga2/sorting.h"
#include "server/ga/nsga2/variation.h"
#include "server/ga/operators/creation.h"
#include "server/ga/random.h"

namespace pumatune::ga {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Seven 2-objective points: fronts {0, 1, 2, 5}, {3, 6}, {4}; 5 duplicates 1.
const std::vector<double> kPoints = {1, 5, 2, 3, 4, 1, 3, 4, 5, 5, 2, 3, 4, 2};

TEST(NsgaSorting, HandMadeFronts) {
  const Fronts f = NonDominatedSort(kPoints, 2);
  ASSERT_EQ(f.fronts.size(), 3u);
  EXPECT_EQ(f.fronts[0], (std::vector<int>{0, 1, 2, 5}));
  EXPECT_EQ(f.fronts[1], (std::vector<int>{3, 6}));
  EXPECT_EQ(f.fronts[2], (std::vector<int>{4}));
  EXPECT_EQ(f.rank, (std::vector<int>{0, 0, 0, 1, 2, 0, 1}));
}

TEST(NsgaSorting, ThreeObjectives) {
  const std::vector<double> points = {1, 2, 3, 3, 2, 1, 2, 2, 2, 3, 3, 3};
  const Fronts f = NonDominatedSort(points, 3);
  ASSERT_EQ(f.fronts.size(), 2u);
  EXPECT_EQ(f.fronts[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(f.fronts[1], (std::vector<int>{3}));
}

TEST(NsgaSorting, CrowdingDistanceByHand) {
  // Front {0, 1, 2, 5} = (1, 5), (2, 3), (4, 1), (2, 3). By f1 (range 3): 0, 1, 5, 2, so
  // 1 gets (2 - 1) / 3 and 5 gets (4 - 2) / 3; by f2 (range 4): 2, 1, 5, 0, so 1 gets
  // (3 - 1) / 4 and 5 gets (5 - 3) / 4. The extremes 0 and 2 are infinite.
  const std::vector<double> d = CrowdingDistance(kPoints, 2, std::vector<int>{0, 1, 2, 5});
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 1.0 / 3.0 + 0.5);
  EXPECT_EQ(d[2], kInf);
  EXPECT_DOUBLE_EQ(d[3], 2.0 / 3.0 + 0.5);
  EXPECT_EQ(CrowdingDistance(kPoints, 2, std::vector<int>{3, 6}),
            (std::vector<double>{kInf, kInf}));

  const Ranking r = RankAndCrowd(kPoints, 2);
  EXPECT_EQ(r.rank, NonDominatedSort(kPoints, 2).rank);
  EXPECT_DOUBLE_EQ(r.crowding[5], 2.0 / 3.0 + 0.5);
  EXPECT_EQ(r.crowding[4], kInf);
}

TEST(NsgaSorting, DuplicatesShareAFrontAndTieByIndex) {
  const std::vector<double> same = {1, 1, 1, 1, 1, 1, 1, 1};
  const Fronts f = NonDominatedSort(same, 2);
  ASSERT_EQ(f.fronts.size(), 1u);
  EXPECT_EQ(f.fronts[0], (std::vector<int>{0, 1, 2, 3}));
  // Zero range: only the first and last in index order are boundary points.
  EXPECT_EQ(CrowdingDistance(same, 2, f.fronts[0]), (std::vector<double>{kInf, 0, 0, kInf}));
  EXPECT_EQ(Survivors(same, 2, 2), (std::vector<int>{0, 3}));
  EXPECT_EQ(Survivors(same, 2, 3), (std::vector<int>{0, 1, 3}));
}

TEST(NsgaSurvivors, WholeFrontsThenCrowding) {
  // Front 0 fits; of front 1 = {3, 6}, both infinite, the lower index survives.
  EXPECT_EQ(Survivors(kPoints, 2, 5), (std::vector<int>{0, 1, 2, 5, 3}));
  // Front 0 cut: 1 (5/6) goes before 5 (7/6); 0 and 2 are infinite.
  EXPECT_EQ(Survivors(kPoints, 2, 3), (std::vector<int>{0, 2, 5}));
  EXPECT_EQ(Survivors(kPoints, 2, 7), (std::vector<int>{0, 1, 2, 5, 3, 6, 4}));
  EXPECT_TRUE(Survivors(kPoints, 2, 0).empty());
}

TEST(NsgaHypervolume, KnownSets) {
  const std::vector<double> ref = {1, 1};
  EXPECT_DOUBLE_EQ(Hypervolume2D(std::vector<double>{0.5, 0.5}, ref), 0.25);
  EXPECT_EQ(Hypervolume2D(std::vector<double>{}, ref), 0.0);
  // Staircase 0.25 + 0.1875 + 0.125 + 0.0625, listed out of order, plus a dominated point and
  // points on or beyond the reference, which add nothing.
  const std::vector<double> stairs = {0.5, 0.25, 0,   0.75, 0.75, 0,   0.25,
                                      0.5, 0.5,  0.5, 1.5,  0,    0.5, 1};
  EXPECT_DOUBLE_EQ(Hypervolume2D(stairs, ref), 0.625);
  EXPECT_DOUBLE_EQ(Hypervolume2D(std::vector<double>{2, 2}, ref), 0.0);
}

// ZDT1's Pareto set f2 = 1 - sqrt(f1), f1 in [0, 1], dominates int_0^1 sqrt(f1) = 2/3 of the
// unit box.
TEST(NsgaHypervolume, Zdt1TrueFront) {
  constexpr int kSamples = 10001;
  std::vector<double> front;
  for (int i = 0; i < kSamples; ++i) {
    const double f1 = static_cast<double>(i) / (kSamples - 1);
    front.push_back(f1);
    front.push_back(1.0 - std::sqrt(f1));
  }
  EXPECT_NEAR(Hypervolume2D(front, std::vector<double>{1, 1}), 2.0 / 3.0, 1e-3);
}

TEST(NsgaVariation, StaysInBounds) {
  const std::vector<double> lb = {-1, 0, 5, 2};
  const std::vector<double> ub = {1, 1e-3, 10, 2};
  Stream stream(7, 0, 1, Purpose::kNsgaCrossover);
  std::vector<double> a(4), b(4), ca(4), cb(4);
  for (int trial = 0; trial < 2000; ++trial) {
    UniformCreation(lb, ub, stream, absl::MakeSpan(a));
    UniformCreation(lb, ub, stream, absl::MakeSpan(b));
    if (trial % 3 == 0) a = lb;  // Parents on the bounds.
    if (trial % 5 == 0) b = ub;
    SbxCrossover(a, b, lb, ub, trial % 2 == 0 ? 15.0 : 0.5, stream, absl::MakeSpan(ca),
                 absl::MakeSpan(cb));
    PolynomialMutation(lb, ub, trial % 2 == 0 ? 20.0 : 0.5, 1.0, stream, absl::MakeSpan(ca));
    for (int j = 0; j < 4; ++j) {
      EXPECT_GE(ca[j], lb[j]);
      EXPECT_LE(ca[j], ub[j]);
      EXPECT_GE(cb[j], lb[j]);
      EXPECT_LE(cb[j], ub[j]);
    }
  }
}

TEST(NsgaVariation, MutationAndCrossoverMoveGenes) {
  const std::vector<double> lb = {0, 0};
  const std::vector<double> ub = {1, 1};
  Stream stream(3, 0, 1, Purpose::kNsgaMutation);
  int moved = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> x = {0.5, 0.5};
    PolynomialMutation(lb, ub, 20.0, 1.0, stream, absl::MakeSpan(x));
    moved += x[0] != 0.5;
  }
  EXPECT_EQ(moved, 100);
  std::vector<double> x = {0.5, 0.5};
  PolynomialMutation(lb, ub, 20.0, 0.0, stream, absl::MakeSpan(x));
  EXPECT_EQ(x, (std::vector<double>{0.5, 0.5}));

  // With eta_c = 15 the children of 0.4 and 0.6 stay close to them.
  std::vector<double> ca(2), cb(2);
  int crossed = 0;
  for (int trial = 0; trial < 100; ++trial) {
    SbxCrossover(std::vector<double>{0.4, 0.4}, std::vector<double>{0.6, 0.6}, lb, ub, 15.0, stream,
                 absl::MakeSpan(ca), absl::MakeSpan(cb));
    crossed += ca[0] != 0.4 && ca[0] != 0.6;
    EXPECT_NEAR(ca[0], 0.5, 0.3);
  }
  EXPECT_GT(crossed, 30);
  EXPECT_LT(crossed, 70);  // Each variable with probability 1/2.
}

TEST(NsgaVariation, CrowdedTournament) {
  // 0 is dominated; 2 is less crowded than 1, so it wins their tournament.
  const Ranking ranking = {{1, 0, 0}, {kInf, 1.0, 2.0}};
  Stream stream(5, 0, 1, Purpose::kNsgaSelection);
  std::vector<int> wins(3, 0);
  for (int t = 0; t < 3000; ++t) ++wins[CrowdedTournament(ranking, stream)];
  EXPECT_EQ(wins[0], 0);
  EXPECT_NEAR(wins[1], 1000, 100);
  EXPECT_NEAR(wins[2], 2000, 100);
  // A full tie goes to the lower index.
  const Ranking tied = {{0, 0}, {kInf, kInf}};
  for (int t = 0; t < 10; ++t) EXPECT_EQ(CrowdedTournament(tied, stream), 0);
}

TEST(NsgaOptions, ValidateNamesTheField) {
  EXPECT_TRUE(Validate(Nsga2Options{}).ok());
  Nsga2Options o;
  o.eta_c = 0.0;
  EXPECT_EQ(Validate(o).message(), "nsga2.eta_c must be finite and > 0, got 0");
  o = {};
  o.eta_m = std::nan("");
  EXPECT_NE(Validate(o).message().find("nsga2.eta_m"), std::string::npos);
  o = {};
  o.crossover_probability = 1.5;
  EXPECT_EQ(Validate(o).message(), "nsga2.crossover_probability must be in [0, 1], got 1.5");
  o = {};
  o.mutation_probability = -0.1;
  EXPECT_NE(Validate(o).message().find("nsga2.mutation_probability"), std::string::npos);
}

TEST(NsgaFront, KneePointAndWeightedPick) {
  // Normalised sums 1, 0.5, 0.65, 1: the knee is 1. f2 scaled by 100 changes nothing.
  const std::vector<double> front = {0, 100, 0.2, 30, 0.5, 15, 1, 0};
  EXPECT_EQ(KneePoint(front, 2), 1);
  EXPECT_EQ(WeightedPick(front, std::vector<double>{1, 1}), 1);
  EXPECT_EQ(WeightedPick(front, std::vector<double>{1, 0}), 0);
  EXPECT_EQ(WeightedPick(front, std::vector<double>{0, 1}), 3);
  EXPECT_EQ(WeightedPick(front, std::vector<double>{1, 3}), 2);  // 3, 1.1, 0.95, 1.
  // Ties go to the lower index.
  EXPECT_EQ(WeightedPick(std::vector<double>{1, 2, 2, 1, 1, 2, 2, 1}, std::vector<double>{1, 1}),
            0);
  EXPECT_EQ(KneePoint(std::vector<double>{1, 2, 2, 1, 1, 2, 2, 1}, 2), 0);
  // One point weakly dominating all, and a single point.
  EXPECT_EQ(KneePoint(std::vector<double>{1, 1, 0, 0, 0.5, 2}, 2), 1);
  EXPECT_EQ(KneePoint(std::vector<double>{3, 4}, 2), 0);
  // Three objectives: least max_j f'_j, 0.4 at index 3.
  const std::vector<double> three = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.4, 0.4, 0.4, 0.3, 0.5, 0.3};
  EXPECT_EQ(KneePoint(three, 3), 3);
  EXPECT_EQ(WeightedPick(three, std::vector<double>{1, 1, 1}), 0);  // 1, 1, 1, 1.2, 1.1.
}

// ZDT1 (Zitzler, Deb, Thiele 2000): f1 = x1, g = 1 + 9 sum_{i >= 2} x_i / (n - 1),
// f2 = g (1 - sqrt(f1 / g)), x in [0, 1]^n.
void Zdt1(absl::Span<const double> x, absl::Span<double> f) {
  double sum = 0.0;
  for (size_t i = 1; i < x.size(); ++i) sum += x[i];
  const double g = 1.0 + 9.0 * sum / (x.size() - 1);
  f[0] = x[0];
  f[1] = g * (1.0 - std::sqrt(x[0] / g));
}

struct Zdt1Run {
  std::vector<double> genomes;
  std::vector<double> objectives;
};

// A plain NSGA-II loop: `size` random genomes, then `generations` - 1 rounds of
// Offspring and Survivors.
Zdt1Run RunZdt1(uint64_t seed, int size, int generations) {
  constexpr int kGenes = 30;
  const std::vector<double> lb(kGenes, 0.0);
  const std::vector<double> ub(kGenes, 1.0);
  Zdt1Run run{std::vector<double>(size * kGenes), std::vector<double>(size * 2)};
  Stream creation(seed, 0, 0, Purpose::kCreation);
  for (int i = 0; i < size; ++i) {
    const absl::Span<double> genome = absl::MakeSpan(run.genomes).subspan(i * kGenes, kGenes);
    UniformCreation(lb, ub, creation, genome);
    Zdt1(genome, absl::MakeSpan(run.objectives).subspan(i * 2, 2));
  }
  for (int generation = 1; generation < generations; ++generation) {
    std::vector<double> genomes = run.genomes;
    std::vector<double> objectives = run.objectives;
    const std::vector<double> children =
        Offspring(run.genomes, RankAndCrowd(run.objectives, 2), lb, ub, {}, seed, 0, generation);
    genomes.insert(genomes.end(), children.begin(), children.end());
    objectives.resize(4 * size);
    for (int i = 0; i < size; ++i) {
      Zdt1(absl::MakeSpan(genomes).subspan((size + i) * kGenes, kGenes),
           absl::MakeSpan(objectives).subspan((size + i) * 2, 2));
    }
    const std::vector<int> survivors = Survivors(objectives, 2, size);
    for (int s = 0; s < size; ++s) {
      const int i = survivors[s];
      std::copy_n(genomes.begin() + i * kGenes, kGenes, run.genomes.begin() + s * kGenes);
      std::copy_n(objectives.begin() + i * 2, 2, run.objectives.begin() + s * 2);
    }
  }
  return run;
}

// 100 genomes; the optimum is 2/3. Seeds 1-5 reach 0.632-0.643 after 100 generations (10,000
// evaluations) and 0.658-0.660 after 200 (20,000); nsga2_engine_test.cc reaches 0.65 at 10,000
// with 50 genomes. For scale, Deb et al. 2002 report a mean
// distance to the ZDT1 front of 0.033 after 25,000 evaluations.
TEST(NsgaZdt1, ReachesTheParetoFront) {
  const std::vector<double> ref = {1, 1};
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const double hv_10k = Hypervolume2D(RunZdt1(seed, 100, 100).objectives, ref);
    const Zdt1Run run = RunZdt1(seed, 100, 200);
    const double hv_20k = Hypervolume2D(run.objectives, ref);
    std::printf("ZDT1 seed %llu: hypervolume %.6f after 10000 evaluations, %.6f after 20000\n",
                static_cast<unsigned long long>(seed), hv_10k, hv_20k);
    RecordProperty(absl::StrFormat("hypervolume_10k_seed_%d", seed),
                   absl::StrFormat("%.6f", hv_10k));
    RecordProperty(absl::StrFormat("hypervolume_20k_seed_%d", seed),
                   absl::StrFormat("%.6f", hv_20k));
    EXPECT_GE(hv_10k, 0.625) << "seed " << seed;
    EXPECT_GE(hv_20k, 0.65) << "seed " << seed;
    for (double x : run.genomes) {
      ASSERT_GE(x, 0.0);
      ASSERT_LE(x, 1.0);
    }
  }
}

std::vector<uint64_t> Bits(absl::Span<const double> values) {
  std::vector<uint64_t> bits;
  for (double v : values) bits.push_back(std::bit_cast<uint64_t>(v));
  return bits;
}

TEST(NsgaZdt1, SameSeedSamePopulation) {
  const Zdt1Run a = RunZdt1(11, 40, 20);
  const Zdt1Run b = RunZdt1(11, 40, 20);
  EXPECT_EQ(Bits(a.genomes), Bits(b.genomes));
  EXPECT_EQ(Bits(a.objectives), Bits(b.objectives));
  EXPECT_NE(Bits(RunZdt1(12, 40, 20).genomes), Bits(a.genomes));
}

TEST(NsgaOffspring, OddPopulationAndBounds) {
  const std::vector<double> lb = {0, -2};
  const std::vector<double> ub = {1, 2};
  const std::vector<double> parents = {0, -2, 1, 2, 0.5, 0};
  const Ranking ranking = RankAndCrowd(std::vector<double>{1, 2, 2, 1, 3, 3}, 2);
  Nsga2Options o;
  o.mutation_probability = 1.0;
  const std::vector<double> children = Offspring(parents, ranking, lb, ub, o, 1, 2, 3);
  ASSERT_EQ(children.size(), parents.size());
  for (size_t i = 0; i < children.size(); ++i) {
    EXPECT_GE(children[i], lb[i % 2]);
    EXPECT_LE(children[i], ub[i % 2]);
  }
  EXPECT_EQ(Offspring(parents, ranking, lb, ub, o, 1, 2, 3), children);
  EXPECT_NE(Offspring(parents, ranking, lb, ub, o, 1, 2, 4), children);
}

}  // namespace
}  // namespace pumatune::ga
