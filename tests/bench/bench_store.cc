// bench_store: the time SQLite takes to commit one generation of the paper preset (1 island of
// 70, 35 genes, 39 diagnostics per individual, one event, 60 evaluation attempts), against a
// real file in WAL mode. Compare with the generation's own time (bench_tune: 60 simulations).
//   bench_store [--generations N] [--json]
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/time/clock.h"
#include "server/store/job_store.h"
#include "worker/flags/flag_or_env.h"

int main(int argc, char** argv) {
  int generations = 200;
  bool json = false;
  CLI::App app(
      "The time SQLite takes to commit one generation of the paper preset, against a real "
      "file in WAL mode.",
      "bench_store");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--generations", generations, "Generations committed")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_flag("--json", json, "Print one JSON object");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;
  using namespace pumatune;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bench_store_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto store = store::JobStore::Open((dir / "bench.db").string());
  if (!store.ok()) {
    std::fprintf(stderr, "%s\n", std::string(store.status().message()).c_str());
    return 1;
  }
  v1::JobSpec spec;
  spec.set_name("bench");
  spec.mutable_mrac();
  const int64_t job = *(*store)->CreateJob(spec);
  // Generations are committed into RUNNING jobs only.
  if (absl::Status s = (*store)->SetState(job, v1::JOB_STATE_RUNNING, "started"); !s.ok()) {
    std::fprintf(stderr, "%s\n", std::string(s.message()).c_str());
    return 1;
  }
  const std::string worker = "w1-bench";
  (void)(*store)->workers().RecordWorker(worker, "ipv4:127.0.0.1:1", 2, absl::Now());

  constexpr int kPopulation = 70, kGenes = 35, kDiagnostics = 39, kAttempts = 60;
  absl::Duration total;
  uint64_t task = 1;
  for (int g = 0; g < generations; ++g) {
    v1::GenerationRecord record;
    record.set_job_id(job);
    record.set_generation(g);
    v1::IslandStats* stats = record.add_islands();
    stats->set_best(0.1);
    std::vector<v1::Individual> individuals(kPopulation);
    for (int i = 0; i < kPopulation; ++i) {
      individuals[i].set_id((uint64_t{0} << 48) | (uint64_t(g) << 24) | i);
      individuals[i].set_slot(i);
      individuals[i].set_generation(g);
      for (int k = 0; k < kGenes; ++k) individuals[i].add_genome(0.001 * (i + k + g));
      for (int k = 0; k < kDiagnostics; ++k) individuals[i].add_diagnostics(k);
      individuals[i].set_fitness(1.0 / (1 + i + g));
    }
    std::vector<store::AttemptRow> attempts;
    const absl::Time now = absl::Now();
    for (int a = 0; a < kAttempts; ++a)
      attempts.push_back({job, task++, 1, worker, now, now, "OK"});
    v1::JobEvent event;
    event.set_kind(v1::JOB_EVENT_KIND_GENERATION);
    event.set_message("generation committed");
    const absl::Time start = absl::Now();
    if (absl::Status s =
            (*store)->generations().CommitGeneration(record, individuals, {&event, 1}, attempts);
        !s.ok()) {
      std::fprintf(stderr, "%s\n", std::string(s.message()).c_str());
      return 1;
    }
    total += absl::Now() - start;
  }
  const double ms = absl::ToDoubleMilliseconds(total) / generations;
  if (json) {
    std::printf("{\"generations\": %d, \"commit_ms_per_generation\": %.4f}\n", generations, ms);
  } else {
    std::printf("paper-preset generation (70 individuals, 35 genes, 60 attempts), %d commits\n",
                generations);
    std::printf("SQLite commit per generation   %.3f ms\n", ms);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
