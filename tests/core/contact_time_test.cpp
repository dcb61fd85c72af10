// The contact-time solvers against dense brute-force sampling of the gap, computed here
// independently from the raw geometry (not through PlateGap), on many random flights and
// on constructed grazing and near-double-root cases, for both waveforms.
#include "shallowbox/core/contact_time.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace shallowbox;

namespace {

enum class Plate { bottom_flat, bottom_bowl, lid };

struct Flight {
  WaveformKind kind = WaveformKind::sine;
  double A = 0.1, g = 0.0, Lz = 1.8;
  Plate plate = Plate::bottom_flat;
  double t0 = 0.0, x = 0.0, y = 0.0, z = 1.0, vx = 0.0, vy = 0.0, vz = 0.0;
  BowlShape bowl{16.5, 16.5, 6.5e-5};
};

// Distance from the grain centre to the plate's contact surface, from first principles.
double raw_gap(const Flight& f, const Waveform& w, double t) {
  const double u = t - f.t0;
  const double z = f.z + f.vz * u - 0.5 * f.g * u * u;
  const double Z = position(w, t);
  switch (f.plate) {
    case Plate::bottom_flat: return z - (Z + 0.5);
    case Plate::bottom_bowl: {
      const double dx = f.x + f.vx * u - f.bowl.centre_x, dy = f.y + f.vy * u - f.bowl.centre_y;
      return z - (Z + 0.5 + f.bowl.curvature * (dx * dx + dy * dy));
    }
    case Plate::lid: return (Z + f.Lz - 0.5) - z;
  }
  return 0.0;
}

PlateGap gap_of(const Flight& f) {
  switch (f.plate) {
    case Plate::bottom_flat: return bottom_gap(f.t0, f.z, f.vz, f.g);
    case Plate::bottom_bowl: return bottom_gap_bowl(f.t0, f.x, f.y, f.z, f.vx, f.vy, f.vz, f.g, f.bowl);
    case Plate::lid: return lid_gap(f.t0, f.z, f.vz, f.g, f.Lz);
  }
  return {};
}

struct Verdict {
  ContactResult solver;
  bool brute_found = false;
  double brute_time = 0.0;  // bisected first sampled penetration
};

// Samples the gap on a uniform grid over (t0, t_end] plus a dense grid about `focus`, and
// checks the solver's answer against it:
//  - a solver contact is a genuine touch (|gap| tiny) and never later than the first
//    sampled penetration (so it cannot have skipped a root the samples see);
//  - a solver "no contact" means no sample penetrates.
Verdict check_against_brute_force(const Flight& f, double t_end, int samples, double focus = NAN) {
  const Waveform w = make_waveform(f.kind, f.A);
  Verdict v;
  v.solver = first_plate_contact(w, gap_of(f), t_end);
  EXPECT_NE(v.solver.status, ContactStatus::iteration_limit);

  std::vector<double> ts;
  ts.reserve(samples + 4001);
  for (int k = 1; k <= samples; ++k) ts.push_back(f.t0 + (t_end - f.t0) * k / samples);
  if (std::isfinite(focus))
    for (int k = -2000; k <= 2000; ++k) {
      const double t = focus + 1e-7 * k;
      if (t > f.t0 && t <= t_end) ts.push_back(t);
    }
  std::sort(ts.begin(), ts.end());
  constexpr double penetration = -1e-12;  // below rounding of the gap
  double prev = f.t0;
  for (double t : ts) {
    if (raw_gap(f, w, t) < penetration) {
      double lo = prev, hi = t;  // gap(lo) >= penetration > gap(hi)
      for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        (raw_gap(f, w, mid) < penetration ? hi : lo) = mid;
      }
      v.brute_found = true;
      v.brute_time = hi;
      break;
    }
    prev = t;
  }

  if (v.solver.status == ContactStatus::contact) {
    const double gap = raw_gap(f, w, v.solver.time);
    EXPECT_LE(std::abs(gap), 1e-11) << "solver contact is not a touch: gap " << gap;
    if (v.brute_found) {
      EXPECT_LE(v.solver.time, v.brute_time + 1e-9) << "solver missed an earlier contact";
    }
  } else if (v.solver.status == ContactStatus::no_contact) {
    EXPECT_FALSE(v.brute_found) << "solver says no contact, samples penetrate at " << v.brute_time;
  }
  return v;
}

