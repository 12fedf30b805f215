// JobStore against a real SQLite file in a temporary directory.
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "server/store/job_store.h"
#include "server/store/schema.h"
#include "server/store/sqlite/database.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::store {
namespace {

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pumatune_store_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "pumatune.db").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<JobStore> OpenStore() {
    absl::StatusOr<std::unique_ptr<JobStore>> store = JobStore::Open(path_);
    EXPECT_TRUE(store.ok()) << store.status();
    return store.ok() ? *std::move(store) : nullptr;
  }

  std::filesystem::path dir_;
  std::string path_;
};

// What migrations 10 and 11 did (schema.cc), undone to make a file of schema 9 or older.
constexpr char kUndoSchemas10To11[] =
    "ALTER TABLE generations DROP COLUMN outbox; "
    "ALTER TABLE generations RENAME COLUMN algorithm_state TO cmaes_state; ";
// What migrations 5 to 11 added (schema.cc), dropped to make a file of schema 4 or older.
constexpr char kUndoSchemas5To11[] =
    "DROP INDEX generations_polished; ALTER TABLE generations DROP COLUMN algorithm_state; "
    "ALTER TABLE generations DROP COLUMN polish_state; ALTER TABLE generations DROP COLUMN "
    "outbox; DROP TABLE submit_requests; ";

v1::JobSpec Spec(const std::string& name, uint64_t seed) {
  v1::JobSpec spec;
  spec.set_name(name);
  spec.set_seed(seed);
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_RASTRIGIN);
  spec.mutable_benchmark()->set_dimension(3);
  spec.mutable_ga()->set_islands(2);
  return spec;
}

// Two islands of two individuals of 3 genes, with values that only a bit-exact store keeps.
struct Generation {
  v1::GenerationRecord record;
  std::vector<v1::Individual> individuals;
};

Generation MakeGeneration(int64_t job_id, uint32_t g) {
  Generation out;
  out.record.set_job_id(job_id);
  out.record.set_generation(g);
  for (uint32_t island = 0; island < 2; ++island) {
    v1::IslandStats& stats = *out.record.add_islands();
    stats.set_island(island);
    stats.set_best(0.1 + g);
    stats.set_mean(1.0 / 3.0 + g);
    stats.set_worst(std::nextafter(2.0, 3.0) + g);
    stats.set_std(std::sqrt(2.0));
    stats.set_evaluations(island == 0 ? 2 : 1);
    stats.set_wall_time_s(0.25);
    stats.set_best_before_migration(std::nextafter(0.1 + g, 1.0));
    stats.set_step_size(0.25 * (island + 1));
    for (uint32_t slot = 0; slot < 2; ++slot) {
      v1::Individual& individual = out.individuals.emplace_back();
      individual.set_id((uint64_t{island} << 48) | (uint64_t{g} << 24) | slot);
      individual.set_island(island);
      individual.set_slot(slot);
      individual.set_generation(g);
      for (double gene : {-0.0, std::numeric_limits<double>::denorm_min(), 1.0 / 7.0}) {
        individual.add_genome(gene + island + slot);
      }
      individual.set_fitness(std::ldexp(1.0, -40) * (1 + slot) + island + g);
      individual.add_diagnostics(std::numeric_limits<double>::infinity());
      individual.add_diagnostics(M_PI);
    }
  }
  if (g > 0) {
    v1::MigrationRecord& migration = *out.record.add_migrations();
    migration.set_generation(g);
    migration.set_from_island(0);
    migration.set_to_island(1);
    migration.set_individual_id(out.individuals[0].id());
    migration.set_replaced_id(out.individuals[3].id());
  }
  out.record.set_evaluations(3);
  return out;
}

v1::JobEvent Event(const std::string& message) {
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_GENERATION);
  event.set_message(message);
  return event;
}

void ExpectBitEqual(const google::protobuf::RepeatedField<double>& a,
                    const google::protobuf::RepeatedField<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(a[i]), std::bit_cast<uint64_t>(b[i])) << "at " << i;
  }
}

int64_t Count(const std::string& path, const std::string& table) {
  absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path);
  EXPECT_TRUE(db.ok()) << db.status();
  absl::StatusOr<int64_t> n = db->QueryInt64("SELECT COUNT(*) FROM " + table);
  EXPECT_TRUE(n.ok()) << n.status();
  return n.value_or(-1);
}

TEST_F(StoreTest, MigratesAnEmptyFileAndSetsItsConnection) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  absl::StatusOr<StoreSettings> settings = store->Settings();
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->user_version, kSchemaVersion);
  EXPECT_EQ(settings->journal_mode, "wal");
  EXPECT_TRUE(settings->foreign_keys);
  EXPECT_GT(settings->busy_timeout_ms, 0);
}

