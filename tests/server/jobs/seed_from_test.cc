// SeedPopulation on a real SQLite store: which rows of the source's final population seed a job,
// in which order, decoded and clipped into the new job's bounds, and each refusal.
#include "server/jobs/spec/seed_from.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "server/jobs/spec/job_spec.h"
#include "server/store/job_store.h"

namespace pumatune::server {
namespace {

// One individual of a final population: its island, genome (search space) and fitness.
struct Member {
  uint32_t island;
  std::vector<double> genome;
  double fitness;
};

v1::JobSpec Benchmark(uint32_t dimension, uint32_t islands, uint32_t population) {
  v1::JobSpec spec;
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_RASTRIGIN);
  spec.mutable_benchmark()->set_dimension(dimension);
  spec.mutable_ga()->set_islands(islands);
  spec.mutable_ga()->set_population_size(population);
  return spec;
}

// The paper's step scenario on 1 island of 10; the diagonal genes unless `full`.
v1::JobSpec Mrac(bool full = false) {
  v1::JobSpec spec;
  spec.mutable_mrac()->add_scenarios()->set_name("step");
  if (full) spec.mutable_mrac()->set_parameterization(v1::PARAMETERIZATION_FULL);
  spec.mutable_ga()->set_islands(1);
  spec.mutable_ga()->set_population_size(10);
  return spec;
}

v1::SeedFrom Seed(int64_t job_id, v1::SeedKind kind = v1::SEED_KIND_FINAL_POPULATION,
                  uint32_t count = 0) {
  v1::SeedFrom seed;
  seed.set_job_id(job_id);
  seed.set_kind(kind);
  seed.set_count(count);
  return seed;
}

class SeedFromTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pumatune_seed_from_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    store_ = *store::JobStore::Open((dir_ / "pumatune.db").string());
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  // Commits generation `g` of job `id`: the members in the order given, numbered slot by slot
  // within their island; islands 0..the largest given.
  void Commit(int64_t id, uint32_t g, const std::vector<Member>& members) {
    v1::GenerationRecord record;
    record.set_job_id(id);
    record.set_generation(g);
    std::vector<uint32_t> slots;
    std::vector<v1::Individual> individuals;
    for (const Member& m : members) {
      if (m.island >= slots.size()) slots.resize(m.island + 1, 0);
      v1::Individual& individual = individuals.emplace_back();
      individual.set_id(individuals.size() + 100 * g);
      individual.set_island(m.island);
      individual.set_slot(slots[m.island]++);
      individual.set_generation(g);
      individual.mutable_genome()->Add(m.genome.begin(), m.genome.end());
      individual.set_fitness(m.fitness);
    }
    for (uint32_t k = 0; k < slots.size(); ++k) record.add_islands()->set_island(k);
    ASSERT_TRUE(store_->generations().CommitGeneration(record, individuals, {}).ok());
  }

  // A job that ran `generations` (each the members, their genes shifted by the generation, so
  // that the last one is told apart) and ended in `state`.
  int64_t Source(const v1::JobSpec& spec, std::vector<Member> members, int generations = 2,
                 v1::JobState state = v1::JOB_STATE_SUCCEEDED) {
    const int64_t id = *store_->CreateJob(spec);
    EXPECT_TRUE(store_->SetState(id, v1::JOB_STATE_RUNNING, "started").ok());
    for (int g = 0; g < generations; ++g) {
      Commit(id, g, members);
      for (Member& m : members) {
        for (double& x : m.genome) x += 0.5;
      }
    }
    EXPECT_TRUE(store_->SetState(id, state, "ended").ok());
    return id;
  }

  absl::StatusOr<std::vector<double>> Resolve(const v1::JobSpec& spec, const v1::SeedFrom& seed) {
    absl::StatusOr<CompiledJob> job = CompileJob(spec);
    EXPECT_TRUE(job.ok()) << job.status();
    if (!job.ok()) return job.status();
    CompiledJobs jobs(store_.get());
    return SeedPopulation(*store_, jobs, *job, seed);
  }

  // The INVALID_ARGUMENT message of a refused seed.
  std::string Refusal(const v1::JobSpec& spec, const v1::SeedFrom& seed) {
    const absl::StatusOr<std::vector<double>> rows = Resolve(spec, seed);
    EXPECT_EQ(rows.status().code(), absl::StatusCode::kInvalidArgument) << rows.status();
    return std::string(rows.status().message());
  }

