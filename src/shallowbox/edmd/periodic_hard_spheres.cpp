#include "shallowbox/edmd/periodic_hard_spheres.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "shallowbox/core/assert.hpp"
#include "shallowbox/core/units.hpp"
#include "shallowbox/edmd/collision_candidates.hpp"

namespace shallowbox::edmd {

namespace {
constexpr double never = std::numeric_limits<double>::infinity();
constexpr int all_offsets[3] = {-1, 0, 1};
}  // namespace

template <class Heap>
BasicPeriodicHardSpheres<Heap>::BasicPeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions,
                                                         std::vector<Vec3> velocities, double restitution)
    : box_(box) {
  composition_.species.assign(positions.size(), 0);
  composition_.masses = {1.0};
  composition_.restitution = {restitution};
  setup(std::move(positions), std::move(velocities));
}

template <class Heap>
BasicPeriodicHardSpheres<Heap>::BasicPeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions,
                                                         std::vector<Vec3> velocities, GasComposition composition,
                                                         double time)
    : box_(box), composition_(std::move(composition)), now_(time) {
  setup(std::move(positions), std::move(velocities));
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::setup(std::vector<Vec3> positions, std::vector<Vec3> velocities) {
  static_assert(sizeof(Body) == 8 * sizeof(double), "the pair filter reads a body as 8 doubles");
  {
    const Body probe;
    const auto at = [&](const void* field) {
      return static_cast<const char*>(field) - reinterpret_cast<const char*>(&probe);
    };
    if (at(probe.r.data()) != 0 || at(&probe.t) != 3 * sizeof(double) || at(probe.v.data()) != 4 * sizeof(double))
      throw std::logic_error("body layout differs from the pair filter's [r, t, v, -]");
  }
  const std::size_t n = positions.size();
  if (velocities.size() != n) throw InputError("positions and velocities differ in number");
  if (n >= (std::size_t{1} << (31 - image_bits)))  // the pair scan packs a sphere's index with its image
    throw InputError(std::to_string(n) + " spheres: at most " + std::to_string((1 << (31 - image_bits)) - 1) +
                                " in one periodic box");
  const std::size_t species = composition_.masses.size();
  if (composition_.species.size() != n) throw InputError("composition: one species per sphere expected");
  if (composition_.restitution.size() != species * species)
    throw InputError("composition: a species x species restitution table expected");
  for (int s : composition_.species)
    if (s < 0 || static_cast<std::size_t>(s) >= species) throw InputError("composition: species index out of range");
  for (double m : composition_.masses)
    if (!(m > 0.0)) throw InputError("composition: masses must be > 0");
  for (double a : composition_.restitution)
    if (!(a > 0.0 && a <= 1.0)) throw InputError("composition: restitution must be in (0, 1]");
  double widest = 0.0;
  for (int d = 0; d < 3; ++d) {
    if (!(box_(d) >= 3.0) || !std::isfinite(box_(d)))
      throw InputError("box side " + std::to_string(box_(d)) + " sigma: at least 3 sigma needed for the cell lists");
    if (box_(d) > 30000.0) throw InputError("box side above 30000 sigma");
    cells_[d] = static_cast<int>(std::floor(box_(d)));  // cells at least sigma = 1 wide
    cell_size_[d] = box_(d) / cells_[d];
    widest = std::max(widest, cell_size_[d]);
  }
  // Spheres of diameter 1 centred in a cell lie in a cube of side (size + 1): volume bound.
  capacity_ = static_cast<int>(std::floor(std::pow(widest + 1.0, 3) / (pi / 6.0)));
  SB_ASSERT(capacity_ >= 4 && capacity_ <= 32, "cell capacity outside the candidate buffer's design");
  const std::size_t cell_count = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  members_.assign(cell_count * cell_stride, 0);
  spill_stride_ = capacity_ - inline_slots;
  spill_.assign(cell_count * spill_stride_, 0);
  body_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    body_[i].r = positions[i];
    body_[i].v = velocities[i];
    body_[i].t = now_;  // the given state is at the given time
  }
  id_.resize(n);
  std::iota(id_.begin(), id_.end(), 0);
  species_ = composition_.species;
  sort_every_ = 16 * static_cast<std::int64_t>(n) + 1000;
  collision_count_.assign(n, 0);
  prediction_.assign(n, {});
  event_time_.assign(n, never);
  rebuild_events();
  if (overlaps(1e-12) > 0) throw InputError("initial configuration has overlapping spheres");
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::rebuild_events() {
  const std::size_t n = body_.size();
  std::vector<std::int32_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    Body& b = body_[i];
    b.r += b.v * (now_ - b.t);
    b.t = now_;
    for (int d = 0; d < 3; ++d) {
      b.r(d) -= box_(d) * std::floor(b.r(d) / box_(d));
      if (b.r(d) >= box_(d)) b.r(d) = 0.0;  // -tiny wraps to L in rounding
      b.c[d] = static_cast<std::int16_t>(std::clamp(static_cast<int>(b.r(d) / cell_size_[d]), 0, cells_[d] - 1));
    }
    cell[i] = cell_of(b);
  }
  into_cell_order(cell);
  next_sort_ = events_ + sort_every_;
  for (std::size_t i = 0; i < body_.size(); ++i) predict(static_cast<int>(i));
  heap_.build(event_time_);
}