TEST_F(StoreTest, RefusesAFileFromANewerSchema) {
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1)).ok());
  }
  absl::StatusOr<std::unique_ptr<JobStore>> store = JobStore::Open(path_);
  EXPECT_EQ(store.status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(StoreTest, CreatesGetsAndPagesJobsNewestFirst) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  std::vector<int64_t> ids;
  for (int i = 0; i < 5; ++i) {
    absl::StatusOr<int64_t> id = store->CreateJob(Spec(i % 2 == 0 ? "even" : "odd", 7 + i));
    ASSERT_TRUE(id.ok()) << id.status();
    ids.push_back(*id);
  }
  absl::StatusOr<v1::Job> job = store->GetJob(ids[1]);
  ASSERT_TRUE(job.ok()) << job.status();
  EXPECT_EQ(job->state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(job->spec().SerializeAsString(), Spec("odd", 8).SerializeAsString());
  EXPECT_FALSE(job->has_generation());
  EXPECT_GT(job->created_at().seconds(), 0);
  EXPECT_EQ(store->GetJob(999).status().code(), absl::StatusCode::kNotFound);

  std::vector<int64_t> seen;
  PageRequest page{.page_size = 2, .page_token = ""};
  for (int pages = 0;; ++pages) {
    ASSERT_LT(pages, 3);
    absl::StatusOr<JobPage> result = store->ListJobs({}, page);
    ASSERT_TRUE(result.ok()) << result.status();
    for (const v1::Job& j : result->jobs) seen.push_back(j.id());
    if (result->next_page_token.empty()) break;
    page.page_token = result->next_page_token;
  }
  EXPECT_EQ(seen, (std::vector<int64_t>{ids[4], ids[3], ids[2], ids[1], ids[0]}));

  absl::StatusOr<JobPage> even = store->ListJobs({.state = {}, .name = "even"}, {});
  ASSERT_TRUE(even.ok());
  ASSERT_EQ(even->jobs.size(), 3u);
  EXPECT_TRUE(even->next_page_token.empty());

  ASSERT_TRUE(store->SetState(ids[0], v1::JOB_STATE_RUNNING, "").ok());
  absl::StatusOr<JobPage> running =
      store->ListJobs({.state = v1::JOB_STATE_RUNNING, .name = ""}, {});
  ASSERT_TRUE(running.ok());
  ASSERT_EQ(running->jobs.size(), 1u);
  EXPECT_EQ(running->jobs[0].id(), ids[0]);

  EXPECT_EQ(store->ListJobs({}, {.page_size = 1001, .page_token = ""}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->ListJobs({}, {.page_size = 1, .page_token = "x"}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(StoreTest, CountsJobsByState) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->CountJobsByState().ok());
  EXPECT_EQ(*store->CountJobsByState(), (std::array<int64_t, 6>{}));
  std::vector<int64_t> ids;
  for (int i = 0; i < 4; ++i) ids.push_back(*store->CreateJob(Spec("job", i)));
  ASSERT_TRUE(store->SetState(ids[0], v1::JOB_STATE_RUNNING, "").ok());
  ASSERT_TRUE(store->SetState(ids[1], v1::JOB_STATE_RUNNING, "").ok());
  ASSERT_TRUE(store->SetState(ids[1], v1::JOB_STATE_SUCCEEDED, "").ok());
  ASSERT_TRUE(store->SetState(ids[2], v1::JOB_STATE_CANCELLED, "").ok());
  absl::StatusOr<std::array<int64_t, 6>> counts = store->CountJobsByState();
  ASSERT_TRUE(counts.ok()) << counts.status();
  EXPECT_EQ((*counts)[v1::JOB_STATE_QUEUED], 1);
  EXPECT_EQ((*counts)[v1::JOB_STATE_RUNNING], 1);
  EXPECT_EQ((*counts)[v1::JOB_STATE_SUCCEEDED], 1);
  EXPECT_EQ((*counts)[v1::JOB_STATE_FAILED], 0);
  EXPECT_EQ((*counts)[v1::JOB_STATE_CANCELLED], 1);
}

TEST_F(StoreTest, StateTransitionsAreCheckedAndLogged) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  absl::StatusOr<int64_t> id = store->CreateJob(Spec("job", 1));
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(store->SetState(*id, v1::JOB_STATE_SUCCEEDED, "").code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(store->SetState(*id, v1::JOB_STATE_RUNNING, "").ok());
  v1::JobEvent stored;
  ASSERT_TRUE(store->SetState(*id, v1::JOB_STATE_FAILED, "worker said no", &stored).ok());
  EXPECT_EQ(stored.seq(), 3u);  // submitted, running, failed
  EXPECT_EQ(stored.job_id(), *id);
  EXPECT_EQ(stored.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(store->SetState(*id, v1::JOB_STATE_RUNNING, "").code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->SetState(999, v1::JOB_STATE_RUNNING, "").code(), absl::StatusCode::kNotFound);
  absl::StatusOr<v1::Job> job = store->GetJob(*id);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(job->reason(), "worker said no");
  store.reset();
  EXPECT_EQ(Count(path_, "job_events"), 3);  // QUEUED, RUNNING, FAILED.
}

TEST_F(StoreTest, CommitsAndLoadsGenerationsBitExactly) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  absl::StatusOr<int64_t> id = store->CreateJob(Spec("job", 1));
  ASSERT_TRUE(id.ok());
  ASSERT_TRUE(store->SetState(*id, v1::JOB_STATE_RUNNING, "").ok());
  absl::StatusOr<std::optional<int>> last = store->generations().LastCommittedGeneration(*id);
  ASSERT_TRUE(last.ok());
  EXPECT_FALSE(last->has_value());

  std::vector<Generation> generations;
  for (uint32_t g = 0; g < 3; ++g) {
    generations.push_back(MakeGeneration(*id, g));
    v1::JobEvent events[] = {Event("generation " + std::to_string(g))};
    absl::Status status = store->generations().CommitGeneration(generations[g].record,
                                                                generations[g].individuals, events);
    ASSERT_TRUE(status.ok()) << status;
  }
  last = store->generations().LastCommittedGeneration(*id);
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(*last, 2);

  absl::StatusOr<StoredGeneration> loaded = store->generations().LoadGeneration(*id, 1);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->record.SerializeAsString(), generations[1].record.SerializeAsString());
  ASSERT_EQ(loaded->individuals.size(), generations[1].individuals.size());
  for (size_t i = 0; i < loaded->individuals.size(); ++i) {
    const v1::Individual& a = loaded->individuals[i];
    const v1::Individual& b = generations[1].individuals[i];
    EXPECT_EQ(a.id(), b.id());
    EXPECT_EQ(a.island(), b.island());
    EXPECT_EQ(a.slot(), b.slot());
    EXPECT_EQ(std::bit_cast<uint64_t>(a.fitness()), std::bit_cast<uint64_t>(b.fitness()));
    ExpectBitEqual(a.genome(), b.genome());
    ExpectBitEqual(a.diagnostics(), b.diagnostics());
  }
  EXPECT_EQ(store->generations().LoadGeneration(*id, 3).status().code(),
            absl::StatusCode::kNotFound);

  absl::StatusOr<std::vector<v1::GenerationRecord>> history =
      store->generations().GetGenerations(*id);
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 3u);
  for (uint32_t g = 0; g < 3; ++g) {
    EXPECT_EQ((*history)[g].SerializeAsString(), generations[g].record.SerializeAsString());
  }

  absl::StatusOr<v1::Job> job = store->GetJob(*id);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->generation(), 2u);
  EXPECT_EQ(job->best_fitness(), generations[0].individuals[0].fitness());
  ExpectBitEqual(job->best_genome(), generations[0].individuals[0].genome());
}

