#include "client/report/mrac_figures.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pumatune::cli::report {
namespace {

// 1-based columns of RunDat.
constexpr int kDatT = 1, kDatThetaD = 2, kDatQ = 14, kDatEps = 20, kDatEm = 26, kDatTau = 38;

std::string Joints(int first) { return absl::StrCat("joints ", first + 1, "–", first + 3); }

// "Fig. 5" -> "fig05", "Figs. 16–19" -> "fig16"; a label without a number (a job's own
// scenario) -> "job".
std::string Stem(const std::string& figure) {
  const size_t start = figure.find(' ') + 1;
  const size_t end = figure.find_first_not_of("0123456789", start);
  int number = 0;
  if (absl::SimpleAtoi(figure.substr(start, end - start), &number)) {
    return absl::StrFormat("fig%02d", number);
  }
  return "job";
}

// One line per joint first..first+count-1, from column base + joint of the run's data.
Plot JointsPlot(const Run& run, const std::string& name, const std::string& title,
                const std::string& ylabel, const std::string& symbol, int base, int first,
                int count) {
  Plot plot;
  plot.name = name;
  plot.title = title;
  plot.xlabel = "time t (s)";
  plot.ylabel = ylabel;
  for (int j = first; j < first + count; ++j) {
    plot.series.push_back({run.dat(), absl::StrCat(kDatT, ":", base + j),
                           absl::StrCat(symbol, j + 1), absl::StrCat("lines lw 1.5 lc ", j + 1)});
  }
  return plot;
}

std::string ReferenceName(sim::FitnessReference reference) {
  return reference == sim::FitnessReference::kDesired ? "θd" : "xm";
}

// The window a zoom shows: `zoom`, or for a run that stopped before it, the same width up to
// where it stopped (an empty window would leave gnuplot nothing to draw).
std::optional<std::pair<double, double>> EffectiveZoom(
    const Run& run, std::optional<std::pair<double, double>> zoom) {
  const sim::Diagnostics& d = run.trace.diagnostics;
  if (zoom && (d.diverged || d.stiff) && d.t_stop <= zoom->first) {
    const double width = zoom->second - zoom->first;
    return std::make_pair(std::max(0.0, d.t_stop - width), d.t_stop);
  }
  return zoom;
}

// Marks, on every figure of a run, what the reader must not miss: the load's interval shaded, a
// run that stopped early named where it stopped, and the zoom's range (from EffectiveZoom).
void Annotate(const Run& run, std::optional<std::pair<double, double>> zoom, Plot& plot) {
  for (size_t k = 0; k < run.scenario.disturbances.size(); ++k) {
    const sim::Disturbance& d = run.scenario.disturbances[k];
    plot.commands.push_back(absl::StrFormat(
        "set object %d rect from %.17g, graph 0 to %.17g, graph 1 behind fc rgb '#dddddd' "
        "fs solid noborder",
        k + 1, d.t_start, d.t_end));
  }
  const sim::Diagnostics& d = run.trace.diagnostics;
  if (d.diverged || d.stiff) {
    plot.commands.push_back(absl::StrFormat(
        "set label 1 \"%s\" at graph 0.4, graph 0.08 center tc rgb '#c00000' front", StopText(d)));
    // Up to where it stopped, and every sample marked: there may be only a few.
    if (!zoom) {
      plot.commands.push_back(
          absl::StrFormat("set xrange [0:%.17g]", std::max(d.t_stop, run.scenario.dt)));
    }
    for (Series& series : plot.series) {
      if (absl::StartsWith(series.style, "lines ")) {
        series.style.replace(0, 6, "linespoints pt 7 ps 0.6 ");
      }
    }
    plot.caption += absl::StrCat(" The run ", StopText(d), " and is drawn up to there.");
  }
  if (zoom) {
    plot.commands.push_back(absl::StrFormat("set xrange [%.17g:%.17g]", zoom->first, zoom->second));
    plot.name += "_zoom";
    plot.title += absl::StrFormat(", %g–%g s", zoom->first, zoom->second);
  }
}

// The islands' numbers, as the coordinator numbers them (from 0).
std::vector<uint32_t> Islands(const v1::GetGenerationsResponse& generations) {
  std::vector<uint32_t> islands;
  if (generations.generations().empty()) return islands;
  for (const v1::IslandStats& island : generations.generations(0).islands()) {
    islands.push_back(island.island());
  }
  return islands;
}

}  // namespace

std::string StopText(const sim::Diagnostics& d) {
  return absl::StrFormat("%s at t = %.4g s", d.diverged ? "diverged" : "stopped (stiff)", d.t_stop);
}

