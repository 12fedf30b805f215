#include "client/output/watch_view.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/output/job_state.h"
#include "client/output/search_label.h"
#include "client/output/text_table.h"

namespace pumatune::cli {
namespace {

constexpr int kBarWidth = 30;

double Seconds(const google::protobuf::Timestamp& t) { return t.seconds() + t.nanos() * 1e-9; }

std::string Bar(uint32_t done, uint32_t total) {
  const int filled =
      total == 0 ? kBarWidth : static_cast<int>(kBarWidth * std::min(done, total) / total);
  return absl::StrCat("[", std::string(filled, '#'), std::string(kBarWidth - filled, '-'), "]");
}

}  // namespace

WatchView::WatchView(const v1::Job& snapshot)
    : job_id_(snapshot.id()),
      path_(snapshot.spec().has_path()),
      total_(path_ ? snapshot.path().points() : TotalGenerations(snapshot.spec())),
      state_(snapshot.state()),
      reason_(snapshot.reason()) {
  if (snapshot.has_generation()) generation_ = snapshot.generation();
  if (path_ && snapshot.path().planned() > 0) generation_ = snapshot.path().planned();
}

std::optional<std::string> WatchView::Add(const v1::JobEvent& event) {
  switch (event.kind()) {
    case v1::JOB_EVENT_KIND_STATE:
      state_ = event.state();
      reason_ = event.message();
      return absl::StrCat("job ", job_id_, " ", StateName(state_),
                          reason_.empty() ? "" : ": " + reason_);
    case v1::JOB_EVENT_KIND_GENERATION:
      last_ = event.generation();
      Progress(last_.generation(), event);
      return std::nullopt;
    case v1::JOB_EVENT_KIND_WAYPOINT:
      // Waypoint 0 is the start configuration, committed as planning begins.
      if (event.waypoint().index() == 0)
        return absl::StrCat("job ", job_id_, ": ", event.message());
      last_waypoint_ = event.message();
      Progress(event.waypoint().index(), event);
      return std::nullopt;
    default:
      return absl::StrCat("job ", job_id_, ": ", event.message());
  }
}

void WatchView::Progress(uint32_t done, const v1::JobEvent& event) {
  generation_ = done;
  const std::pair<uint32_t, double> seen = {done, Seconds(event.time())};
  if (!first_seen_) first_seen_ = seen;
  last_seen_ = seen;
}

std::optional<double> WatchView::EtaSeconds() const {
  if (!first_seen_ || last_seen_->first <= first_seen_->first) return std::nullopt;
  const double per_generation =
      (last_seen_->second - first_seen_->second) / (last_seen_->first - first_seen_->first);
  const double remaining = last_seen_->first >= total_ ? 0 : total_ - last_seen_->first;
  return std::max(0.0, per_generation * remaining);
}

std::vector<std::string> WatchView::Lines() const {
  const uint32_t g = generation_.value_or(0);
  const std::optional<double> eta = EtaSeconds();
  std::vector<std::string> lines;
  // Generations past the islands' are the hybrid polish's iterations: the bar and the count are
  // the islands', then the polish's polls and evaluations of its budget.
  if (const std::optional<ga::PolishState> polish = PolishOf(last_)) {
    const uint32_t islands_done = g - std::min<uint32_t>(g, polish->search.iteration);
    lines.push_back(absl::StrFormat("job %d %s  %s  %d/%d + polish %d (%d of %d evaluations)",
                                    job_id_, StateName(state_), Bar(islands_done, total_),
                                    islands_done, total_, polish->search.iteration,
                                    polish->search.evaluations, polish->budget));
  } else {
    lines.push_back(absl::StrFormat("job %d %s  %s  %s/%d%s  ETA %s", job_id_, StateName(state_),
                                    Bar(g, total_), generation_ ? absl::StrCat(g) : "-", total_,
                                    path_ ? " points" : "", eta ? FormatDuration(*eta) : "-"));
  }
  if (path_) {
    if (!last_waypoint_.empty()) lines.push_back(last_waypoint_);
    return lines;
  }
  if (last_.islands().empty()) return lines;
  TextTable table({"island", "best", "mean", "worst", "std"});
  for (const v1::IslandStats& island : last_.islands()) {
    table.AddRow({absl::StrCat(island.island()), FormatNumber(island.best()),
                  FormatNumber(island.mean()), FormatNumber(island.worst()),
                  FormatNumber(island.std())});
  }
  for (absl::string_view line : absl::StrSplit(table.Format(), '\n', absl::SkipEmpty())) {
    lines.emplace_back(line);
  }
  return lines;
}

std::string FormatDuration(double seconds) {
  const int64_t s = std::llround(seconds);
  if (s >= 3600) return absl::StrFormat("%d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
  return absl::StrFormat("%d:%02d", s / 60, s % 60);
}

}  // namespace pumatune::cli