TEST_F(StoreTest, AFailedCommitChangesNothing) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  absl::StatusOr<int64_t> id = store->CreateJob(Spec("job", 1));
  ASSERT_TRUE(id.ok());
  ASSERT_TRUE(store->SetState(*id, v1::JOB_STATE_RUNNING, "").ok());
  Generation g0 = MakeGeneration(*id, 0);
  v1::JobEvent events[] = {Event("generation 0")};
  ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, events).ok());

  // The same generation again.
  EXPECT_EQ(store->generations().CommitGeneration(g0.record, g0.individuals, events).code(),
            absl::StatusCode::kAlreadyExists);
  // A gap.
  Generation g2 = MakeGeneration(*id, 2);
  EXPECT_EQ(store->generations().CommitGeneration(g2.record, g2.individuals, events).code(),
            absl::StatusCode::kFailedPrecondition);
  // Generation 1 failing half-way: its last individual takes a slot already written.
  Generation g1 = MakeGeneration(*id, 1);
  g1.individuals.back().set_slot(0);
  absl::Status status = store->generations().CommitGeneration(g1.record, g1.individuals, events);
  EXPECT_EQ(status.code(), absl::StatusCode::kAlreadyExists) << status;
  // An unknown job, and malformed input.
  Generation orphan = MakeGeneration(999, 0);
  EXPECT_EQ(store->generations().CommitGeneration(orphan.record, orphan.individuals, events).code(),
            absl::StatusCode::kNotFound);
  g1 = MakeGeneration(*id, 1);
  g1.individuals[0].set_island(2);
  EXPECT_EQ(store->generations().CommitGeneration(g1.record, g1.individuals, events).code(),
            absl::StatusCode::kInvalidArgument);

  absl::StatusOr<std::optional<int>> last = store->generations().LastCommittedGeneration(*id);
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(*last, 0);
  store.reset();
  EXPECT_EQ(Count(path_, "generations"), 2);
  EXPECT_EQ(Count(path_, "individuals"), 4);
  EXPECT_EQ(Count(path_, "migrations"), 0);
  EXPECT_EQ(Count(path_, "job_events"), 3);  // QUEUED, RUNNING and generation 0.
}

