#include "worker/sim/portable_libm.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace pumatune::sim {

void UsePortableLibm(char** argv) {
  const char* current = std::getenv("GLIBC_TUNABLES");
  if (current != nullptr && std::strstr(current, kPortableLibmTunable) != nullptr) return;
  // First, ahead of the tunables already set, which are kept.
  std::string value = kPortableLibmTunable;
  if (current != nullptr && *current != '\0') value = value + ":" + current;
  setenv("GLIBC_TUNABLES", value.c_str(), 1);
  execv("/proc/self/exe", argv);
  std::fprintf(stderr,
               "warning: cannot re-execute with GLIBC_TUNABLES=%s (%s); libm results may "
               "differ from other machines' in the last bit\n",
               value.c_str(), std::strerror(errno));
}

}  // namespace pumatune::sim
