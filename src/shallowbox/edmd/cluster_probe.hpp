#pragma once
// The cluster probe: does a gathered heavy cluster with light grains trapped in it burst by
// itself, and how soon?  The simulator on a prepared state, nothing else in the box: the
// scene's heavy grains and `trapped_light` light grains on the sites nearest the box centre
// (where the bowl gathers a cluster) of a triangular lattice of pitch `spacing`, the light
// grains' sites drawn at random, every grain at rest horizontally on its own species'
// vertical fixed point (the state a lone grain of the species reaches in the
// simulator from the box's mid-height after `settle` periods), no light gas.  Each trial
// runs until the heavy grains' horizontal energy E_Hh (mean per heavy grain, averaged over a
// period) first exceeds `burst_level` times the heavy fixed point's vertical energy (the
// scene's burst threshold with burst_reference = "fixed_point", docs/REGIME.md), or for
// `periods` periods.  Without light grains the cluster never bursts (it is a stable crystal:
// docs/VALIDATION.md, stage heavy_only); what the trapped grains do to it depends on the lid,
// the amplitude and the restitutions, which the lone grain's multipliers do not show.
//
// Randomness: trial k draws its trapped sites from seed and k alone (std::mt19937_64), so a
// trial's result does not depend on how many trials run, in which order, or on how many
// threads run them (the trials run in parallel, OpenMP).
//
// Units: lengths sigma, energies m_L (sigma omega)^2, times T (periods).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::edmd {

struct ClusterProbeOptions {
  double spacing = 1.05;          // sigma: lattice pitch, > 1 (touching grains overlap at 1)
  long trapped_light = 15;        // light grains among the cluster's sites, 0 .. the heavy count
  int trials = 40;                // independent draws of the trapped sites, >= 1
  std::int64_t periods = 300;     // T: each trial's window, >= 1
  double burst_level = 0.01;      // E_Hh over the heavy fixed point's vertical energy, in (0, 1]
  std::int64_t settle = 300;      // T: the lone grains' run onto their fixed points, >= 1
  // T: how long a trial that burst is followed on, to measure how far the burst expands the
  // cluster (0: it stops at the burst)
  std::int64_t follow = 0;
  std::uint64_t seed = 1;
};

struct ClusterProbeTrial {
  std::int64_t burst_period = -1;  // the first period whose E_Hh exceeds the level (1-based); -1: none
  double peak_energy = 0;          // largest period-mean E_Hh over the heavy fixed point's energy
  // ln(delta_max^2 / delta_0^2): the heavy grains' quadratic radius about their centre at its
  // largest over the `follow` periods after the burst, against the prepared cluster's (as
  // `analyze`'s burst_expansion); NaN without a burst or a follow.
  double expansion = std::numeric_limits<double>::quiet_NaN();
  // The largest heavy cluster's area fraction at the follow's end (as the runs'
  // cluster_area_fraction, heavy_cluster.hpp): how far the cluster has closed again `follow`
  // periods after the burst; NaN without a burst or a follow.
  double area_fraction_after = std::numeric_limits<double>::quiet_NaN();
};

struct ClusterProbeResult {
  std::vector<ClusterProbeTrial> trials;
  long heavy = 0, light = 0;             // grains in the prepared cluster
  double fixed_point_energy = 0;         // the heavy lone grain's vertical energy, m_L (sigma omega)^2
  double cluster_radius = 0;             // sigma: the outermost site's distance from the centre
  int bursts = 0;                        // trials that burst within the window
  double burst_share = 0, burst_share_error = 0;  // bursts / trials, binomial error (floored at 1/trials)
  double median_onset = -1;              // T: median burst period of the trials that burst; -1 if none
  // Bursts per 10^3 T at risk (each trial at risk until it bursts or its window ends: the
  // exponential hazard's maximum-likelihood estimate) and its Poisson error (hazard / sqrt(bursts);
  // with no burst, the 1-burst bound).
  double hazard = 0, hazard_error = 0;
  // The mean of the trials' expansions, its standard error and the trials' spread about it, the
  // burst-to-burst spread of the expansion from one prepared state (NaN when none was measured;
  // the error and the spread NaN below two).
  double mean_expansion = std::numeric_limits<double>::quiet_NaN(), mean_expansion_error = std::numeric_limits<double>::quiet_NaN();
  double expansion_sd = std::numeric_limits<double>::quiet_NaN();
  // The same for the area fraction after the follow.
  double mean_area_fraction_after = std::numeric_limits<double>::quiet_NaN(),
         mean_area_fraction_after_error = std::numeric_limits<double>::quiet_NaN();
  double wall_seconds = 0;
};

// The options a scene implies: its simulation seed (1 without [simulation]) and, when its
// [analysis] measures bursts against the fixed point, its burst threshold as the level (the
// runs' own burst level); the rest as ClusterProbeOptions{}.
ClusterProbeOptions probe_options_for(const Scene& scene);

// Throws InputError naming the option or the scene's key when the probe cannot be set up: no
// heavy species, trapped light grains without a light species, an option out of its range,
// or a cluster that does not fit the box; std::runtime_error naming the trial if the engine
// fails in one.  `progress(done, total)` is called after each trial (serialised).
ClusterProbeResult probe_cluster(const Scene& scene, const ClusterProbeOptions& options,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace shallowbox::edmd
