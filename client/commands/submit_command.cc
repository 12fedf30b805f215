// `pumatune submit [FILE.json | --preset paper|default] [--seed N] [--generations N]
// [--max-evaluations N] [--name S] [--seed-from JOB [--seed-best N]] [--verify none|elites|all]
// [--watch]`: submits a job and prints its id, or with --json the Job as stored; --watch then
// watches it to its end (exit code 0 only if it SUCCEEDED).
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/str_join.h"
#include "client/args/job_id.h"
#include "client/commands/registry.h"
#include "client/files/job_file.h"
#include "client/files/presets.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_submission.h"
#include "client/rpc/job_watch.h"

namespace pumatune::cli {
namespace {

struct SubmitOptions {
  std::string file;
  std::string preset;
  uint64_t seed = 0;
  uint32_t generations = 0;
  uint64_t max_evaluations = 0;
  std::string name;
  std::string seed_from;
  uint32_t seed_best = 0;
  std::string verify;
  bool watch = false;
  bool json = false;
  ConnectionOptions connection;
  const CLI::Option* seed_flag = nullptr;
  const CLI::Option* generations_flag = nullptr;
  const CLI::Option* max_evaluations_flag = nullptr;
  const CLI::Option* name_flag = nullptr;
  const CLI::Option* seed_from_flag = nullptr;
  const CLI::Option* seed_best_flag = nullptr;
};

// --seed-from JOB [--seed-best N] in place of the spec's seed_from.
absl::Status SetSeedFrom(const SubmitOptions& o, v1::JobSpec& spec) {
  const absl::StatusOr<int64_t> source = ParseJobId(o.seed_from, "--seed-from");
  if (!source.ok()) return source.status();
  v1::SeedFrom& seed_from = *spec.mutable_seed_from();
  seed_from.Clear();
  seed_from.set_job_id(*source);
  if (o.seed_best_flag->count() > 0) {
    seed_from.set_kind(v1::SEED_KIND_BEST);
    seed_from.set_count(o.seed_best);
  } else {
    seed_from.set_kind(v1::SEED_KIND_FINAL_POPULATION);
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::JobSpec> Spec(const SubmitOptions& o) {
  if (o.file.empty() && o.preset.empty()) {
    return absl::InvalidArgumentError("expected a job file (FILE.json) or --preset " +
                                      absl::StrJoin(PresetNames(), "|"));
  }
  absl::StatusOr<v1::JobSpec> spec = o.file.empty() ? Preset(o.preset) : ReadJobFile(o.file);
  if (!spec.ok()) return spec;
  if (o.seed_flag->count() > 0) spec->set_seed(o.seed);
  if (o.generations_flag->count() > 0) spec->mutable_stopping()->set_generations(o.generations);
  if (o.max_evaluations_flag->count() > 0) {
    spec->mutable_stopping()->set_max_evaluations(o.max_evaluations);
  }
  if (o.name_flag->count() > 0) spec->set_name(o.name);
  if (o.seed_from_flag->count() > 0) {
    if (absl::Status s = SetSeedFrom(o, *spec); !s.ok()) return s;
  }
  if (!o.verify.empty()) {
    v1::VerifyPolicy policy = v1::VERIFY_POLICY_UNSPECIFIED;
    v1::VerifyPolicy_Parse("VERIFY_POLICY_" + absl::AsciiStrToUpper(o.verify), &policy);
    spec->mutable_ga()->set_verify(policy);
  }
  return spec;
}

absl::Status RunSubmit(const SubmitOptions& o) {
  absl::StatusOr<v1::JobSpec> spec = Spec(o);
  if (!spec.ok()) return spec.status();
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  const absl::StatusOr<v1::Job> job = SubmitJob(*client, *spec);
  if (!job.ok()) return job.status();
  PrintSubmitted(*job, o.json, o.watch);
  if (!o.watch) return absl::OkStatus();
  return WatchJobToEnd(*client, job->id(), ChooseWatchOutput(o.json), std::cout);
}

}  // namespace

Command AddSubmitCommand(CLI::App& app) {
  CLI::App* submit = app.add_subcommand(
      "submit", "Submit a tuning job from a JSON job file or a preset, and print its id");
  auto o = std::make_shared<SubmitOptions>();
  CLI::Option* file = submit->add_option(
      "FILE", o->file, "Job spec in the protobuf JSON mapping (pumatune.v1.JobSpec)");
  CLI::Option* preset = submit->add_option(
      "--preset", o->preset,
      "paper (Table 5: step, unlimited, 1 island × 70) or default (step, sinusoid and "
      "disturbance under Table 4 with a 2.5 kg payload, torque and overshoot requirements)");
  file->excludes(preset);
  o->seed_flag = submit->add_option("--seed", o->seed, "Seed, overriding the file's or preset's");
  o->generations_flag = submit->add_option("--generations", o->generations,
                                           "Generations G, overriding the file's or preset's");
  o->max_evaluations_flag = submit->add_option(
      "--max-evaluations", o->max_evaluations,
      "Simulations after which the islands stop (the polish's on top; 0: none), overriding the "
      "file's or preset's");
  o->name_flag = submit->add_option("--name", o->name, "Job name, overriding the file's");
  CLI::Option* seed_from = submit->add_option(
      "--seed-from", o->seed_from,
      "Start from the final population of this finished job (same genes), overriding the file's "
      "or preset's seed_from");
  o->seed_from_flag = seed_from;
  o->seed_best_flag =
      submit
          ->add_option("--seed-best", o->seed_best,
                       "With --seed-from: its N best individuals only (0: all, best first)")
          ->needs(seed_from);
  submit
      ->add_option("--verify", o->verify,
                   "Which results a second worker must confirm: elites (the default: elites, "
                   "migrants and the best), all (twice the evaluations) or none")
      ->check(CLI::IsMember({"none", "elites", "all"}));
  submit->add_flag("--watch", o->watch, "Then watch the job to its end");
  submit->add_flag("--json", o->json,
                   "Print the Job as JSON (with --watch: JSON lines, the Job then the stream)");
  AddConnectionFlags(*submit, o->connection);
  return {submit, [o]() { return RunSubmit(*o); }};
}

}  // namespace pumatune::cli
