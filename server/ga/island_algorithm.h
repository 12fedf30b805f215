// An island's algorithm as an object, as pagmo's algorithms are: the engine (engine.h) creates
// every island's generation 0 (uniform or given rows) and scores and migrates all islands alike;
// what an island samples next, what it learns from the scores, which results it builds on and
// what it remembers between generations are its algorithm's. island_algorithms.h lists them.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "server/ga/options.h"
#include "server/ga/population/algorithm_state.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// A generation's population of one island: slots [first_new, end_new) are new and unscored,
// the others keep their scores.
struct IslandOffspring {
  IslandState island;
  int first_new = 0;
  int end_new = 0;
};

// An algorithm keeps the problem and options it was made with (island_algorithms.h), as pagmo's
// keep their parameters.
class IslandAlgorithm {
 public:
  IslandAlgorithm(std::shared_ptr<const Problem> problem, std::shared_ptr<const Options> options)
      : problem_(std::move(problem)), options_(std::move(options)) {}
  virtual ~IslandAlgorithm() = default;

  // Generation `generation` >= 1 of island `island` from `cur`, the island as committed after
  // generation - 1. A pure function of (seed, island, generation, cur).
  virtual IslandOffspring Next(const IslandState& cur, int island, int generation) const = 0;
  // Under VerifyPolicy::kElites, the slots of the island as scored (before Scored and
  // migration) whose results what follows builds on (trusted_slots.h).
  virtual std::vector<int> Trusted(const IslandState& scored, int island, int generation) const = 0;
  // Told the scores of generation `generation` (0 included), before migration.
  virtual void Scored(IslandState& /*scored*/) const {}
  // After migration: learns from the island as it will be committed.
  virtual void Migrated(IslandState& /*island*/, int /*island_index*/, int /*generation*/) const {}
  // Whether migration takes the island's best and worst by slot (slot 0 best) rather than by
  // score (migration.h).
  virtual bool ranked() const { return false; }
  // For a resumed state: OK if `island` has the state this algorithm keeps, else the error, which
  // names the island as "island K". By default an algorithm keeps none.
  virtual absl::Status CheckState(const IslandState& island, int island_index) const;
  // How many individuals the island holds as committed after `generation`; requires
  // CheckState's OK. By default N (Options::population_size).
  virtual int Size(const IslandState& /*island*/, int /*generation*/) const {
    return options_->population_size;
  }

 protected:
  std::shared_ptr<const Problem> problem_;
  std::shared_ptr<const Options> options_;
};

}  // namespace pumatune::ga
