#include "shallowbox/maps/soft_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shallowbox/maps/periodic_orbit.hpp"

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {
SingleGrainModel s2_heavy() {
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  return single_grain_model(s, s.species_index("heavy"), true);
}
double hard_energy(const SingleGrainModel& m) {
  for (const auto& o : find_periodic_orbits(m, 1, {}, {"bt"}))
    if (o.stable()) return o.vertical_energy;
  return std::nan("");
}
}  // namespace

TEST(SoftContact, ConvergesToTheHardSphereFixedPointAtFirstOrderInTheContactTime) {
  // Odeint's pattern: each stiffness x4 halves t_c; the error must halve with it.
  const SingleGrainModel m = s2_heavy();
  const double hard = hard_energy(m);
  ASSERT_TRUE(std::isfinite(hard));
  SoftContactOptions o;
  o.transient_periods = 60;
  o.average_periods = 10;
  std::vector<double> error;
  for (double K : {1e4, 4e4, 1.6e5, 6.4e5}) {
    o.stiffness = K;
    const SoftContactResult r = soft_contact_energy(m, o);
    ASSERT_TRUE(r.ok) << r.message;
    error.push_back(std::abs(r.vertical_energy - hard));
  }
  for (std::size_t k = 0; k + 1 < error.size(); ++k) {
    const double order = std::log2(error[k] / error[k + 1]);
    EXPECT_NEAR(order, 1.0, 0.3) << "K step " << k << ": errors " << error[k] << " -> " << error[k + 1];
  }
  EXPECT_LT(error.back() / hard, 2e-2);
}

TEST(SoftContact, CvodeAndOdeintIntegrateTheSameOrbit) {
  const SingleGrainModel m = s2_heavy();
  SoftContactOptions o;
  o.stiffness = 1e5;
  o.transient_periods = 40;
  o.average_periods = 10;
  const SoftContactResult a = soft_contact_energy(m, o);
  o.integrator = SoftIntegrator::odeint;
  const SoftContactResult b = soft_contact_energy(m, o);
  ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
  EXPECT_NEAR(a.vertical_energy / b.vertical_energy, 1.0, 1e-6);
  EXPECT_GT(a.rhs_evaluations, 0);
  EXPECT_GT(b.rhs_evaluations, 0);
}

TEST(SoftContact, BadOptionsAreAResultNotACrash) {
  SoftContactOptions o;
  o.stiffness = -1;
  const SoftContactResult r = soft_contact_energy(s2_heavy(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.message.empty());
}
