// The paper's figures of MRAC tuning (§V, Figs. 4–19) as plots of the report's .dat files.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "client/report/plot.h"
#include "client/report/resimulation.h"
#include "pumatune/v1/coordinator.pb.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/scenario.h"

namespace pumatune::cli::report {

// One re-simulation of the best gains, written as ID.dat (RunDat).
struct Run {
  std::string id;      // file stem, e.g. "step_unlimited"
  std::string label;   // e.g. "step, unlimited actuators, 5 s"
  std::string source;  // where it was simulated
  sim::Scenario scenario;
  Trace trace;
  robot::Vector6 tau_max =
      robot::Vector6::Zero();  // the model's Table 4 limits, N·m, drawn on torque plots

  std::string dat() const { return id + ".dat"; }
};

// "diverged at t = 0.25 s", or "stopped (stiff) at t = ...", for a run that stopped early.
std::string StopText(const sim::Diagnostics& d);

// ID.dat, every sample: t (s), theta_d1..6 (rad), xm1..6 (rad), q1..6 (rad), eps1..6 =
// theta_d − q (the tracking error, paper eq. 10, rad), em1..6 = xm − q (the model-following
// error, rad), tau_cmd1..6 (N·m), tau1..6 (applied, N·m).
std::string RunDat(const Run& run, sim::FitnessReference reference);

// Fig. 4 (paper §V "optimization fitness function per each generation"): best and mean J per
// generation, one pair of lines per island, from GetGenerations. Its data goes to FitnessDat.
Plot FitnessPlot(const v1::GetGenerationsResponse& generations);
std::string FitnessDat(const v1::GetGenerationsResponse& generations);

// The tracking error ε = θd − q (paper eq. 10) of joints first..first+2 (0-based `first`): Figs.
// 5–6 (step), 12–13 (sinusoid), 16–17 (disturbance). `figure` is e.g. "Fig. 5". With
// `zoom`, only [t0, t1] s.
Plot ErrorPlot(const Run& run, const std::string& figure, int first,
               std::optional<std::pair<double, double>> zoom = std::nullopt);
// The same joints' model-following error e = xm − q: what J integrates unless the job measures
// against θd (`reference`).
Plot ModelErrorPlot(const Run& run, const std::string& figure, int first,
                    sim::FitnessReference reference);

// The torques applied to joints first..first+2: Figs. 7–8 (step, unlimited), 9–10 (step,
// Table 4 limits), 14–15 (sinusoid), 18–19 (disturbance). Table 4's ±τmax are drawn; when a
// peak exceeds kTorqueRange × the largest τmax shown, the axis is clipped there and each clipped
// peak is named. With `zoom`, only [t0, t1] s.
inline constexpr double kTorqueRange = 3;
Plot TorquePlot(const Run& run, const std::string& figure, int first,
                std::optional<std::pair<double, double>> zoom = std::nullopt);

// Fig. 11: the desired signal theta_d of the sinusoid, joints 1–6, each offset by kDesiredOffset ×
// its index so that six equal curves stay apart.
inline constexpr double kDesiredOffset = 1.25;  // rad
Plot DesiredPlot(const Run& run, const std::string& figure);

// The response q of joints 1–6 to the disturbance, with theta_d and the load interval shaded
// (the paper shows only the errors and torques of Figs. 16–19; this is their context).
Plot ResponsePlot(const Run& run, const std::string& figure);

}  // namespace pumatune::cli::report
