#include "client/report/report.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/job_state.h"
#include "client/output/proto_json.h"
#include "client/output/text_table.h"
#include "client/output/validation_table.h"
#include "client/report/comparison.h"
#include "client/report/gnuplot.h"
#include "client/report/mrac_report.h"
#include "client/report/path_report.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli::report {
namespace {

constexpr char kIndex[] = "index.html";

absl::Status PrepareDir(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return absl::InvalidArgumentError(
        absl::StrCat("-o: cannot create the directory '", dir, "': ", error.message()));
  }
  const std::string probe = absl::StrCat(dir, "/.pumatune-report-probe");
  const bool writable = static_cast<bool>(std::ofstream(probe));
  std::filesystem::remove(probe, error);
  if (!writable) {
    return absl::InvalidArgumentError(absl::StrCat("-o: cannot write in '", dir, "'"));
  }
  return absl::OkStatus();
}

// A call about job `job_id` into `response`; NOT_FOUND, an unknown job, is bad input here.
template <typename Response>
absl::Status Take(const CoordinatorClient& client, int64_t job_id, absl::StatusOr<Response> called,
                  Response* response) {
  if (absl::IsNotFound(called.status())) {
    return absl::InvalidArgumentError(absl::StrCat("JOB: no job '", job_id, "'"));
  }
  if (!called.ok()) return client.connection().Error(called.status(), std::to_string(job_id));
  *response = *std::move(called);
  return absl::OkStatus();
}

// Every generation of the job; NOT_FOUND stays "no job 'ID'".
absl::StatusOr<v1::GetGenerationsResponse> Generations(const CoordinatorClient& client,
                                                       int64_t job_id) {
  absl::StatusOr<v1::GetGenerationsResponse> generations = client.GetGenerations(job_id);
  if (!generations.ok()) {
    return client.connection().Error(generations.status(), std::to_string(job_id));
  }
  return generations;
}

absl::Status AddMrac(const CoordinatorClient& client, const ReportOptions& options,
                     const v1::Job& job, Page& page) {
  MracJob in;
  in.job = job;
  if (absl::Status s = Take(client, job.id(), client.GetBest(job.id()), &in.best); !s.ok()) {
    return s;
  }
  absl::StatusOr<v1::GetGenerationsResponse> generations = Generations(client, job.id());
  if (!generations.ok()) return generations.status();
  in.generations = *std::move(generations);
  absl::StatusOr<MracReport> report = WriteMracData(client, in, options.local, options.dir);
  if (!report.ok()) return report.status();
  page.facts.push_back({"tuned on", report->tuned_on});
  page.facts.push_back({"figures",
                        "the paper's step, sinusoid and disturbance scenarios, "
                        "simulated with the job's best gains whatever it was tuned "
                        "on"});
  page.facts.push_back({"best fitness", FormatFitness(in.best.best().fitness(), /*encoded=*/true)});
  // The job's validation (server/jobs/job_manager.h ValidateBest): stored when it succeeded.
  const absl::StatusOr<v1::Validation> validated = client.GetValidation(job.id());
  if (validated.ok()) {
    page.facts.push_back({"validation", ValidationSummary(*validated)});
  } else if (absl::IsFailedPrecondition(validated.status())) {
    page.facts.push_back({"validation", "none stored (only a succeeded job has one)"});
  } else {
    return client.connection().Error(validated.status(), std::to_string(job.id()));
  }
  page.sections = std::move(report->sections);
  page.tables = std::move(report->tables);
  if (validated.ok()) {
    page.tables.push_back(
        {"Validation: the best gains on the validation set (pumatune validate; "
         "worst joint per run)",
         ValidationHeader(), ValidationRows(*validated)});
  }
  Table genes{"The best genes", {"gene", "value"}, {}};
  for (int g = 0; g < in.best.gains_size(); ++g) {
    genes.rows.push_back({in.best.gene_names(g), FormatNumber(in.best.gains(g))});
  }
  page.tables.push_back(std::move(genes));
  return absl::OkStatus();
}

absl::Status AddPath(const CoordinatorClient& client, const ReportOptions& options,
                     const v1::Job& job, Page& page) {
  absl::StatusOr<std::vector<uint32_t>> points = ChoosePoints(options.points, job.path().points());
  if (!points.ok()) return points.status();
  v1::GetPathRequest request;
  request.set_job_id(job.id());
  for (uint32_t p : *points) request.add_history_points(p);
  v1::GetPathResponse path;
  if (absl::Status s = Take(client, job.id(), client.GetPath(request), &path); !s.ok()) {
    return s;
  }
  absl::StatusOr<PathReport> report = WritePathData(path, *points, options.dir);
  if (!report.ok()) return report.status();
  page.facts.push_back({"figures",
                        "from the coordinator's stored path results (GetPath); "
                        "nothing is re-simulated"});
  page.sections = std::move(report->sections);
  page.tables = std::move(report->tables);
  return absl::OkStatus();
}

