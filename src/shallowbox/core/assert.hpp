#pragma once
// SB_ASSERT: internal invariants.  Checked when SHALLOWBOX_CHECKS is defined (every build
// type but Release, so the Sanitize test build checks them); compiled out otherwise.
// A failed invariant is a bug in shallowbox, not bad input: bad input is reported with
// SceneError or a status, never with SB_ASSERT.

#ifdef SHALLOWBOX_CHECKS
#include <cstdio>
#include <cstdlib>
#define SB_ASSERT(cond, what)                                                          \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      std::fprintf(stderr, "%s:%d: shallowbox internal invariant failed: %s (%s)\n",   \
                   __FILE__, __LINE__, #cond, what);                                   \
      std::abort();                                                                    \
    }                                                                                  \
  } while (false)
#else
#define SB_ASSERT(cond, what) \
  do {                        \
  } while (false)
#endif
