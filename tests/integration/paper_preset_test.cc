// The paper preset (issue 4) completes with 2 workers, and what `pumatune history --csv` and
// `pumatune best --json` print is what GetGenerations and GetBest return and the SQLite file
// holds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "nlohmann/json.hpp"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr int kGenerations = 2;

double ParseDouble(absl::string_view text) {
  return std::strtod(std::string(text).c_str(), nullptr);
}

class PaperPresetTest : public ClusterTest {
 protected:
  void SetUp() override {
    ClusterTest::SetUp();
    ASSERT_OK(StartCoordinator());
    ASSERT_OK(StartWorker().status());
    ASSERT_OK(StartWorker().status());
    ASSERT_OK_AND_ASSIGN(const CliRun submit,
                         RunCli({"submit", "--preset=paper", "--seed=3",
                                 absl::StrCat("--generations=", kGenerations), "--watch"}));
    ASSERT_EQ(submit.exit_code, 0) << submit.out << submit.err;
    CoordinatorClient client = Client();
    ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, client.ListAllJobs());
    ASSERT_EQ(jobs.size(), 1u);
    job_ = jobs[0];
    ASSERT_EQ(job_.state(), v1::JOB_STATE_SUCCEEDED) << job_.reason();
    ASSERT_EQ(job_.generation(), static_cast<uint32_t>(kGenerations));
    ASSERT_OK_AND_ASSIGN(generations_, client.GetGenerations(job_.id()));
    ASSERT_EQ(generations_.generations_size(), kGenerations + 1);
  }

  v1::Job job_;
  v1::GetGenerationsResponse generations_;
};

TEST_F(PaperPresetTest, HistoryCsvIsWhatGetGenerationsReturns) {
  ASSERT_OK_AND_ASSIGN(const CliRun history, RunCli({"history", absl::StrCat(job_.id()), "--csv"}));
  ASSERT_EQ(history.exit_code, 0) << history.err;
  std::vector<std::string> lines = absl::StrSplit(history.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), generations_.generations_size() + 1u) << history.out;
  EXPECT_EQ(lines[0], "generation,island,best,mean,worst,std,evaluations,wall_time_s");
  for (int g = 0; g < generations_.generations_size(); ++g) {
    const v1::IslandStats& island = generations_.generations(g).islands(0);
    const std::vector<absl::string_view> cells = absl::StrSplit(lines[g + 1], ',');
    ASSERT_EQ(cells.size(), 8u) << lines[g + 1];
    EXPECT_EQ(cells[0], absl::StrCat(g));
    EXPECT_EQ(cells[1], "0");
    EXPECT_EQ(ParseDouble(cells[2]), island.best()) << lines[g + 1];
    EXPECT_EQ(ParseDouble(cells[3]), island.mean()) << lines[g + 1];
    EXPECT_EQ(ParseDouble(cells[4]), island.worst()) << lines[g + 1];
    EXPECT_EQ(ParseDouble(cells[5]), island.std()) << lines[g + 1];
    EXPECT_EQ(cells[6], absl::StrCat(island.evaluations()));
    EXPECT_EQ(ParseDouble(cells[7]), island.wall_time_s()) << lines[g + 1];
  }
}

