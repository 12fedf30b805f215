// Every pumatune process simulates with the same libm variants whatever the CPU
// (worker/sim/portable_libm.h): started without the tunable, the coordinator and a worker
// re-execute themselves with it. (glibc cuts the GLIBC_TUNABLES that /proc/PID/environ shows
// after the first tunable it has read; UsePortableLibm puts its own first.)
#include "worker/sim/portable_libm.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/integration/cluster.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

// The GLIBC_TUNABLES of process `pid` ("" if unset), from /proc/PID/environ.
std::string Tunables(pid_t pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/environ"));
  std::string entry;
  while (std::getline(in, entry, '\0')) {
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) return entry.substr(15);
  }
  return "";
}

// Polls until `pid` runs with the tunable (it re-executes at once, before anything else).
bool RunsPortable(pid_t pid) {
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (absl::Now() < until) {
    if (Tunables(pid).find(sim::kPortableLibmTunable) != std::string::npos) return true;
    absl::SleepFor(absl::Milliseconds(10));
  }
  return false;
}

using PortableLibmTest = ClusterTest;

TEST_F(PortableLibmTest, TheServicesReExecuteWithTheTunable) {
  // The children inherit this process's environment.
  unsetenv("GLIBC_TUNABLES");
  ASSERT_OK(StartCoordinator());
  EXPECT_TRUE(RunsPortable(coordinator().pid())) << Tunables(coordinator().pid());
  ASSERT_OK_AND_ASSIGN(Process * worker, StartWorker());
  EXPECT_TRUE(RunsPortable(worker->pid())) << Tunables(worker->pid());
  // And they work after the exec: a job runs to its end.
  v1::JobSpec spec;
  spec.mutable_benchmark();
  spec.mutable_stopping()->set_generations(2);
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().Submit(spec));
  EXPECT_EQ(Client().WaitForEnd(job.id(), kJobTimeout)->state(), v1::JOB_STATE_SUCCEEDED);
}

TEST_F(PortableLibmTest, AnotherTunableDoesNotStopIt) {
  setenv("GLIBC_TUNABLES", "glibc.malloc.mmap_threshold=65536", 1);
  ASSERT_OK(StartCoordinator());
  EXPECT_TRUE(RunsPortable(coordinator().pid())) << Tunables(coordinator().pid());
}

}  // namespace
}  // namespace pumatune::integration
