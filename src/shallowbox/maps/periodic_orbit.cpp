#include "shallowbox/maps/periodic_orbit.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "shallowbox/maps/closed_form.hpp"

namespace shallowbox::maps {

std::string to_string(OrbitStatus s) {
  switch (s) {
    case OrbitStatus::converged: return "converged";
    case OrbitStatus::not_converged: return "not_converged";
    case OrbitStatus::invalid: return "invalid";
    case OrbitStatus::grazing: return "grazing";
    case OrbitStatus::no_impact: return "no_impact";
    case OrbitStatus::singular: return "singular";
  }
  return "?";
}

double PeriodicOrbit::bottom_impact_phase() const { return impacts.empty() ? 0.0 : wrap_phase(impacts[0].time); }

namespace {

Plate plate_of(char c) { return c == 'b' ? Plate::bottom : Plate::lid; }

// The sticking collision law on (v_x, omega_y) at one impact, from core's law applied to
// two small slips (exactly linear while the impact sticks).
Eigen::Matrix2d transverse_impact_matrix(const SingleGrainModel& m, Plate plate, double pre_velocity,
                                         double plate_velocity, double& stick_radius) {
  const ContactCoefficients& c = m.wall;
  const double gn = std::abs(pre_velocity - plate_velocity);
  // The largest slip that still sticks; 0 without static friction, unbounded for beta0 = -1
  // (no tangential impulse at all).
  stick_radius = c.tangential_restitution > -1.0
                     ? c.static_friction * (1.0 + c.normal_restitution) * gn / ((2.0 / 7.0) * (1.0 + c.tangential_restitution))
                     : HUGE_VAL;
  if (c.smooth()) return Eigen::Matrix2d::Identity();
  const double eps = 1e-3 * stick_radius / (1.0 + grain_radius);
  const Vec3 normal(0.0, 0.0, plate == Plate::bottom ? 1.0 : -1.0);
  const Vec3 wall(0.0, 0.0, plate_velocity);
  Eigen::Matrix2d M;
  for (int k = 0; k < 2; ++k) {
    GrainMotion g{Vec3(k == 0 ? eps : 0.0, 0.0, pre_velocity), Vec3(0.0, k == 1 ? eps : 0.0, 0.0)};
    collide_with_wall(c, m.mass, g, wall, normal);
    M(0, k) = g.velocity.x() / eps;
    M(1, k) = g.spin.y() / eps;
  }
  return M;
}

struct Evaluation {
  bool ok = false;
  FlightStatus failure = FlightStatus::ok;
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();
  Eigen::Matrix2d monodromy = Eigen::Matrix2d::Identity();
  std::vector<ImpactPoint> impacts;
  std::vector<Flight> flights;
};

Evaluation evaluate(const SingleGrainModel& m, std::string_view seq, int period, const ImpactPoint& start,
                    const FlightOptions& fo) {
  Evaluation e;
  e.impacts.push_back(start);
  ImpactPoint at = start;
  const std::size_t n = seq.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Flight f = next_impact(m, at, plate_of(seq[(k + 1) % n]), fo);
    if (f.status != FlightStatus::ok) {
      e.failure = f.status;
      return e;
    }
    e.monodromy = f.jacobian * e.monodromy;
    e.flights.push_back(f);
    at = f.next;
    if (k + 1 < n) e.impacts.push_back(at);
  }
  e.residual = {at.time - start.time - drive_period * period, at.velocity - start.velocity};
  e.ok = true;
  return e;
}

// Completes `o` from a successful evaluation at its start: validity, stability, energy.
void complete(const SingleGrainModel& m, const Evaluation& e, const OrbitOptions& opt, PeriodicOrbit& o) {
  o.impacts = e.impacts;
  o.monodromy = e.monodromy;
  o.residual = e.residual.norm();
  o.relative_impact_velocities.clear();
  o.vertical_energy = 0.0;
  o.transverse_monodromy = Eigen::Matrix2d::Identity();
  o.stick_radius = HUGE_VAL;
  const Waveform drive = m.drive();
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    const Flight& f = e.flights[k];
    o.relative_impact_velocities.push_back(f.relative_impact_velocity);
    o.vertical_energy += 0.5 * m.mass * f.kinetic_integral;
    double radius = 0.0;
    o.transverse_monodromy = transverse_impact_matrix(m, f.next.plate, f.pre_impact_velocity,
                                                      velocity(drive, f.next.time), radius) * o.transverse_monodromy;
    o.stick_radius = std::min(o.stick_radius, radius);
  }
  o.vertical_energy /= drive_period * o.period;
  o.vertical = classify(o.monodromy);
  o.transverse = classify(o.transverse_monodromy);
  // Validity: every flight's first contact with either plate is the sequence's impact.
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    const ImpactPoint& from = e.impacts[k];
    const Flight natural = next_impact(m, from, std::nullopt, opt.flight);
    const ImpactPoint& expected = e.flights[k].next;
    if (natural.status != FlightStatus::ok && natural.status != FlightStatus::grazing) {
      o.status = OrbitStatus::invalid;
      o.message = "flight " + std::to_string(k) + " has no first contact";
      return;
    }
    if (natural.next.plate != expected.plate || std::abs(natural.next.time - expected.time) > 1e-8) {
      std::ostringstream os;
      os << "the grain meets the " << (natural.next.plate == Plate::bottom ? "bottom" : "lid") << " at phase "
         << wrap_phase(natural.next.time) << " rad before its impact " << k + 1 << " on the "
         << (expected.plate == Plate::bottom ? "bottom" : "lid");
      o.status = OrbitStatus::invalid;
      o.message = os.str();
      return;
    }
  }
  if (o.residual <= opt.tolerance * (1.0 + std::abs(o.impacts[0].velocity))) {
    o.status = OrbitStatus::converged;
    o.message = "valid periodic orbit";
  } else {
    o.status = OrbitStatus::not_converged;
    std::ostringstream os;
    os << "not an orbit of the map: residual " << o.residual << " (the flights do not close after " << o.period
       << " period(s))";
    o.message = os.str();
  }
}

}  // namespace

