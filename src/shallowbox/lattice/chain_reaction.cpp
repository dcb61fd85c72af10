#include "shallowbox/lattice/chain_reaction.hpp"
#include "shallowbox/core/cluster_area.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace shallowbox::lattice {

namespace {
void require(bool ok, const char* name, double value, const char* range) {
  if (!ok) throw InputError(std::string("lattice.") + name + " = " + std::to_string(value) + ": expected " + range);
}
// splitmix64, to seed xoshiro256** from one number (Vigna's recommendation).
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

double ChainReaction::uniform() {
  // xoshiro256** (Blackman & Vigna 2018): the model draws ~10^8 numbers per second, which
  // std::mt19937_64 would make the bottleneck; Debian 12's Boost (1.74) has no xoshiro.
  const std::uint64_t result = rotl(rng_[1] * 5, 7) * 9, t = rng_[1] << 17;
  rng_[2] ^= rng_[0], rng_[3] ^= rng_[1], rng_[1] ^= rng_[2], rng_[0] ^= rng_[3], rng_[2] ^= t;
  rng_[3] = rotl(rng_[3], 45);
  return static_cast<double>(result >> 11) * 0x1.0p-53;
}

ChainReaction::ChainReaction(const ChainReactionParameters& p) : p_(p) {
  require(p.sites >= 7, "sites", static_cast<double>(p.sites), ">= 7");
  require(p.impurity_fraction >= 0 && p.hole_fraction >= 0 && p.impurity_fraction + p.hole_fraction < 1, "impurity_fraction",
          p.impurity_fraction, "impurity_fraction, hole_fraction >= 0 with sum < 1");
  for (auto [name, v] : {std::pair{"edge_trigger", p.edge_trigger}, {"impurity_trigger", p.impurity_trigger},
                         {"propagation", p.propagation}, {"impurity_damping", p.impurity_damping},
                         {"expansion", p.expansion}, {"recompression_rate", p.recompression_rate},
                         {"relaxation_rate", p.relaxation_rate}, {"compaction_threshold", p.compaction_threshold},
                         {"gathering_rate", p.gathering_rate},
                         {"trigger_gating", p.trigger_gating}, {"trap_intake", p.trap_intake},
                         {"trap_release", p.trap_release}})
    require(v >= 0 && v <= 1, name, v, "a probability or fraction in [0, 1]");
  require(p.compaction_width > 0, "compaction_width", p.compaction_width, "> 0");
  require(p.front_noise >= 0 && std::isfinite(p.front_noise), "front_noise", p.front_noise, ">= 0");
  require(p.gas_exposure >= 0 && std::isfinite(p.gas_exposure), "gas_exposure", p.gas_exposure, ">= 0");
  require(p.excited_weight >= 0 && std::isfinite(p.excited_weight), "excited_weight", p.excited_weight, ">= 0");
  require(p.excitation_energy > 0, "excitation_energy", p.excitation_energy, "> 0");
  require(p.readiness_hazard.empty() || p.readiness_hazard.size() == p.readiness_trapped.size(), "readiness_hazard",
          static_cast<double>(p.readiness_hazard.size()), "one hazard per readiness_trapped entry");
  for (double h : p.readiness_hazard) require(h >= 0 && h <= 1, "readiness_hazard", h, "[0, 1] per period");
  require(p.readiness_trapped.size() == p.readiness_share.size(), "readiness_share",
          static_cast<double>(p.readiness_share.size()), "one share per readiness_trapped entry");
  for (std::size_t k = 0; k < p.readiness_trapped.size(); ++k) {
    require(p.readiness_trapped[k] > (k ? p.readiness_trapped[k - 1] : 0.0) && std::isfinite(p.readiness_trapped[k]),
            "readiness_trapped", p.readiness_trapped[k], "finite, > 0 and increasing");
    require(p.readiness_share[k] >= 0 && p.readiness_share[k] <= 1, "readiness_share", p.readiness_share[k], "[0, 1]");
  }
  if (!p.readiness_trapped.empty() && p.trap_intake <= 0)
    throw InputError("lattice.readiness_trapped: the readiness gate reads the trapped light grains, which need "
                     "lattice.trap_intake > 0 (it is " + std::to_string(p.trap_intake) + ")");
  require(p.quiescent_energy >= 0, "quiescent_energy", p.quiescent_energy, ">= 0");
  require(p.closing_ready >= 0 && p.closing_ready < 1, "closing_ready", p.closing_ready, "[0, 1) (0: no closing gate)");
  require(p.closing_amplitude >= 0 && p.closing_amplitude < 1, "closing_amplitude", p.closing_amplitude, "[0, 1)");
  require(p.closing_time > 0 && std::isfinite(p.closing_time), "closing_time", p.closing_time, "> 0 periods");
  require(p.growth_area_fraction.size() == p.growth_share.size() && (p.closing_ready == 0 || !p.growth_share.empty()),
          "growth_share", static_cast<double>(p.growth_share.size()),
          "one share per growth_area_fraction entry, at least one with closing_ready > 0");
  for (std::size_t k = 0; k < p.growth_area_fraction.size(); ++k) {
    require(p.growth_area_fraction[k] > (k ? p.growth_area_fraction[k - 1] : 0.0) && p.growth_area_fraction[k] < 1,
            "growth_area_fraction", p.growth_area_fraction[k], "increasing, in (0, 1)");
    require(p.growth_share[k] >= 0 && p.growth_share[k] <= 1, "growth_share", p.growth_share[k], "[0, 1]");
  }
  std::uint64_t s = p.seed;
  for (auto& r : rng_) r = splitmix(s);
  // The `sites` triangular-lattice points nearest the centre (ties by angle: deterministic).
  const long R = static_cast<long>(std::ceil(std::sqrt(static_cast<double>(p.sites)))) + 2;
  struct Point {
    long i, j;
    double x, y, r2, angle;
  };
  std::vector<Point> pts;
  for (long i = -R; i <= R; ++i)
    for (long j = -R; j <= R; ++j) {
      const double x = static_cast<double>(i) + 0.5 * static_cast<double>(j), y = std::sqrt(3.0) / 2 * static_cast<double>(j);
      pts.push_back({i, j, x, y, x * x + y * y, std::atan2(y, x)});
    }
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) {
    return a.r2 != b.r2 ? a.r2 < b.r2 - 1e-9 : a.angle < b.angle;
  });
  pts.resize(static_cast<std::size_t>(p.sites));
  const long n = p.sites;
  std::vector<long> index(static_cast<std::size_t>((2 * R + 1) * (2 * R + 1)), -1);
  auto key = [&](long i, long j) { return static_cast<std::size_t>((i + R) * (2 * R + 1) + (j + R)); };
  for (long k = 0; k < n; ++k) index[key(pts[k].i, pts[k].j)] = k;
  neighbour_.assign(static_cast<std::size_t>(6 * n), -1);
  const long di[6] = {1, -1, 0, 0, 1, -1}, dj[6] = {0, 0, 1, -1, -1, 1};
  for (long k = 0; k < n; ++k) {
    x_.push_back(pts[k].x), y_.push_back(pts[k].y);
    for (int d = 0; d < 6; ++d) {
      const long i = pts[k].i + di[d], j = pts[k].j + dj[d];
      if (std::abs(i) <= R && std::abs(j) <= R) neighbour_[6 * k + d] = static_cast<std::int32_t>(index[key(i, j)]);
    }
  }
  // Impurities and holes at random sites (seeded), heavy grains elsewhere.
  kind_.assign(static_cast<std::size_t>(n), heavy);
  std::vector<long> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0L);
  for (long k = n - 1; k > 0; --k) std::swap(order[k], order[static_cast<long>(uniform() * static_cast<double>(k + 1))]);
  const long impurities = std::lround(p.impurity_fraction * static_cast<double>(n)),
             holes = std::lround(p.hole_fraction * static_cast<double>(n));
  for (long k = 0; k < impurities + holes && k < n; ++k) kind_[order[k]] = k < impurities ? impurity : hole;
  heavy_ = static_cast<long>(std::count(kind_.begin(), kind_.end(), heavy));
  impurity_neighbours_.assign(static_cast<std::size_t>(n), 0);
  trigger_probability_.assign(static_cast<std::size_t>(n), 0.0);
  edge_.assign(static_cast<std::size_t>(n), 0);
  double cx = 0, cy = 0;
  for (long k = 0; k < n; ++k)
    if (kind_[k] == heavy) cx += x_[k], cy += y_[k];
  cx /= static_cast<double>(std::max(1L, heavy_)), cy /= static_cast<double>(std::max(1L, heavy_));
  double r2 = 0;
  for (long k = 0; k < n; ++k) {
    if (kind_[k] != heavy) continue;
    r2 += (x_[k] - cx) * (x_[k] - cx) + (y_[k] - cy) * (y_[k] - cy);
    bool edge = false;
    for (int d = 0; d < 6; ++d) {
      const int m = neighbour_[6 * k + d];
      if (m < 0) edge = true;
      else if (kind_[m] == impurity) ++impurity_neighbours_[k];
    }
    edge_[k] = edge ? 1 : 0;
    heavy_list_.push_back(static_cast<std::int32_t>(k));
    double quiet = edge ? 1.0 - p.edge_trigger : 1.0;
    quiet *= std::pow(1.0 - p.impurity_trigger, impurity_neighbours_[k]);
    trigger_probability_[k] = 1.0 - quiet;
    if (trigger_probability_[k] > 0) edge_or_impurity_.push_back(static_cast<std::int32_t>(k));
  }
  delta0_ = std::sqrt(r2 / static_cast<double>(std::max(1L, heavy_)));
  {
    std::vector<Eigen::Vector2d> centres;
    for (long k = 0; k < n; ++k) centres.emplace_back(x_[k], y_[k]);
    closed_area_fraction_ = dilated_hull_area_fraction(centres, static_cast<std::size_t>(heavy_));
  }
  impurities_ = static_cast<long>(std::count(kind_.begin(), kind_.end(), impurity));
  compaction_.assign(static_cast<std::size_t>(n), 1.0);
  excited_.assign(static_cast<std::size_t>(n), 0);
  reached_.assign(static_cast<std::size_t>(n), 0);
  // The compact start holds what a burst leaves trapped (drawn like a burst's intake).
  trapped_.assign(static_cast<std::size_t>(n), 0);
  if (p.trap_intake > 0)
    for (long k = 0; k < n; ++k)
      if (kind_[k] == heavy && uniform() < p.trap_intake) trapped_[k] = 1, ++trapped_count_;
}