std::string RunDat(const Run& run, sim::FitnessReference reference) {
  std::vector<std::string> columns = {"t"};
  for (const char* name : {"theta_d", "xm", "q", "eps", "em", "tau_cmd", "tau"}) {
    for (int i = 1; i <= 6; ++i) columns.push_back(absl::StrCat(name, i));
  }
  std::vector<std::vector<double>> rows;
  for (const std::vector<double>& r : run.trace.rows) {
    std::vector<double>& out = rows.emplace_back(r.begin(), r.begin() + kQd);  // t, θd, xm, q
    for (int i = 0; i < 6; ++i) out.push_back(r[kThetaD + i] - r[kQ + i]);
    for (int i = 0; i < 6; ++i) out.push_back(r[kXm + i] - r[kQ + i]);
    out.insert(out.end(), r.begin() + kTauCmd, r.begin() + kTau + 6);
  }
  return DatTable(
      {absl::StrCat(run.label, "; ", run.source),
       absl::StrCat("units: s, rad, N·m; eps = θd − q (tracking error, eq. 10), em = "
                    "xm − q (model-following error); J integrates ",
                    ReferenceName(reference), " − q; every sample, dt = ", run.scenario.dt, " s")},
      columns, rows);
}

Plot FitnessPlot(const v1::GetGenerationsResponse& generations) {
  Plot plot;
  plot.name = "fig04_fitness";
  plot.title = "Fig. 4: fitness per generation";
  plot.caption =
      "Best and mean fitness J = sqrt(∫‖x_ref − q‖² dt) of each island's population after each "
      "generation (paper Fig. 4, \"optimization fitness function per each generation\"); "
      "generation 0 is the initial population. Logarithmic scale: a diverging individual scores "
      "about 1e6.";
  plot.xlabel = "generation";
  plot.ylabel = "fitness J (rad·√s)";
  plot.log_y = true;
  const std::vector<uint32_t> islands = Islands(generations);
  for (size_t k = 0; k < islands.size(); ++k) {
    const std::string color = absl::StrCat(" lc ", k + 1);
    plot.series.push_back({"fig04_fitness.dat", absl::StrCat("1:", 2 + 2 * k),
                           absl::StrCat("best, island ", islands[k]),
                           "linespoints lw 2 pt 7 ps 0.5" + color});
    plot.series.push_back({"fig04_fitness.dat", absl::StrCat("1:", 3 + 2 * k),
                           absl::StrCat("mean, island ", islands[k]), "lines dt 2 lw 1.5" + color});
  }
  return plot;
}

std::string FitnessDat(const v1::GetGenerationsResponse& generations) {
  std::vector<std::string> columns = {"generation"};
  for (uint32_t island : Islands(generations)) {
    columns.push_back(absl::StrCat("best_island", island));
    columns.push_back(absl::StrCat("mean_island", island));
  }
  std::vector<std::vector<double>> rows;
  for (const v1::GenerationRecord& g : generations.generations()) {
    std::vector<double>& row = rows.emplace_back(1, g.generation());
    for (const v1::IslandStats& island : g.islands()) {
      row.push_back(island.best());
      row.push_back(island.mean());
    }
  }
  return DatTable({"Fitness per generation and island (GetGenerations); J in rad·√s"}, columns,
                  rows);
}

Plot ErrorPlot(const Run& run, const std::string& figure, int first,
               std::optional<std::pair<double, double>> zoom) {
  zoom = EffectiveZoom(run, zoom);
  Plot plot =
      JointsPlot(run, absl::StrCat(Stem(figure), "_", run.id, "_error_j", first + 1, first + 3),
                 absl::StrCat(figure, ": tracking error ε = θd − q, ", Joints(first), " (",
                              run.scenario.name, ")"),
                 "tracking error ε = θd − q (rad)", "ε", kDatEps, first, 3);
  plot.caption = absl::StrCat("Tracking error ε = θd − q (paper eq. 10) of ", Joints(first), ", ",
                              run.label, ".");
  Annotate(run, zoom, plot);
  return plot;
}

Plot ModelErrorPlot(const Run& run, const std::string& figure, int first,
                    sim::FitnessReference reference) {
  Plot plot = JointsPlot(
      run, absl::StrCat(Stem(figure), "_", run.id, "_model_error_j", first + 1, first + 3),
      absl::StrCat(figure, " (second panel): model-following error e = xm − q, ", Joints(first),
                   " (", run.scenario.name, ")"),
      "model-following error e = xm − q (rad)", "e", kDatEm, first, 3);
  plot.caption =
      absl::StrCat("Model-following error e = xm − q of ", Joints(first), ", ", run.label, ": ",
                   reference == sim::FitnessReference::kDesired
                       ? "the job's J integrates ε = θd − q instead (fitness reference θd)."
                       : "the error the job's fitness J integrates.");
  Annotate(run, std::nullopt, plot);
  return plot;
}