TEST_F(StoreTest, ACommitIntoAJobThatIsNotRunningChangesNothing) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  const int64_t queued = *store->CreateJob(Spec("queued", 1));
  const int64_t failed = *store->CreateJob(Spec("failed", 2));
  ASSERT_TRUE(store->SetState(failed, v1::JOB_STATE_RUNNING, "").ok());
  ASSERT_TRUE(store->SetState(failed, v1::JOB_STATE_FAILED, "by another coordinator").ok());
  const int64_t events = Count(path_, "job_events");
  for (const int64_t id : {queued, failed}) {
    const Generation g0 = MakeGeneration(id, 0);
    const absl::Status s = store->generations().CommitGeneration(g0.record, g0.individuals, {});
    EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition) << s;
    EXPECT_NE(s.message().find("not RUNNING: nothing is committed"), std::string::npos) << s;
  }
  EXPECT_EQ(Count(path_, "generations"), 0);
  EXPECT_EQ(Count(path_, "job_events"), events);
}

TEST_F(StoreTest, ReopeningKeepsEverything) {
  int64_t running = 0, queued = 0;
  Generation g0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    ASSERT_NE(store, nullptr);
    running = store->CreateJob(Spec("running", 1)).value();
    queued = store->CreateJob(Spec("queued", 2)).value();
    const int64_t done = store->CreateJob(Spec("done", 3)).value();
    ASSERT_TRUE(store->SetState(running, v1::JOB_STATE_RUNNING, "").ok());
    ASSERT_TRUE(store->SetState(done, v1::JOB_STATE_CANCELLED, "by test").ok());
    g0 = MakeGeneration(running, 0);
    ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, {}).ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  absl::StatusOr<std::vector<v1::Job>> unfinished = store->UnfinishedJobs();
  ASSERT_TRUE(unfinished.ok());
  ASSERT_EQ(unfinished->size(), 2u);
  EXPECT_EQ((*unfinished)[0].id(), running);
  EXPECT_EQ((*unfinished)[0].state(), v1::JOB_STATE_RUNNING);
  EXPECT_EQ((*unfinished)[0].generation(), 0u);
  EXPECT_EQ((*unfinished)[1].id(), queued);
  EXPECT_EQ((*unfinished)[1].spec().SerializeAsString(), Spec("queued", 2).SerializeAsString());
  absl::StatusOr<StoredGeneration> loaded = store->generations().LoadGeneration(running, 0);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->record.SerializeAsString(), g0.record.SerializeAsString());
  EXPECT_EQ(loaded->individuals.size(), 4u);
  absl::StatusOr<StoreSettings> settings = store->Settings();
  ASSERT_TRUE(settings.ok());
  EXPECT_EQ(settings->user_version, kSchemaVersion);
}

TEST_F(StoreTest, BestIndividualIsTheLowestFitnessOfAnyGeneration) {
  std::unique_ptr<JobStore> store = OpenStore();
  const int64_t id = *store->CreateJob(Spec("best", 1));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  EXPECT_FALSE(store->generations().BestIndividual(id)->has_value());
  for (uint32_t g = 0; g < 2; ++g) {
    Generation gen = MakeGeneration(id, g);
    if (g == 1) gen.individuals[3].set_fitness(-1);  // island 1, slot 1
    ASSERT_TRUE(store->generations().CommitGeneration(gen.record, gen.individuals, {}).ok());
  }
  const v1::Individual best = **store->generations().BestIndividual(id);
  EXPECT_EQ(best.fitness(), -1);
  EXPECT_EQ(best.generation(), 1u);
  EXPECT_EQ(best.island(), 1u);
  EXPECT_EQ(best.slot(), 1u);
  EXPECT_EQ(best.diagnostics_size(), 2);
  EXPECT_EQ(store->generations().BestIndividual(999).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(StoreTest, ResumeStateRoundTrips) {
  std::unique_ptr<JobStore> store = OpenStore();
  const int64_t id = *store->CreateJob(Spec("resume", 1));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  const Generation g0 = MakeGeneration(id, 0);
  ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, {}).ok());
  const StoredGeneration loaded = *store->generations().LoadGeneration(id, 0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(std::bit_cast<uint64_t>(loaded.record.islands(k).best_before_migration()),
              std::bit_cast<uint64_t>(g0.record.islands(k).best_before_migration()));
    EXPECT_EQ(loaded.record.islands(k).step_size(), g0.record.islands(k).step_size());
  }
}

// An island's algorithm state (a CMA-ES island's, say) round-trips bit for bit, a GA island's
// stays NULL, and a file of schema 9, which named the column cmaes_state, keeps its bytes.
TEST_F(StoreTest, AnIslandsAlgorithmStateRoundTripsBitForBitAndAGaIslandsStaysNull) {
  std::unique_ptr<JobStore> store = OpenStore();
  const int64_t id = *store->CreateJob(Spec("cmaes", 1));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  Generation g0 = MakeGeneration(id, 0);
  const std::vector<double> packed = {1.0, -0.0, std::numeric_limits<double>::denorm_min(),
                                      1.0 / 3.0, std::nextafter(1.0, 2.0)};
  g0.record.mutable_islands(1)->mutable_algorithm_state()->Add(packed.begin(), packed.end());
  ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, {}).ok());
  const auto expect_packed = [&](const StoredGeneration& loaded) {
    EXPECT_TRUE(loaded.record.islands(0).algorithm_state().empty());
    ASSERT_EQ(loaded.record.islands(1).algorithm_state_size(), static_cast<int>(packed.size()));
    for (size_t i = 0; i < packed.size(); ++i) {
      EXPECT_EQ(std::bit_cast<uint64_t>(loaded.record.islands(1).algorithm_state(i)),
                std::bit_cast<uint64_t>(packed[i]));
    }
  };
  expect_packed(*store->generations().LoadGeneration(id, 0));
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    EXPECT_EQ(*db->QueryInt64("SELECT COUNT(*) FROM generations WHERE algorithm_state IS NULL"), 1);
    EXPECT_EQ(*db->QueryInt64("SELECT length(algorithm_state) FROM generations WHERE island = 1"),
              8 * static_cast<int64_t>(packed.size()));
  }
  store.reset();
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec(absl::StrCat(kUndoSchemas10To11, "PRAGMA user_version = 9")).ok());
  }
  store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  expect_packed(*store->generations().LoadGeneration(id, 0));
}

