// The MRAC figures' data and scripts (issue 16): a 60 Hz oscillation survives into the .dat at
// full rate, the tracking error is θd − q, torque plots carry Table 4's limits and clip their
// kicks with the peaks named, and a run that diverged says where.
#include "client/report/mrac_figures.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"

namespace pumatune::cli::report {
namespace {

using FigureRun = Run;  // gtest's Test::Run hides the name inside TEST bodies

constexpr double kDt = 1e-3;  // s, the scenarios' sample period

// A run of `seconds` at kDt whose joint-1 position is q1(t), with θd = xm = 0, and whose
// applied τ1 is tau1(t).
template <typename Q, typename Tau>
FigureRun SyntheticRun(double seconds, Q q1, Tau tau1) {
  FigureRun run;
  run.id = "synthetic";
  run.label = "synthetic";
  run.scenario.name = "step";
  run.scenario.dt = kDt;
  run.tau_max << 97.6, 186.4, 89.4, 24.2, 20.1, 21.3;
  for (int k = 0; k * kDt <= seconds + 1e-12; ++k) {
    std::vector<double> row(kTau + 6, 0.0);
    const double t = k * kDt;
    row[kT] = t;
    row[kQ] = q1(t);
    row[kTauCmd] = row[kTau] = tau1(t);
    run.trace.rows.push_back(row);
  }
  return run;
}

// Column `c` (0-based) of a .dat's data lines.
std::vector<double> Column(const std::string& dat, int c) {
  std::vector<double> values;
  std::istringstream in(dat);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = absl::StrSplit(line, ' ');
    values.push_back(std::stod(fields[c]));
  }
  return values;
}

TEST(MracFigures, ASixtyHertzOscillationIsKeptAtFullRate) {
  // ε1 = θd1 − q1 = 0.01 sin(2π 60 t): 120 sign changes a second. One sample in 10 (100 Hz)
  // would alias it to 40 Hz, 80 sign changes, and cut its peaks.
  const FigureRun run = SyntheticRun(
      1.0, [](double t) { return -0.01 * std::sin(2 * std::numbers::pi * 60 * t + 0.1); },
      [](double) { return 0.0; });
  const std::vector<double> eps1 = Column(RunDat(run, sim::FitnessReference::kReferenceModel), 19);
  ASSERT_EQ(eps1.size(), run.trace.rows.size());
  int changes = 0;
  double peak = 0;
  for (size_t k = 1; k < eps1.size(); ++k) {
    if ((eps1[k] > 0) != (eps1[k - 1] > 0)) ++changes;
    peak = std::max(peak, std::abs(eps1[k]));
  }
  EXPECT_NEAR(changes, 120, 1);
  EXPECT_GT(peak, 0.0099);
}

TEST(MracFigures, TheTrackingErrorIsThetaDMinusQAndTheModelErrorXmMinusQ) {
  FigureRun run = SyntheticRun(
      0.01, [](double) { return 0.2; }, [](double) { return 0.0; });
  for (std::vector<double>& row : run.trace.rows) {
    row[kThetaD] = 0.5;
    row[kXm] = 0.4;
  }
  const std::string dat = RunDat(run, sim::FitnessReference::kReferenceModel);
  EXPECT_DOUBLE_EQ(Column(dat, 19)[0], 0.5 - 0.2);  // eps1
  EXPECT_DOUBLE_EQ(Column(dat, 25)[0], 0.4 - 0.2);  // em1
  const std::string eps = GnuplotScript(ErrorPlot(run, "Fig. 5", 0));
  EXPECT_TRUE(absl::StrContains(eps, "using 1:20 ")) << eps;
  EXPECT_TRUE(absl::StrContains(eps, "tracking error ε = θd − q")) << eps;
  const std::string em =
      GnuplotScript(ModelErrorPlot(run, "Fig. 5", 0, sim::FitnessReference::kReferenceModel));
  EXPECT_TRUE(absl::StrContains(em, "using 1:26 ")) << em;
  EXPECT_TRUE(absl::StrContains(em, "model-following error e = xm − q")) << em;
}

TEST(MracFigures, TorquePlotsDrawTheLimitsAndClipKicksNamingThePeaks) {
  // A 1265 N·m kick at t = 0 on joint 1, then 10 N·m.
  const FigureRun kicked = SyntheticRun(
      1.0, [](double) { return 0.0; }, [](double t) { return t < kDt / 2 ? 1265.0 : 10.0; });
  const std::string script = GnuplotScript(TorquePlot(kicked, "Fig. 7", 0));
  EXPECT_TRUE(absl::StrContains(script,
                                "first 97.599999999999994 to graph 1, first "
                                "97.599999999999994 nohead dt 2"))
      << script;
  EXPECT_TRUE(absl::StrContains(script, "first -186.40000000000001")) << script;
  EXPECT_TRUE(absl::StrContains(script, "±τmax1 = 97.6 N·m")) << script;
  const double range = kTorqueRange * 186.4;
  EXPECT_TRUE(absl::StrContains(script, absl::StrFormat("set yrange [%.17g:%.17g]", -range, range)))
      << script;
  EXPECT_TRUE(absl::StrContains(script, "τ1 peaks at 1265 N·m (13 × τmax) at t = 0 s, off scale"))
      << script;
  // The zoom of the first 0.5 s.
  const Plot zoom = TorquePlot(kicked, "Fig. 7", 0, std::make_pair(0.0, 0.5));
  EXPECT_TRUE(absl::EndsWith(zoom.name, "_zoom")) << zoom.name;
  EXPECT_TRUE(absl::StrContains(GnuplotScript(zoom), "set xrange [0:0.5]"));

  // Torques within the range keep gnuplot's own.
  const FigureRun calm = SyntheticRun(
      1.0, [](double) { return 0.0; }, [](double) { return 50.0; });
  const std::string calm_script = GnuplotScript(TorquePlot(calm, "Fig. 7", 0));
  EXPECT_FALSE(absl::StrContains(calm_script, "set yrange")) << calm_script;
  EXPECT_FALSE(absl::StrContains(calm_script, "off scale")) << calm_script;
}

TEST(MracFigures, ARunThatDivergedIsMarkedWhereItStopped) {
  FigureRun run = SyntheticRun(
      0.25, [](double t) { return t; }, [](double) { return 0.0; });
  run.trace.diagnostics.diverged = true;
  run.trace.diagnostics.t_stop = 0.25;
  const Plot plot = ErrorPlot(run, "Fig. 5", 0);
  EXPECT_TRUE(absl::StrContains(GnuplotScript(plot), "diverged at t = 0.25 s"));
  EXPECT_TRUE(absl::StrContains(plot.caption, "diverged at t = 0.25 s and is drawn up to there"));
}

TEST(MracFigures, AZoomAfterARunStoppedShowsWhereItStoppedWithItsPeaks) {
  FigureRun run = SyntheticRun(
      1.0, [](double) { return 0.0; }, [](double t) { return t < 0.5 ? 10.0 : 5000.0; });
  run.trace.diagnostics.diverged = true;
  run.trace.diagnostics.t_stop = 1.0;
  const Plot zoom = TorquePlot(run, "Fig. 18", 0, std::make_pair(2.5, 3.7));
  const std::string script = GnuplotScript(zoom);
  EXPECT_TRUE(absl::StrContains(script, "set xrange [0:1]")) << script;
  EXPECT_TRUE(absl::StrContains(script, "τ1 peaks at 5000 N·m")) << script;
  EXPECT_TRUE(absl::StrContains(zoom.title, "0–1 s")) << zoom.title;
}

TEST(MracFigures, TheDisturbanceIsShaded) {
  FigureRun run = SyntheticRun(
      3.0, [](double) { return 0.0; }, [](double) { return 0.0; });
  run.scenario.disturbances.push_back({});
  run.scenario.disturbances[0].t_start = 2.6;
  run.scenario.disturbances[0].t_end = 2.7;
  const std::string script = GnuplotScript(ErrorPlot(run, "Fig. 16", 0, std::make_pair(2.5, 3.7)));
  EXPECT_TRUE(absl::StrContains(script,
                                "set object 1 rect from 2.6000000000000001, graph 0 to "
                                "2.7000000000000002, graph 1 behind"))
      << script;
  EXPECT_TRUE(absl::StrContains(script, "set xrange [2.5:3.7000000000000002]")) << script;
}

}  // namespace
}  // namespace pumatune::cli::report