Plot TorquePlot(const Run& run, const std::string& figure, int first,
                std::optional<std::pair<double, double>> zoom) {
  zoom = EffectiveZoom(run, zoom);
  Plot plot =
      JointsPlot(run, absl::StrCat(Stem(figure), "_", run.id, "_torque_j", first + 1, first + 3),
                 absl::StrCat(figure, ": control torque, ", Joints(first), " (", run.scenario.name,
                              ", ", sim::ActuatorModeName(run.scenario.actuators.mode), ")"),
                 "applied torque τ (N·m)", "τ", kDatTau, first, 3);
  plot.caption = absl::StrCat("Torque applied to ", Joints(first), " (after saturation, if any), ",
                              run.label, "; dashed: Table 4's ±τmax.");
  // Table 4's limits, and the range: up to kTorqueRange × the largest of them, unless the
  // torques stay within it.
  double tau_max = 0, peak = 0;
  int arrow = 1;
  for (int j = first; j < first + 3; ++j) {
    tau_max = std::max(tau_max, run.tau_max[j]);
    for (const double sign : {1.0, -1.0}) {
      plot.commands.push_back(absl::StrFormat(
          "set arrow %d from graph 0, first %.17g to graph 1, first %.17g nohead dt 2 lw 1.5 "
          "lc %d front",
          arrow++, sign * run.tau_max[j], sign * run.tau_max[j], j + 1));
    }
    // A legend entry for the dashed pair: a series with no point.
    plot.series.push_back({run.dat(), absl::StrCat(kDatT, ":(1/0)"),
                           absl::StrFormat("±τmax%d = %g N·m", j + 1, run.tau_max[j]),
                           absl::StrCat("lines dt 2 lw 1.5 lc ", j + 1)});
  }
  // The peaks' labels take the top right; the legend goes below.
  plot.commands.push_back("set key bottom right box opaque");
  int label = 10;
  const double range = kTorqueRange * tau_max;
  for (int j = first; j < first + 3; ++j) {
    double peak_j = 0, t_peak = 0;
    for (const std::vector<double>& r : run.trace.rows) {
      if (zoom && (r[kT] < zoom->first || r[kT] > zoom->second)) continue;
      if (std::abs(r[kTau + j]) > std::abs(peak_j)) {
        peak_j = r[kTau + j];
        t_peak = r[kT];
      }
    }
    peak = std::max(peak, std::abs(peak_j));
    if (tau_max > 0 && std::abs(peak_j) > range) {
      plot.commands.push_back(absl::StrFormat(
          "set label %d \"τ%d peaks at %.4g N·m (%.3g × τmax) at t = %.3g s, off scale\" at "
          "graph 0.98, graph %.2f right tc lt %d front",
          label++, j + 1, peak_j, std::abs(peak_j) / run.tau_max[j], t_peak,
          0.95 - 0.06 * (j - first), j + 1));
    }
  }
  if (tau_max > 0 && peak > range) {
    plot.commands.push_back(absl::StrFormat("set yrange [%.17g:%.17g]", -range, range));
    plot.caption += absl::StrFormat(
        " The axis is clipped at ±%g × the largest τmax shown; the clipped peaks are named.",
        kTorqueRange);
  }
  Annotate(run, zoom, plot);
  return plot;
}

Plot DesiredPlot(const Run& run, const std::string& figure) {
  Plot plot;
  plot.name = absl::StrCat(Stem(figure), "_", run.id, "_desired");
  plot.title = absl::StrCat(figure, ": desired signal θd, joints 1–6 (", run.scenario.name, ")");
  plot.xlabel = "time t (s)";
  plot.ylabel = absl::StrFormat("θd + %g rad × (joint − 1)", kDesiredOffset);
  plot.commands.push_back("set key outside right top box");
  for (int j = 0; j < 6; ++j) {
    plot.series.push_back(
        {run.dat(), absl::StrFormat("%d:($%d + %.17g)", kDatT, kDatThetaD + j, kDesiredOffset * j),
         absl::StrFormat("θd%d + %g rad", j + 1, kDesiredOffset * j),
         absl::StrCat("lines lw 1.5 lc ", j + 1)});
  }
  plot.caption = absl::StrFormat(
      "The desired trajectory of %s, each joint offset by %g rad × its index so that the six "
      "curves, equal up to q(0), stay apart.",
      run.label, kDesiredOffset);
  Annotate(run, std::nullopt, plot);
  return plot;
}

Plot ResponsePlot(const Run& run, const std::string& figure) {
  Plot plot = JointsPlot(run, absl::StrCat(Stem(figure), "_", run.id, "_response"),
                         absl::StrCat(figure, ": response q, joints 1–6 (", run.scenario.name, ")"),
                         "joint angle q (rad)", "q", kDatQ, 0, 6);
  for (int j = 0; j < 6; ++j) {
    plot.series.push_back({run.dat(), absl::StrCat(kDatT, ":", kDatThetaD + j),
                           absl::StrCat("θd", j + 1), absl::StrCat("lines dt 2 lc ", j + 1)});
  }
  plot.commands.push_back("set key outside right top box");  // twelve entries
  plot.caption = absl::StrCat("Joint angles q (solid) and θd (dashed) of ", run.label,
                              "; the load acts during the shaded interval.");
  Annotate(run, std::nullopt, plot);
  return plot;
}

}  // namespace pumatune::cli::report
