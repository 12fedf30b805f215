#include "client/report/path_report.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/output/text_table.h"

namespace pumatune::cli::report {
namespace {

constexpr char kPathDat[] = "fig21_path.dat";
constexpr char kTrackDat[] = "fig21_track.dat";

std::string PointDat(uint32_t point) { return absl::StrCat("fig20_point", point, ".dat"); }

std::vector<double> Xyz(const v1::Point3& p) { return {p.x(), p.y(), p.z()}; }

// fig21_path.dat: index, target x y z, reached x y z (m), from the start (index 0) on.
std::string PathDat(const v1::GetPathResponse& path) {
  std::vector<std::vector<double>> rows;
  const auto add = [&rows](const v1::Waypoint& w, const v1::Point3& target) {
    std::vector<double>& row = rows.emplace_back(1, w.index());
    for (double v : Xyz(target)) row.push_back(v);
    for (double v : Xyz(w.reached())) row.push_back(v);
  };
  add(path.start(), path.start().reached());  // the start's target is where it is
  for (const v1::Waypoint& w : path.waypoints()) add(w, w.target());
  return DatTable(
      {"Waypoints of the path job (GetPath), m; index 0 is the start configuration"},
      {"index", "target_x", "target_y", "target_z", "reached_x", "reached_y", "reached_z"}, rows);
}

// fig21_track.dat: t (s), desired x y z, actual x y z, deviation (m).
std::string TrackDat(const v1::GetPathResponse& path) {
  std::vector<std::vector<double>> rows;
  for (const v1::TrackedSample& s : path.track()) {
    std::vector<double>& row = rows.emplace_back(1, s.t());
    for (double v : Xyz(s.desired())) row.push_back(v);
    for (double v : Xyz(s.actual())) row.push_back(v);
    row.push_back(s.deviation_m());
  }
  return DatTable(
      {"The tracking simulation of the path job (GetPath): flange at theta_d(t) and "
       "at q(t), m"},
      {"t", "desired_x", "desired_y", "desired_z", "actual_x", "actual_y", "actual_z", "deviation"},
      rows);
}

// Fig. 20 (paper: "the optimization value between the point 147 to 148"): the best and mean
// fitness of each chosen point's GA per generation.
Plot ConvergencePlot(const std::vector<uint32_t>& points) {
  Plot plot;
  plot.name = "fig20_convergence";
  plot.title = absl::StrCat("Fig. 20: GA convergence, point", points.size() > 1 ? "s " : " ",
                            absl::StrJoin(points, ", "));
  plot.caption =
      "Best (solid) and mean (dashed) fitness ‖p(θ) − p_k‖² / tol² + λ·KE + penalties of the "
      "inverse-kinematics GA of each chosen point, per generation (paper Fig. 20 shows the move "
      "from point 147 to 148).";
  plot.xlabel = "generation";
  plot.ylabel = "fitness (dimensionless)";
  plot.log_y = true;
  for (size_t k = 0; k < points.size(); ++k) {
    const std::string color = absl::StrCat(" lc ", k + 1);
    plot.series.push_back({PointDat(points[k]), "1:2", absl::StrCat("best, point ", points[k]),
                           "linespoints lw 2 pt 7 ps 0.5" + color});
    plot.series.push_back({PointDat(points[k]), "1:3", absl::StrCat("mean, point ", points[k]),
                           "lines dt 2 lw 1.5" + color});
  }
  return plot;
}

// Fig. 21 (paper: "path tracking of the robot"), in 3-D or projected on two axes (1-based
// columns x = 2, y = 3, z = 4 of both files, +3 for the tracked one).
Plot PathPlot(const std::string& view, bool tracked) {
  Plot plot;
  plot.name = absl::StrCat("fig21_path_", view);
  plot.caption =
      "The desired flange path (the waypoints p_k) and the flange path of the MRAC "
      "closed loop driven through the GA's joint waypoints.";
  plot.equal_axes = view != "3d";
  std::string path_cols, track_cols;
  if (view == "3d") {
    plot.title = "Fig. 21: desired and tracked flange path (3-D)";
    plot.three_d = true;
    plot.xlabel = "x (m)";
    plot.ylabel = "y (m)";
    plot.zlabel = "z (m)";
    path_cols = "2:3:4";
    track_cols = "5:6:7";
  } else if (view == "yz") {
    plot.title = "Fig. 21: desired and tracked flange path (y-z projection)";
    plot.xlabel = "y (m)";
    plot.ylabel = "z (m)";
    path_cols = "3:4";
    track_cols = "6:7";
  } else {
    plot.title = "Fig. 21: desired and tracked flange path (x-y projection)";
    plot.xlabel = "x (m)";
    plot.ylabel = "y (m)";
    path_cols = "2:3";
    track_cols = "5:6";
  }
  plot.series.push_back(
      {kPathDat, path_cols, "desired path (waypoints p_k)", "linespoints lw 1.5 pt 7 ps 0.4 lc 1"});
  if (tracked) {
    plot.series.push_back({kTrackDat, track_cols, "tracked flange path", "lines lw 1.5 lc 2"});
  }
  return plot;
}

Plot DeviationPlot() {
  Plot plot;
  plot.name = "fig21_deviation";
  plot.title = "Fig. 21: deviation of the tracked flange path from the desired one";
  plot.caption = "Distance of the flange at q(t) from the desired polyline p_0..p_N.";
  plot.xlabel = "time t (s)";
  plot.ylabel = "deviation (m)";
  plot.series.push_back({kTrackDat, "1:8", "deviation", "lines lw 1.5 lc 2"});
  return plot;
}

std::vector<std::string> WaypointCells(const v1::Waypoint& w) {
  return {std::to_string(w.index()),
          absl::StrCat(FormatNumber(w.target().x()), ", ", FormatNumber(w.target().y()), ", ",
                       FormatNumber(w.target().z())),
          FormatNumber(w.position_error_m()),
          FormatNumber(w.kinetic_energy()),
          FormatNumber(w.max_torque_ratio()),
          FormatNumber(w.fitness()),
          std::to_string(w.generations()),
          w.within_tolerance() ? "yes" : "no"};
}

}  // namespace

absl::StatusOr<std::vector<uint32_t>> ChoosePoints(const std::vector<uint32_t>& requested,
                                                   uint32_t points) {
  if (requested.empty()) {
    if (points <= 1) return std::vector<uint32_t>(points, 1);
    return std::vector<uint32_t>{1, points};
  }
  for (uint32_t p : requested) {
    if (p < 1 || p > points) {
      return absl::InvalidArgumentError(
          absl::StrCat("--points: point ", p, " is outside the path's points 1..", points));
    }
  }
  return requested;
}

absl::StatusOr<PathReport> WritePathData(const v1::GetPathResponse& path,
                                         const std::vector<uint32_t>& points,
                                         const std::string& dir) {
  std::map<uint32_t, std::vector<std::vector<double>>> history;
  for (const v1::PathPointGeneration& g : path.history()) {
    history[g.point()].push_back({static_cast<double>(g.generation()), g.best(), g.mean(),
                                  static_cast<double>(g.evaluations())});
  }
  for (uint32_t p : points) {
    const std::string dat = DatTable({absl::StrCat("GA of path point ", p, " (GetPath history)")},
                                     {"generation", "best", "mean", "evaluations"}, history[p]);
    if (absl::Status s = WriteTextFile(dir, PointDat(p), dat); !s.ok()) return s;
  }
  if (absl::Status s = WriteTextFile(dir, kPathDat, PathDat(path)); !s.ok()) return s;
  const bool tracked = path.track_size() > 0;
  if (absl::Status s = WriteTextFile(dir, kTrackDat, TrackDat(path)); !s.ok()) return s;

  const v1::PathSummary& sum = path.summary();
  PathReport report;
  // A point without stored generations (not planned yet) has nothing to draw.
  std::vector<uint32_t> drawn;
  for (uint32_t p : points) {
    if (!history[p].empty()) drawn.push_back(p);
  }
  Section convergence{"GA path planning: convergence (Fig. 20)",
                      absl::StrCat("The inverse-kinematics GA of points ",
                                   absl::StrJoin(points, ", "), " of ", sum.points(), "."),
                      {}};
  if (drawn.size() < points.size()) {
    absl::StrAppend(&convergence.text, " No GA history for ", points.size() - drawn.size(),
                    " of them (not planned yet).");
  }
  if (!drawn.empty()) convergence.plots.push_back(ConvergencePlot(drawn));
  report.sections.push_back(std::move(convergence));
  Section tracking{"Path tracking (Fig. 21)",
                   tracked ? absl::StrCat("Maximum deviation ", FormatNumber(sum.max_deviation_m()),
                                          " m, RMS ", FormatNumber(sum.rms_deviation_m()), " m.")
                           : "The job has not run its tracking simulation: the desired path only.",
                   {PathPlot("3d", tracked), PathPlot("yz", tracked), PathPlot("xy", tracked)}};
  if (tracked) tracking.plots.push_back(DeviationPlot());
  report.sections.push_back(std::move(tracking));

  report.tables.push_back(
      {"Path summary",
       {"points", "planned", "outside tolerance", "max position error (m)",
        "RMS position error (m)", "planning time (s)", "tracked", "max deviation (m)",
        "RMS deviation (m)"},
       {{std::to_string(sum.points()), std::to_string(sum.planned()),
         std::to_string(sum.outside_tolerance()), FormatNumber(sum.max_position_error_m()),
         FormatNumber(sum.rms_position_error_m()), FormatNumber(sum.planning_time_s()),
         sum.tracked() ? "yes" : "no", FormatNumber(sum.max_deviation_m()),
         FormatNumber(sum.rms_deviation_m())}}});
  Table waypoints{"Waypoints of the chosen points",
                  {"point", "target x, y, z (m)", "position error (m)", "KE (J)", "max |τ|/τmax",
                   "fitness", "generations", "within tolerance"},
                  {}};
  for (const v1::Waypoint& w : path.waypoints()) {
    for (uint32_t p : points) {
      if (w.index() == p) waypoints.rows.push_back(WaypointCells(w));
    }
  }
  report.tables.push_back(std::move(waypoints));
  return report;
}

}  // namespace pumatune::cli::report
