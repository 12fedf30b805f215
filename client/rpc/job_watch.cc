#include "client/rpc/job_watch.h"

#include <unistd.h>

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/output/job_state.h"
#include "client/output/proto_json.h"
#include "client/output/watch_view.h"

namespace pumatune::cli {
namespace {

// Prints lines, and on a terminal the view below them, redrawn in place.
class Printer {
 public:
  Printer(WatchOutput output, std::ostream& out) : output_(output), out_(out) {}

  // Flushed: a log or a pipe gets each line as it happens.
  void Line(const std::string& line) {
    Erase();
    out_ << line << "\n";
    out_.flush();
  }

  void View(const WatchView& view) {
    Erase();
    const std::vector<std::string> lines = view.Lines();
    for (const std::string& line : lines) out_ << line << "\n";
    out_.flush();
    if (output_ == WatchOutput::kLive) drawn_ = lines.size();
  }

 private:
  // Moves up over the view drawn last and clears to the end of the screen.
  void Erase() {
    if (drawn_ > 0) out_ << "\r\x1b[" << drawn_ << "A\x1b[J";
    drawn_ = 0;
  }

  WatchOutput output_;
  std::ostream& out_;
  size_t drawn_ = 0;
};

}  // namespace

WatchOutput ChooseWatchOutput(bool json) {
  if (json) return WatchOutput::kJson;
  return isatty(STDOUT_FILENO) ? WatchOutput::kLive : WatchOutput::kLines;
}

absl::Status WatchJobToEnd(const CoordinatorClient& client, int64_t job_id, WatchOutput output,
                           std::ostream& out) {
  ServerStream<v1::WatchJobResponse> stream = client.WatchJob(job_id);
  Printer printer(output, out);
  std::optional<WatchView> view;
  v1::WatchJobResponse response;
  while (stream.Read(response)) {
    if (output == WatchOutput::kJson) out << ProtoToJson(response).dump() << std::endl;
    if (response.has_snapshot()) {
      const v1::Job& snapshot = response.snapshot();
      view.emplace(snapshot);
      if (output == WatchOutput::kLive) printer.View(*view);
      if (output != WatchOutput::kLines) continue;
      printer.Line(view->Lines().front());
      // The lines count the job's evaluations, those before the watch began too.
      if (snapshot.has_generation() && !snapshot.spec().has_path()) {
        const absl::StatusOr<v1::GetGenerationsResponse> history = client.GetGenerations(job_id);
        if (!history.ok()) return client.connection().Error(history.status(), absl::StrCat(job_id));
        view->AddEarlierGenerations(*history);
      }
      continue;
    }
    if (!view) {
      return absl::InternalError(
          absl::StrCat("the watch of job ", job_id, " sent an event before its snapshot"));
    }
    const std::optional<std::string> line = view->Add(response.event());
    if (output == WatchOutput::kJson) continue;
    if (line) printer.Line(*line);
    if (output == WatchOutput::kLive) {
      printer.View(*view);
    } else if (!line) {
      printer.Line(view->StepLine());  // a generation or a planned point
    }
  }
  const absl::Status status = stream.Finish();
  if (!status.ok()) return client.connection().Error(status, absl::StrCat(job_id));
  if (!view || !IsFinal(view->state())) {
    return absl::UnavailableError(
        absl::StrCat("the watch of job ", job_id, " ended before the job did"));
  }
  if (view->state() == v1::JOB_STATE_SUCCEEDED) return absl::OkStatus();
  return absl::AbortedError(absl::StrCat("job ", job_id, " ended ", StateName(view->state()),
                                         view->reason().empty() ? "" : ": " + view->reason()));
}

}  // namespace pumatune::cli
