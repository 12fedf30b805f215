#include "client/output/watch_view.h"

#include <gtest/gtest.h>

#include "worker/sim/tuning.h"

namespace pumatune::cli {
namespace {

v1::Job Running(uint32_t generations) {
  v1::Job job;
  job.set_id(7);
  job.set_state(v1::JOB_STATE_RUNNING);
  job.mutable_spec()->mutable_stopping()->set_generations(generations);
  return job;
}

v1::Job RunningMrac(uint32_t generations) {
  v1::Job job = Running(generations);
  job.mutable_spec()->mutable_mrac();
  return job;
}

v1::JobEvent Generation(uint32_t g, double time_s, int islands) {
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_GENERATION);
  event.mutable_time()->set_seconds(static_cast<int64_t>(time_s));
  event.mutable_time()->set_nanos(
      static_cast<int32_t>((time_s - static_cast<int64_t>(time_s)) * 1e9));
  v1::GenerationRecord& record = *event.mutable_generation();
  record.set_generation(g);
  record.set_evaluations(14 * islands);
  for (int i = 0; i < islands; ++i) {
    v1::IslandStats& stats = *record.add_islands();
    stats.set_island(i);
    stats.set_best(1.0 / (g + 1) + i);
    stats.set_mean(2);
    stats.set_worst(3);
    stats.set_std(0.5);
  }
  return event;
}

// The polish's third poll, as the coordinator summarises it (IslandStats.search).
v1::IslandSearch ThirdPoll() {
  v1::IslandSearch search;
  v1::IslandSearch::Polish& polish = *search.mutable_polish();
  polish.set_mesh(0.05);
  polish.set_iteration(3);
  polish.set_evaluations(12);
  polish.set_budget(247);
  return search;
}

TEST(WatchView, ProgressBarAndNoEtaBeforeTwoGenerations) {
  WatchView view(Running(20));
  EXPECT_EQ(view.Lines(), std::vector<std::string>{
                              "job 7 RUNNING  [------------------------------]  -/20  ETA -"});
  EXPECT_FALSE(view.Add(Generation(0, 1000, 2)));
  EXPECT_FALSE(view.EtaSeconds());
  const std::vector<std::string> lines = view.Lines();
  ASSERT_EQ(lines.size(), 4u);  // progress, header, 2 islands
  EXPECT_EQ(lines[0], "job 7 RUNNING  [------------------------------]  0/20  ETA -");
  EXPECT_EQ(lines[1], "island  best  mean  worst  std");
  EXPECT_EQ(lines[2], "0          1     2      3  0.5");
  EXPECT_EQ(lines[3], "1          2     2      3  0.5");
}

TEST(WatchView, EtaFromTheGenerationTimes) {
  WatchView view(Running(20));
  view.Add(Generation(4, 1000, 1));
  view.Add(Generation(5, 1002.5, 1));
  view.Add(Generation(10, 1015, 1));  // 2.5 s per generation, 10 to go
  ASSERT_TRUE(view.EtaSeconds());
  EXPECT_DOUBLE_EQ(*view.EtaSeconds(), 25);
  EXPECT_EQ(view.Lines()[0], "job 7 RUNNING  [###############---------------]  10/20  ETA 0:25");
}

TEST(WatchView, ThePolishCountsItsPollsAfterTheIslandsGenerations) {
  WatchView view(Running(20));
  view.Add(Generation(11, 1000, 2));
  view.Add(Generation(12, 1002, 2));  // the islands stall here, 8 generations early
  v1::JobEvent third_poll = Generation(15, 1010, 2);
  *third_poll.mutable_generation()->mutable_islands(1)->mutable_search() = ThirdPoll();
  view.Add(third_poll);
  const std::vector<std::string> lines = view.Lines();
  EXPECT_EQ(lines[0],
            "job 7 RUNNING  [##################------------]  12/20 + polish 3 (12 of 247 "
            "evaluations)");
  EXPECT_EQ(lines.size(), 4u);  // the islands' table still follows
}

TEST(WatchView, ASnapshotInThePolishCountsItsIterations) {
  v1::Job job = Running(285);
  job.set_state(v1::JOB_STATE_SUCCEEDED);
  job.set_generation(301);
  job.set_polish_from(286);
  EXPECT_EQ(WatchView(job).Lines(),
            std::vector<std::string>{
                "job 7 SUCCEEDED  [##############################]  285/285 + polish 16"});
}

TEST(WatchView, StateAndMessageEventsAreLines) {
  WatchView view(Running(20));
  v1::JobEvent message;
  message.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
  message.set_message("resumed from generation 3");
  EXPECT_EQ(view.Add(message), "job 7: resumed from generation 3");
  v1::JobEvent done;
  done.set_kind(v1::JOB_EVENT_KIND_STATE);
  done.set_state(v1::JOB_STATE_FAILED);
  done.set_message("worker error");
  EXPECT_EQ(view.Add(done), "job 7 FAILED: worker error");
  EXPECT_EQ(view.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(view.reason(), "worker error");
  EXPECT_NE(view.Lines()[0].find("-/20"), std::string::npos);
}

TEST(WatchView, OneLinePerGenerationWithTheEvaluationsTheBestAndTheEta) {
  WatchView view(Running(20));
  view.Add(Generation(0, 1000, 2));
  EXPECT_EQ(view.StepLine(), "job 7 generation 0/20  evaluations 28  best 1  ETA -");
  view.Add(Generation(1, 1002.5, 2));
  EXPECT_EQ(view.StepLine(), "job 7 generation 1/20  evaluations 56  best 0.5  ETA 0:48");
}

TEST(WatchView, AnMracJobsLineSaysWhetherTheBestIsFeasible) {
  WatchView view(RunningMrac(285));
  v1::JobEvent first = Generation(0, 1000, 1);
  first.mutable_generation()->mutable_islands(0)->set_best(sim::kInfeasible * (1 + 13.2765));
  view.Add(first);
  EXPECT_EQ(view.StepLine(),
            "job 7 generation 0/285  evaluations 14  best infeasible, violation 13.2765  ETA -");
  v1::JobEvent second = Generation(1, 1001, 1);
  second.mutable_generation()->mutable_islands(0)->set_best(sim::kInfeasible * (1 + 0.31));
  view.Add(second);
  EXPECT_EQ(view.StepLine(),
            "job 7 generation 1/285  evaluations 28  best infeasible, violation 0.31  ETA 4:44");
  view.Add(Generation(2, 1002, 1));  // best 1/3, feasible
  EXPECT_EQ(view.StepLine(),
            "job 7 generation 2/285  evaluations 42  best 0.333333 (feasible)  "
            "ETA 4:43");
  // The best is the job's: a worse generation after it leaves it.
  v1::JobEvent worse = Generation(3, 1003, 1);
  worse.mutable_generation()->mutable_islands(0)->set_best(sim::kInfeasible * 2);
  view.Add(worse);
  EXPECT_NE(view.StepLine().find("best 0.333333 (feasible)"), std::string::npos) << view.StepLine();
}

TEST(WatchView, ALineFromTheMiddleOfAJobCountsTheEvaluationsBeforeIt) {
  v1::Job snapshot = RunningMrac(20);
  snapshot.set_generation(1);
  snapshot.set_best_fitness(sim::kInfeasible * (1 + 2));
  WatchView view(snapshot);
  v1::GetGenerationsResponse history;
  for (uint32_t g = 0; g < 3; ++g) {  // generation 2 came after the snapshot: its event counts it
    v1::GenerationRecord& record = *history.add_generations();
    record.set_generation(g);
    record.set_evaluations(100);
  }
  view.AddEarlierGenerations(history);
  v1::JobEvent next = Generation(2, 1000, 1);
  next.mutable_generation()->mutable_islands(0)->set_best(sim::kInfeasible * (1 + 3));
  view.Add(next);
  EXPECT_EQ(view.StepLine(),
            "job 7 generation 2/20  evaluations 214  best infeasible, violation 2  ETA -");
}

TEST(WatchView, ThePolishsLineCountsItsEvaluationsWithoutAnEta) {
  WatchView view(Running(20));
  view.Add(Generation(12, 1000, 1));
  v1::JobEvent third_poll = Generation(15, 1010, 1);
  *third_poll.mutable_generation()->mutable_islands(0)->mutable_search() = ThirdPoll();
  view.Add(third_poll);
  EXPECT_EQ(view.StepLine(),
            "job 7 generation 12/20 + polish 3 (12 of 247 evaluations)  evaluations 28  best "
            "0.0625");
}

TEST(WatchView, APathJobsLineIsItsLastPoints) {
  v1::Job job = Running(0);
  job.mutable_spec()->mutable_path();
  job.mutable_path()->set_points(148);
  WatchView view(job);
  v1::JobEvent point;
  point.set_kind(v1::JOB_EVENT_KIND_WAYPOINT);
  point.mutable_waypoint()->set_index(12);
  point.set_message("point 12/148: error 0.41 mm, KE 0.3 J, 30 generations");
  EXPECT_FALSE(view.Add(point));
  EXPECT_EQ(view.StepLine(), "job 7 point 12/148: error 0.41 mm, KE 0.3 J, 30 generations  ETA -");
}

TEST(WatchView, TheTerminalsTableShowsInfeasibleValuesAsSuch) {
  WatchView view(RunningMrac(20));
  v1::JobEvent event = Generation(0, 1000, 1);
  v1::IslandStats& island = *event.mutable_generation()->mutable_islands(0);
  island.set_best(sim::kInfeasible * (1 + 0.31));
  island.set_mean(sim::kInfeasible * (1 + 2));
  island.set_worst(sim::kInfeasible * (1 + 5));
  island.set_std(sim::kInfeasible);
  view.Add(event);
  const std::vector<std::string> lines = view.Lines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "job 7 RUNNING  [------------------------------]  0/20  ETA -");
  EXPECT_EQ(lines[1], "island                        best        mean       worst  std");
  EXPECT_EQ(lines[2], "0       infeasible, violation 0.31  infeasible  infeasible    -");
}

TEST(FormatDuration, MinutesAndHours) {
  EXPECT_EQ(FormatDuration(7.4), "0:07");
  EXPECT_EQ(FormatDuration(242), "4:02");
  EXPECT_EQ(FormatDuration(3909), "1:05:09");
}

}  // namespace
}  // namespace pumatune::cli