std::optional<OrbitResidual> orbit_residual(const SingleGrainModel& m, std::string_view seq, int period,
                                            const ImpactPoint& start, const FlightOptions& fo) {
  const Evaluation e = evaluate(m, seq, period, start, fo);
  if (!e.ok) return std::nullopt;
  return OrbitResidual{e.residual, e.monodromy};
}

namespace {

OrbitStatus status_of(FlightStatus f) {
  return f == FlightStatus::grazing ? OrbitStatus::grazing : OrbitStatus::no_impact;
}

}  // namespace

PeriodicOrbit evaluate_orbit(const SingleGrainModel& m, std::string_view seq, int period, const ImpactPoint& start,
                             const OrbitOptions& opt) {
  PeriodicOrbit o;
  o.sequence = seq;
  o.period = period;
  const Evaluation e = evaluate(m, seq, period, start, opt.flight);
  if (!e.ok) {
    o.status = status_of(e.failure);
    o.message = "a flight failed: " + to_string(e.failure);
    o.impacts = e.impacts;
    return o;
  }
  complete(m, e, opt, o);
  return o;
}

PeriodicOrbit find_periodic_orbit(const SingleGrainModel& m, std::string_view seq, int period, const ImpactPoint& guess,
                                  const OrbitOptions& opt) {
  PeriodicOrbit o;
  o.sequence = seq;
  o.period = period;
  if (seq.empty() || seq[0] != 'b' || guess.plate != Plate::bottom) {
    o.status = OrbitStatus::not_converged;
    o.message = "sequences start with a bottom impact ('b')";
    return o;
  }
  ImpactPoint x = guess;
  Evaluation e = evaluate(m, seq, period, x, opt.flight);
  if (!e.ok) {
    o.status = status_of(e.failure);
    o.message = "the guess's flight failed: " + to_string(e.failure);
    return o;
  }
  const double scale = 1.0 + std::abs(x.velocity);
  for (int it = 0; it < opt.max_iterations; ++it) {
    o.iterations = it;
    if (e.residual.norm() <= opt.tolerance * scale) break;
    const Eigen::Matrix2d J = e.monodromy - Eigen::Matrix2d::Identity();
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-300) || !std::isfinite(det)) {
      o.status = OrbitStatus::singular;
      o.message = "DP - I is singular";
      return o;
    }
    const Eigen::Vector2d step = J.partialPivLu().solve(e.residual);
    // Damped: halve the step until the residual decreases and every flight succeeds.
    bool improved = false;
    for (double lambda = 1.0; lambda > 1e-6; lambda *= 0.5) {
      const ImpactPoint trial{x.time - lambda * step(0), x.velocity - lambda * step(1), Plate::bottom};
      // A step that throws the impact time periods away is no Newton step of this orbit.
      if (!(std::abs(trial.time - guess.time) < 4.0 * drive_period * period) || !std::isfinite(trial.velocity)) continue;
      Evaluation et = evaluate(m, seq, period, trial, opt.flight);
      if (et.ok && et.residual.norm() < e.residual.norm()) {
        x = trial;
        e = std::move(et);
        improved = true;
        break;
      }
    }
    if (!improved) {
      o.status = OrbitStatus::not_converged;
      std::ostringstream os;
      os << "damped Newton stalled at residual " << e.residual.norm();
      o.message = os.str();
      o.impacts = e.impacts;
      return o;
    }
    o.iterations = it + 1;
  }
  // Keep the orbit's times local: shift to a first impact in [0, 2 pi).
  const double shift = x.time - reduce_to_period(x.time);
  if (shift != 0.0) {
    x.time -= shift;
    e = evaluate(m, seq, period, x, opt.flight);
    if (!e.ok) {
      o.status = status_of(e.failure);
      o.message = "flight failed after shifting the orbit by whole periods";
      return o;
    }
  }
  complete(m, e, opt, o);
  // Grazing impacts make the Jacobian meaningless: say so even if Newton converged.
  for (double w : o.relative_impact_velocities)
    if (std::abs(w) < 1e3 * opt.flight.grazing_velocity && o.status == OrbitStatus::converged) {
      o.status = OrbitStatus::grazing;
      o.message = "an impact is grazing (relative velocity " + std::to_string(w) + ")";
    }
  return o;
}

