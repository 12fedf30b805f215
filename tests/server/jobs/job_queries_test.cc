// JobQueries on a real SQLite store: the best decoded to problem units, TraceGenome's
// re-simulation, its stride within one reply, its solver steps and its errors; the job, the jobs
// listed, the generations and the individuals, paged within one reply; a path job's GetPath; and
// each request's errors, naming their field.
#include "server/jobs/queries/job_queries.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/jobs/queries/island_search.h"
#include "server/jobs/spec/job_spec.h"
#include "worker/control/gains.h"
#include "worker/problems/spec_defaults.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/simulator.h"

namespace pumatune::server {
namespace {

class JobQueriesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("job_queries_test_" + std::to_string(::getpid()) + ".db");
    std::filesystem::remove(path_);
    store_ = *store::JobStore::Open(path_.string());
  }
  void TearDown() override {
    store_.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(path_.string() + suffix);
    }
  }

  // An MRAC job (step, and a 20 s sinusoid) with one committed generation whose only individual
  // is the hand-set gains.
  int64_t JobWithHandSetBest() {
    v1::JobSpec spec;
    spec.set_name("queries");
    v1::WeightedScenario& step = *spec.mutable_mrac()->add_scenarios();
    step.set_name("step");
    v1::WeightedScenario& sinusoid = *spec.mutable_mrac()->add_scenarios();
    sinusoid.set_name("sinusoid");
    sinusoid.set_duration_s(20);
    spec.mutable_ga()->set_islands(1);
    spec.mutable_ga()->set_population_size(10);
    // Stored filled, as JobManager::Submit stores every spec (and migration 9 every older one).
    const int64_t id = *store_->CreateJob(problems::WithDefaults(spec));
    EXPECT_TRUE(store_->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
    const CompiledJob compiled = *CompileJob(spec);
    robot::Data data;
    const control::ReferenceModel ref;
    gains_ = control::GenomeFromGains(
        control::HandTunedGains(robot::Crba(model_, data, robot::Qz()), ref.zeta, ref.omega));
    v1::GenerationRecord record;
    record.set_job_id(id);
    record.set_generation(0);
    v1::IslandStats& island = *record.add_islands();
    island.set_evaluations(1);
    v1::Individual individual;
    individual.set_generation(0);
    individual.set_fitness(0.25);
    for (size_t g = 0; g < gains_.size(); ++g) {
      // Rates of 0 sit below a log-scale gene's range: keep them at its lower bound.
      const ga::Gene& gene = compiled.problem.genes()[g];
      const double value = gene.log_scale ? std::max(gains_[g], gene.lo) : gains_[g];
      gains_[g] = value;
      individual.add_genome(compiled.problem.Encode(static_cast<int>(g), value));
    }
    v1::JobEvent event;
    event.set_kind(v1::JOB_EVENT_KIND_GENERATION);
    event.set_message("generation 0");
    EXPECT_TRUE(store_->generations()
                    .CommitGeneration(record, {individual}, absl::MakeSpan(&event, 1))
                    .ok());
    return id;
  }

  // A RUNNING benchmark job with nothing committed.
  int64_t RunningJob() {
    v1::JobSpec spec;
    spec.set_name("benchmark");
    spec.mutable_benchmark();
    const int64_t id = *store_->CreateJob(spec);
    EXPECT_TRUE(store_->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
    return id;
  }

  // Commits the next generation of `id`: `islands` islands, the first carrying a CMA-ES state of
  // `state_doubles` values, and `per_island` individuals on each, of `genes` genes.
  void Commit(int64_t id, uint32_t generation, int islands, int per_island, int genes,
              int state_doubles) {
    v1::GenerationRecord record;
    record.set_job_id(id);
    record.set_generation(generation);
    for (int i = 0; i < islands; ++i) {
      v1::IslandStats& island = *record.add_islands();
      island.set_island(i);
      island.set_best(1.0 / (generation + 1));
      island.set_evaluations(per_island);
    }
    record.mutable_islands(0)->mutable_algorithm_state()->Resize(state_doubles, 0.5 + generation);
    std::vector<v1::Individual> individuals;
    for (int i = 0; i < islands; ++i) {
      for (int k = 0; k < per_island; ++k) {
        v1::Individual& individual = individuals.emplace_back();
        individual.set_generation(generation);
        individual.set_island(i);
        individual.set_slot(k);
        individual.set_id(static_cast<uint64_t>(i) << 48 | k);
        individual.set_fitness(k + 0.25 * i);
        individual.mutable_genome()->Resize(genes, 1.0 * k);
      }
    }
    ASSERT_TRUE(store_->generations().CommitGeneration(record, individuals, {}).ok());
  }

  std::filesystem::path path_;
  std::unique_ptr<store::JobStore> store_;
  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  std::vector<double> gains_;
};

TEST_F(JobQueriesTest, TheBestIsDecodedToProblemUnits) {
  const int64_t id = JobWithHandSetBest();
  JobQueries queries(store_.get());
  const v1::GetBestResponse best = *queries.Best(id);
  ASSERT_EQ(best.gains_size(), 35);
  for (int g = 0; g < best.gains_size(); ++g) {
    EXPECT_NEAR(best.gains(g), gains_[g], 1e-12 * (1 + std::abs(gains_[g]))) << g;
  }
  EXPECT_EQ(best.gene_names(0), "Kp1");
  EXPECT_EQ(best.gene_names(34), "mu");
  EXPECT_EQ(best.parameterization(), v1::PARAMETERIZATION_DIAGONAL);
  EXPECT_EQ(best.best().fitness(), 0.25);
  EXPECT_FALSE(best.has_verification());
  ASSERT_TRUE(store_->results().RecordVerification(id, 0.25, 0.2501).ok());
  EXPECT_TRUE(queries.Best(id)->verification().verified());
}

TEST_F(JobQueriesTest, TraceGenomeReturnsEverySampleAndTheSameJ) {
  const int64_t id = JobWithHandSetBest();
  JobQueries queries(store_.get());
  v1::TraceGenomeRequest request;
  request.set_job_id(id);
  request.set_solver_steps(true);
  const v1::TraceGenomeResponse trace = *queries.Trace(request);
  EXPECT_EQ(trace.stride(), 1u);
  ASSERT_EQ(trace.rows_size(), 5001);
  EXPECT_EQ(trace.rows(1).values(0), 1e-3);
  EXPECT_EQ(trace.columns_size(), trace.rows(0).values_size());
  const control::MracGains gains =
      *control::GainsFromGenome(control::Parameterization::kDiagonal, gains_);
  const sim::SimResult direct = *sim::Simulate(model_, *sim::BuiltinScenario("step"), gains);
  EXPECT_EQ(trace.fitness(), direct.J);
  long accepted = 0;
  for (const v1::SolverStep& step : trace.steps()) accepted += step.accepted();
  EXPECT_EQ(accepted, direct.diagnostics.solver.steps_accepted);
  EXPECT_FALSE(trace.steps_truncated());
  EXPECT_LE(trace.ByteSizeLong(), kMaxReplyBytes);
}

TEST_F(JobQueriesTest, ALongScenarioGetsTheStrideThatFitsOneReply) {
  const int64_t id = JobWithHandSetBest();
  JobQueries queries(store_.get());
  v1::TraceGenomeRequest request;
  request.set_job_id(id);
  request.set_scenario("sinusoid");  // 20 s: 20,001 samples
  const v1::TraceGenomeResponse trace = *queries.Trace(request);
  EXPECT_EQ(trace.stride(), 4u);
  EXPECT_EQ(trace.rows_size(), 5001);
  EXPECT_EQ(trace.rows(1).values(0), 4e-3);
  EXPECT_LE(trace.ByteSizeLong(), kMaxReplyBytes);
}

TEST_F(JobQueriesTest, BadRequestsNameTheirField) {
  const int64_t id = JobWithHandSetBest();
  JobQueries queries(store_.get());
  EXPECT_EQ(queries.Best(id + 1).status().code(), absl::StatusCode::kNotFound);
  v1::TraceGenomeRequest request;
  request.set_job_id(id);
  request.set_scenario("moonwalk");
  absl::Status status = queries.Trace(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message().find("scenario: "), 0u) << status;
  request.clear_scenario();
  request.add_genome(1.0);
  status = queries.Trace(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;

  v1::JobSpec benchmark;
  benchmark.mutable_benchmark();
  const int64_t other = *store_->CreateJob(benchmark);
  request.clear_genome();
  request.set_job_id(other);
  status = queries.Trace(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message().find("job_id: "), 0u) << status;
  EXPECT_EQ(queries.Best(other).status().code(), absl::StatusCode::kFailedPrecondition);
}

bool StartsWith(const absl::Status& status, absl::string_view prefix) {
  return absl::StartsWith(status.message(), prefix);
}

TEST_F(JobQueriesTest, AJobTooLargeForOneReplyComesWithoutItsSpec) {
  JobQueries queries(store_.get());
  EXPECT_EQ(queries.Job(1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(queries.StoredJob(1).status().code(), absl::StatusCode::kNotFound);
  v1::JobSpec small;
  small.set_name("small");
  small.mutable_benchmark();
  const int64_t whole = *store_->CreateJob(small);
  EXPECT_EQ(queries.Job(whole)->spec().SerializeAsString(), small.SerializeAsString());
  EXPECT_EQ(queries.StoredJob(whole)->spec().SerializeAsString(), small.SerializeAsString());

  v1::JobSpec large = small;
  large.set_name(std::string(kMaxReplyBytes, 'x'));  // stored before specs were limited
  const int64_t id = *store_->CreateJob(large);
  const v1::Job job = *queries.Job(id);
  EXPECT_EQ(job.id(), id);
  EXPECT_FALSE(job.has_spec());
  EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED);
  EXPECT_LE(job.ByteSizeLong(), kMaxReplyBytes);
  EXPECT_TRUE(absl::StartsWith(job.damage(), absl::StrCat("job ", id, " takes "))) << job.damage();
  EXPECT_TRUE(absl::EndsWith(job.damage(), absl::StrCat(" bytes, more than one reply holds (",
                                                        kMaxReplyBytes, "): its spec is left out")))
      << job.damage();
  // WatchJob's snapshot is the job as stored.
  const v1::Job stored = *queries.StoredJob(id);
  EXPECT_EQ(stored.spec().name().size(), kMaxReplyBytes);
  EXPECT_TRUE(stored.damage().empty());
}

TEST_F(JobQueriesTest, ListJobsNamesItsBadFields) {
  JobQueries queries(store_.get());
  v1::ListJobsRequest request;
  request.set_page_size(1001);
  absl::Status status = queries.ListJobs(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), "page_size: must be at most 1000, got 1001");
  request.set_page_size(1000);
  request.set_state(static_cast<v1::JobState>(99));
  status = queries.ListJobs(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), "state: unknown value 99");
  request.clear_state();
  request.set_page_token("yesterday");
  status = queries.ListJobs(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(StartsWith(status, "page_token")) << status;
  request.clear_page_token();
  EXPECT_TRUE(queries.ListJobs(request)->jobs().empty());
}

TEST_F(JobQueriesTest, ListJobsEndsAPageBeforeTheReplyOutgrowsItsLimit) {
  JobQueries queries(store_.get());
  // Newest first: three jobs of 1.2 MB, of which two fit a reply, and one too large for any,
  // listed without its spec.
  std::vector<int64_t> ids;
  for (int i = 0; i < 4; ++i) {
    v1::JobSpec spec;
    spec.mutable_benchmark();
    spec.set_name(std::string(i == 1 ? kMaxReplyBytes + 1 : 1200000, static_cast<char>('a' + i)));
    ids.insert(ids.begin(), *store_->CreateJob(spec));
  }
  v1::ListJobsRequest request;
  std::vector<v1::Job> listed;
  int pages = 0;
  for (;;) {
    absl::StatusOr<v1::ListJobsResponse> page = queries.ListJobs(request);
    ASSERT_TRUE(page.ok()) << page.status();
    ++pages;
    EXPECT_LE(page->ByteSizeLong(), kMaxReplyBytes);
    ASSERT_FALSE(page->jobs().empty());
    for (const v1::Job& job : page->jobs()) listed.push_back(job);
    if (page->next_page_token().empty()) break;
    EXPECT_EQ(page->next_page_token(), absl::StrCat(listed.back().id()));
    request.set_page_token(page->next_page_token());
  }
  EXPECT_EQ(pages, 2);
  ASSERT_EQ(listed.size(), 4u);
  for (size_t i = 0; i < listed.size(); ++i) {
    EXPECT_EQ(listed[i].id(), ids[i]) << i;
    const bool too_large = ids[i] == ids[2];
    EXPECT_EQ(listed[i].has_spec(), !too_large) << i;
    EXPECT_EQ(listed[i].damage().empty(), !too_large) << i;
  }
  EXPECT_EQ(listed[0].spec().name(), std::string(1200000, 'd'));
}

TEST_F(JobQueriesTest, GenerationsArePagedWithinOneReplyAndReassembleToAll) {
  JobQueries queries(store_.get());
  v1::GetGenerationsRequest request;
  request.set_job_id(1);
  EXPECT_EQ(queries.Generations(request).status().code(), absl::StatusCode::kNotFound);
  const int64_t id = RunningJob();
  request.set_job_id(id);
  const v1::GetGenerationsResponse none = *queries.Generations(request);
  EXPECT_TRUE(none.generations().empty());
  EXPECT_FALSE(none.has_next_generation());
  // Five generations of 800 kB (a CMA-ES state of 100,000 doubles each): three fit a reply.
  for (uint32_t g = 0; g < 5; ++g) Commit(id, g, 2, 1, 2, 100000);
  std::vector<v1::GenerationRecord> all;
  std::vector<uint32_t> starts;
  for (;;) {
    starts.push_back(request.from_generation());
    absl::StatusOr<v1::GetGenerationsResponse> page = queries.Generations(request);
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_LE(page->ByteSizeLong(), kMaxReplyBytes);
    for (const v1::GenerationRecord& record : page->generations()) all.push_back(record);
    if (!page->has_next_generation()) break;
    request.set_from_generation(page->next_generation());
  }
  EXPECT_EQ(starts, (std::vector<uint32_t>{0, 3}));
  // As stored, with the islands' search summaries that every reply carries.
  std::vector<v1::GenerationRecord> stored = *store_->generations().GetGenerations(id);
  const absl::StatusOr<CompiledJob> compiled = CompileJob(store_->GetJob(id)->spec());
  ASSERT_TRUE(compiled.ok()) << compiled.status();
  for (v1::GenerationRecord& record : stored) {
    FillIslandSearch(compiled->options, compiled->problem.n_genes(), record);
  }
  ASSERT_EQ(all.size(), stored.size());
  for (size_t g = 0; g < all.size(); ++g) {
    EXPECT_EQ(all[g].SerializeAsString(), stored[g].SerializeAsString()) << g;
  }
  request.set_from_generation(5);
  EXPECT_TRUE(queries.Generations(request)->generations().empty());
}

TEST_F(JobQueriesTest, IndividualsArePagedWithinOneReplyAndFilteredByIsland) {
  JobQueries queries(store_.get());
  v1::GetIndividualsRequest request;
  request.set_job_id(1);
  EXPECT_EQ(queries.Individuals(request).status().code(), absl::StatusCode::kNotFound);
  request.set_generation(0);
  EXPECT_EQ(queries.Individuals(request).status().code(), absl::StatusCode::kNotFound);
  const int64_t id = RunningJob();
  request.set_job_id(id);
  request.clear_generation();
  const v1::GetIndividualsResponse none = *queries.Individuals(request);
  EXPECT_TRUE(none.individuals().empty());
  EXPECT_FALSE(none.has_next_index());
  // Generation 1 (the last): two islands of five individuals of 400 kB (50,000 genes); seven fit
  // a reply.
  Commit(id, 0, 2, 1, 2, 0);
  Commit(id, 1, 2, 5, 50000, 0);
  std::vector<v1::Individual> all;
  std::vector<uint32_t> starts;
  for (;;) {
    starts.push_back(request.from_index());
    absl::StatusOr<v1::GetIndividualsResponse> page = queries.Individuals(request);
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_LE(page->ByteSizeLong(), kMaxReplyBytes);
    for (const v1::Individual& individual : page->individuals()) all.push_back(individual);
    if (!page->has_next_index()) break;
    request.set_from_index(page->next_index());
  }
  EXPECT_EQ(starts, (std::vector<uint32_t>{0, 7}));
  const store::StoredGeneration stored = *store_->generations().LoadGeneration(id, 1);
  ASSERT_EQ(all.size(), stored.individuals.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].SerializeAsString(), stored.individuals[i].SerializeAsString()) << i;
  }

  request.set_from_index(0);
  request.set_island(1);
  const v1::GetIndividualsResponse island = *queries.Individuals(request);
  ASSERT_EQ(island.individuals_size(), 5);
  EXPECT_FALSE(island.has_next_index());
  for (const v1::Individual& individual : island.individuals()) EXPECT_EQ(individual.island(), 1u);

  request.clear_island();
  request.set_generation(0);
  const v1::GetIndividualsResponse first = *queries.Individuals(request);
  ASSERT_EQ(first.individuals_size(), 2);
  EXPECT_EQ(first.individuals(0).generation(), 0u);
  request.set_generation(2);
  EXPECT_EQ(queries.Individuals(request).status().code(), absl::StatusCode::kNotFound);
}

