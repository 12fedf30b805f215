// JobQueries on a real SQLite store: the best decoded to problem units, and TraceGenome's
// re-simulation, its stride within one reply, its solver steps and its errors.
#include "server/jobs/job_queries.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "server/jobs/job_spec.h"
#include "worker/control/gains.h"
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
    const int64_t id = *store_->CreateJob(spec);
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
    EXPECT_TRUE(store_->CommitGeneration(record, {individual}, absl::MakeSpan(&event, 1)).ok());
    return id;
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
  ASSERT_TRUE(store_->RecordVerification(id, 0.25, 0.2501).ok());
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

}  // namespace
}  // namespace pumatune::server