  std::filesystem::path dir_;
  std::unique_ptr<store::JobStore> store_;
};

// Two islands of three, genes 1-dimensional; the last generation (1) adds 0.5 to each.
std::vector<Member> TwoIslandsOfThree() {
  return {{1, {1.0}, 5.0},  {0, {0.0}, 3.0}, {1, {1.25}, 1.0},
          {0, {0.25}, 1.0}, {1, {1.5}, 3.0}, {0, {0.125}, 4.0}};
}

TEST_F(SeedFromTest, FinalPopulationFillsIsland0ThenIsland1FromTheLastGeneration) {
  const int64_t id = Source(Benchmark(1, 2, 3), TwoIslandsOfThree());
  // Island 0: slots 0, 1, 2; island 1: slots 0, 1, 2; each + 0.5.
  const std::vector<double> all = {0.5, 0.75, 0.625, 1.5, 1.75, 2.0};
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 3), Seed(id)), all);
  EXPECT_EQ(*Resolve(Benchmark(1, 4, 5), Seed(id, v1::SEED_KIND_UNSPECIFIED)), all);
  // Rows beyond islands × population_size are dropped, and count takes the first.
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 2), Seed(id)),
            std::vector<double>(all.begin(), all.end() - 2));
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 3), Seed(id, v1::SEED_KIND_FINAL_POPULATION, 2)),
            std::vector<double>({0.5, 0.75}));
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 3), Seed(id, v1::SEED_KIND_FINAL_POPULATION, 50)), all);
}

TEST_F(SeedFromTest, BestSortsByFitnessWithTiesByIslandThenSlot) {
  const int64_t id = Source(Benchmark(1, 2, 3), TwoIslandsOfThree());
  // Fitness 1: island 0 slot 1 (0.75), island 1 slot 1 (1.75); 3: island 0 slot 0 (0.5), island 1
  // slot 2 (2.0); 4: island 0 slot 2 (0.625); 5: island 1 slot 0 (1.5).
  const std::vector<double> best_first = {0.75, 1.75, 0.5, 2.0, 0.625, 1.5};
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 3), Seed(id, v1::SEED_KIND_BEST)), best_first);
  EXPECT_EQ(*Resolve(Benchmark(1, 2, 3), Seed(id, v1::SEED_KIND_BEST, 3)),
            std::vector<double>({0.75, 1.75, 0.5}));
  // Fewer slots than the count: the best that fit.
  EXPECT_EQ(*Resolve(Benchmark(1, 1, 2), Seed(id, v1::SEED_KIND_BEST, 3)),
            std::vector<double>({0.75, 1.75}));
}

TEST_F(SeedFromTest, GenesAreClippedIntoTheNewBounds) {
  const int64_t id = Source(Benchmark(3, 1, 2), {{0, {-4.0, 0.25, 4.5}, 1.0}}, 1);
  v1::JobSpec narrow = Benchmark(3, 1, 2);
  narrow.mutable_benchmark()->set_lo(-1);
  narrow.mutable_benchmark()->set_hi(1);
  EXPECT_EQ(*Resolve(narrow, Seed(id)), std::vector<double>({-1.0, 0.25, 1.0}));
}

TEST_F(SeedFromTest, LogGenesAreDecodedFromTheSourcesSearchSpace) {
  // The diagonal genes: 30 linear gains, then the rates alpha..mu, log10 over [1, 1e9].
  std::vector<double> genome(35, 10.0);
  genome[30] = 3.5;   // alpha: 10^3.5
  genome[31] = 5.0;   // beta: 1e5, above the new job's [1, 100]
  genome[32] = 2.25;  // gamma: 10^2.25 in a linear gene of the new job
  genome[33] = -1.0;  // delta: 0.1, below the default [1, 1e9]
  const int64_t id = Source(Mrac(), {{0, genome, 1.0}}, 1);
  v1::JobSpec job = Mrac();
  v1::GeneBound& beta = *job.mutable_mrac()->add_bounds();
  beta.set_name("beta");
  beta.set_lo(1);
  beta.set_hi(100);
  beta.set_log_scale(true);
  v1::GeneBound& gamma = *job.mutable_mrac()->add_bounds();
  gamma.set_name("gamma");
  gamma.set_lo(0);
  gamma.set_hi(1e9);
  const std::vector<double> rows = *Resolve(job, Seed(id));
  ASSERT_EQ(rows.size(), 35u);
  EXPECT_EQ(rows[0], 10.0);  // Kp1, linear: as stored.
  EXPECT_EQ(rows[30], std::pow(10.0, 3.5));
  EXPECT_EQ(rows[31], 100.0);
  EXPECT_EQ(rows[32], std::pow(10.0, 2.25));
  EXPECT_EQ(rows[33], 1.0);
  EXPECT_EQ(rows[34], 1e9);  // mu: 10^10, above the default [1, 1e9].
}

