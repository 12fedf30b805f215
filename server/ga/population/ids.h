#pragma once

#include <cstdint>

namespace pumatune::ga {

// An individual's id packs where it was born: island (16 bits), generation (24 bits) and slot
// index in that island's population (24 bits). Elites and migrants keep their id.
inline constexpr int kMaxIslands = (1 << 16) - 1;
inline constexpr int kMaxGenerations = (1 << 24) - 1;
inline constexpr int kMaxPopulation = (1 << 24) - 1;

struct BirthPlace {
  int island = 0;
  int generation = 0;
  int index = 0;
};

constexpr uint64_t MakeId(int island, int generation, int index) {
  return (static_cast<uint64_t>(island) << 48) | (static_cast<uint64_t>(generation) << 24) |
         static_cast<uint64_t>(index);
}

constexpr BirthPlace ParseId(uint64_t id) {
  return {static_cast<int>(id >> 48), static_cast<int>((id >> 24) & 0xFFFFFF),
          static_cast<int>(id & 0xFFFFFF)};
}

}  // namespace pumatune::ga
