// Multi-objective jobs on NSGA-II islands over real coordinator and worker processes: the Pareto
// front a job stores, checked against ZDT1 recomputed from the genes; the same front whatever
// the number of workers; the picks; and bad input.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using Nsga2JobTest = ClusterTest;

std::vector<uint64_t> FrontBits(const v1::GetParetoFrontResponse& front) {
  std::vector<uint64_t> bits;
  for (const v1::ParetoPoint& p : front.points()) {
    bits.push_back(p.individual().id());
    for (double f : p.objectives()) bits.push_back(std::bit_cast<uint64_t>(f));
    for (double g : p.gains()) bits.push_back(std::bit_cast<uint64_t>(g));
  }
  return bits;
}

absl::StatusOr<v1::GetParetoFrontResponse> Front(CoordinatorClient& client, int64_t job,
                                                 std::vector<double> weights = {}) {
  v1::GetParetoFrontRequest request;
  request.set_job_id(job);
  request.mutable_pick_weights()->Add(weights.begin(), weights.end());
  return client.GetParetoFront(request);
}

TEST_F(Nsga2JobTest, AZdt1JobStoresANonDominatedFrontOfTheTrueObjectives) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(Zdt1Job(7, 30, 2, 20)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();

  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse front, Front(client, job.id()));
  EXPECT_EQ(front.generation(), 30u);
  ASSERT_EQ(front.objective_names_size(), 2);
  EXPECT_EQ(front.objective_names(0), "f1");
  ASSERT_GE(front.points_size(), 5);
  ASSERT_LE(front.points_size(), 40);
  for (int i = 0; i < front.points_size(); ++i) {
    const v1::ParetoPoint& p = front.points(i);
    // The objectives are ZDT1 of the genes, recomputed here.
    ASSERT_EQ(p.gains_size(), 10);
    double sum = 0;
    for (int g = 1; g < 10; ++g) sum += p.gains(g);
    const double g = 1 + 9 * sum / 9;
    EXPECT_DOUBLE_EQ(p.objectives(0), p.gains(0)) << i;
    EXPECT_DOUBLE_EQ(p.objectives(1), g * (1 - std::sqrt(p.gains(0) / g))) << i;
    EXPECT_DOUBLE_EQ(p.individual().fitness(), p.objectives(0) + p.objectives(1)) << i;
    EXPECT_EQ(p.violation(), 0);
    // Ordered by f1, and none dominates another: f2 falls as f1 rises.
    if (i > 0) {
      EXPECT_GE(p.objectives(0), front.points(i - 1).objectives(0)) << i;
      EXPECT_LT(p.objectives(1), front.points(i - 1).objectives(1)) << i;
    }
  }
  EXPECT_LT(front.picked(), static_cast<uint32_t>(front.points_size()));
  // Weight on f1 alone picks the smallest f1, on f2 alone the smallest f2.
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse f1, Front(client, job.id(), {1, 0}));
  EXPECT_EQ(f1.picked(), 0u);
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse f2, Front(client, job.id(), {0, 1}));
  EXPECT_EQ(f2.picked(), static_cast<uint32_t>(front.points_size() - 1));

  // Generation 0's front is a worse one: every final point is at least as good as some of it.
  v1::GetParetoFrontRequest first;
  first.set_job_id(job.id());
  first.set_generation(0);
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse initial, client.GetParetoFront(first));
  EXPECT_EQ(initial.generation(), 0u);
  double initial_best_f2 = 1e9, final_best_f2 = 1e9;
  for (const v1::ParetoPoint& p : initial.points()) {
    initial_best_f2 = std::min(initial_best_f2, p.objectives(1));
  }
  for (const v1::ParetoPoint& p : front.points()) {
    final_best_f2 = std::min(final_best_f2, p.objectives(1));
  }
  EXPECT_LT(final_best_f2, initial_best_f2);
}

// (coordinator_restart_test.cc resumes an NSGA-II job after a kill.)
TEST_F(Nsga2JobTest, TheFrontIsTheSameWithOneOrThreeWorkers) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK_AND_ASSIGN(Process* const one, StartWorker());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job a, client.Submit(Zdt1Job(8, 12, 3, 12)));
  ASSERT_OK(client.WaitForEnd(a.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse a_front, Front(client, a.id()));

  one->Kill();
  for (int w = 0; w < 3; ++w) ASSERT_OK(StartWorker().status());
  ASSERT_OK_AND_ASSIGN(const v1::Job b, client.Submit(Zdt1Job(8, 12, 3, 12)));
  ASSERT_OK_AND_ASSIGN(const v1::Job b_end, client.WaitForEnd(b.id(), kJobTimeout));
  ASSERT_EQ(b_end.state(), v1::JOB_STATE_SUCCEEDED) << b_end.reason();
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse b_front, Front(client, b.id()));
  EXPECT_EQ(FrontBits(a_front), FrontBits(b_front));
  EXPECT_EQ(a_front.picked(), b_front.picked());
}