v1::Waypoint MakeWaypoint(uint32_t k) {
  v1::Waypoint w;
  w.set_index(k);
  w.mutable_target()->set_x(0.5);
  w.mutable_target()->set_z(0.1 * k);
  for (int i = 0; i < 6; ++i) w.add_theta(0.1 * i + k);
  *w.mutable_reached() = w.target();
  w.set_position_error_m(1e-4 * k);
  w.set_within_tolerance(true);
  w.set_wall_time_s(0.5);
  return w;
}

TEST_F(JobQueriesTest, GetPathReturnsThePathAndNamesItsBadFields) {
  JobQueries queries(store_.get());
  v1::GetPathRequest request;
  request.set_job_id(1);
  EXPECT_EQ(queries.Path(request).status().code(), absl::StatusCode::kNotFound);
  const int64_t other = RunningJob();
  request.set_job_id(other);
  absl::Status status = queries.Path(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), absl::StrCat("job_id: job ", other, " is not a path job"));

  v1::JobSpec spec;
  spec.set_name("path");
  spec.mutable_path()->set_points(2);
  const int64_t id = *store_->CreateJob(spec);
  ASSERT_TRUE(store_->SetState(id, v1::JOB_STATE_RUNNING, "").ok());
  store::PathStore& paths = store_->paths();
  ASSERT_TRUE(paths.CommitWaypoint(id, MakeWaypoint(0), {}, {}).ok());
  for (uint32_t k = 1; k <= 2; ++k) {
    std::vector<v1::PathPointGeneration> history(3);
    for (uint32_t g = 0; g < history.size(); ++g) {
      history[g].set_point(k);
      history[g].set_generation(g);
      history[g].set_best(1.0 / (g + k));
    }
    ASSERT_TRUE(paths.CommitWaypoint(id, MakeWaypoint(k), history, {}).ok());
  }
  std::vector<v1::TrackedSample> track(4);
  for (size_t i = 0; i < track.size(); ++i) {
    track[i].set_t(0.01 * i);
    track[i].set_deviation_m(1e-3 * i);
  }
  ASSERT_TRUE(paths.CommitTrack(id, track, false, 0.03, {}).ok());

  request.set_job_id(id);
  for (int i = 0; i < 1001; ++i) request.add_history_points(1);
  status = queries.Path(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), "history_points: at most 1000, got 1001");
  request.clear_history_points();
  request.add_history_points(2);
  request.add_history_points(3);
  status = queries.Path(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), "history_points[1]: points are 1..2, got 3");
  request.set_history_points(1, 0);
  status = queries.Path(request).status();
  EXPECT_EQ(status.message(), "history_points[1]: points are 1..2, got 0");

  request.clear_history_points();
  request.add_history_points(2);
  const v1::GetPathResponse path = *queries.Path(request);
  EXPECT_EQ(path.start().SerializeAsString(), MakeWaypoint(0).SerializeAsString());
  ASSERT_EQ(path.waypoints_size(), 2);
  EXPECT_EQ(path.waypoints(0).SerializeAsString(), MakeWaypoint(1).SerializeAsString());
  EXPECT_EQ(path.waypoints(1).index(), 2u);
  ASSERT_EQ(path.history_size(), 3);
  for (const v1::PathPointGeneration& g : path.history()) EXPECT_EQ(g.point(), 2u);
  ASSERT_EQ(path.track_size(), 4);
  EXPECT_EQ(path.track(3).deviation_m(), 3e-3);
  EXPECT_EQ(path.summary().points(), 2u);
  EXPECT_EQ(path.summary().planned(), 2u);
  EXPECT_TRUE(path.summary().tracked());
  EXPECT_EQ(path.summary().tracked_s(), 0.03);
  EXPECT_EQ(path.summary().SerializeAsString(), queries.Job(id)->path().SerializeAsString());
}

}  // namespace
}  // namespace pumatune::server
