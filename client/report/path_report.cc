#include "client/report/path_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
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

// fig21_track.dat: t (s), desired x y z, actual x y z, the deviation from the polyline and the
// same-time deviation |actual − desired| (m).
std::string TrackDat(const v1::GetPathResponse& path) {
  std::vector<std::vector<double>> rows;
  for (const v1::TrackedSample& s : path.track()) {
    std::vector<double>& row = rows.emplace_back(1, s.t());
    for (double v : Xyz(s.desired())) row.push_back(v);
    for (double v : Xyz(s.actual())) row.push_back(v);
    row.push_back(s.deviation_m());
    row.push_back(std::hypot(s.actual().x() - s.desired().x(), s.actual().y() - s.desired().y(),
                             s.actual().z() - s.desired().z()));
  }
  return DatTable(
      {"The tracking simulation of the path job (GetPath): flange at theta_d(t) and "
       "at q(t), m; deviation: to the nearest point of the polyline p_0..p_N; same_time: from "
       "the desired point at the same time"},
      {"t", "desired_x", "desired_y", "desired_z", "actual_x", "actual_y", "actual_z", "deviation",
       "same_time"},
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

// Where the desired and tracked paths lie, m, per axis x, y, z.
struct Extent {
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void Add(const v1::Point3& p) {
    const std::vector<double> v = Xyz(p);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  }
};

Extent ExtentOf(const v1::GetPathResponse& path) {
  Extent e;
  e.Add(path.start().reached());
  for (const v1::Waypoint& w : path.waypoints()) {
    e.Add(w.target());
    e.Add(w.reached());
  }
  for (const v1::TrackedSample& s : path.track()) {
    e.Add(s.desired());
    e.Add(s.actual());
  }
  return e;
}

// The 1-2-5 step of at least `span` / 6: tick spacing, mm.
double NiceStep(double span) {
  const double raw = std::max(span, 1e-3) / 6;
  const double decade = std::pow(10, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10 * decade;
}

// Fig. 21 (paper: "path tracking of the robot"), in 3-D or projected on two axes, in mm and at
// equal scales. Every axis spans the same length (the largest extent, plus a margin) around the
// data's centre, so that a path that is flat along one axis is not a sliver, and every axis has
// the same tick spacing.
Plot PathPlot(const std::string& view, bool tracked, const Extent& extent) {
  Plot plot;
  plot.name = absl::StrCat("fig21_path_", view);
  plot.caption =
      "The desired flange path (the waypoints p_k) and the flange path of the MRAC "
      "closed loop driven through the GA's joint waypoints; axes in mm at equal scales.";
  std::vector<int> axes;  // 0 x, 1 y, 2 z
  if (view == "3d") {
    plot.title = "Fig. 21: desired and tracked flange path (3-D)";
    plot.three_d = true;
    plot.commands.push_back("set view equal xyz");
    axes = {0, 1, 2};
  } else {
    plot.title = absl::StrCat("Fig. 21: desired and tracked flange path (",
                              view == "yz" ? "y-z" : "x-y", " projection)");
    plot.equal_axes = true;
    axes = view == "yz" ? std::vector<int>{1, 2} : std::vector<int>{0, 1};
  }
  constexpr const char* kAxisName[] = {"x", "y", "z"};
  constexpr const char* kGnuplotAxis[] = {"x", "y", "z"};
  double span = 0;
  for (int a : axes) span = std::max(span, 1e3 * (extent.hi[a] - extent.lo[a]));
  const double half = 0.55 * std::max(span, 1.0);  // mm
  const double step = NiceStep(2 * half);
  std::string path_cols, track_cols;
  for (size_t i = 0; i < axes.size(); ++i) {
    const int a = axes[i];
    const double centre = 1e3 * (extent.lo[a] + extent.hi[a]) / 2;
    plot.commands.push_back(
        absl::StrFormat("set %srange [%.6g:%.6g]", kGnuplotAxis[i], centre - half, centre + half));
    plot.commands.push_back(absl::StrFormat("set %stics %.6g", kGnuplotAxis[i], step));
    const std::string label = absl::StrCat(kAxisName[a], " (mm)");
    (i == 0 ? plot.xlabel : i == 1 ? plot.ylabel : plot.zlabel) = label;
    absl::StrAppend(&path_cols, i == 0 ? "" : ":", "($", 2 + a, "*1e3)");
    absl::StrAppend(&track_cols, i == 0 ? "" : ":", "($", 5 + a, "*1e3)");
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
  plot.caption =
      "Distance of the flange at q(t) from the desired point at the same time (which also counts "
      "lagging along the path) and from the nearest point of the desired polyline p_0..p_N "
      "(which counts only leaving it).";
  plot.xlabel = "time t (s)";
  plot.ylabel = "deviation (mm)";
  plot.commands.push_back("set yrange [0:*]");  // a distance, from 0 up
  plot.series.push_back(
      {kTrackDat, "1:($9*1e3)", "from the desired point at the same time", "lines lw 1.5 lc 1"});
  plot.series.push_back(
      {kTrackDat, "1:($8*1e3)", "from the nearest point of the path", "lines lw 1.5 lc 2"});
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
  const Extent extent = ExtentOf(path);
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
                   {PathPlot("3d", tracked, extent), PathPlot("yz", tracked, extent),
                    PathPlot("xy", tracked, extent)}};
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
