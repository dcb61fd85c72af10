// Validations that take long: label "slow", outside the default test run (ctest -L slow).
#include "long_run_check.hpp"

using namespace shallowbox::edmd;

TEST(ShallowBoxSlow, ImpactPhaseStaysExactOverAMillionPeriods) { long_run::expect_phase_exact_after(1000000); }
