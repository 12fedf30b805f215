// With the build option PUMATUNE_CHECK_NO_MALLOC (EIGEN_RUNTIME_NO_MALLOC), a scope in which any
// Eigen heap allocation asserts, as Pinocchio checks its algorithms; otherwise nothing.
#pragma once

#include <Eigen/Core>

namespace pumatune::sim {

#ifdef EIGEN_RUNTIME_NO_MALLOC
class NoMallocScope {
 public:
  NoMallocScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
};
#else
class NoMallocScope {};
#endif

}  // namespace pumatune::sim