namespace {
// y(v), linear between the table's points (x increasing), the last y beyond them; below the
// first point linear from `origin`'s (0, 0) or, without it, the first y held.
double table_value(const std::vector<double>& x, const std::vector<double>& y, double v, bool origin) {
  if (v >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  if (k == 0 && !origin) return y.front();
  const double x0 = k ? x[k - 1] : 0.0, y0 = k ? y[k - 1] : 0.0;
  return y0 + (y[k] - y0) * (v - x0) / (x[k] - x0);
}
}  // namespace

double ChainReaction::readiness(const std::vector<double>& values) const {
  if (p_.readiness_trapped.empty()) return 1.0;
  return table_value(p_.readiness_trapped, values, static_cast<double>(trapped_count_), true);
}

double ChainReaction::closing_area_fraction() const {
  const double tau = compact_ ? static_cast<double>(periods_ - compact_since_) : 0.0;
  return p_.closing_ready + p_.closing_amplitude * std::log1p(tau / p_.closing_time);
}

double ChainReaction::closing_growth() const {
  if (!(p_.closing_ready > 0) || !compact_) return 1.0;
  return table_value(p_.growth_area_fraction, p_.growth_share, closing_area_fraction(), false);
}

long ChainReaction::edge_sites() const {
  return static_cast<long>(std::count(edge_.begin(), edge_.end(), std::uint8_t{1}));  // heavy sites only
}

void ChainReaction::step() {
  next_active_.clear();
  std::int64_t fresh = 0;
  auto excite = [&](int k) {
    excited_[k] = 1;
    compaction_[k] *= 1.0 - p_.expansion;
    reached_[k] = 1;
    next_active_.push_back(k);
    ++fresh;
    // The expanded site exchanges its light grain with the gas: trapped afresh, or not.
    if (p_.trap_intake > 0) {
      const std::uint8_t now = uniform() < p_.trap_intake ? 1 : 0;
      trapped_count_ += static_cast<long>(now) - static_cast<long>(trapped_[k]);
      trapped_[k] = now;
    }
  };
  // 4. relaxation of the grains excited before this step (the newly excited wait a step)
  std::size_t kept = 0;
  for (int k : excited_list_) {
    if (uniform() < p_.relaxation_rate) excited_[k] = 0;
    else excited_list_[kept++] = k;
  }
  excited_list_.resize(kept);
  // 1. triggers
  auto gate = [this](int k) { return 1.0 / (1.0 + std::exp(-(compaction_[k] - p_.compaction_threshold) / p_.compaction_width)); };
  const double g = p_.trigger_gating;
  // The readiness gate: a trigger counts as far as the closed cluster, with its trapped light
  // grains, would grow it (the cluster probe's share; 1 without a table).
  const double ready = readiness(p_.readiness_share) * closing_growth();
  for (int k : edge_or_impurity_) {
    if (excited_[k]) continue;
    const double u = uniform(), q = trigger_probability_[k] * ready;
    if (u < q && (g == 0.0 || u < q * (1.0 - g + g * gate(k)))) excite(k);
  }
  // The closed cluster's own bursts: one random heavy site, if compact, at the probe's hazard.
  if (!p_.readiness_hazard.empty() && !heavy_list_.empty() && uniform() < readiness(p_.readiness_hazard)) {
    const int k = heavy_list_[std::min(heavy_list_.size() - 1, static_cast<std::size_t>(uniform() * static_cast<double>(heavy_list_.size())))];
    if (!excited_[k] && gate(k) > 0.5) excite(k);
  }
  // 2.-3. fronts: a grain passes its excitation on once, in the step after its own
  const double damping = 1.0 - p_.impurity_damping;
  // The dephasing: the excited grains are those of the last step (the front's own kicks).
  const double phase =
      p_.front_noise > 0
          ? 1.0 - 1.0 / std::sqrt(1.0 + 2.0 * p_.front_noise *
                                            (static_cast<double>(trapped_count_) + p_.gas_exposure +
                                             p_.excited_weight * static_cast<double>(excited_list_.size())) /
                                            static_cast<double>(std::max(1L, heavy_)))
          : 1.0;
  for (int k : active_) {
    for (int d = 0; d < 6; ++d) {
      const int m = neighbour_[6 * k + d];
      if (m < 0 || kind_[m] != heavy || excited_[m]) continue;
      double prob = p_.propagation * phase * gate(m);
      for (int q = 0; q < impurity_neighbours_[m]; ++q) prob *= damping;
      if (uniform() < prob) excite(m);
    }
  }
  excited_list_.insert(excited_list_.end(), next_active_.begin(), next_active_.end());
  // A compact site lets its trapped light grain go (the closing cluster expels them).
  if (p_.trap_release > 0 && trapped_count_ > 0)
    for (std::size_t k = 0; k < trapped_.size(); ++k)
      if (trapped_[k] && !excited_[k] && !(p_.edge_keeps_trapped && edge_[k]) && gate(static_cast<int>(k)) > 0.5 && uniform() < p_.trap_release)
        trapped_[k] = 0, --trapped_count_;
  // 5. recompression and the bowl's gathering of every site not excited (vectorisable: one
  //    FMA per site, and a multiply and a min where the bowl gathers)
  const std::size_t n = compaction_.size();
  const double r = p_.recompression_rate;
  if (p_.gathering_rate == 0.0) {
    for (std::size_t k = 0; k < n; ++k) {
      const double grow = excited_[k] ? 0.0 : r;
      compaction_[k] += grow * (1.0 - compaction_[k]);
    }
  } else {
    const double gather = std::exp(2.0 * p_.gathering_rate);
    for (std::size_t k = 0; k < n; ++k) {
      const double grow = excited_[k] ? 0.0 : r, factor = excited_[k] ? 1.0 : gather;
      compaction_[k] = std::min(1.0, (compaction_[k] + grow * (1.0 - compaction_[k])) * factor);
    }
  }
  std::swap(active_, next_active_);
  ++periods_;
  site_updates_ += static_cast<std::int64_t>(n);
  // Observables
  double c = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (kind_[k] == heavy) c += compaction_[k];
  const double h = static_cast<double>(std::max(1L, heavy_));
  last_.excited_fraction = static_cast<double>(excited_list_.size()) / h;
  last_.mean_compaction = c / h;
  // The closing gate's clock: the periods since the cluster last became compact.
  const bool compact = last_.mean_compaction > p_.compaction_threshold;
  if (compact && !compact_) compact_since_ = periods_;
  compact_ = compact;
  last_.E_Hh = last_.excited_fraction * p_.excitation_energy + p_.quiescent_energy;
  last_.E_Hv = (1.0 - last_.excited_fraction) * p_.excitation_energy;
  last_.delta = delta0_ / std::sqrt(std::max(last_.mean_compaction, 1e-6));
  last_.sigma_Hz = last_.excited_fraction * 0.5 * p_.gap;
  last_.newly_excited = fresh;
  last_.trapped_light = trapped_count_;
  last_.area_fraction = closed_area_fraction_ * last_.mean_compaction;
  last_.light_inside = trapped_count_ + impurities_;
  last_.cluster_size = heavy_;
}

void ChainReaction::run(long periods, std::vector<LatticeObservables>* rows) {
  for (long t = 0; t < periods; ++t) {
    step();
    if (rows) rows->push_back(last_);
  }
}

bool ChainReaction::front_spanned() const {
  // Reached sites touching the leftmost and the rightmost heavy columns (within one spacing).
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < kind_.size(); ++k)
    if (kind_[k] == heavy) lo = std::min(lo, x_[k]), hi = std::max(hi, x_[k]);
  bool left = false, right = false;
  for (std::size_t k = 0; k < kind_.size(); ++k)
    if (reached_[k]) left = left || x_[k] < lo + 1.0, right = right || x_[k] > hi - 1.0;
  return left && right;
}

void ChainReaction::seed_front_at_left() {
  long best = -1;
  for (std::size_t k = 0; k < kind_.size(); ++k)
    if (kind_[k] == heavy && !excited_[k] &&
        (best < 0 || x_[k] < x_[best] - 1e-9 || (std::abs(x_[k] - x_[best]) < 1e-9 && std::abs(y_[k]) < std::abs(y_[best]))))
      best = static_cast<long>(k);
  if (best < 0) return;
  excited_[best] = 1;
  reached_[best] = 1;
  compaction_[best] *= 1.0 - p_.expansion;
  active_.push_back(static_cast<std::int32_t>(best));
  excited_list_.push_back(static_cast<std::int32_t>(best));
}

void ChainReaction::reset_reached() { std::fill(reached_.begin(), reached_.end(), std::uint8_t{0}); }

}  // namespace shallowbox::lattice
