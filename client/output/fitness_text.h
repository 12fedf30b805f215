// How a fitness reads. An MRAC tuning job's fitness encodes its hard requirements
// (worker/sim/tuning.h): a genome that violates them by H in total scores sim::kInfeasible ·
// (1 + H), a feasible one its objective capped at sim::kInfeasible. A raw value above
// sim::kInfeasible is therefore a penalty, not a cost, and is printed as the violation it
// encodes, "infeasible, violation 0.31"; watch, show, history, jobs, best and the report print
// fitness through this file. Other jobs' fitness (benchmarks) is a plain number.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "pumatune/v1/ga.pb.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// Whether the fitness of `spec`'s job encodes a hard violation: MRAC tuning jobs.
bool EncodesViolation(const v1::JobSpec& spec);

// The total hard violation H that an encoded `fitness` carries; nullopt for a feasible one.
std::optional<double> HardViolation(double fitness);

// "0.0123" (FormatNumber), or for an encoded infeasible fitness "infeasible, violation 0.31".
std::string FormatFitness(double fitness, bool encoded);

// An island's best, mean, worst and std as table cells. Plain numbers when `encoded` is false or
// every individual is feasible (its worst is). Otherwise the best as FormatFitness gives it, the
// worst "infeasible", the mean "infeasible" when the whole island is (its best is) and "-" when
// it mixes costs and penalties, which have no mean, and the std "-", its spread being mostly the
// penalties'. The best alone carries its violation, which keeps the table narrow.
std::array<std::string, 4> IslandCells(const v1::IslandStats& island, bool encoded);

}  // namespace pumatune::cli
