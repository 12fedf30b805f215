// bench_service: the service's figures on this machine, each from real processes on 127.0.0.1.
//  - dispatch capacity: evaluations per second through the coordinator with a near-zero-cost
//    problem (Rastrigin-10, 4 islands × 2500, 10 generations) and 2 workers of 1 thread;
//  - efficiency: the paper preset's wall time with 2 workers against bench_tune in process with
//    2 threads (same seed);
//  - memory: the coordinator's RSS at generations 100 and 1000 of a 1000-generation job.
//   bench_service [--only capacity|efficiency|memory] [--seed N] [--json]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/integration/coordinator_client.h"
#include "tests/integration/process.h"
#include "worker/flags/flag_or_env.h"

namespace {

using namespace pumatune;
using integration::CoordinatorClient;
using integration::Process;

struct Cluster {
  std::unique_ptr<Process> coordinator;
  std::vector<std::unique_ptr<Process>> workers;
  std::string clients, workers_address;
};

std::string Field(const std::string& line, const std::string& key) {
  const size_t at = line.find(key + "=");
  if (at == std::string::npos) return "";
  const size_t start = at + key.size() + 1;
  return line.substr(start, line.find(' ', start) - start);
}

absl::StatusOr<Cluster> StartCluster(const std::string& dir, int workers) {
  Cluster c;
  absl::StatusOr<std::unique_ptr<Process>> coordinator = Process::Start(
      PUMATUNE_COORDINATOR_BINARY,
      {"--listen", "127.0.0.1:0", "--worker-listen", "127.0.0.1:0", "--db", dir + "/bench.db"},
      dir + "/coordinator");
  if (!coordinator.ok()) return coordinator.status();
  c.coordinator = *std::move(coordinator);
  absl::StatusOr<std::string> line = c.coordinator->WaitForLine("listening", absl::Seconds(20));
  if (!line.ok()) return line.status();
  c.clients = Field(*line, "clients");
  c.workers_address = Field(*line, "workers");
  for (int i = 0; i < workers; ++i) {
    absl::StatusOr<std::unique_ptr<Process>> w = Process::Start(
        PUMATUNE_WORKER_BINARY,
        {"--coordinator", c.workers_address, "--threads", "1", "--name", absl::StrCat("bench-", i)},
        absl::StrCat(dir, "/worker-", i));
    if (!w.ok()) return w.status();
    c.workers.push_back(*std::move(w));
  }
  return c;
}

long RssKiB(pid_t pid) {
  std::ifstream status(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return -1;
}

v1::JobSpec Rastrigin(int islands, int population, int generations) {
  v1::JobSpec spec;
  spec.set_name("bench");
  spec.set_seed(1);
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_RASTRIGIN);
  spec.mutable_benchmark()->set_dimension(10);
  spec.mutable_ga()->set_islands(islands);
  spec.mutable_ga()->set_population_size(population);
  spec.mutable_stopping()->set_generations(generations);
  spec.mutable_stopping()->set_stall_generations(generations);
  return spec;
}

v1::JobSpec PaperPreset(uint64_t seed) {
  v1::JobSpec spec;
  spec.set_name("paper");
  spec.set_seed(seed);
  spec.mutable_mrac()->add_scenarios()->set_name("step");
  spec.mutable_ga()->set_islands(1);
  spec.mutable_stopping()->set_generations(20);
  return spec;
}

absl::Status Capacity(const std::string& dir, nlohmann::json& out) {
  absl::StatusOr<Cluster> c = StartCluster(dir, 2);
  if (!c.ok()) return c.status();
  CoordinatorClient client(c->clients);
  const absl::Time start = absl::Now();
  absl::StatusOr<v1::Job> job = client.Submit(Rastrigin(4, 2500, 10));
  if (!job.ok()) return job.status();
  absl::StatusOr<v1::Job> end = client.WaitForEnd(job->id(), absl::Minutes(5));
  if (!end.ok()) return end.status();
  const double wall = absl::ToDoubleSeconds(absl::Now() - start);
  absl::StatusOr<v1::GetGenerationsResponse> generations = client.GetGenerations(job->id());
  if (!generations.ok()) return generations.status();
  double evaluations = 0, seconds = 0;
  for (const v1::GenerationRecord& g : generations->generations()) {
    evaluations += g.evaluations();
    seconds += g.islands(0).wall_time_s();
  }
  out["capacity"] = {{"evaluations", evaluations},
                     {"generation_seconds", seconds},
                     {"evaluations_per_second", evaluations / seconds},
                     {"wall_s_including_recording", wall}};
  return absl::OkStatus();
}

absl::Status Efficiency(const std::string& dir, uint64_t seed, nlohmann::json& out) {
  absl::StatusOr<Cluster> c = StartCluster(dir, 2);
  if (!c.ok()) return c.status();
  CoordinatorClient client(c->clients);
  const absl::Time start = absl::Now();
  absl::StatusOr<v1::Job> job = client.Submit(PaperPreset(seed));
  if (!job.ok()) return job.status();
  absl::StatusOr<v1::Job> end = client.WaitForEnd(job->id(), absl::Minutes(10));
  if (!end.ok()) return end.status();
  const double distributed = absl::ToDoubleSeconds(absl::Now() - start);
  c->workers.clear();
  c->coordinator.reset();

  absl::StatusOr<std::unique_ptr<Process>> tune = Process::Start(
      PUMATUNE_BENCH_TUNE_BINARY,
      {"--preset", "paper", "--seed", std::to_string(seed), "--threads", "2", "--json"},
      dir + "/bench_tune");
  if (!tune.ok()) return tune.status();
  if (!(*tune)->WaitExit(absl::Minutes(10))) return absl::DeadlineExceededError("bench_tune");
  const nlohmann::json local = nlohmann::json::parse((*tune)->Stdout());
  const double in_process = local["wall_time_s"];
  out["efficiency"] = {{"distributed_wall_s", distributed},
                       {"in_process_wall_s", in_process},
                       {"ratio", distributed / in_process},
                       {"distributed_best", end->best_fitness()},
                       {"in_process_best", local["final_J"]}};
  return absl::OkStatus();
}

absl::Status Memory(const std::string& dir, nlohmann::json& out) {
  absl::StatusOr<Cluster> c = StartCluster(dir, 2);
  if (!c.ok()) return c.status();
  CoordinatorClient client(c->clients);
  absl::StatusOr<v1::Job> job = client.Submit(Rastrigin(1, 70, 1000));
  if (!job.ok()) return job.status();
  nlohmann::json rss;
  for (uint32_t g : {10u, 100u, 500u, 1000u}) {
    if (absl::StatusOr<integration::JobProgress> p =
            client.WaitForGeneration(job->id(), g, absl::Minutes(10));
        !p.ok()) {
      return p.status();
    }
    rss[std::to_string(g)] = RssKiB(c->coordinator->pid());
  }
  out["memory_rss_kib_at_generation"] = rss;
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  std::string only;
  uint64_t seed = 1;
  bool json = false;
  CLI::App app(
      "The service's figures on this machine (dispatch capacity, efficiency against "
      "bench_tune, the coordinator's memory), each from real processes on 127.0.0.1.",
      "bench_service");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--only", only, "Measure only this figure [default: all three]")
      ->check(CLI::IsMember({"capacity", "efficiency", "memory"}));
  app.add_option("--seed", seed, "Seed of the efficiency run's paper preset")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast<uint64_t>(0));
  app.add_flag("--json", json, "Print the figures on one line");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bench_service_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  nlohmann::json out;
  absl::Status status = absl::OkStatus();
  if (only.empty() || only == "capacity") status.Update(Capacity(dir.string(), out));
  if (only.empty() || only == "efficiency") status.Update(Efficiency(dir.string(), seed, out));
  if (only.empty() || only == "memory") status.Update(Memory(dir.string(), out));
  if (!status.ok()) {
    std::fprintf(stderr, "bench_service: %s (logs in %s)\n", std::string(status.message()).c_str(),
                 dir.c_str());
    return 1;
  }
  std::printf("%s\n", out.dump(json ? -1 : 2).c_str());
  std::filesystem::remove_all(dir);
  return 0;
}