template <class Heap>
std::vector<std::int32_t> BasicPeriodicHardSpheres<Heap>::into_cell_order(const std::vector<std::int32_t>& cell) {
  // Spheres in cell order, so that neighbours in space are neighbours in memory (at 10^5
  // spheres the engine no longer fits the caches; PERFORMANCE.md).
  const std::size_t n = body_.size();
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Ties by the caller's index: the order follows from the state alone, as resumes need.
  std::sort(order.begin(), order.end(), [&](int a, int b) { return cell[a] != cell[b] ? cell[a] < cell[b] : id_[a] < id_[b]; });
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t i = 0; i < n; ++i) v[i] = copy[order[i]];
  };
  permute(body_);
  permute(id_);
  permute(species_);
  permute(collision_count_);
  permute(prediction_);
  permute(event_time_);
  for (std::size_t c = 0; c < members_.size(); c += cell_stride) members_[c] = 0;
  for (std::size_t i = 0; i < n; ++i) insert_in_cell(static_cast<int>(i));
  return order;
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::resort() {
  // The same order without touching the dynamics: every prediction stays valid and moves
  // with its sphere (its partner renumbered), so a re-sort costs no re-prediction.
  const std::size_t n = body_.size();
  std::vector<std::int32_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) cell[i] = cell_of(body_[i]);
  const std::vector<std::int32_t> order = into_cell_order(cell);
  std::vector<std::int32_t> place(n);
  for (std::size_t i = 0; i < n; ++i) place[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  for (Prediction& p : prediction_)
    if (p.partner >= 0) p.partner = place[static_cast<std::size_t>(p.partner)];
  heap_.build(event_time_);
  next_sort_ = events_ + sort_every_;
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::insert_in_cell(int i) {
  Body& b = body_[i];
  const int cell = cell_of(b);
  std::int32_t* block = &members_[static_cast<std::size_t>(cell) * cell_stride];
  const int slot = block[0];
  if (slot >= capacity_) throw std::runtime_error("cell list overflow: spheres overlap (engine inconsistency)");
  member(cell, slot) = i;
  b.slot = static_cast<std::uint8_t>(slot);
  block[0] = slot + 1;
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::remove_from_cell(int i) {
  const int cell = cell_of(body_[i]);
  std::int32_t* block = &members_[static_cast<std::size_t>(cell) * cell_stride];
  const int moved = member(cell, --block[0]);
  member(cell, body_[i].slot) = moved;
  body_[moved].slot = body_[i].slot;
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::synchronise(int i) {
  Body& b = body_[i];
  b.r += b.v * (now_ - b.t);
  b.t = now_;
}

template <class Heap>
template <int Layer>
void BasicPeriodicHardSpheres<Heap>::scan_pairs(int i, int side, Prediction& p) const {
  // Three passes, free of unpredictable branches (they, not the arithmetic, bound the
  // speed; PERFORMANCE.md): gather the candidates of the cells with their image shifts;
  // filter them four at a time (collision_candidates.hpp: approaching, not missing, within
  // the prediction in hand); take the roots of the few left and select the earliest.
  const Body& bi = body_[i];
  // The cells' offsets per axis, known at compile time (loops of fixed length, unrolled):
  // all 27 neighbour cells, or the layer of 9 on side `side` of axis Layer.
  constexpr int nx = Layer == 0 ? 1 : 3, ny = Layer == 1 ? 1 : 3, nz = Layer == 2 ? 1 : 3;
  const int layer[1] = {side};
  const int* ox = Layer == 0 ? layer : all_offsets;
  const int* oy = Layer == 1 ? layer : all_offsets;
  const int* oz = Layer == 2 ? layer : all_offsets;
  constexpr int max_candidates = 27 * 32;
  std::int32_t candidate[max_candidates + 8];
  double shift[3][3];  // per axis, per offset index: the image shift of that neighbour cell
  int z[3], y[3], x[3];
  auto wrap = [&](int d, const int* o, int count, int* out) {
    for (int a = 0; a < count; ++a) {
      int c = bi.c[d] + o[a];
      shift[d][a] = 0.0;
      if (c < 0) c += cells_[d], shift[d][a] = -box_(d);
      else if (c >= cells_[d]) c -= cells_[d], shift[d][a] = box_(d);
      out[a] = c;
    }
  };
  wrap(0, ox, nx, x);
  wrap(1, oy, ny, y);
  wrap(2, oz, nz, z);
  const Vec3 ri = bi.r + bi.v * (now_ - bi.t);
  // One pass over the cells, one 16-byte store per cell: a candidate is stored as
  // (sphere << 5 | its cell's row in seen_from), the three inline slots at once, the list
  // advancing by the true count (the stores, not the loads, bound this loop).
  alignas(32) double seen_from[27][4];  // per neighbour cell: i's position minus its image shift
  using i4 = std::int32_t __attribute__((vector_size(16)));
  int n = 0;
  for (int a = 0; a < nz; ++a)
    for (int b = 0; b < ny; ++b)
      for (int c = 0; c < nx; ++c) {
        const int code = (a * 3 + b) * 3 + c;
        const int cell = cell_index(x[c], y[b], z[a]);
        i4 record;  // [count, slot 0, slot 1, slot 2]
        std::memcpy(&record, &members_[static_cast<std::size_t>(cell) * cell_stride], sizeof record);
        const i4 slots = __builtin_shufflevector(record, record, 1, 2, 3, 3);
        const i4 packed = (slots << image_bits) | code;
        std::memcpy(&candidate[n], &packed, sizeof packed);
        seen_from[code][0] = ri(0) - shift[0][c], seen_from[code][1] = ri(1) - shift[1][b];
        seen_from[code][2] = ri(2) - shift[2][a], seen_from[code][3] = 0.0;
        const int count = record[0];
        if (count > inline_slots) [[unlikely]] {
          const std::int32_t* spill = &spill_[static_cast<std::size_t>(cell) * spill_stride_];
          for (int s = inline_slots; s < count; ++s) candidate[n + s] = spill[s - inline_slots] << image_bits | code;
        }
        n += count;
      }
  // Whole blocks of four: pad with i itself (dv = 0, so never a hit), seen from row 0.
  for (int s = n; s < n + 3; ++s) candidate[s] = i << image_bits;
  alignas(32) double gap[max_candidates + 8], bb[max_candidates + 8], disc[max_candidates + 8];
  std::int32_t hit[max_candidates + 8];
  const int m = filter_collision_candidates({body_[0].r.data(), candidate, seen_from, n, now_, bi.v.data(),
                                             p.pair_time - now_},
                                            gap, bb, disc, hit);
  double best = p.pair_time;
  int best_k = -1;
  for (int s = 0; s < m; ++s) {
    const int h = hit[s];
    // Cancellation-free root (the denominator is > 0 since bb < 0); a pair already touching
    // (gap <= 0) collides now.  The earliest by selection, not by a branch: which candidate
    // wins is as unpredictable as the positions.
    const double t = now_ + std::max(gap[h] / (-bb[h] + std::sqrt(disc[h])), 0.0);
    std::int64_t better = -static_cast<std::int64_t>(t < best);
    asm("" : "+r"(better));  // keeps g++ from turning the selection back into a branch
    best = t < best ? t : best;
    best_k = static_cast<int>(((candidate[h] >> image_bits) & better) | (best_k & ~better));
  }
  if (best_k >= 0) {
    p.pair_time = best;
    p.partner = best_k;
    p.partner_collisions = collision_count_[best_k];
  }
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::predict_cell(int i, Prediction& p) const {
  // Branch-free: the signs of the velocity components are random, so branches on them are
  // mispredicted half the time.
  const Body& b = body_[i];
  double t[3];
  for (int d = 0; d < 3; ++d) {
    const double v = b.v(d);
    const double r = b.r(d) + v * (now_ - b.t);
    const double wall = (b.c[d] + (v > 0.0 ? 1 : 0)) * cell_size_[d];
    const double dt = std::max(0.0, (wall - r) / v);
    t[d] = v != 0.0 ? dt : never;
  }
  const int axis = t[1] < t[0] ? (t[2] < t[1] ? 2 : 1) : (t[2] < t[0] ? 2 : 0);
  p.cell_time = now_ + t[axis];
  p.axis = static_cast<std::int8_t>(axis);
  p.direction = b.v(axis) > 0.0 ? 1 : -1;
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::predict(int i) {
  predict_cell(i, prediction_[i]);
  predict_pairs(i);
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::predict_pairs(int i) {
  Prediction& p = prediction_[i];
  p.pair_time = never;
  p.partner = -1;
  scan_pairs<-1>(i, 0, p);
  event_time_[i] = std::min(p.pair_time, p.cell_time);
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::process_top() {
  const int i = heap_.top();
  Prediction& p = prediction_[i];
  if (event_time_[i] < now_ - 1e-9)
    throw std::runtime_error("engine inconsistency: an event at t = " + std::to_string(event_time_[i]) +
                             " predicted in the past (now " + std::to_string(now_) + ") for sphere " + std::to_string(id_[i]));
  now_ = std::max(now_, event_time_[i]);
  ++events_;
  if (p.cell_time <= p.pair_time) {
    // Cell crossing: keep the pair prediction, scan the layer of 9 cells that became neighbours.
    synchronise(i);
    Body& b = body_[i];
    const int d = p.axis, s = p.direction;
    remove_from_cell(i);
    int c = b.c[d] + s;
    if (c < 0) c += cells_[d], b.r(d) += box_(d);
    else if (c >= cells_[d]) c -= cells_[d], b.r(d) -= box_(d);
    b.c[d] = static_cast<std::int16_t>(c);
    insert_in_cell(i);
    predict_cell(i, p);
    if (d == 0) scan_pairs<0>(i, s, p);
    else if (d == 1) scan_pairs<1>(i, s, p);
    else scan_pairs<2>(i, s, p);
    event_time_[i] = std::min(p.pair_time, p.cell_time);
    heap_.update(i, event_time_);
    return;
  }
  const int k = p.partner;
  if (collision_count_[k] != p.partner_collisions) {
    // Stale: the partner moved on since.  A new pair scan; the crossing time stands (i's
    // velocity and cell are unchanged).
    predict_pairs(i);
    heap_.update(i, event_time_);
    return;
  }
  synchronise(i);
  synchronise(k);
  // The image of k nearest to i: cells are >= sigma and touching spheres are neighbours.
  Vec3 dr = body_[i].r - body_[k].r;
  for (int d = 0; d < 3; ++d) {
    if (dr(d) > 0.5 * box_(d)) dr(d) -= box_(d);
    else if (dr(d) < -0.5 * box_(d)) dr(d) += box_(d);
  }
  const Vec3 normal = dr.normalized();
  const int si = species_[i], sk = species_[k];
  // Core's law for smooth spheres (no tangential impulse, no spin).
  collide_pair_smooth(composition_.restitution[si * composition_.masses.size() + sk], composition_.masses[si],
                      composition_.masses[sk], body_[i].v, body_[k].v, normal);
  ++collision_count_[i];
  ++collision_count_[k];
  ++collisions_;
  predict(i);
  heap_.update(i, event_time_);
  predict(k);
  heap_.update(k, event_time_);
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::run_until(double t) {
  while (!heap_.empty() && event_time_[heap_.top()] <= t) {
    process_top();
    if (events_ >= next_sort_) resort();
  }
  now_ = std::max(now_, t);
  for (std::size_t i = 0; i < body_.size(); ++i) synchronise(static_cast<int>(i));
}

template <class Heap>
void BasicPeriodicHardSpheres<Heap>::run_collisions(std::int64_t n) {
  const std::int64_t target = collisions_ + n;
  while (collisions_ < target && !heap_.empty() && std::isfinite(event_time_[heap_.top()])) {
    process_top();
    if (events_ >= next_sort_) resort();
  }
}

template <class Heap>
std::vector<Vec3> BasicPeriodicHardSpheres<Heap>::positions() {
  std::vector<Vec3> r(body_.size());
  for (std::size_t i = 0; i < body_.size(); ++i) {
    synchronise(static_cast<int>(i));
    r[id_[i]] = body_[i].r;
  }
  return r;
}

template <class Heap>
std::vector<Vec3> BasicPeriodicHardSpheres<Heap>::velocities() const {
  std::vector<Vec3> v(body_.size());
  for (std::size_t i = 0; i < body_.size(); ++i) v[id_[i]] = body_[i].v;
  return v;
}

template <class Heap>
double BasicPeriodicHardSpheres<Heap>::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < body_.size(); ++i) e += 0.5 * mass(static_cast<int>(i)) * body_[i].v.squaredNorm();
  return e;
}

template <class Heap>
Vec3 BasicPeriodicHardSpheres<Heap>::momentum() const {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < body_.size(); ++i) p += mass(static_cast<int>(i)) * body_[i].v;
  return p;
}

template <class Heap>
std::int64_t BasicPeriodicHardSpheres<Heap>::overlaps(double tolerance) {
  for (std::size_t i = 0; i < body_.size(); ++i) synchronise(static_cast<int>(i));
  std::int64_t count = 0;
  const double limit = (1.0 - tolerance) * (1.0 - tolerance);
  for (int i = 0; i < static_cast<int>(body_.size()); ++i) {
    const Body& bi = body_[i];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int off[3] = {dx, dy, dz};
          int c[3];
          Vec3 shift = Vec3::Zero();
          for (int d = 0; d < 3; ++d) {
            c[d] = bi.c[d] + off[d];
            if (c[d] < 0) c[d] += cells_[d], shift(d) = -box_(d);
            else if (c[d] >= cells_[d]) c[d] -= cells_[d], shift(d) = box_(d);
          }
          const int cell = cell_index(c[0], c[1], c[2]);
          for (int s = 0; s < members_[static_cast<std::size_t>(cell) * cell_stride]; ++s) {
            const int k = member(cell, s);
            if (k > i && (bi.r - body_[k].r - shift).squaredNorm() < limit) ++count;
          }
        }
  }
  return count;
}

template class BasicPeriodicHardSpheres<BasicEventHeap<2>>;
template class BasicPeriodicHardSpheres<BasicEventHeap<4>>;
template class BasicPeriodicHardSpheres<BasicEventHeap<8>>;

namespace {
// Maxwellian velocities at kT = 1 for the given masses, zero total momentum, exact kT.
std::vector<Vec3> maxwellian(const std::vector<double>& masses, std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> v;
  double total = 0.0;
  Vec3 p = Vec3::Zero();
  for (double m : masses) {
    const double s = 1.0 / std::sqrt(m);
    v.emplace_back(s * unit(rng), s * unit(rng), s * unit(rng));
    p += m * v.back();
    total += m;
  }
  double e = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] -= p / total;
    e += 0.5 * masses[i] * v[i].squaredNorm();
  }
  if (e > 0.0) {
    const double scale = std::sqrt(1.5 * static_cast<double>(v.size()) / e);
    for (Vec3& u : v) u *= scale;
  }
  return v;
}
}  // namespace

GasState lattice_gas(int n_per_side, double phi, std::uint64_t seed) {
  GasState g;
  const double n = static_cast<double>(n_per_side);
  const double side = std::cbrt(n * n * n * (pi / 6.0) / phi);
  if (side / n < 1.0) throw InputError("packing fraction too high for a simple-cubic start (max pi/6)");
  g.box = Eigen::Vector3d::Constant(side);
  std::mt19937_64 rng(seed);
  const double a = side / n;
  for (int x = 0; x < n_per_side; ++x)
    for (int y = 0; y < n_per_side; ++y)
      for (int z = 0; z < n_per_side; ++z) g.positions.emplace_back((x + 0.5) * a, (y + 0.5) * a, (z + 0.5) * a);
  g.velocities = maxwellian(std::vector<double>(g.positions.size(), 1.0), rng);
  return g;
}

GasState random_gas(const Eigen::Vector3d& box, const std::vector<double>& masses, std::uint64_t seed) {
  GasState g;
  g.box = box;
  const std::size_t count = masses.size();
  // Smallest cubic-pitch lattice with at least `count` sites: pitch a, sites floor(L/a)^3.
  double a = std::cbrt(box.prod() / static_cast<double>(std::max<std::size_t>(count, 1)));
  int side[3];
  auto sites = [&] {
    for (int d = 0; d < 3; ++d) side[d] = static_cast<int>(std::floor(box(d) / a));
    return static_cast<std::size_t>(side[0]) * side[1] * side[2];
  };
  while (sites() < count) a *= 0.999;
  if (a < 1.0 + 1e-9)
    throw InputError(std::to_string(count) + " spheres do not fit a simple-cubic start in this box (pitch " +
                                std::to_string(a) + " sigma < 1)");
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> site(sites());
  std::iota(site.begin(), site.end(), std::size_t{0});
  std::shuffle(site.begin(), site.end(), rng);
  site.resize(count);
  std::sort(site.begin(), site.end());  // spatial order: neighbours in memory are neighbours in space
  for (std::size_t s : site) {
    const int x = static_cast<int>(s % side[0]), y = static_cast<int>((s / side[0]) % side[1]),
              z = static_cast<int>(s / (static_cast<std::size_t>(side[0]) * side[1]));
    g.positions.emplace_back((x + 0.5) * box(0) / side[0], (y + 0.5) * box(1) / side[1], (z + 0.5) * box(2) / side[2]);
  }
  g.velocities = maxwellian(masses, rng);
  return g;
}

double enskog_collision_frequency(double phi) {
  const double number_density = phi / (pi / 6.0);
  const double contact = (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3);
  return 4.0 * number_density * contact * std::sqrt(pi);
}

}  // namespace shallowbox::edmd
