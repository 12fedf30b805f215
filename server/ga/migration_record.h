#pragma once

#include <cstdint>

namespace pumatune::ga {

// One migrant copied from island `from_island` over individual `replaced_id` of `to_island`
// at the end of `generation` (SPEC 5 Islands; pagmo's migration log as a table row).
struct Migration {
  int generation = 0;
  int from_island = 0;
  int to_island = 0;
  uint64_t individual_id = 0;
  uint64_t replaced_id = 0;

  friend bool operator==(const Migration&, const Migration&) = default;
};

}  // namespace pumatune::ga