Flight random_flight(std::mt19937_64& rng, WaveformKind kind) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Flight f;
  f.kind = kind;
  f.A = std::pow(10.0, -3.0 + 2.7 * U(rng));  // 1e-3 .. 0.5
  f.g = U(rng) < 0.3 ? 0.0 : 1.0 / std::pow(2.0 + 38.0 * U(rng), 2);
  f.Lz = 1.01 + 0.98 * U(rng);
  const double r = U(rng);
  f.plate = r < 0.4 ? Plate::bottom_flat : r < 0.7 ? Plate::lid : Plate::bottom_bowl;
  if (U(rng) < 0.5) f.bowl.curvature = 1e-4;  // a strong bowl, to make its terms matter
  f.t0 = 2.0 * pi * U(rng);
  const Waveform w = make_waveform(kind, f.A);
  const double h = f.Lz - 1.0;
  const double Z0 = position(w, f.t0);
  f.x = 33.0 * U(rng);
  f.y = 33.0 * U(rng);
  f.vx = 2.0 * U(rng) - 1.0;
  f.vy = 2.0 * U(rng) - 1.0;
  const double dx = f.x - 16.5, dy = f.y - 16.5;
  const double floor = Z0 + 0.5 + (f.plate == Plate::bottom_bowl ? f.bowl.curvature * (dx * dx + dy * dy) : 0.0);
  const double ceiling = Z0 + f.Lz - 0.5;
  if (ceiling - floor < 1e-3) {  // a strong bowl near a wall of a thin box leaves no room
    f.x = f.y = 16.5;
    return f.z = Z0 + 0.5 * (1.0 + f.Lz), f;
  }
  f.z = floor + (ceiling - floor) * (0.001 + 0.998 * U(rng));
  f.vz = (2.0 * U(rng) - 1.0) * (0.05 + h);
  (void)h;
  return f;
}

}  // namespace

TEST(FirstPlateContact, AgreesWithBruteForceOnRandomFlightsForBothWaveforms) {
  std::mt19937_64 rng(20261213);
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    int contacts = 0, matched = 0;
    double worst = 0.0;
    for (int n = 0; n < 800; ++n) {
      const Flight f = random_flight(rng, kind);
      const Verdict v = check_against_brute_force(f, f.t0 + 4.0 * pi, 100000);
      if (v.solver.status == ContactStatus::contact) {
        ++contacts;
        if (v.brute_found) {
          const double err = std::abs(v.solver.time - v.brute_time);
          worst = std::max(worst, err);
          if (err < 1e-8) ++matched;
        }
      }
      if (::testing::Test::HasFailure()) {
        ADD_FAILURE() << "case " << n << " kind " << to_string(kind) << " A " << f.A << " g " << f.g
                      << " Lz " << f.Lz << " plate " << static_cast<int>(f.plate) << " t0 " << f.t0
                      << " z " << f.z << " vz " << f.vz;
        return;
      }
    }
    // Nearly every flight meets a plate within two periods, and the solver's time is the
    // bisected sampled one to 1e-8 (a contact the samples cannot see is a dip shallower
    // than 1e-12: allowed, and checked to be a touch above).
    EXPECT_GT(contacts, 300) << to_string(kind);
    EXPECT_GE(matched, contacts - 5) << to_string(kind);
    EXPECT_LT(worst, 1e-6) << to_string(kind);
    std::printf("%s: %d contacts, %d match brute force to 1e-8, largest difference %.3g\n",
                std::string(to_string(kind)).c_str(), contacts, matched, worst);
  }
}

