#include "client/report/mrac_figures.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pumatune::cli::report {
namespace {

// 1-based columns of RunDat.
constexpr int kDatT = 1, kDatThetaD = 2, kDatQ = 14, kDatE = 20, kDatTau = 32;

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

std::string RunDat(const Run& run, sim::FitnessReference reference) {
  std::vector<std::string> columns = {"t"};
  for (const char* name : {"theta_d", "xm", "q", "e", "tau_cmd", "tau"}) {
    for (int i = 1; i <= 6; ++i) columns.push_back(absl::StrCat(name, i));
  }
  const int ref = reference == sim::FitnessReference::kDesired ? kThetaD : kXm;
  std::vector<std::vector<double>> rows;
  for (const std::vector<double>& r : run.trace.rows) {
    std::vector<double>& out = rows.emplace_back(r.begin(), r.begin() + kQd);  // t, θd, xm, q
    for (int i = 0; i < 6; ++i) out.push_back(r[ref + i] - r[kQ + i]);
    out.insert(out.end(), r.begin() + kTauCmd, r.begin() + kTau + 6);
  }
  return DatTable({absl::StrCat(run.label, "; ", run.source),
                   absl::StrCat("units: s, rad, N·m; e = ", ReferenceName(reference),
                                " − q; every sample, dt = ", run.scenario.dt, " s")},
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
               sim::FitnessReference reference) {
  Plot plot = JointsPlot(
      run, absl::StrCat(Stem(figure), "_", run.id, "_error_j", first + 1, first + 3),
      absl::StrCat(figure, ": tracking error, ", Joints(first), " (", run.scenario.name, ")"),
      absl::StrCat("error e = ", ReferenceName(reference), " − q (rad)"), "e", kDatE, first, 3);
  plot.caption = absl::StrCat("Tracking error of ", Joints(first), ", ", run.label, ".");
  return plot;
}

Plot TorquePlot(const Run& run, const std::string& figure, int first) {
  Plot plot =
      JointsPlot(run, absl::StrCat(Stem(figure), "_", run.id, "_torque_j", first + 1, first + 3),
                 absl::StrCat(figure, ": control torque, ", Joints(first), " (", run.scenario.name,
                              ", ", sim::ActuatorModeName(run.scenario.actuators.mode), ")"),
                 "applied torque τ (N·m)", "τ", kDatTau, first, 3);
  plot.caption = absl::StrCat("Torque applied to ", Joints(first), " (after saturation, if any), ",
                              run.label, ".");
  return plot;
}

Plot DesiredPlot(const Run& run, const std::string& figure) {
  Plot plot =
      JointsPlot(run, absl::StrCat(Stem(figure), "_", run.id, "_desired"),
                 absl::StrCat(figure, ": desired signal θd, joints 1–6 (", run.scenario.name, ")"),
                 "desired joint angle θd (rad)", "θd", kDatThetaD, 0, 6);
  plot.caption = absl::StrCat("The desired trajectory of ", run.label, ".");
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
  for (size_t k = 0; k < run.scenario.disturbances.size(); ++k) {
    const sim::Disturbance& d = run.scenario.disturbances[k];
    plot.commands.push_back(absl::StrFormat(
        "set object %d rect from %.17g, graph 0 to %.17g, graph 1 behind fc rgb '#dddddd' "
        "fs solid noborder",
        k + 1, d.t_start, d.t_end));
  }
  plot.caption = absl::StrCat("Joint angles q (solid) and θd (dashed) of ", run.label,
                              "; the load acts during the shaded interval.");
  return plot;
}

}  // namespace pumatune::cli::report