namespace {
// Calls f(sequence) for each canonical sequence of m <= max_impacts, shortest first.
template <class F>
void for_each_canonical_sequence(int max_impacts, F&& f) {
  std::string s, rot;
  for (int m = 1; m <= max_impacts; ++m) {
    for (unsigned long bits = 0; bits < (1ul << (m - 1)); ++bits) {
      s.assign(1, 'b');
      for (int k = 0; k < m - 1; ++k) s += (bits >> k & 1ul) ? 't' : 'b';
      bool least = true;
      for (int r = 1; r < m && least; ++r) {
        if (s[static_cast<std::size_t>(r)] != 'b') continue;  // a rotation must start with 'b'
        rot.assign(s, static_cast<std::size_t>(r)).append(s, 0, static_cast<std::size_t>(r));
        if (rot < s) least = false;
      }
      if (least) f(s);
    }
  }
}
}  // namespace

std::vector<std::string> canonical_sequences(int max_impacts) {
  std::vector<std::string> out;
  for_each_canonical_sequence(max_impacts, [&](const std::string& s) { out.push_back(s); });
  return out;
}

double canonical_sequence_count(int max_impacts) {
  double total = 0;
  for (int m = 1; m <= max_impacts; ++m) {
    double necklaces = 0;
    for (int d = 1; d <= m; ++d) {
      if (m % d != 0) continue;
      int phi = 0;  // Euler's totient of d
      for (int k = 1; k <= d; ++k) phi += std::gcd(k, d) == 1;
      necklaces += phi * std::ldexp(1.0, m / d);
    }
    total += necklaces / m - 1.0;  // less the all-lid necklace
  }
  return total;
}

