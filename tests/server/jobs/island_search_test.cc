// FillIslandSearch: the typed summary of each island's search, decoded by its algorithm from the
// packed states the engine stores (cmaes::Pack, ga::PackPolish), as the CLI and the dashboard
// read it.
#include "server/jobs/queries/island_search.h"

#include <gtest/gtest.h>

#include <vector>

#include "server/ga/cmaes/cmaes.h"
#include "server/ga/hybrid_polish.h"

namespace pumatune::server {
namespace {

TEST(IslandSearch, GaCmaesAndPolishAreDecodedAndABrokenStateIsUnreadable) {
  v1::GenerationRecord record;
  for (int i = 0; i < 5; ++i) record.add_islands()->set_island(i);
  ga::Options job;
  job.islands = 5;
  job.algorithms = {ga::Algorithm::kGa, ga::Algorithm::kCmaes, ga::Algorithm::kGa,
                    ga::Algorithm::kCmaes, ga::Algorithm::kGa};
  ga::cmaes::Options options;
  ga::cmaes::State cmaes = ga::cmaes::Start(options, std::vector<double>(3, 0.5), 7);
  cmaes.sigma = 0.0213;
  cmaes.restarts = 2;
  const std::vector<double> packed = ga::cmaes::Pack(cmaes);
  record.mutable_islands(1)->mutable_algorithm_state()->Add(packed.begin(), packed.end());
  ga::PolishState polish;
  polish.budget = 10;
  polish.search = ga::polish::StartPatternSearch(
      ga::PatternOptions(ga::PolishOptions{0.1, 0.0125, 1e-6}, 10), {0.5, 0.5, 0.5}, 1.0);
  const std::vector<double> polished = ga::PackPolish(polish);
  record.mutable_islands(2)->mutable_polish_state()->Add(polished.begin(), polished.end());
  record.mutable_islands(3)->mutable_algorithm_state()->Add(packed.begin(), packed.begin() + 5);
  // A GA island keeps no state: one stored there is not read as CMA-ES's.
  record.mutable_islands(4)->mutable_algorithm_state()->Add(packed.begin(), packed.end());

  FillIslandSearch(job, 3, record);
  const v1::IslandSearch& ga = record.islands(0).search();
  EXPECT_EQ(ga.kind_case(), v1::IslandSearch::KIND_NOT_SET);
  EXPECT_FALSE(ga.unreadable());
  const v1::IslandSearch& c = record.islands(1).search();
  ASSERT_TRUE(c.has_cmaes());
  EXPECT_FALSE(c.unreadable());
  EXPECT_EQ(c.cmaes().lambda(), 7u);
  EXPECT_EQ(c.cmaes().sigma(), 0.0213);
  EXPECT_EQ(c.cmaes().restarts(), 2u);
  const v1::IslandSearch& p = record.islands(2).search();
  ASSERT_TRUE(p.has_polish());
  EXPECT_FALSE(p.unreadable());
  EXPECT_EQ(p.polish().mesh(), 0.0125);
  EXPECT_EQ(p.polish().iteration(), static_cast<uint32_t>(polish.search.iteration));
  EXPECT_EQ(p.polish().evaluations(), static_cast<uint64_t>(polish.search.evaluations));
  EXPECT_EQ(p.polish().budget(), 10u);
  for (int island : {3, 4}) {
    const v1::IslandSearch& broken = record.islands(island).search();
    EXPECT_EQ(broken.kind_case(), v1::IslandSearch::KIND_NOT_SET) << island;
    EXPECT_TRUE(broken.unreadable()) << island;
  }
}

}  // namespace
}  // namespace pumatune::server