TEST_F(SeedFromTest, FailedAndCancelledSourcesSeedToo) {
  for (const v1::JobState state : {v1::JOB_STATE_FAILED, v1::JOB_STATE_CANCELLED}) {
    const int64_t id = Source(Benchmark(1, 2, 3), TwoIslandsOfThree(), 1, state);
    EXPECT_EQ(Resolve(Benchmark(1, 1, 2), Seed(id))->size(), 2u) << v1::JobState_Name(state);
  }
}

TEST_F(SeedFromTest, EachRefusalNamesTheField) {
  EXPECT_EQ(Refusal(Benchmark(1, 1, 2), Seed(7)), "spec.seed_from.job_id: no job 7");

  const int64_t queued = *store_->CreateJob(Benchmark(1, 1, 2));
  EXPECT_TRUE(absl::StartsWith(Refusal(Benchmark(1, 1, 2), Seed(queued)),
                               "spec.seed_from.job_id: job 1 is QUEUED, and its population may "
                               "still change"));
  ASSERT_TRUE(store_->SetState(queued, v1::JOB_STATE_RUNNING, "started").ok());
  Commit(queued, 0, {{0, {0.5}, 1.0}});
  EXPECT_TRUE(absl::StartsWith(Refusal(Benchmark(1, 1, 2), Seed(queued)),
                               "spec.seed_from.job_id: job 1 is RUNNING"));

  const int64_t empty = *store_->CreateJob(Benchmark(1, 1, 2));
  ASSERT_TRUE(store_->SetState(empty, v1::JOB_STATE_CANCELLED, "cancelled by client").ok());
  EXPECT_EQ(Refusal(Benchmark(1, 1, 2), Seed(empty)),
            "spec.seed_from.job_id: job 2 has no committed generation");

  const int64_t mrac = Source(Mrac(), {{0, std::vector<double>(35, 1.0), 1.0}}, 1);
  EXPECT_EQ(Refusal(Benchmark(35, 1, 2), Seed(mrac)),
            "spec.seed_from.job_id: job 3 is an MRAC tuning job, this job a benchmark job");
  const int64_t benchmark = Source(Benchmark(3, 1, 2), {{0, {0.0, 0.0, 0.0}, 1.0}}, 1);
  EXPECT_EQ(Refusal(Mrac(), Seed(benchmark)),
            "spec.seed_from.job_id: job 4 is a benchmark job, this job an MRAC tuning job");

  EXPECT_EQ(Refusal(Mrac(/*full=*/true), Seed(mrac)),
            "spec.seed_from: job 3 tunes 35 genes Kp1..mu, this job 185 genes Kp1_1..mu: gene 1 "
            "is Kp1 there, Kp1_1 here");
  EXPECT_EQ(Refusal(Benchmark(4, 1, 2), Seed(benchmark)),
            "spec.seed_from: job 4 tunes 3 genes x1..x3, this job 4 genes x1..x4: gene 4, x4, is "
            "not tuned there");
  EXPECT_EQ(Refusal(Benchmark(2, 1, 2), Seed(benchmark)),
            "spec.seed_from: job 4 tunes 3 genes x1..x3, this job 2 genes x1..x2: gene 3, x3, is "
            "not tuned here");

  EXPECT_EQ(Refusal(Benchmark(3, 1, 2), Seed(benchmark, static_cast<v1::SeedKind>(9))),
            "spec.seed_from.kind: unknown value 9");
  v1::JobSpec path;
  path.mutable_path();
  EXPECT_TRUE(absl::StartsWith(Refusal(path, Seed(benchmark)),
                               "spec.seed_from: a path planning job seeds each point's GA itself"));
}

}  // namespace
}  // namespace pumatune::server
