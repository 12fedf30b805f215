#include "server/ga/fitness_cache.h"

#include <cstring>
#include <utility>

namespace pumatune::ga {

std::string FitnessCache::Key(absl::Span<const double> genome) {
  std::string key(genome.size() * sizeof(double), '\0');
  std::memcpy(key.data(), genome.data(), key.size());
  return key;
}

const Evaluation* FitnessCache::Find(absl::Span<const double> genome) const {
  auto it = map_.find(Key(genome));
  return it == map_.end() ? nullptr : &it->second;
}

void FitnessCache::Insert(absl::Span<const double> genome, Evaluation evaluation) {
  map_.insert_or_assign(Key(genome), std::move(evaluation));
}

}  // namespace pumatune::ga