// A flight built to touch the plate tangentially at t_g, missing it or cutting into it by
// d: the gap there has a local minimum of exactly d.
TEST(FirstPlateContact, FindsEveryGrazingContactAndStepsOverNearMisses) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double depths[] = {-1e-6, -1e-9, -1e-12, 1e-9, 1e-6};
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    int grazes_tested = 0;
    for (int n = 0; n < 400; ++n) {
      Flight f;
      f.kind = kind;
      f.A = 0.05 + 0.45 * U(rng);
      f.g = U(rng) < 0.3 ? 0.0 : 1.0 / std::pow(5.0 + 30.0 * U(rng), 2);
      f.Lz = 1.05 + 0.9 * U(rng);
      f.plate = U(rng) < 0.5 ? Plate::bottom_flat : Plate::lid;
      const bool bottom = f.plate == Plate::bottom_flat;
      const Waveform w = make_waveform(kind, f.A);
      // A tangency time where the gap is convex: plate decelerating harder than gravity.
      double tg = 0.0;
      for (int tries = 0; tries < 100; ++tries) {
        tg = 2.0 * pi * (1.0 + U(rng));
        const double curvature = bottom ? -f.g - acceleration(w, tg) : acceleration(w, tg) + f.g;
        const double to_switch = std::abs(std::remainder(tg, pi));
        if (curvature > 0.02 && to_switch > 0.05) break;
      }
      const double curvature = bottom ? -f.g - acceleration(w, tg) : acceleration(w, tg) + f.g;
      if (!(curvature > 0.02)) continue;
      const double d = depths[n % 5];
      const double zg = bottom ? position(w, tg) + 0.5 + d : position(w, tg) + f.Lz - 0.5 - d;
      const double vg = velocity(w, tg);
      const double delta = 0.2 + 2.5 * U(rng);
      f.t0 = tg - delta;
      f.z = zg - vg * delta - 0.5 * f.g * delta * delta;
      f.vz = vg + f.g * delta;
      const double Z0 = position(w, f.t0);
      if (!(f.z > Z0 + 0.5 + 1e-3 && f.z < Z0 + f.Lz - 0.5 - 1e-3)) continue;  // starts outside
      const Verdict v = check_against_brute_force(f, tg + 1.0, 200000, tg);
      // Only cases whose first sampled event is this graze say something about grazing.
      const bool earlier = v.brute_found && v.brute_time < tg - 1e-3;
      if (earlier) continue;
      ++grazes_tested;
      if (d < 0.0) {
        ASSERT_EQ(v.solver.status, ContactStatus::contact) << "missed a graze of depth " << d;
        EXPECT_LE(v.solver.time, tg + 1e-9);
        // The dense samples about t_g see every such dip; the solver must report it (at a
        // touch: its gap is checked in check_against_brute_force) and not after it.
        EXPECT_TRUE(v.brute_found || d > -1e-11) << "depth " << d;
      } else if (v.solver.status == ContactStatus::contact) {
        EXPECT_GT(v.solver.time, tg + 1e-9) << "reported a near miss by " << d << " as contact";
      }
    }
    EXPECT_GT(grazes_tested, 150) << to_string(kind);
  }
}

TEST(FirstPlateContact, JustReflectedGrainFindsItsNextContactNotTheCurrentOne) {
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    const Waveform w = make_waveform(kind, 0.062);
    Flight f;
    f.kind = kind;
    f.A = 0.062;
    f.Lz = 1.78;
    f.t0 = 0.4;
    // Off the bottom upwards, under a gravity strong enough to bring it back soon.
    f.plate = Plate::bottom_flat;
    f.g = 0.1;
    f.z = position(w, f.t0) + 0.5;
    f.vz = velocity(w, f.t0) + 0.3;
    // Off the lid downwards, slowly and without gravity: the lid's swing catches it again.
    Flight lid = f;
    lid.plate = Plate::lid;
    lid.g = 0.0;
    lid.t0 = 0.1;
    lid.z = position(w, lid.t0) + lid.Lz - 0.5;
    lid.vz = velocity(w, lid.t0) - 0.01;
    for (const Flight& flight : {f, lid}) {
      const Verdict v = check_against_brute_force(flight, flight.t0 + 4.0 * pi, 200000);
      ASSERT_EQ(v.solver.status, ContactStatus::contact);
      EXPECT_GT(v.solver.time, flight.t0 + 0.1);
      ASSERT_TRUE(v.brute_found);
      EXPECT_NEAR(v.solver.time, v.brute_time, 1e-8);
    }
  }
}

TEST(FirstPlateContact, GrainPressedOntoAnAcceleratingPlateIsInContactNow) {
  // At t = 3 pi/2 the sine plate is lowest and accelerates upwards at A > g: a grain
  // resting on it (same velocity) is pressed, not separating.
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    const Waveform w = make_waveform(kind, 0.1);
    const double t0 = 1.5 * pi, g = 0.01;
    const PlateGap gap = bottom_gap(t0, position(w, t0) + 0.5, velocity(w, t0), g);
    const ContactResult r = first_plate_contact(w, gap, t0 + 10.0);
    EXPECT_EQ(r.status, ContactStatus::contact);
    EXPECT_EQ(r.time, t0);
  }
}

