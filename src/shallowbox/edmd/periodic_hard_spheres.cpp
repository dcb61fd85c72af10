#include "shallowbox/edmd/periodic_hard_spheres.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "shallowbox/core/assert.hpp"
#include "shallowbox/core/units.hpp"

namespace shallowbox::edmd {

namespace {
constexpr double never = std::numeric_limits<double>::infinity();
inline int wrap(int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); }
}  // namespace

PeriodicHardSpheres::PeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions,
                                         std::vector<Vec3> velocities, double restitution)
    : box_(box), law_{restitution, -1.0, 0.0, 0.0}, position_(std::move(positions)), velocity_(std::move(velocities)) {
  const std::size_t n = position_.size();
  if (velocity_.size() != n) throw std::invalid_argument("positions and velocities differ in number");
  for (int d = 0; d < 3; ++d) {
    cells_(d) = static_cast<int>(std::floor(box_(d)));  // cells at least sigma = 1 wide
    if (cells_(d) < 3) throw std::invalid_argument("box side < 3 sigma: too small for the cell lists");
    cell_size_(d) = box_(d) / cells_(d);
  }
  updated_.assign(n, 0.0);
  collision_count_.assign(n, 0);
  cell_.assign(n, -1);
  next_.assign(n, -1);
  prev_.assign(n, -1);
  head_.assign(static_cast<std::size_t>(cells_.prod()), -1);
  event_.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) position_[i](d) -= box_(d) * std::floor(position_[i](d) / box_(d));
    insert_in_cell(static_cast<int>(i), cell_of(position_[i]));
  }
  if (overlaps(1e-12) > 0) throw std::invalid_argument("initial configuration has overlapping spheres");
  event_time_.assign(n, never);
  for (std::size_t i = 0; i < n; ++i) predict(static_cast<int>(i));
  heap_.build(event_time_);
}

int PeriodicHardSpheres::cell_of(const Vec3& r) const {
  int c[3];
  for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(r(d) / cell_size_(d)), 0, cells_(d) - 1);
  return (c[2] * cells_(1) + c[1]) * cells_(0) + c[0];
}

void PeriodicHardSpheres::insert_in_cell(int i, int cell) {
  cell_[i] = cell;
  prev_[i] = -1;
  next_[i] = head_[cell];
  if (head_[cell] >= 0) prev_[head_[cell]] = i;
  head_[cell] = i;
}

void PeriodicHardSpheres::remove_from_cell(int i) {
  if (prev_[i] >= 0) next_[prev_[i]] = next_[i];
  else head_[cell_[i]] = next_[i];
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
}

void PeriodicHardSpheres::synchronise(int i) {
  position_[i] += velocity_[i] * (now_ - updated_[i]);
  updated_[i] = now_;
}

template <class F>
void PeriodicHardSpheres::for_each_neighbour(int i, F&& f) const {
  const int c = cell_[i];
  const int cx = c % cells_(0), cy = (c / cells_(0)) % cells_(1), cz = c / (cells_(0) * cells_(1));
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy, nz = cz + dz;
        const Vec3 shift((nx < 0 ? -box_(0) : nx >= cells_(0) ? box_(0) : 0.0),
                         (ny < 0 ? -box_(1) : ny >= cells_(1) ? box_(1) : 0.0),
                         (nz < 0 ? -box_(2) : nz >= cells_(2) ? box_(2) : 0.0));
        const int cell = (wrap(nz, cells_(2)) * cells_(1) + wrap(ny, cells_(1))) * cells_(0) + wrap(nx, cells_(0));
        for (int k = head_[cell]; k >= 0; k = next_[k])
          if (k != i) f(k, shift);
      }
}

void PeriodicHardSpheres::predict(int i) {
  Event best;
  best.time = never;
  // Cell crossing: the earliest wall of i's cell it reaches.
  const int c = cell_[i];
  const int ci[3] = {c % cells_(0), (c / cells_(0)) % cells_(1), c / (cells_(0) * cells_(1))};
  const Vec3 r = position_[i] + velocity_[i] * (now_ - updated_[i]);
  for (int d = 0; d < 3; ++d) {
    const double v = velocity_[i](d);
    if (v == 0.0) continue;
    const double wall = (v > 0.0 ? ci[d] + 1 : ci[d]) * cell_size_(d);
    const double dt = std::max(0.0, (wall - r(d)) / v);
    if (now_ + dt < best.time) best = {now_ + dt, d, v > 0.0 ? 1 : -1, 0, EventType::cell};
  }
  // Pair collisions with the 27 neighbour cells, images from the wrap.
  for_each_neighbour(i, [&](int k, const Vec3& shift) {
    const Vec3 dr = r - (position_[k] + velocity_[k] * (now_ - updated_[k]) + shift);
    const Vec3 dv = velocity_[i] - velocity_[k];
    const double b = dr.dot(dv);
    if (b >= 0.0) return;  // separating
    const double v2 = dv.squaredNorm();
    const double gap = dr.squaredNorm() - 1.0;
    const double disc = b * b - v2 * gap;
    if (disc < 0.0) return;  // misses
    // Cancellation-free root; a pair already touching (gap <= 0, approaching) collides now.
    const double dt = gap <= 0.0 ? 0.0 : gap / (-b + std::sqrt(disc));
    if (now_ + dt < best.time) best = {now_ + dt, k, 0, collision_count_[k], EventType::pair};
  });
  event_[i] = best;
  event_time_[i] = best.time;
}

