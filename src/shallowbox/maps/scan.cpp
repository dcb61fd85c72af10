#include <cstdio>
#include "shallowbox/maps/scan.hpp"

#include "shallowbox/core/toml_format.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "shallowbox/maps/closed_form.hpp"

namespace shallowbox::maps {

std::string to_string(AttractorStatus s) {
  switch (s) {
    case AttractorStatus::periodic: return "periodic";
    case AttractorStatus::aperiodic: return "aperiodic";
    case AttractorStatus::stuck: return "stuck";
    case AttractorStatus::escaped: return "escaped";
  }
  return "?";
}

namespace {

template <class Drive>
Attractor attractor(const Drive& drive, const SingleGrainModel& m, ImpactPoint x, const AttractorOptions& o) {
  Attractor a;
  long periods_done = 0;  // whole periods subtracted from the time, to keep it local
  auto step = [&](Flight& f) {
    f = next_impact(drive, m, x, std::nullopt, o.flight);
    if (f.status != FlightStatus::ok) return false;
    x = f.next;
    if (x.time >= drive_period) {
      const double k = std::floor(x.time / drive_period);
      x.time -= k * drive_period;
      periods_done += static_cast<long>(k);
    }
    return true;
  };
  auto fail = [&](const Flight& f) {
    a.status = f.status == FlightStatus::no_impact ? AttractorStatus::escaped : AttractorStatus::stuck;
    return a;
  };
  Flight f;
  const long transient_cap = static_cast<long>(o.transient_periods + 1) * o.max_impacts_per_period;
  for (long n = 0; periods_done < o.transient_periods; ++n) {
    if (n > transient_cap) {
      a.status = AttractorStatus::stuck;
      return a;
    }
    if (!step(f)) return fail(f);
  }
  // Go on to a bottom impact, then log max_period periods of impacts.
  for (int n = 0; x.plate != Plate::bottom; ++n) {
    if (n > o.max_impacts_per_period || !step(f)) return n > o.max_impacts_per_period ? a : fail(f);
  }
  const long start_period = periods_done;
  const double t0 = x.time;
  const double v0 = x.velocity;
  std::vector<char> plates{'b'};
  std::vector<double> kinetic{0.0};  // integral of v^2 over the flight ending at impact k
  const long log_cap = static_cast<long>(o.max_period + 1) * o.max_impacts_per_period;
  while (true) {
    if (static_cast<long>(plates.size()) > log_cap) {
      a.status = AttractorStatus::stuck;
      return a;
    }
    if (!step(f)) return fail(f);
    const double elapsed = static_cast<double>(periods_done - start_period) * drive_period + x.time - t0;
    plates.push_back(plate_letter(x.plate));
    kinetic.push_back(f.kinetic_integral);
    if (x.plate == Plate::bottom) {
      const double n_periods = elapsed / drive_period;
      const long n = std::lround(n_periods);
      if (n >= 1 && std::abs(n_periods - static_cast<double>(n)) * drive_period < o.tolerance &&
          std::abs(x.velocity - v0) < o.tolerance) {
        a.status = AttractorStatus::periodic;
        a.period = static_cast<int>(n);
        a.sequence.assign(plates.begin(), plates.end() - 1);
        double integral = 0.0;
        for (std::size_t k = 1; k < kinetic.size(); ++k) integral += kinetic[k];
        a.vertical_energy = 0.5 * m.mass * integral / (drive_period * static_cast<double>(n));
        a.bottom_impact_phase = wrap_phase(t0);
        a.bottom_impact_velocity = v0;
        return a;
      }
    }
    if (elapsed > drive_period * (o.max_period + 0.5)) {
      a.status = AttractorStatus::aperiodic;
      double integral = 0.0;
      for (double k : kinetic) integral += k;
      a.vertical_energy = 0.5 * m.mass * integral / elapsed;
      a.bottom_impact_phase = wrap_phase(t0);
      a.bottom_impact_velocity = v0;
      return a;
    }
  }
}

template <class Cell>
std::vector<Attractor> parallel_cells(long all, const Cell& cell, const ScanProgress& progress, const CellRange& range) {
  const long begin = std::clamp(range.begin, 0L, all), end = range.end < 0 ? all : std::clamp(range.end, begin, all);
  const long total = end - begin;
  std::vector<Attractor> out(static_cast<std::size_t>(total));
  std::atomic<long> done{0};
#pragma omp parallel for schedule(dynamic, 16)
  for (long k = 0; k < total; ++k) {
    out[static_cast<std::size_t>(k)] = cell(begin + k);
    const long d = ++done;
    if (progress && (d % 256 == 0 || d == total)) {
#pragma omp critical(shallowbox_scan_progress)
      progress(d, total);
    }
  }
  return out;
}

}  // namespace

Attractor find_attractor(const SingleGrainModel& model, const ImpactPoint& initial, const AttractorOptions& options) {
  return std::visit([&](const auto& d) { return attractor(d, model, initial, options); }, model.drive());
}

std::vector<Attractor> stability_scan(const Scene& scene, int species, bool gravity, const ScanAxis& axis1,
                                      const std::optional<ScanAxis>& axis2, const ImpactPoint& initial,
                                      const AttractorOptions& options, const ScanProgress& progress, const CellRange& range,
                                      std::string_view source) {
  const SingleGrainModel base = single_grain_model(scene, species, gravity);
  const ModelParameter p1(axis1.key, scene, species, source);
  const std::optional<ModelParameter> p2 =
      axis2 ? std::optional<ModelParameter>(ModelParameter(axis2->key, scene, species, source)) : std::nullopt;
  // Every value of each axis, and the grid's corners (the loader's cross-key rules are
  // monotone in each key), go through the loader: a scan computes only valid scenes.
  auto refuse = [](const std::string& why) { throw InputError("--param: " + why); };
  for (const auto* a : {&axis1, axis2 ? &*axis2 : nullptr}) {
    if (!a) continue;
    if (a->count < 1) throw InputError("--param " + a->key + ": expected at least 1 point");
    const ModelParameter& p = a == &axis1 ? p1 : *p2;
    for (int i = 0; i < a->count; ++i)
      if (const std::string why = p.why_not(a->value(i)); !why.empty()) refuse(why);
  }
  if (axis2)
    for (double v1 : {axis1.from, axis1.to})
      for (double v2 : {axis2->from, axis2->to}) {
        try {
          parse_scene(to_toml(scene), std::string(source) + " (resolved, as check prints it)",
                      {axis1.key + "=" + detail::shortest_number(v1), axis2->key + "=" + detail::shortest_number(v2)});
        } catch (const SceneError& e) {
          refuse(e.what());
        }
      }
  const int n2 = axis2 ? axis2->count : 1;
  return parallel_cells(
      static_cast<long>(axis1.count) * n2,
      [&](long k) {
        SingleGrainModel m = base;
        p1.set(m, axis1.value(static_cast<int>(k / n2)));
        if (axis2) p2->set(m, axis2->value(static_cast<int>(k % n2)));
        ImpactPoint x = initial;
        // The initial relative velocity is kept: the lab velocity follows the plate.
        x.velocity = velocity(m.drive(), x.time) + initial.velocity;
        return find_attractor(m, x, options);
      },
      progress, range);
}

std::vector<Attractor> basin_scan(const SingleGrainModel& model, int phases, double v_lo, double v_hi, int velocities,
                                  const AttractorOptions& options, const ScanProgress& progress, const CellRange& range) {
  const Waveform drive = model.drive();
  return parallel_cells(
      static_cast<long>(phases) * velocities,
      [&](long k) {
        const double phase = -pi + 2.0 * pi * (static_cast<double>(k / velocities) + 0.5) / phases;
        const int j = static_cast<int>(k % velocities);
        const double w = velocities == 1 ? v_lo : v_lo + (v_hi - v_lo) * j / (velocities - 1);
        return find_attractor(model, {phase, velocity(drive, phase) + w, Plate::bottom}, options);
      },
      progress, range);
}

}  // namespace shallowbox::maps
