#include "client/output/watch_view.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/output/fitness_text.h"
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

// The islands' generations done when `g` generations are committed, the last `polish`'s.
uint32_t IslandsDone(uint32_t g, const v1::IslandSearch::Polish& polish) {
  return g - std::min<uint32_t>(g, polish.iteration());
}

}  // namespace

WatchView::WatchView(const v1::Job& snapshot)
    : job_id_(snapshot.id()),
      path_(snapshot.spec().has_path()),
      encoded_(EncodesViolation(snapshot.spec())),
      total_(path_ ? snapshot.path().points() : TotalGenerations(snapshot.spec())),
      state_(snapshot.state()),
      reason_(snapshot.reason()) {
  if (snapshot.has_generation()) {
    generation_ = snapshot_generation_ = snapshot.generation();
    best_ = snapshot.best_fitness();
  }
  if (snapshot.has_polish_from() && snapshot.polish_from() >= 1) {
    polish_from_ = snapshot.polish_from();
  }
  if (path_ && snapshot.path().planned() > 0) generation_ = snapshot.path().planned();
}

void WatchView::AddEarlierGenerations(const v1::GetGenerationsResponse& history) {
  if (!snapshot_generation_) return;
  for (const v1::GenerationRecord& record : history.generations()) {
    if (record.generation() <= *snapshot_generation_) evaluations_ += record.evaluations();
  }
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
      evaluations_ += last_.evaluations();
      for (const v1::IslandStats& island : last_.islands()) {
        best_ = best_ ? std::min(*best_, island.best()) : island.best();
      }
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
  if (const std::optional<v1::IslandSearch::Polish> polish = PolishOf(last_)) {
    const uint32_t islands_done = IslandsDone(g, *polish);
    lines.push_back(absl::StrFormat("job %d %s  %s  %d/%d + polish %d (%d of %d evaluations)",
                                    job_id_, StateName(state_), Bar(islands_done, total_),
                                    islands_done, total_, polish->iteration(),
                                    polish->evaluations(), polish->budget()));
  } else if (last_.islands().empty() && polish_from_ && *polish_from_ <= g) {
    // A snapshot in (or after) the polish, before any event: its iterations, as `show` counts.
    const uint32_t islands_done = *polish_from_ - 1;
    lines.push_back(absl::StrFormat("job %d %s  %s  %d/%d + polish %d", job_id_, StateName(state_),
                                    Bar(islands_done, total_), islands_done, total_,
                                    g - islands_done));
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
    const std::array<std::string, 4> cells = IslandCells(island, encoded_);
    table.AddRow({absl::StrCat(island.island()), cells[0], cells[1], cells[2], cells[3]});
  }
  for (absl::string_view line : absl::StrSplit(table.Format(), '\n', absl::SkipEmpty())) {
    lines.emplace_back(line);
  }
  return lines;
}

std::string WatchView::StepLine() const {
  const std::optional<double> eta = EtaSeconds();
  const std::string eta_text = absl::StrCat("  ETA ", eta ? FormatDuration(*eta) : "-");
  if (path_) return absl::StrCat("job ", job_id_, " ", last_waypoint_, eta_text);
  const uint32_t g = generation_.value_or(0);
  std::string best = "-";
  if (best_) {
    best = FormatFitness(*best_, encoded_);
    if (encoded_ && !HardViolation(*best_)) absl::StrAppend(&best, " (feasible)");
  }
  if (const std::optional<v1::IslandSearch::Polish> polish = PolishOf(last_)) {
    return absl::StrFormat(
        "job %d generation %d/%d + polish %d (%d of %d evaluations)  "
        "evaluations %d  best %s",
        job_id_, IslandsDone(g, *polish), total_, polish->iteration(), polish->evaluations(),
        polish->budget(), evaluations_, best);
  }
  return absl::StrFormat("job %d generation %d/%d  evaluations %d  best %s%s", job_id_, g, total_,
                         evaluations_, best, eta_text);
}

std::string FormatDuration(double seconds) {
  const int64_t s = std::llround(seconds);
  if (s >= 3600) return absl::StrFormat("%d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
  return absl::StrFormat("%d:%02d", s / 60, s % 60);
}

}  // namespace pumatune::cli