namespace {

// Is the orbit a repetition of an orbit of a smaller period?
bool has_smaller_period(const PeriodicOrbit& o) {
  const int m = static_cast<int>(o.sequence.size());
  for (int d = 2; d <= o.period; ++d) {
    if (o.period % d != 0 || m % d != 0) continue;
    const int sub = m / d;
    const ImpactPoint& a = o.impacts[0];
    const ImpactPoint& b = o.impacts[sub];
    if (b.plate == Plate::bottom && std::abs(b.time - a.time - drive_period * (o.period / d)) < 1e-7 &&
        std::abs(b.velocity - a.velocity) < 1e-7)
      return true;
  }
  return false;
}

bool same_orbit(const PeriodicOrbit& a, const PeriodicOrbit& b) {
  if (a.sequence != b.sequence || a.period != b.period) return false;
  // The same orbit may be found starting from another of its bottom impacts.
  for (const ImpactPoint& p : b.impacts)
    if (p.plate == Plate::bottom && std::abs(wrap_phase(p.time - a.impacts[0].time)) < 1e-7 &&
        std::abs(p.velocity - a.impacts[0].velocity) < 1e-7)
      return true;
  return false;
}

}  // namespace

std::vector<PeriodicOrbit> find_periodic_orbits(const SingleGrainModel& m, int period, const OrbitOptions& opt,
                                                std::vector<std::string> sequences, const SearchProgress& progress) {
  std::vector<PeriodicOrbit> found;
  const Waveform drive = m.drive();
  auto consider = [&](const std::string& seq, const ImpactPoint& guess) {
    PeriodicOrbit o = find_periodic_orbit(m, seq, period, guess, opt);
    if (o.status != OrbitStatus::converged || has_smaller_period(o)) return;
    for (const PeriodicOrbit& f : found)
      if (same_orbit(f, o)) return;
    found.push_back(std::move(o));
  };
  // Work in impacts: the default search's total from the count of each length.
  double total = 0, done = 0;
  if (progress) {
    if (sequences.empty())
      for (int k = 1; k <= 2 * period; ++k) total += (canonical_sequence_count(k) - canonical_sequence_count(k - 1)) * k;
    else
      for (const auto& s : sequences) total += static_cast<double>(s.size());
  }
  auto search = [&](const std::string& seq) {
    if (seq == "bt" && period == 1)
      for (const ClosedFormOrbit& c : zero_gravity_fixed_points(m))
        consider(seq, {c.bottom_impact_phase, c.speed, Plate::bottom});  // leaves the bottom at +u
    for (int i = 0; i < opt.phase_samples; ++i) {
      const double phase = -pi + 2.0 * pi * (i + 0.5) / opt.phase_samples;
      for (int j = 0; j < opt.velocity_samples; ++j) {
        const double w = opt.velocity_samples == 1 ? 0.3 : 0.01 * std::pow(200.0, double(j) / (opt.velocity_samples - 1));
        consider(seq, {phase, velocity(drive, phase) + w, Plate::bottom});
      }
    }
    if (progress) progress(done += static_cast<double>(seq.size()), total);
  };
  if (sequences.empty()) for_each_canonical_sequence(2 * period, search);
  else
    for (const std::string& seq : sequences) search(seq);
  std::sort(found.begin(), found.end(), [](const PeriodicOrbit& a, const PeriodicOrbit& b) {
    if (a.sequence.size() != b.sequence.size()) return a.sequence.size() < b.sequence.size();
    if (a.sequence != b.sequence) return a.sequence < b.sequence;
    return a.bottom_impact_phase() < b.bottom_impact_phase();
  });
  return found;
}

OrbitOptions orbit_options(const Scene& scene) {
  OrbitOptions o;
  const MapsSettings settings = scene.maps.value_or(MapsSettings{});
  o.tolerance = settings.tolerance;
  o.max_iterations = settings.max_iterations;
  o.phase_samples = settings.phase_samples;
  return o;
}

std::optional<double> heavy_fixed_point_energy(const Scene& scene) {
  const int heavy = scene.heavy_species();
  if (heavy < 0 || !scene.box.has_plates()) return std::nullopt;
  if (const auto o = stable_fixed_point(scene, heavy, scene.drive.gravity)) return o->vertical_energy;
  return std::nullopt;
}

std::optional<PeriodicOrbit> stable_fixed_point(const Scene& scene, int species, bool gravity) {
  for (auto& o : find_periodic_orbits(single_grain_model(scene, species, gravity), 1, orbit_options(scene), {"bt"}))
    if (o.stable()) return std::move(o);
  return std::nullopt;
}

}  // namespace shallowbox::maps