TEST_F(StoreTest, AJobSaysWhichGenerationItsPolishStartedAt) {
  std::unique_ptr<JobStore> store = OpenStore();
  const int64_t id = *store->CreateJob(Spec("polish", 1));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  for (uint32_t g = 0; g < 6; ++g) {
    Generation generation = MakeGeneration(id, g);
    // Generations 4 and 5 are polish iterations on island 1, as Engine::PolishStep records them.
    if (g >= 4) generation.record.mutable_islands(1)->add_polish_state(0.5);
    ASSERT_TRUE(
        store->generations().CommitGeneration(generation.record, generation.individuals, {}).ok());
    const v1::Job job = *store->GetJob(id);
    EXPECT_EQ(job.generation(), g);
    EXPECT_EQ(job.has_polish_from(), g >= 4) << g;
    if (g >= 4) EXPECT_EQ(job.polish_from(), 4u);
  }
  absl::StatusOr<JobPage> listed = store->ListJobs({}, {});
  ASSERT_TRUE(listed.ok()) << listed.status();
  ASSERT_EQ(listed->jobs.size(), 1u);
  EXPECT_EQ(listed->jobs[0].polish_from(), 4u);
  // A file of schema 7 gains the index over the generations it holds.
  store.reset();
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok()) << db.status();
    ASSERT_TRUE(db->Exec(absl::StrCat(kUndoSchemas10To11,
                                      "DROP INDEX generations_polished; PRAGMA user_version = 7"))
                    .ok());
  }
  store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  EXPECT_EQ(store->GetJob(id)->polish_from(), 4u);
}

// A coordinator before specs were filled on submission stored them as given; migration 9 fills
// each once, leaves a filled one as it is and a damaged one for its reader to report.
TEST_F(StoreTest, AFileOfSchemaEightHasItsSpecsFilledOnce) {
  int64_t given = 0, filled = 0, damaged = 0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    ASSERT_NE(store, nullptr);
    given = *store->CreateJob(Spec("given", 1));
    filled = *store->CreateJob(problems::WithDefaults(Spec("filled", 2)));
    damaged = *store->CreateJob(Spec("damaged", 3));
  }
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok()) << db.status();
    ASSERT_TRUE(db->Exec(absl::StrCat(kUndoSchemas10To11,
                                      "UPDATE jobs SET spec = x'ff' WHERE id = ", damaged,
                                      "; PRAGMA user_version = 8"))
                    .ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  EXPECT_EQ(store->GetJob(given)->spec().SerializeAsString(),
            problems::WithDefaults(Spec("given", 1)).SerializeAsString());
  EXPECT_EQ(store->GetJob(given)->spec().ga().population_size(), 70u);
  EXPECT_EQ(store->GetJob(filled)->spec().SerializeAsString(),
            problems::WithDefaults(Spec("filled", 2)).SerializeAsString());
  EXPECT_EQ(store->GetJob(damaged).status().code(), absl::StatusCode::kDataLoss);
}

TEST_F(StoreTest, AFileOfSchemaFourKeepsItsGenerationsAndGainsTheCmaesColumn) {
  int64_t id = 0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    id = *store->CreateJob(Spec("ga", 1));
    ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
    const Generation g0 = MakeGeneration(id, 0);
    ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, {}).ok());
  }
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db->Exec(absl::StrCat(kUndoSchemas5To11, "PRAGMA user_version = 4")).ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  const StoredGeneration loaded = *store->generations().LoadGeneration(id, 0);
  ASSERT_EQ(loaded.record.islands_size(), 2);
  EXPECT_TRUE(loaded.record.islands(1).algorithm_state().empty());
  EXPECT_EQ(loaded.individuals.size(), 4u);
}