absl::StatusOr<std::vector<std::string>> WriteComparison(const CoordinatorClient& client,
                                                         const ReportOptions& options,
                                                         const std::string& gnuplot) {
  std::vector<int64_t> ids = {options.job_id};
  ids.insert(ids.end(), options.compare.begin(), options.compare.end());
  if (ids.size() > kMaxCompared) {
    return absl::InvalidArgumentError(
        absl::StrCat("JOB: at most ", kMaxCompared, " jobs are compared, got ", ids.size()));
  }
  std::vector<ComparedJob> jobs;
  for (int64_t id : ids) {
    ComparedJob& c = jobs.emplace_back();
    if (absl::Status s = Take(client, id, client.GetJob(id), &c.job); !s.ok()) return s;
    if (!c.job.spec().has_mrac()) {
      return absl::InvalidArgumentError(
          absl::StrCat("JOB: job ", id, " is not an MRAC tuning job; a comparison is of those"));
    }
    if (absl::Status s = Take(client, id, client.GetBest(id), &c.best); !s.ok()) return s;
    absl::StatusOr<v1::GetGenerationsResponse> generations = Generations(client, id);
    if (!generations.ok()) return generations.status();
    c.generations = *std::move(generations);
  }
  Page page;
  page.title = absl::StrCat("pumatune: jobs ", absl::StrJoin(ids, ", "), " compared");
  page.facts = {{"jobs", absl::StrJoin(ids, ", ")},
                {"figures", "every job's best gains re-simulated in process"}};
  if (absl::Status s = AddComparison(jobs, options.dir, page); !s.ok()) return s;
  return WritePage(page, options.dir, gnuplot);
}

}  // namespace

absl::StatusOr<std::vector<std::string>> WriteReport(const CoordinatorClient& client,
                                                     const ReportOptions& options) {
  if (absl::Status s = PrepareDir(options.dir); !s.ok()) return s;
  absl::StatusOr<std::string> gnuplot = FindGnuplot();
  if (!gnuplot.ok()) return gnuplot.status();
  if (!options.compare.empty()) return WriteComparison(client, options, *gnuplot);
  v1::Job job;
  if (absl::Status s = Take(client, options.job_id, client.GetJob(options.job_id), &job); !s.ok()) {
    return s;
  }

  Page page;
  page.title = absl::StrCat("pumatune job ", job.id(), ": ",
                            job.spec().name().empty() ? "(no name)" : job.spec().name());
  page.facts = {
      {"job", std::to_string(job.id())},
      {"state", job.reason().empty() ? StateName(job.state())
                                     : absl::StrCat(StateName(job.state()), ": ", job.reason())},
      {"seed", std::to_string(job.spec().seed())}};
  page.spec_json = ProtoToJson(job.spec()).dump(2);
  absl::Status added;
  if (job.spec().has_mrac()) {
    added = AddMrac(client, options, job, page);
  } else if (job.spec().has_path()) {
    added = AddPath(client, options, job, page);
  } else {
    added = absl::InvalidArgumentError(absl::StrCat(
        "JOB: job ", job.id(), " is a benchmark job; reports are for MRAC tuning and path jobs"));
  }
  if (!added.ok()) return added;

  return WritePage(page, options.dir, *gnuplot);
}

absl::StatusOr<std::vector<std::string>> WritePage(const Page& page, const std::string& dir,
                                                   const std::string& gnuplot) {
  std::vector<std::string> files;
  for (const Section& section : page.sections) {
    for (const Plot& plot : section.plots) {
      if (absl::Status s = WriteTextFile(dir, plot.script(), GnuplotScript(plot)); !s.ok()) {
        return s;
      }
      if (absl::Status s = RunGnuplot(gnuplot, dir, plot.script()); !s.ok()) return s;
      files.insert(files.end(), {plot.script(), plot.svg(), plot.png()});
    }
  }
  if (absl::Status s = WriteTextFile(dir, kIndex, Html(page)); !s.ok()) return s;
  files.push_back(kIndex);
  return files;
}

}  // namespace pumatune::cli::report