TEST(FirstPlateContact, AGrainRoundedIntoThePlateAndSlowlySeparatingMeetsItAgainAtOnce) {
  // Found in a dense S1 run: a grain left by a collision 3.4e-13 sigma inside the bottom
  // plate (within the gap tolerance) moving up 2.5e-7 sigma omega faster than the plate,
  // which accelerates upwards: the gap never becomes positive, so a search for where it
  // turns from > 0 to <= 0 found nothing and the grain sank into the plate.  The plate
  // catches it again within -2 rate / gap curvature.
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    const Waveform w = make_waveform(kind, 0.15);
    const double t0 = 5.3946966418, g = 1.0 / 49.0, dv = 2.497e-7;
    const PlateGap gap = bottom_gap(t0, position(w, t0) + 0.5 - 3.373e-13, velocity(w, t0) + dv, g);
    auto value = [&](double t) { return std::visit([&](const auto& d) { return gap.value(d, t); }, w); };
    ASSERT_LT(value(t0), 0.0);
    const double curvature = std::visit([&](const auto& d) { return gap.curvature(d, t0); }, w);
    ASSERT_LT(curvature, 0.0);
    const ContactResult r = first_plate_contact(w, gap, t0 + 10.0);
    ASSERT_EQ(r.status, ContactStatus::contact);
    EXPECT_GT(r.time, t0);
    // Any instant after the gap's apex (-dv / curvature), when the grain, still within the
    // tolerance, approaches the plate again, is the contact: the quadratic pieces give the
    // return to the starting gap (-2 dv / curvature), the sine's bounded steps an instant in
    // between.
    const double apex = -dv / curvature;
    EXPECT_GE(r.time - t0, apex);
    EXPECT_LE(r.time - t0, 2.05 * apex);
    EXPECT_LE(value(r.time), 1e-13);  // in contact there, not inside
    EXPECT_GT(value(r.time), -1e-12);
  }
}

TEST(FirstPlateContact, ReportsNoContactWhenTheWindowEndsFirst) {
  for (WaveformKind kind : {WaveformKind::sine, WaveformKind::biparabolic}) {
    const Waveform w = make_waveform(kind, 0.05);
    // Mid-gap, rising slowly, no gravity: the lid is more than a short window away.
    const PlateGap lid = lid_gap(0.0, 0.89, 0.01, 0.0, 1.78);
    EXPECT_EQ(first_plate_contact(w, lid, 0.5).status, ContactStatus::no_contact);
    EXPECT_EQ(first_plate_contact(w, lid, 100.0).status, ContactStatus::contact);
  }
}

TEST(FirstPlateContact, FreeGrainWithoutGravityNeverMeetsAPlateMovingAwayFaster) {
  // Zero gravity, a grain moving with the plates' mean: with A small and the gap large it
  // still reaches a plate eventually; with it exactly at rest in a box of constant speed
  // zero... the sine's bound is global, so "no contact ever" needs a convex gap: g large.
  const SineDrive w(0.001);
  const double g = 1.0;  // the lid gap's curvature is g - A sin t > 0: convex, rising away
  const PlateGap lid = lid_gap(0.0, 0.9, -0.5, g, 1.8);
  const ContactResult r = first_plate_contact(w, lid, 1e9);
  EXPECT_EQ(r.status, ContactStatus::no_contact);
  EXPECT_LE(r.iterations, 2);
}

TEST(FirstPlateContact, TerminatesForTimesFarFromTheOrigin) {
  // At t ~ 1e17 consecutive half periods round to the same double; the solver must still
  // return (callers are told to keep times local, but a bad Newton step may not).
  const BiparabolicDrive bip(0.1);
  const SineDrive sine(0.1);
  for (double t0 : {1e12, 1e17, 1e300}) {
    const PlateGap gap = bottom_gap(t0, 0.8, 0.3, 0.01);
    const ContactResult a = first_plate_contact(bip, gap, t0 + 100.0);
    const ContactResult b = first_plate_contact(sine, gap, t0 + 100.0);
    EXPECT_LE(a.iterations, 1000);
    EXPECT_LE(b.iterations, 2000);
  }
  const PlateGap nan_gap = bottom_gap(NAN, 0.8, 0.3, 0.01);
  EXPECT_EQ(first_plate_contact(bip, nan_gap, 10.0).status, ContactStatus::no_contact);
}
