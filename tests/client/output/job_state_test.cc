#include "client/output/job_state.h"

#include <gtest/gtest.h>

#include "client/args/job_id.h"
#include "client/files/presets.h"
#include "client/output/job_summary.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::cli {
namespace {

TEST(JobState, NamesAndParsing) {
  EXPECT_EQ(StateName(v1::JOB_STATE_RUNNING), "RUNNING");
  for (const std::string text : {"running", "RUNNING", "job_state_running"}) {
    const absl::StatusOr<v1::JobState> state = ParseState(text);
    ASSERT_TRUE(state.ok()) << text;
    EXPECT_EQ(*state, v1::JOB_STATE_RUNNING);
  }
  EXPECT_EQ(ParseState("unspecified").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(ParseState("done").status().message().find("--state: unknown state 'done'"),
            absl::string_view::npos);
  EXPECT_TRUE(IsFinal(v1::JOB_STATE_CANCELLED));
  EXPECT_FALSE(IsFinal(v1::JOB_STATE_QUEUED));
}

TEST(JobId, PositiveIntegersOnly) {
  EXPECT_EQ(*ParseJobId("42"), 42);
  for (const std::string text : {"", "0", "-3", "x", "4.5", "99999999999999999999"}) {
    const absl::StatusOr<int64_t> id = ParseJobId(text);
    EXPECT_EQ(id.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_NE(id.status().message().find("JOB: "), absl::string_view::npos);
  }
}

TEST(JobSummary, DescribesThePaperPreset) {
  v1::Job job;
  *job.mutable_spec() = problems::WithDefaults(*Preset("paper"));  // as the coordinator stores it
  EXPECT_EQ(ProblemSummary(job.spec()),
            "MRAC tuning: puma560-akb, diagonal, scenarios step (weight 1, unlimited)");
  EXPECT_EQ(GaSummary(job.spec()), "1 island × 70, 10 elites, crossover 0.8, gaussian mutation");
  EXPECT_EQ(StoppingSummary(job.spec()), "20 generations, stall 50, tolerance 1e-06");
  EXPECT_EQ(GenerationProgress(job), "-/20");
  EXPECT_EQ(BestFitness(job), "-");
  job.set_generation(3);
  job.set_best_fitness(0.25);
  EXPECT_EQ(GenerationProgress(job), "3/20");
  EXPECT_EQ(BestFitness(job), "0.25");
  job.set_generation(27);  // the hybrid polish's 7th poll
  job.set_polish_from(21);
  EXPECT_EQ(GenerationProgress(job), "20/20 + polish 7");
  job.set_polish_from(15);  // max evaluations ended the islands at generation 14
  EXPECT_EQ(GenerationProgress(job), "14/20 + polish 13");
  job.set_polish_from(28);  // past the last generation: not believed
  EXPECT_EQ(GenerationProgress(job), "27/20");
}

TEST(JobSummary, BenchmarkAndTimes) {
  v1::JobSpec spec;
  spec.mutable_benchmark()->set_dimension(3);
  EXPECT_EQ(ProblemSummary(problems::WithDefaults(spec)),
            "benchmark: rastrigin, 3 genes in [-5.12, 5.12]");
  google::protobuf::Timestamp t;
  EXPECT_EQ(FormatTimestamp(t), "-");
  t.set_seconds(1'800'000'000);
  t.set_nanos(5);
  EXPECT_EQ(FormatTimestamp(t), "2027-01-15 08:00:00");
}

}  // namespace
}  // namespace pumatune::cli