TEST_F(StoreTest, AttemptsGoInWithTheirGenerationAndLateAnswersReplaceTheirRow) {
  std::unique_ptr<JobStore> store = OpenStore();
  const int64_t id = *store->CreateJob(Spec("attempts", 1));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  const absl::Time t = absl::FromUnixSeconds(1700000000);
  ASSERT_TRUE(store->workers().RecordWorker("w1@ipv4:127.0.0.1:1", "ipv4:127.0.0.1:1", 2, t).ok());
  ASSERT_TRUE(store->workers().RecordWorker("w1@ipv4:127.0.0.1:1", "ipv4:127.0.0.1:1", 2, t).ok());
  const Generation g0 = MakeGeneration(id, 0);
  const std::vector<AttemptRow> attempts = {
      {id, 1, 1, "w1@ipv4:127.0.0.1:1", t, t, "OK"},
      {id, 2, 1, "w1@ipv4:127.0.0.1:1", t, t, "DEADLINE"},
      {id, 2, 2, "w1@ipv4:127.0.0.1:1", t, t, "OK"},
      {id, 2, 1, "w1@ipv4:127.0.0.1:1", t, t + absl::Seconds(1), "LATE"},
      {id, 4, 1, "w1@ipv4:127.0.0.1:1", t, t, "REJECTED"},  // schema 6
  };
  ASSERT_TRUE(store->generations().CommitGeneration(g0.record, g0.individuals, {}, attempts).ok());
  EXPECT_EQ(Count(path_, "workers"), 1);
  EXPECT_EQ(Count(path_, "evaluation_attempts"), 4);
  // An attempt by an unknown worker fails the whole commit.
  const Generation g1 = MakeGeneration(id, 1);
  const std::vector<AttemptRow> orphan = {{id, 3, 1, "nobody", t, t, "OK"}};
  EXPECT_FALSE(store->generations().CommitGeneration(g1.record, g1.individuals, {}, orphan).ok());
  EXPECT_EQ(*store->generations().LastCommittedGeneration(id), std::optional<int>(0));
}

// Path jobs (SPEC 6): waypoints in order with their GA history, the tracked path, the summary.
v1::JobSpec PathSpec(uint32_t points) {
  v1::JobSpec spec;
  spec.set_name("path");
  spec.mutable_path()->set_points(points);
  return spec;
}

v1::Waypoint MakeWaypoint(uint32_t k, double error, bool within) {
  v1::Waypoint w;
  w.set_index(k);
  w.mutable_target()->set_x(0.5);
  w.mutable_target()->set_y(1.0 / 3.0);
  w.mutable_target()->set_z(std::nextafter(0.6, 1.0));
  for (int i = 0; i < 6; ++i) w.add_theta(std::nextafter(0.1 * i, 1.0) + k);
  *w.mutable_reached() = w.target();
  w.set_position_error_m(error);
  w.set_kinetic_energy(0.25 * k);
  w.set_max_torque_ratio(0.5);
  w.set_fitness(error * error * 1e6);
  w.set_generations(30);
  w.set_evaluations(600);
  w.set_within_tolerance(within);
  w.set_wall_time_s(0.5);
  return w;
}

std::vector<v1::PathPointGeneration> MakeHistory(uint32_t k, int generations) {
  std::vector<v1::PathPointGeneration> history;
  for (int g = 0; g < generations; ++g) {
    v1::PathPointGeneration& row = history.emplace_back();
    row.set_point(k);
    row.set_generation(g);
    row.set_best(1.0 / (g + 1));
    row.set_mean(2.0 / (g + 1));
    row.set_evaluations(40);
  }
  return history;
}

TEST_F(StoreTest, WaypointsCommitInOrderWithTheirHistoryAndEvents) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  const int64_t id = *store->CreateJob(PathSpec(2));
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_WAYPOINT);
  event.set_message("point 1/2");
  // Waypoint 0 (the start) first: 1 is refused until it is in.
  EXPECT_EQ(store->paths().CommitWaypoint(id, MakeWaypoint(1, 1e-4, true), {}, {}).code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(store->paths().CommitWaypoint(id, MakeWaypoint(0, 0, true), {}, {}).ok());
  ASSERT_TRUE(store->paths()
                  .CommitWaypoint(id, MakeWaypoint(1, 3e-4, true), MakeHistory(1, 31),
                                  absl::MakeSpan(&event, 1))
                  .ok());
  EXPECT_EQ(event.seq(), 3u);  // after the QUEUED and RUNNING events
  EXPECT_EQ(store->paths().CommitWaypoint(id, MakeWaypoint(1, 3e-4, true), {}, {}).code(),
            absl::StatusCode::kAlreadyExists);
  // A history row of another point changes nothing.
  EXPECT_EQ(
      store->paths().CommitWaypoint(id, MakeWaypoint(2, 4e-3, false), MakeHistory(1, 1), {}).code(),
      absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(
      store->paths().CommitWaypoint(id, MakeWaypoint(2, 4e-3, false), MakeHistory(2, 5), {}).ok());

  absl::StatusOr<std::vector<v1::Waypoint>> waypoints = store->paths().GetWaypoints(id);
  ASSERT_TRUE(waypoints.ok()) << waypoints.status();
  ASSERT_EQ(waypoints->size(), 3u);
  for (uint32_t k = 0; k < 3; ++k) {
    const v1::Waypoint expected = MakeWaypoint(k, k == 0 ? 0 : k == 1 ? 3e-4 : 4e-3, k != 2);
    EXPECT_EQ((*waypoints)[k].SerializeAsString(), expected.SerializeAsString()) << k;
  }
  const std::vector<uint32_t> points = {2, 1};
  absl::StatusOr<std::vector<v1::PathPointGeneration>> history =
      store->paths().GetPointHistory(id, points);
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 36u);
  EXPECT_EQ((*history)[0].point(), 2u);
  EXPECT_EQ((*history)[5].point(), 1u);
  EXPECT_EQ((*history)[35].generation(), 30u);
  EXPECT_EQ((*history)[35].best(), 1.0 / 31);

  absl::StatusOr<v1::Job> job = store->GetJob(id);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->path().points(), 2u);
  EXPECT_EQ(job->path().planned(), 2u);
  EXPECT_EQ(job->path().outside_tolerance(), 1u);
  EXPECT_EQ(job->path().max_position_error_m(), 4e-3);
  EXPECT_DOUBLE_EQ(job->path().rms_position_error_m(), std::sqrt((9e-8 + 1.6e-5) / 2));
  EXPECT_EQ(job->path().planning_time_s(), 1.0);
  EXPECT_FALSE(job->path().tracked());
}

