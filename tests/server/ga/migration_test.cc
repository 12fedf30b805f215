#include "server/ga/migration.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "gtest/gtest.h"
#include "server/ga/population/ids.h"

namespace pumatune::ga {
namespace {

// Island k, slot i: genome {100 k + i}, score given, id MakeId(k, 0, i), diagnostics {score}.
IslandState MakeIsland(int k, const std::vector<double>& scores) {
  IslandState s;
  for (size_t i = 0; i < scores.size(); ++i) {
    s.genomes.push_back(100.0 * k + i);
    s.scores.push_back(scores[i]);
    s.ids.push_back(MakeId(k, 0, static_cast<int>(i)));
    s.diagnostics.push_back({scores[i]});
  }
  return s;
}

std::vector<IslandState> ThreeIslands() {
  return {MakeIsland(0, {5, 1, 4, 2, 3}), MakeIsland(1, {10, 30, 20, 50, 40}),
          MakeIsland(2, {0.5, 0.1, 0.9, 0.7, 0.3})};
}

TEST(GaMigration, ForwardCopiesBestOverWorstOfNextIslandWithScores) {
  std::vector<IslandState> islands = ThreeIslands();
  MigrationOptions o;
  o.fraction = 0.4;  // round(0.4 * 5) = 2 migrants.
  const std::vector<Migration> records = Migrate(o, 5, 1, islands);
  ASSERT_EQ(records.size(), 6u);

  // Island 0's best (slots 1, 3) replace island 1's worst (slots 3, 4).
  EXPECT_EQ(islands[1].genomes, (std::vector<double>{100, 101, 102, 1, 3}));
  EXPECT_EQ(islands[1].scores, (std::vector<double>{10, 30, 20, 1, 2}));
  EXPECT_EQ(islands[1].ids[3], MakeId(0, 0, 1));
  EXPECT_EQ(islands[1].diagnostics[4], std::vector<double>{2});
  // Ring: island 2's best (slots 1, 4) replace island 0's worst (slots 0, 2).
  EXPECT_EQ(islands[0].genomes, (std::vector<double>{201, 1, 204, 3, 4}));
  EXPECT_EQ(islands[0].scores, (std::vector<double>{0.1, 1, 0.3, 2, 3}));
  // Island 1's best, chosen before migration (slots 0, 2), over island 2's worst (2, 3).
  EXPECT_EQ(islands[2].scores, (std::vector<double>{0.5, 0.1, 10, 20, 0.3}));

  EXPECT_EQ(records[0], (Migration{5, 2, 0, MakeId(2, 0, 1), MakeId(0, 0, 0)}));
  EXPECT_EQ(records[1], (Migration{5, 2, 0, MakeId(2, 0, 4), MakeId(0, 0, 2)}));
  EXPECT_EQ(records[2], (Migration{5, 0, 1, MakeId(0, 0, 1), MakeId(1, 0, 3)}));
}

TEST(GaMigration, BothSendsToEachNeighbour) {
  std::vector<IslandState> islands = ThreeIslands();
  MigrationOptions o;
  o.direction = MigrationDirection::kBoth;
  o.fraction = 0.2;  // 1 migrant per neighbour.
  const std::vector<Migration> records = Migrate(o, 10, 1, islands);
  ASSERT_EQ(records.size(), 6u);
  // Island 1 gets island 0's best (score 1) over its worst (slot 3) and island 2's best
  // (score 0.1) over its next-worst (slot 4).
  EXPECT_EQ(islands[1].scores, (std::vector<double>{10, 30, 20, 1, 0.1}));
  EXPECT_EQ(islands[1].ids[4], MakeId(2, 0, 1));
  // Island 0 gets island 2's best over slot 0, island 1's best (10, before migration) over 2.
  EXPECT_EQ(islands[0].scores, (std::vector<double>{0.1, 1, 10, 2, 3}));
  EXPECT_EQ(islands[0].genomes[2], 100.0);
}

TEST(GaMigration, OnlyEveryIntervalAndNeverAtGenerationZero) {
  std::vector<IslandState> islands = ThreeIslands();
  MigrationOptions o;
  EXPECT_TRUE(Migrate(o, 4, 1, islands).empty());
  EXPECT_TRUE(Migrate(o, 0, 1, islands).empty());
  std::vector<IslandState> one = {MakeIsland(0, {1, 2, 3, 4, 5})};
  EXPECT_TRUE(Migrate(o, 5, 1, one).empty());
  EXPECT_EQ(Migrate(o, 5, 1, islands).size(), 3u);
}

// What a resumed run needs of the migrants in flight: bit for bit, and nothing else read as one.
TEST(GaMigration, AnOutboxPacksBitForBitAndABrokenOneIsDataLoss) {
  IslandState island = MakeIsland(2, {0.5, -0.0, 1e-300});
  island.diagnostics[1] = {};
  island.ids[2] = ~uint64_t{0};
  MigrationOptions o;
  o.fraction = 1.0;
  const Outbox sent = FillOutbox(o, 1, 2, 6, island, /*ranked=*/false);
  ASSERT_EQ(sent.best.size(), 3);
  const std::vector<double> packed = PackOutbox(sent, 1);
  absl::StatusOr<Outbox> back = UnpackOutbox(packed, 2, 6, 1);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->size, 3);
  EXPECT_EQ(back->best.ids, sent.best.ids);
  EXPECT_EQ(back->best.genomes, sent.best.genomes);
  EXPECT_EQ(back->best.diagnostics, sent.best.diagnostics);
  const std::vector<double> again = PackOutbox(*back, 1);  // an id's bits may read as NaN
  ASSERT_EQ(again.size(), packed.size());
  EXPECT_EQ(std::memcmp(again.data(), packed.data(), packed.size() * sizeof(double)), 0);
  EXPECT_TRUE(std::signbit(back->best.scores[0]));  // -0.0, the best, first
  for (size_t cut : {size_t{0}, size_t{1}, packed.size() - 1}) {
    const std::vector<double> short_one(packed.begin(), packed.begin() + cut);
    EXPECT_EQ(UnpackOutbox(short_one, 2, 6, 1).status().code(), absl::StatusCode::kDataLoss) << cut;
  }
  std::vector<double> longer = packed;
  longer.push_back(0.0);
  EXPECT_EQ(UnpackOutbox(longer, 2, 6, 1).status().code(), absl::StatusCode::kDataLoss);
  std::vector<double> bad_count = packed;
  bad_count[1] = 4.0;  // More migrants than the island held.
  EXPECT_EQ(UnpackOutbox(bad_count, 2, 6, 1).status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace pumatune::ga