TEST_F(Nsga2JobTest, BadObjectivesAndPicksAreRefusedNamingTheField) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  struct Case {
    v1::JobSpec spec;
    std::string message;
  };
  std::vector<Case> cases;
  {
    v1::JobSpec s = Zdt1Job(1, 3, 1, 10);
    s.mutable_ga()->set_objectives(1, "f3");
    cases.push_back({s, "spec.ga.objectives[1]: unknown objective \"f3\"; ZDT1 has f1 and f2"});
  }
  {
    v1::JobSpec s = Zdt1Job(1, 3, 1, 10);
    s.mutable_ga()->mutable_objectives()->RemoveLast();
    cases.push_back({s, "spec.ga.objectives: nsga2 islands need 2 to 8 objectives, got 1"});
  }
  {
    v1::JobSpec s = Zdt1Job(1, 3, 1, 10);
    s.mutable_ga()->set_objectives(1, "f1");
    cases.push_back({s, "spec.ga.objectives[1]: \"f1\" is named twice"});
  }
  {
    v1::JobSpec s = BenchmarkJob(1, 3, 1, 10);
    s.mutable_ga()->add_objectives("f1");
    cases.push_back(
        {s, "spec.ga.objectives: only nsga2 islands have objectives; set ga.algorithms to nsga2"});
  }
  {
    v1::JobSpec s = Zdt1Job(1, 3, 2, 10);
    s.mutable_ga()->set_algorithms(1, v1::ISLAND_ALGORITHM_GA);
    cases.push_back({s, "spec.ga: algorithms must be all nsga2 or have none, got 1 nsga2 of 2"});
  }
  {
    v1::JobSpec s = Nsga2MracJob(1, 3, 1, 10);
    s.mutable_ga()->set_objectives(1, "torque");
    cases.push_back({s, "spec.ga.objectives[1]: unknown objective \"torque\""});
  }
  {
    v1::JobSpec s = Zdt1Job(1, 3, 1, 10);
    s.mutable_ga()->mutable_nsga2()->set_eta_c(0);
    cases.push_back({s, "spec.ga.nsga2.eta_c: must be finite and > 0, got 0"});
  }
  {
    v1::JobSpec s = Zdt1Job(1, 3, 1, 10);
    s.mutable_benchmark()->set_lo(-1);
    s.mutable_benchmark()->set_hi(1);
    cases.push_back({s, "spec.benchmark: ZDT1 is defined on [0, 1]"});
  }
  for (const Case& c : cases) {
    const absl::StatusOr<v1::Job> job = client.Submit(c.spec);
    ASSERT_FALSE(job.ok()) << c.message;
    EXPECT_EQ(job.status().code(), absl::StatusCode::kInvalidArgument) << job.status();
    EXPECT_TRUE(absl::StartsWith(job.status().message(), c.message)) << job.status();
  }
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> none, client.ListAllJobs());
  EXPECT_TRUE(none.empty());

  // Picks and fronts of jobs that have none.
  ASSERT_OK_AND_ASSIGN(const v1::Job ga, client.Submit(BenchmarkJob(1, 2, 1, 10)));
  ASSERT_OK(client.WaitForEnd(ga.id(), kJobTimeout).status());
  const absl::StatusOr<v1::GetParetoFrontResponse> single = Front(client, ga.id());
  EXPECT_EQ(single.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(single.status().message(), "job_id: job 1 is not multi-objective"))
      << single.status();
  ASSERT_OK_AND_ASSIGN(const v1::Job zdt, client.Submit(Zdt1Job(1, 2, 1, 10)));
  ASSERT_OK(client.WaitForEnd(zdt.id(), kJobTimeout).status());
  const absl::StatusOr<v1::GetParetoFrontResponse> three = Front(client, zdt.id(), {1, 1, 1});
  EXPECT_EQ(three.status().message(), "pick_weights: one weight per objective (2) or none, got 3");
  const absl::StatusOr<v1::GetParetoFrontResponse> zero = Front(client, zdt.id(), {0, 0});
  EXPECT_EQ(zero.status().message(), "pick_weights: must not all be 0");
  const absl::StatusOr<v1::GetParetoFrontResponse> negative = Front(client, zdt.id(), {1, -1});
  EXPECT_EQ(negative.status().message(), "pick_weights[1]: must be finite and >= 0, got -1");
  v1::GetParetoFrontRequest late;
  late.set_job_id(zdt.id());
  late.set_generation(99);
  EXPECT_EQ(client.GetParetoFront(late).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(Front(client, 99).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace pumatune::integration