TEST_F(StoreTest, ATrackReplacesTheLastOne) {
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  const int64_t id = *store->CreateJob(PathSpec(1));
  auto track = [](int n, double deviation) {
    std::vector<v1::TrackedSample> samples(n);
    for (int i = 0; i < n; ++i) {
      samples[i].set_t(0.01 * i);
      samples[i].mutable_desired()->set_x(0.5);
      samples[i].mutable_actual()->set_x(0.5 + deviation);
      samples[i].set_deviation_m(i == 0 ? 0 : deviation);
    }
    return samples;
  };
  ASSERT_TRUE(store->paths().CommitTrack(id, track(5, 0.1), true, 0.04, {}).ok());
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
  event.set_message("tracked");
  ASSERT_TRUE(
      store->paths().CommitTrack(id, track(3, 0.002), false, 0.02, absl::MakeSpan(&event, 1)).ok());
  absl::StatusOr<std::vector<v1::TrackedSample>> stored = store->paths().GetTrack(id);
  ASSERT_TRUE(stored.ok());
  ASSERT_EQ(stored->size(), 3u);
  EXPECT_EQ((*stored)[2].SerializeAsString(), track(3, 0.002)[2].SerializeAsString());
  absl::StatusOr<v1::Job> job = store->GetJob(id);
  EXPECT_TRUE(job->path().tracked());
  EXPECT_FALSE(job->path().diverged());
  EXPECT_EQ(job->path().tracked_s(), 0.02);
  EXPECT_EQ(job->path().max_deviation_m(), 0.002);
  EXPECT_DOUBLE_EQ(job->path().rms_deviation_m(), std::sqrt(2 * 0.002 * 0.002 / 3));
  EXPECT_EQ(store->paths().CommitTrack(id + 1, track(1, 0), false, 0, {}).code(),
            absl::StatusCode::kNotFound);
}

TEST_F(StoreTest, AFileOfSchemaOneGainsThePathTablesAndKeepsItsEvents) {
  int64_t id = 0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    ASSERT_NE(store, nullptr);
    id = *store->CreateJob(Spec("old", 1));
    ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_RUNNING, "started").ok());
  }
  {
    // Back to version 1: no path tables.
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec(absl::StrCat("DROP TABLE job_validations; DROP TABLE job_verifications; "
                                      "DROP TABLE path_track; "
                                      "DROP TABLE path_tracking; DROP TABLE path_generations; "
                                      "DROP TABLE path_waypoints; ",
                                      kUndoSchemas5To11, "PRAGMA user_version = 1"))
                    .ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  EXPECT_EQ(store->GetJob(id)->state(), v1::JOB_STATE_RUNNING);
  v1::JobEvent event;
  ASSERT_TRUE(store->SetState(id, v1::JOB_STATE_SUCCEEDED, "done", &event).ok());
  EXPECT_EQ(event.seq(), 3u);  // QUEUED and RUNNING were kept
  const int64_t path = *store->CreateJob(PathSpec(1));
  ASSERT_TRUE(store->SetState(path, v1::JOB_STATE_RUNNING, "").ok());
  EXPECT_TRUE(store->paths().CommitWaypoint(path, MakeWaypoint(0, 0, true), {}, {}).ok());
}

