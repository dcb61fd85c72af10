#include "shallowbox/edmd/cluster_probe.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <chrono>
#include <cmath>
#include <random>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/heavy_cluster.hpp"
#include "shallowbox/edmd/shallow_box.hpp"
#include "shallowbox/edmd/simulation.hpp"

namespace shallowbox::edmd {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError("cluster probe: " + message);
}

// A grain's start: the lone grain's state (at rest horizontally, without spin).
Grain at_rest_horizontally(Grain g) {
  g.velocity.x() = g.velocity.y() = 0.0;
  g.spin = Vec3::Zero();
  return g;
}

template <class Drive>
ClusterProbeResult run_probe(const Scene& scene, const ClusterProbeOptions& o, const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const int heavy = scene.heavy_species(), light = scene.light_species();
  ClusterProbeResult r;
  r.heavy = scene.species[static_cast<std::size_t>(heavy)].count;
  r.light = o.trapped_light;
  const long sites = r.heavy + r.light;

  // The sites: the `sites` points of the triangular lattice nearest the centre (ties by angle,
  // so the set does not depend on the sort's order).
  std::vector<Vec3> lattice;
  const int reach = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(sites)))) + 2;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      lattice.emplace_back(o.spacing * (i + 0.5 * j), o.spacing * (std::sqrt(3.0) / 2.0 * j), 0.0);
  auto before = [](const Vec3& a, const Vec3& b) {
    const double ra = a.squaredNorm(), rb = b.squaredNorm();
    if (std::abs(ra - rb) > 1e-9) return ra < rb;
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  };
  std::sort(lattice.begin(), lattice.end(), before);
  lattice.resize(static_cast<std::size_t>(sites));
  r.cluster_radius = std::sqrt(lattice.back().squaredNorm());

  const double cx = 0.5 * scene.box.length_x, cy = 0.5 * scene.box.length_y;
  const bool walls = scene.box.boundaries == HorizontalBoundary::walls;
  const double room = 0.5 * std::min(scene.box.length_x, scene.box.length_y) - (walls ? 0.5 : 0.0);
  require(r.cluster_radius + 0.5 < room,
          "a cluster of " + std::to_string(sites) + " grains at spacing " + number_text(o.spacing) + " sigma has radius " +
              number_text(r.cluster_radius + 0.5) + " sigma, which does not fit the box (box.length_x, box.length_y = " +
              number_text(scene.box.length_x) + ", " + number_text(scene.box.length_y) + ": at most " + number_text(room) +
              " sigma from the centre); lower the spacing or the counts");

  const int settle = static_cast<int>(o.settle);  // <= 10^6, checked
  const LoneGrain lone_heavy = lone_grain_on_fixed_point(scene, heavy, settle, 100);
  const Grain heavy_state = at_rest_horizontally(lone_heavy.state);
  const Grain light_state = r.light > 0 ? at_rest_horizontally(lone_grain_on_fixed_point(scene, light, settle, 1).state)  // its energy unused
                                         : heavy_state;
  r.fixed_point_energy = lone_heavy.vertical_energy;
  require(r.fixed_point_energy > 0, "the heavy lone grain has no vertical energy in this scene (it rests on the bottom)");

  Scene cluster = scene;
  for (auto& s : cluster.species) s.count = 0;
  cluster.species[static_cast<std::size_t>(heavy)].count = r.heavy;
  if (r.light > 0) cluster.species[static_cast<std::size_t>(light)].count = r.light;
  const BowlShape bowl = scene.box.bowl();
  const double ceiling = scene.box.height - 0.5;
  const double level = o.burst_level * r.fixed_point_energy;
  // One trial: its own sites, its own engine; nothing shared but what is read.
  auto run_trial = [&](int trial) {
    std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<std::uint64_t>(trial));
    std::vector<long> order(static_cast<std::size_t>(sites));
    for (long k = 0; k < sites; ++k) order[static_cast<std::size_t>(k)] = k;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<char> is_light(static_cast<std::size_t>(sites), 0);
    for (long k = 0; k < r.light; ++k) is_light[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 1;
    std::vector<Grain> grains;
    grains.reserve(static_cast<std::size_t>(sites));
    for (long k = 0; k < sites; ++k) {
      Grain g = is_light[static_cast<std::size_t>(k)] ? light_state : heavy_state;
      const Vec3& s = lattice[static_cast<std::size_t>(k)];
      g.position.x() = cx + s.x();
      g.position.y() = cy + s.y();
      g.position.z() += bowl.curvature * s.squaredNorm();  // the bottom is higher off the centre
      grains.push_back(g);
    }
    // The heavy grains' squared quadratic radius about their centre (the runs' delta^2).
    auto spread = [heavy](const std::vector<Grain>& gs) {
      double mx = 0, my = 0, n = 0;
      for (const Grain& g : gs)
        if (g.species == heavy) mx += g.position.x(), my += g.position.y(), n += 1;
      mx /= n, my /= n;
      double r2 = 0;
      for (const Grain& g : gs)
        if (g.species == heavy) r2 += (g.position.x() - mx) * (g.position.x() - mx) + (g.position.y() - my) * (g.position.y() - my);
      return r2 / n;
    };
    const double spread0 = spread(grains);
    ShallowBox<Drive> box(cluster, std::move(grains));
    ClusterProbeTrial t;
    std::int64_t p = 0;
    while (p < o.periods) {
      box.reset_energy_integrals();
      box.run_periods(1);
      box.grains();  // brings every grain's integrals to the period's end
      ++p;
      const double e = box.energy_integrals()[static_cast<std::size_t>(heavy)].horizontal / (drive_period * static_cast<double>(r.heavy));
      t.peak_energy = std::max(t.peak_energy, e / r.fixed_point_energy);
      if (e > level) {
        t.burst_period = p;
        break;
      }
    }
    if (t.burst_period >= 0 && o.follow > 0) {  // how far the burst spreads the cluster
      double widest = spread(box.grains());
      for (std::int64_t f = 0; f < o.follow; ++f) {
        box.run_periods(1);
        widest = std::max(widest, spread(box.grains()));
      }
      t.expansion = std::log(widest / spread0);
      const std::vector<Grain>& end = box.grains();
      std::vector<Eigen::Vector3d> position;
      std::vector<std::uint8_t> role;
      for (const Grain& g : end)
        position.push_back(g.position), role.push_back(g.species == heavy ? 1 : g.species == light ? 2 : 0);
      t.area_fraction_after = largest_heavy_cluster(position, role, scene.box.length_x, scene.box.length_y,
                                                    scene.box.boundaries == HorizontalBoundary::periodic)
                                  .area_fraction;
    }
    return t;
  };
  // The bowl must not lift the outermost grains into the lid (the same for every trial).
  for (const Vec3& s : lattice)
    require(heavy_state.position.z() + bowl.curvature * s.squaredNorm() < ceiling &&
                light_state.position.z() + bowl.curvature * s.squaredNorm() < ceiling,
            "the bowl lifts a grain " + number_text(std::sqrt(s.squaredNorm())) + " sigma from the centre into the lid (box.bowl_drop = " +
                number_text(scene.box.bowl_drop) + "); lower the spacing or the counts");
  // Trials in parallel (OpenMP), each from its own seed: the same results for any thread count.
  r.trials.assign(static_cast<std::size_t>(o.trials), {});
  std::vector<std::string> failure(static_cast<std::size_t>(o.trials));
  std::atomic<int> done{0};