void PeriodicHardSpheres::process_top() {
  const int i = heap_.top();
  const Event e = event_[i];
  SB_ASSERT(e.time >= now_ - 1e-12, "event in the past");
  now_ = std::max(now_, e.time);
  ++events_;
  if (e.type == EventType::cell) {
    synchronise(i);
    const int c = cell_[i];
    int ci[3] = {c % cells_(0), (c / cells_(0)) % cells_(1), c / (cells_(0) * cells_(1))};
    const int d = e.partner;
    ci[d] += e.direction;
    if (ci[d] < 0) {
      ci[d] += cells_(d);
      position_[i](d) += box_(d);
    } else if (ci[d] >= cells_(d)) {
      ci[d] -= cells_(d);
      position_[i](d) -= box_(d);
    }
    remove_from_cell(i);
    insert_in_cell(i, (ci[2] * cells_(1) + ci[1]) * cells_(0) + ci[0]);
    predict(i);
    heap_.update(i, event_time_);
    return;
  }
  const int k = e.partner;
  if (e.type != EventType::pair || collision_count_[k] != e.partner_collisions) {
    predict(i);  // stale: the partner moved on since
    heap_.update(i, event_time_);
    return;
  }
  synchronise(i);
  synchronise(k);
  // The image of k nearest to i: cells are >= sigma and touching spheres are neighbours.
  Vec3 dr = position_[i] - position_[k];
  for (int d = 0; d < 3; ++d) {
    if (dr(d) > 0.5 * box_(d)) dr(d) -= box_(d);
    else if (dr(d) < -0.5 * box_(d)) dr(d) += box_(d);
  }
  const Vec3 normal = dr.normalized();
  GrainMotion a{velocity_[i], Vec3::Zero()}, b{velocity_[k], Vec3::Zero()};
  collide_pair(law_, 1.0, 1.0, a, b, normal);
  velocity_[i] = a.velocity;
  velocity_[k] = b.velocity;
  ++collision_count_[i];
  ++collision_count_[k];
  ++collisions_;
  predict(i);
  heap_.update(i, event_time_);
  predict(k);
  heap_.update(k, event_time_);
}

void PeriodicHardSpheres::run_until(double t) {
  while (!heap_.empty() && event_time_[heap_.top()] <= t) process_top();
  now_ = std::max(now_, t);
}

void PeriodicHardSpheres::run_collisions(std::int64_t n) {
  const std::int64_t target = collisions_ + n;
  while (collisions_ < target && !heap_.empty() && std::isfinite(event_time_[heap_.top()])) process_top();
}

const std::vector<Vec3>& PeriodicHardSpheres::positions() {
  for (std::size_t i = 0; i < position_.size(); ++i) synchronise(static_cast<int>(i));
  return position_;
}

double PeriodicHardSpheres::kinetic_energy() const {
  double e = 0.0;
  for (const Vec3& v : velocity_) e += 0.5 * v.squaredNorm();
  return e;
}

Vec3 PeriodicHardSpheres::momentum() const {
  Vec3 p = Vec3::Zero();
  for (const Vec3& v : velocity_) p += v;
  return p;
}

std::int64_t PeriodicHardSpheres::overlaps(double tolerance) {
  positions();
  std::int64_t count = 0;
  const double limit = (1.0 - tolerance) * (1.0 - tolerance);
  for (int i = 0; i < static_cast<int>(position_.size()); ++i)
    for_each_neighbour(i, [&](int k, const Vec3& shift) {
      if (k > i && (position_[i] - position_[k] - shift).squaredNorm() < limit) ++count;
    });
  return count;
}

GasState lattice_gas(int n_per_side, double phi, std::uint64_t seed) {
  GasState g;
  const double n = static_cast<double>(n_per_side);
  const double side = std::cbrt(n * n * n * (pi / 6.0) / phi);
  if (side / n < 1.0) throw std::invalid_argument("packing fraction too high for a simple-cubic start (max pi/6)");
  g.box = Eigen::Vector3d::Constant(side);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> maxwell(0.0, 1.0);
  const double a = side / n;
  for (int x = 0; x < n_per_side; ++x)
    for (int y = 0; y < n_per_side; ++y)
      for (int z = 0; z < n_per_side; ++z) {
        g.positions.emplace_back((x + 0.5) * a, (y + 0.5) * a, (z + 0.5) * a);
        g.velocities.emplace_back(maxwell(rng), maxwell(rng), maxwell(rng));
      }
  Vec3 mean = Vec3::Zero();
  for (const Vec3& v : g.velocities) mean += v;
  mean /= static_cast<double>(g.velocities.size());
  double e = 0.0;
  for (Vec3& v : g.velocities) {
    v -= mean;
    e += 0.5 * v.squaredNorm();
  }
  const double scale = std::sqrt(1.5 * static_cast<double>(g.velocities.size()) / e);  // kT = 1
  for (Vec3& v : g.velocities) v *= scale;
  return g;
}

double enskog_collision_frequency(double phi) {
  const double number_density = phi / (pi / 6.0);
  const double contact = (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3);
  return 4.0 * number_density * contact * std::sqrt(pi);
}

}  // namespace shallowbox::edmd