TEST_F(StoreTest, AVerificationIsStoredWithItsJobAndSurvivesAnUpgradeFromSchemaTwo) {
  int64_t id = 0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    ASSERT_NE(store, nullptr);
    id = *store->CreateJob(Spec("verified", 1));
    EXPECT_FALSE(store->GetJob(id)->has_verification());
    ASSERT_TRUE(store->results().RecordVerification(id, 2.0e-4, 2.01e-4).ok());
    const v1::Verification v = store->GetJob(id)->verification();
    EXPECT_EQ(v.fitness(), 2.0e-4);
    EXPECT_EQ(v.fitness_verify(), 2.01e-4);
    EXPECT_NEAR(v.rel_diff(), 0.01 / 2.01, 1e-12);
    EXPECT_TRUE(v.verified());
    // Replaced, not duplicated; and listed jobs carry it too.
    ASSERT_TRUE(store->results().RecordVerification(id, 2.0e-4, 3.0e-4).ok());
    absl::StatusOr<JobPage> page = store->ListJobs({}, {});
    ASSERT_TRUE(page.ok());
    ASSERT_EQ(page->jobs.size(), 1u);
    EXPECT_FALSE(page->jobs[0].verification().verified());
    EXPECT_EQ(store->results().RecordVerification(id + 1, 1, 1).code(),
              absl::StatusCode::kNotFound);
  }
  {
    // Back to version 2: no verification table.
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec(absl::StrCat("DROP TABLE job_validations; DROP TABLE job_verifications; ",
                                      kUndoSchemas5To11, "PRAGMA user_version = 2"))
                    .ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  EXPECT_FALSE(store->GetJob(id)->has_verification());
  ASSERT_TRUE(store->results().RecordVerification(id, 1.0, 1.0).ok());
  EXPECT_EQ(store->GetJob(id)->verification().rel_diff(), 0.0);
}

TEST_F(StoreTest, AValidationIsStoredRowByRowReplacedWholeAndSurvivesAnUpgradeFromSchemaThree) {
  v1::Validation validation;
  for (int run = 0; run < 3; ++run) {
    v1::ValidationRow& row = *validation.add_rows();
    row.set_scenario(run == 2 ? "disturbance" : "step");
    row.set_actuators(v1::ACTUATOR_MODE_TABLE4);
    row.set_variant_name(absl::StrCat("payload ", run, " kg"));
    row.mutable_variant()->set_payload_kg(run);
    row.set_j(0.1 * (run + 1));
    for (int i = 0; i < 6; ++i) row.add_peak_torque(0.5 + 0.1 * i + run);
    row.set_diverged(run == 1);
    row.set_recovery_s(run == 2 ? 0.4 : 0);
  }
  int64_t id = 0;
  {
    std::unique_ptr<JobStore> store = OpenStore();
    ASSERT_NE(store, nullptr);
    id = *store->CreateJob(Spec("validated", 1));
    ASSERT_TRUE(store->results().GetValidation(id).ok());
    EXPECT_FALSE(store->results().GetValidation(id)->has_value());
    ASSERT_TRUE(store->results().RecordValidation(id, validation).ok());
    absl::StatusOr<std::optional<v1::Validation>> read = store->results().GetValidation(id);
    ASSERT_TRUE(read.ok() && read->has_value());
    EXPECT_EQ((*read)->SerializeAsString(), validation.SerializeAsString());
    // Replaced whole: a shorter validation leaves no rows of the longer one.
    v1::Validation shorter;
    *shorter.add_rows() = validation.rows(2);
    ASSERT_TRUE(store->results().RecordValidation(id, shorter).ok());
    ASSERT_EQ((*store->results().GetValidation(id))->rows_size(), 1);
    EXPECT_EQ((*store->results().GetValidation(id))->rows(0).scenario(), "disturbance");
    EXPECT_EQ(store->results().RecordValidation(id + 1, validation).code(),
              absl::StatusCode::kNotFound);
    EXPECT_EQ(store->results().GetValidation(id + 1).status().code(), absl::StatusCode::kNotFound);
    ASSERT_TRUE(store->results().RecordValidation(id, validation).ok());
  }
  {
    // The queryable columns hold what the rows say.
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok());
    EXPECT_EQ(*db->QueryInt64("SELECT COUNT(*) FROM job_validations WHERE diverged = 1"), 1);
    EXPECT_EQ(*db->QueryInt64("SELECT COUNT(*) FROM job_validations WHERE actuators = "
                              "'ACTUATOR_MODE_TABLE4' AND J > 0.25"),
              1);
    // Back to version 3: no validation table; opening migrates again.
    ASSERT_TRUE(db->Exec(absl::StrCat("DROP TABLE job_validations; ", kUndoSchemas5To11,
                                      "PRAGMA user_version = 3"))
                    .ok());
  }
  std::unique_ptr<JobStore> store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->Settings()->user_version, kSchemaVersion);
  EXPECT_FALSE(store->results().GetValidation(id)->has_value());
  // A row that does not parse is data loss, not a crash.
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db->Exec(absl::StrCat("INSERT INTO job_validations VALUES (", id,
                                      ", 0, 'step', 'x', 'nominal', 0, 0, x'ffff')"))
                    .ok());
  }
  EXPECT_EQ(store->results().GetValidation(id).status().code(), absl::StatusCode::kDataLoss);
}

TEST(MakeVerificationTest, VerifiedMeansWithinOnePercent) {
  EXPECT_TRUE(MakeVerification(1.0, 1.0).verified());
  EXPECT_TRUE(MakeVerification(0.995, 1.0).verified());
  EXPECT_FALSE(MakeVerification(0.98, 1.0).verified());
  EXPECT_FALSE(MakeVerification(1.5e6, 1.5e-3).verified());
}

}  // namespace
}  // namespace pumatune::store