#pragma omp parallel for schedule(dynamic, 1)
  for (int trial = 0; trial < o.trials; ++trial) {
    try {
      r.trials[static_cast<std::size_t>(trial)] = run_trial(trial);
    } catch (const std::exception& e) {  // an exception may not leave the parallel region
      failure[static_cast<std::size_t>(trial)] = e.what();
    }
    const int d = ++done;
    if (progress) {
#pragma omp critical(shallowbox_probe_progress)
      progress(d, o.trials);
    }
  }
  for (std::size_t k = 0; k < failure.size(); ++k)
    if (!failure[k].empty()) throw std::runtime_error("cluster probe, trial " + std::to_string(k) + ": " + failure[k]);
  std::vector<std::int64_t> onsets;
  double at_risk = 0.0;  // periods
  for (const ClusterProbeTrial& t : r.trials) {
    at_risk += static_cast<double>(t.burst_period >= 0 ? t.burst_period : o.periods);
    if (t.burst_period >= 0) onsets.push_back(t.burst_period);
  }
  r.bursts = static_cast<int>(onsets.size());
  const double n = o.trials, share = r.bursts / n;
  r.burst_share = share;
  r.burst_share_error = std::sqrt(std::max(share * (1.0 - share), 1.0 / n) / n);
  if (!onsets.empty()) {
    std::sort(onsets.begin(), onsets.end());
    const std::size_t m = onsets.size();
    r.median_onset = m % 2 ? static_cast<double>(onsets[m / 2]) : 0.5 * static_cast<double>(onsets[m / 2 - 1] + onsets[m / 2]);
  }
  // The mean, standard error and spread (sd) of a per-trial measurement over the trials that have it.
  auto mean_of = [&](double ClusterProbeTrial::*field, double& mean, double& error, double* spread) {
    std::vector<double> x;
    for (const ClusterProbeTrial& t : r.trials)
      if (std::isfinite(t.*field)) x.push_back(t.*field);
    if (x.empty()) return;
    const double m = static_cast<double>(x.size());
    double sum = 0, sum2 = 0;
    for (double v : x) sum += v, sum2 += v * v;
    mean = sum / m;
    if (x.size() < 2) return;
    const double sd = std::sqrt(std::max(0.0, (sum2 - sum * sum / m) / (m - 1)));
    error = sd / std::sqrt(m);
    if (spread) *spread = sd;
  };
  mean_of(&ClusterProbeTrial::expansion, r.mean_expansion, r.mean_expansion_error, &r.expansion_sd);
  mean_of(&ClusterProbeTrial::area_fraction_after, r.mean_area_fraction_after, r.mean_area_fraction_after_error, nullptr);
  r.hazard = 1e3 * r.bursts / at_risk;
  r.hazard_error = 1e3 * std::sqrt(std::max(r.bursts, 1)) / at_risk;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

