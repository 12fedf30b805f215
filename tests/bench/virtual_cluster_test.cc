// VirtualCluster against schedules computed by hand: FIFO in release order, each task on the
// worker free earliest (ties by the lower index), start max(release, free), makespan the
// latest completion.
#include "tests/bench/virtual_cluster.h"

#include <vector>

#include "gtest/gtest.h"

namespace pumatune::bench {
namespace {

struct Task {
  double release, cost;
};

// Submits `tasks` in order; returns each one's placement.
std::vector<VirtualCluster::Placement> RunAll(VirtualCluster& cluster,
                                              const std::vector<Task>& tasks) {
  std::vector<VirtualCluster::Placement> out;
  for (const Task& t : tasks) out.push_back(cluster.Submit(t.release, t.cost));
  return out;
}

TEST(VirtualCluster, OneWorkerRunsTheTasksBackToBack) {
  VirtualCluster cluster(1);
  EXPECT_EQ(cluster.makespan(), 0);
  const auto p = RunAll(cluster, {{0, 1}, {0, 2}, {0, 3}});
  EXPECT_EQ(p[0].completion, 1);
  EXPECT_EQ(p[1].start, 1);
  EXPECT_EQ(p[1].completion, 3);
  EXPECT_EQ(p[2].completion, 6);
  EXPECT_EQ(cluster.makespan(), 6);  // 1 + 2 + 3
  EXPECT_EQ(cluster.tasks(), 3);
}

TEST(VirtualCluster, EachTaskTakesTheWorkerFreeEarliest) {
  // w0: [0, 3]; w1: [0, 1], [1, 2], [2, 3].
  VirtualCluster cluster(2);
  const auto p = RunAll(cluster, {{0, 3}, {0, 1}, {0, 1}, {0, 1}});
  EXPECT_EQ(p[0].worker, 0);
  EXPECT_EQ(p[1].worker, 1);
  EXPECT_EQ(p[2].worker, 1);
  EXPECT_EQ(p[2].start, 1);
  EXPECT_EQ(p[3].worker, 1);
  EXPECT_EQ(p[3].completion, 3);
  EXPECT_EQ(cluster.makespan(), 3);
}

TEST(VirtualCluster, TiesGoToTheLowerIndex) {
  // Both free at 1 after the first two: the third goes to w0.
  VirtualCluster cluster(2);
  const auto p = RunAll(cluster, {{0, 1}, {0, 1}, {0, 1}});
  EXPECT_EQ(p[0].worker, 0);
  EXPECT_EQ(p[1].worker, 1);
  EXPECT_EQ(p[2].worker, 0);
  EXPECT_EQ(p[2].start, 1);
  EXPECT_EQ(cluster.makespan(), 2);
}

TEST(VirtualCluster, ATaskStartsNoEarlierThanItsRelease) {
  // A on w0 [0, 5], B on w1 [0, 1]; C released at 4 waits for nothing: w1 [4, 5]; D at 4 finds
  // both busy until 5 and takes w0 (the tie): [5, 7].
  VirtualCluster cluster(2);
  const auto p = RunAll(cluster, {{0, 5}, {0, 1}, {4, 1}, {4, 2}});
  EXPECT_EQ(p[2].worker, 1);
  EXPECT_EQ(p[2].start, 4);
  EXPECT_EQ(p[2].completion, 5);
  EXPECT_EQ(p[3].worker, 0);
  EXPECT_EQ(p[3].start, 5);
  EXPECT_EQ(p[3].completion, 7);
  EXPECT_EQ(cluster.makespan(), 7);
}

TEST(VirtualCluster, BatchesBehindABarrierWaitForTheSlowest) {
  // As bench_scaling replays one generation per batch: batch 1 at 0 on 3 workers, costs
  // 2, 2, 2, 5: w0 [0, 2] then [2, 7], w1 and w2 [0, 2]; makespan 7. Batch 2 released at 7,
  // one task of 1: w1 (free at 2, before w2 at 2 by index) [7, 8].
  VirtualCluster cluster(3);
  RunAll(cluster, {{0, 2}, {0, 2}, {0, 2}, {0, 5}});
  EXPECT_EQ(cluster.makespan(), 7);
  const VirtualCluster::Placement p = cluster.Submit(cluster.makespan(), 1);
  EXPECT_EQ(p.worker, 1);
  EXPECT_EQ(p.start, 7);
  EXPECT_EQ(cluster.makespan(), 8);
}

TEST(VirtualCluster, MoreWorkersThanTasksGiveTheLongestTask) {
  // 14 tasks of costs 1..14 on 256 workers: each has a worker of its own.
  VirtualCluster cluster(256);
  for (int k = 1; k <= 14; ++k) cluster.Submit(0, k);
  EXPECT_EQ(cluster.makespan(), 14);
}

TEST(VirtualCluster, AHeavyTailBoundsTheMakespan) {
  // Costs 4, 1 x 6 on 4 workers: w0 [0, 4]; w1-w3 take two each, [0, 1] and [1, 2]. The
  // makespan is 4, not the 10 / 4 = 2.5 of perfect balance.
  VirtualCluster cluster(4);
  RunAll(cluster, {{0, 4}, {0, 1}, {0, 1}, {0, 1}, {0, 1}, {0, 1}, {0, 1}});
  EXPECT_EQ(cluster.makespan(), 4);
}

}  // namespace
}  // namespace pumatune::bench
