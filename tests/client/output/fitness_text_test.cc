// An MRAC tuning job's fitness reads as the violation it encodes when infeasible
// (client/output/fitness_text.h), and other jobs' as plain numbers.
#include "client/output/fitness_text.h"

#include <gtest/gtest.h>

#include "worker/sim/tuning.h"

namespace pumatune::cli {
namespace {

using Cells = std::array<std::string, 4>;

v1::IslandStats Island(double best, double mean, double worst, double std) {
  v1::IslandStats island;
  island.set_best(best);
  island.set_mean(mean);
  island.set_worst(worst);
  island.set_std(std);
  return island;
}

TEST(FitnessText, OnlyMracTuningJobsEncodeAViolation) {
  v1::JobSpec spec;
  spec.mutable_mrac();
  EXPECT_TRUE(EncodesViolation(spec));
  spec.mutable_benchmark();
  EXPECT_FALSE(EncodesViolation(spec));
  spec.mutable_path();
  EXPECT_FALSE(EncodesViolation(spec));
}

TEST(FitnessText, TheViolationIsReadBackFromTheFitness) {
  EXPECT_EQ(HardViolation(0.5), std::nullopt);
  // A feasible objective is capped at kInfeasible: no violation there.
  EXPECT_EQ(HardViolation(sim::kInfeasible), std::nullopt);
  EXPECT_DOUBLE_EQ(HardViolation(sim::kInfeasible * (1 + 0.31)).value(), 0.31);
  EXPECT_DOUBLE_EQ(HardViolation(sim::Fitness(12.5, 2.5)).value(), 2.5);
}

TEST(FitnessText, AnInfeasibleFitnessIsPrintedAsSuchNeverAsThePenalty) {
  EXPECT_EQ(FormatFitness(sim::kInfeasible * (1 + 0.31), true), "infeasible, violation 0.31");
  EXPECT_EQ(FormatFitness(1.4e10, true), "infeasible, violation 13");
  EXPECT_EQ(FormatFitness(0.0123456789, true), "0.0123457");
  EXPECT_EQ(FormatFitness(sim::kInfeasible, true), "1e+09");
  // A benchmark's fitness has no such encoding: a large value is a large value.
  EXPECT_EQ(FormatFitness(1.4e10, false), "1.4e+10");
}

TEST(FitnessText, IslandCellsDecodeWhatCanBeDecoded) {
  // Feasible throughout, or a job without the encoding: numbers.
  EXPECT_EQ(IslandCells(Island(0.5, 1, 2, 0.25), true), (Cells{"0.5", "1", "2", "0.25"}));
  EXPECT_EQ(IslandCells(Island(2e9, 3e9, 4e9, 1e9), false),
            (Cells{"2e+09", "3e+09", "4e+09", "1e+09"}));
  // Every individual infeasible: the best says by how much.
  EXPECT_EQ(IslandCells(Island(2e9, 3e9, 4e9, 1e9), true),
            (Cells{"infeasible, violation 1", "infeasible", "infeasible", "-"}));
  // Costs and penalties mixed: the mean is neither.
  EXPECT_EQ(IslandCells(Island(0.5, 1.5e9, 4e9, 1e9), true),
            (Cells{"0.5", "-", "infeasible", "-"}));
}

}  // namespace
}  // namespace pumatune::cli