TEST_F(PaperPresetTest, BestJsonIsWhatGetBestReturns) {
  ASSERT_OK_AND_ASSIGN(const v1::GetBestResponse best, Client().GetBest(job_.id()));
  ASSERT_OK_AND_ASSIGN(const CliRun run, RunCli({"best", absl::StrCat(job_.id()), "--json"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json file = nlohmann::json::parse(run.out);
  EXPECT_EQ(file["job"].get<int64_t>(), job_.id());
  EXPECT_EQ(file["fitness"].get<double>(), best.best().fitness());
  EXPECT_EQ(file["fitness"].get<double>(), job_.best_fitness());
  EXPECT_EQ(file["parameterization"], "diagonal");
  ASSERT_EQ(best.gene_names_size(), 35);
  ASSERT_EQ(file["genes"].size(), 35u);
  for (int g = 0; g < best.gene_names_size(); ++g) {
    EXPECT_EQ(file["genes"][best.gene_names(g)].get<double>(), best.gains(g)) << best.gene_names(g);
  }
  // Where it was found: that generation's population holds it.
  EXPECT_EQ(file["generation"].get<uint32_t>(), best.best().generation());
  EXPECT_EQ(file["island"].get<uint32_t>(), best.best().island());
  ASSERT_OK_AND_ASSIGN(const v1::GetIndividualsResponse found,
                       Client().GetIndividuals(job_.id(), best.best().generation()));
  ASSERT_LT(best.best().slot(), static_cast<uint32_t>(found.individuals_size()));
  EXPECT_EQ(found.individuals(best.best().slot()).DebugString(), best.best().DebugString());
  // The best is the lowest best of every generation.
  double lowest = generations_.generations(0).islands(0).best();
  for (const v1::GenerationRecord& record : generations_.generations()) {
    lowest = std::min(lowest, record.islands(0).best());
  }
  EXPECT_EQ(best.best().fitness(), lowest);
}

TEST_F(PaperPresetTest, TheDatabaseHoldsWhatGetGenerationsAndGetIndividualsReturn) {
  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  const std::string id = absl::StrCat(job_.id());
  EXPECT_EQ(*db.QueryInt("SELECT COUNT(*) FROM jobs WHERE state = 'SUCCEEDED' AND id = " + id), 1);
  ASSERT_OK_AND_ASSIGN(
      const std::vector<Row> rows,
      db.Query("SELECT generation, island, best, mean, worst, std, evaluations, wall_time_s, "
               "best_before_migration, step_size FROM generations WHERE job_id = " +
               id + " ORDER BY generation, island"));
  ASSERT_EQ(rows.size(), static_cast<size_t>(generations_.generations_size()));
  for (size_t g = 0; g < rows.size(); ++g) {
    const v1::IslandStats& island = generations_.generations(g).islands(0);
    const Row expected = {static_cast<int64_t>(g),
                          int64_t{0},
                          island.best(),
                          island.mean(),
                          island.worst(),
                          island.std(),
                          static_cast<int64_t>(island.evaluations()),
                          island.wall_time_s(),
                          island.best_before_migration(),
                          island.step_size()};
    EXPECT_EQ(rows[g], expected) << "generation " << g;
  }

  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::GetIndividualsResponse last, client.GetIndividuals(job_.id()));
  ASSERT_OK_AND_ASSIGN(
      const std::vector<Row> individuals,
      db.Query(absl::StrCat("SELECT island, slot, id, genome, fitness, diagnostics FROM "
                            "individuals WHERE job_id = ",
                            id, " AND generation = ", kGenerations, " ORDER BY island, slot")));
  ASSERT_EQ(individuals.size(), 70u);
  ASSERT_EQ(last.individuals_size(), 70);
  for (int i = 0; i < last.individuals_size(); ++i) {
    const v1::Individual& individual = last.individuals(i);
    const Row& row = individuals[i];
    EXPECT_EQ(std::get<int64_t>(row[0]), individual.island());
    EXPECT_EQ(std::get<int64_t>(row[1]), individual.slot());
    EXPECT_EQ(static_cast<uint64_t>(std::get<int64_t>(row[2])), individual.id());
    EXPECT_EQ(DoublesFromBlob(std::get<std::string>(row[3])),
              std::vector<double>(individual.genome().begin(), individual.genome().end()));
    EXPECT_EQ(std::get<double>(row[4]), individual.fitness());
    EXPECT_EQ(
        DoublesFromBlob(std::get<std::string>(row[5])),
        std::vector<double>(individual.diagnostics().begin(), individual.diagnostics().end()));
  }
}

}  // namespace
}  // namespace pumatune::integration