ClusterProbeOptions probe_options_for(const Scene& scene) {
  ClusterProbeOptions o;
  o.seed = scene.simulation ? scene.simulation->seed : 1;
  if (scene.analysis && scene.analysis->burst_reference == BurstReference::fixed_point) o.burst_level = scene.analysis->burst_threshold;
  return o;
}

ClusterProbeResult probe_cluster(const Scene& scene, const ClusterProbeOptions& o, const std::function<void(int, int)>& progress) {
  require(scene.box.has_plates(), "box.kind = \"periodic_3d\" has no plates: the probe needs the shallow box");
  const int heavy = scene.heavy_species(), light = scene.light_species();
  require(heavy >= 0, "the scene has no heavy species (species.NAME.role = \"heavy\", or a unique heaviest species)");
  require(scene.species[static_cast<std::size_t>(heavy)].count >= 1,
          "species." + scene.species[static_cast<std::size_t>(heavy)].name + ".count = 0: the probe needs heavy grains");
  require(o.trapped_light == 0 || light >= 0,
          "trapped light grains = " + std::to_string(o.trapped_light) +
              ", but the scene has no light species (species.NAME.role = \"light\", or a unique lightest species)");
  require(o.trapped_light >= 0 && o.trapped_light <= scene.species[static_cast<std::size_t>(heavy)].count,
          "trapped light grains = " + std::to_string(o.trapped_light) + ": expected 0 .. the heavy count, " +
              std::to_string(scene.species[static_cast<std::size_t>(heavy)].count));
  require(std::isfinite(o.spacing) && o.spacing > 1.0 && o.spacing <= 2.0,
          "spacing = " + number_text(o.spacing) + ": expected 1 < spacing <= 2 (sigma; grains touch at 1)");
  require(o.trials >= 1 && o.trials <= 1000000, "trials = " + std::to_string(o.trials) + ": expected 1 .. 10^6");
  require(o.periods >= 1 && o.periods <= 1000000000, "periods = " + std::to_string(o.periods) + ": expected 1 .. 10^9");
  require(o.settle >= 1 && o.settle <= 1000000, "settle = " + std::to_string(o.settle) + ": expected 1 .. 10^6 periods");
  require(o.follow >= 0 && o.follow <= 1000000, "follow = " + std::to_string(o.follow) + ": expected 0 .. 10^6 periods");
  require(std::isfinite(o.burst_level) && o.burst_level > 0 && o.burst_level <= 1,
          "burst level = " + number_text(o.burst_level) + ": expected 0 < level <= 1 (E_Hh over the heavy fixed point's energy)");
  if (scene.drive.waveform == WaveformKind::sine) return run_probe<SineDrive>(scene, o, progress);
  return run_probe<BiparabolicDrive>(scene, o, progress);
}

}  // namespace shallowbox::edmd
