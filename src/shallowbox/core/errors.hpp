#pragma once
// The one error type of the libraries for input that cannot be used: a scene value, an
// option of a request, a file's contents.  Its message names what was wrong (file, key,
// value, what was expected); the executable reports it with exit status 2 in one place.
// SceneError (every problem of a scene file at once) and edmd::CheckpointError are kinds
// of it.  Not for broken internal invariants (SB_ASSERT, core/assert.hpp) nor for
// numerical non-convergence (a status in the algorithm's result).
#include <stdexcept>

namespace shallowbox {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace shallowbox
