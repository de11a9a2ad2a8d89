#pragma once

// Debug checks of the kernel's documented preconditions and invariants (event-list order,
// reference counts, queue membership). On in the debug and asan presets
// (CROPLINE_DEBUG_CHECKS), compiled out in release builds, where SimulationError keeps guarding
// what a model can get wrong.
#if defined(CROPLINE_DEBUG_CHECKS)
#include <cstdio>
#include <cstdlib>
#define CROPLINE_ASSERT(condition, what)                                                          \
  do {                                                                                            \
    if (!(condition)) {                                                                           \
      std::fprintf(stderr, "%s:%d: kernel invariant broken: %s (%s)\n", __FILE__, __LINE__, what, \
                   #condition);                                                                   \
      std::abort();                                                                               \
    }                                                                                             \
  } while (false)
#else
#define CROPLINE_ASSERT(condition, what) \
  do {                                   \
  } while (false)
#endif
