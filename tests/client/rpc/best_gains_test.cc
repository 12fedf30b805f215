#include "client/rpc/best_gains.h"

#include <gtest/gtest.h>

#include "client/files/gains_file.h"

namespace pumatune::cli {
namespace {

// A best of the diagonal parameterization with distinct gains, as the coordinator sends it.
v1::GetBestResponse DiagonalBest() {
  v1::GetBestResponse best;
  best.set_parameterization(v1::PARAMETERIZATION_DIAGONAL);
  for (const control::Gene& gene : control::DefaultGenes(control::Parameterization::kDiagonal)) {
    best.add_gains(0.5 * best.gains_size() + 0.125);
    best.add_gene_names(gene.name);
  }
  best.mutable_best()->set_fitness(0.0123456789012345);
  best.mutable_best()->set_generation(20);
  best.mutable_best()->set_island(3);
  return best;
}

TEST(BestGains, RoundTripsThroughTheGainsFile) {
  const v1::GetBestResponse best = DiagonalBest();
  const absl::StatusOr<BestGains> gains = BestGainsOf(7, best);
  ASSERT_TRUE(gains.ok()) << gains.status();
  const std::string path = testing::TempDir() + "/best_7.json";
  ASSERT_TRUE(WriteGainsFile(path, gains->gains, gains->annotations).ok());

  const absl::StatusOr<control::MracGains> read = ReadGainsFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  const std::vector<double> genome = control::GenomeFromGains(*read);
  ASSERT_EQ(genome.size(), 35u);
  for (int g = 0; g < 35; ++g) EXPECT_EQ(genome[g], best.gains(g)) << best.gene_names(g);
}

TEST(BestGains, DocumentNamesTheJobAndFitness) {
  const absl::StatusOr<BestGains> gains = BestGainsOf(7, DiagonalBest());
  ASSERT_TRUE(gains.ok()) << gains.status();
  const nlohmann::ordered_json document = GainsToJson(gains->gains, gains->annotations);
  EXPECT_EQ(document["job"], 7);
  EXPECT_EQ(document["fitness"], 0.0123456789012345);
  EXPECT_EQ(document["generation"], 20);
  EXPECT_EQ(document["island"], 3);
  EXPECT_EQ(document["parameterization"], "diagonal");
  EXPECT_EQ(document["genes"]["Kp1"], 0.125);
  EXPECT_EQ(document["genes"]["mu"], 0.5 * 34 + 0.125);
}

TEST(BestGains, FullParameterization) {
  v1::GetBestResponse best;
  best.set_parameterization(v1::PARAMETERIZATION_FULL);
  for (int g = 0; g < control::GenomeSize(control::Parameterization::kFull); ++g) {
    best.add_gains(g);
  }
  const absl::StatusOr<BestGains> gains = BestGainsOf(3, best);
  ASSERT_TRUE(gains.ok()) << gains.status();
  EXPECT_EQ(gains->gains.parameterization, control::Parameterization::kFull);
}

TEST(BestGains, ABenchmarkGenomeIsNotGains) {
  v1::GetBestResponse best;
  for (int g = 0; g < 10; ++g) best.add_gains(0);
  const absl::StatusOr<BestGains> gains = BestGainsOf(4, best);
  EXPECT_EQ(gains.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(gains.status().message().find("has 10 genes, not the 35"), absl::string_view::npos)
      << gains.status();
}

TEST(BestGains, GeneNamesMustMatch) {
  v1::GetBestResponse best = DiagonalBest();
  best.set_gene_names(0, "Kv1");
  const absl::StatusOr<BestGains> gains = BestGainsOf(4, best);
  EXPECT_EQ(gains.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(gains.status().message().find("gene 1 is named 'Kv1'"), absl::string_view::npos);
}

}  // namespace
}  // namespace pumatune::cli
