#include "shallowbox/edmd/shallow_box.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "shallowbox/core/assert.hpp"

namespace shallowbox::edmd {

namespace {
constexpr double never = std::numeric_limits<double>::infinity();
inline int wrap(int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); }
}  // namespace

template <class Drive, bool Rough, bool Bowl>
ShallowBox<Drive, Rough, Bowl>::ShallowBox(const Scene& scene, std::vector<Grain> grains, const ShallowBoxOptions& options)
    : drive_(scene.drive.amplitude),
      gravity_(scene.drive.gravity_acceleration()),
      height_(scene.box.height),
      length_x_(scene.box.length_x),
      length_y_(scene.box.length_y),
      options_(options),
      n_species_(static_cast<int>(scene.species.size())),
      grain_(std::move(grains)) {
  periodic_ = scene.box.boundaries == HorizontalBoundary::periodic;
  collapse_ = scene.collapse;
  if (!scene.box.has_plates()) throw InputError("ShallowBox needs a shallow box with plates");
  if (scene.box.bottom == BottomShape::bowl) {
    if constexpr (!Bowl) throw InputError("engine variant without a bowl given a bowl-bottom scene");
    bowl_ = scene.box.bowl();
  }
  if constexpr (!Rough)
    if (!scene_is_smooth(scene)) throw InputError("smooth engine variant given a scene with friction");
  cells_x_ = static_cast<int>(std::floor(length_x_));
  cells_y_ = static_cast<int>(std::floor(length_y_));
  if (cells_x_ < 3 || cells_y_ < 3) throw InputError("box side < 3 sigma: too small for the cell lists");
  cell_x_ = length_x_ / cells_x_;
  cell_y_ = length_y_ / cells_y_;
  for (const Species& s : scene.species) {
    mass_.push_back(s.mass);
    wall_law_.push_back(s.coefficients);
  }
  for (int a = 0; a < n_species_; ++a)
    for (int b = 0; b < n_species_; ++b) pair_law_.push_back(scene.pair_coefficients(a, b));
  const std::size_t n = grain_.size();
  updated_.assign(n, 0.0);
  collision_count_.assign(n, 0);
  last_collision_.assign(n, -never);
  energy_integral_.assign(static_cast<std::size_t>(n_species_), {});
  cell_.assign(n, -1);
  next_.assign(n, -1);
  prev_.assign(n, -1);
  head_.assign(static_cast<std::size_t>(cells_x_) * cells_y_, -1);
  event_.assign(n, {});
  event_time_.assign(n, never);
  const double lid = drive_.position(0.0) + height_ - grain_radius;
  for (std::size_t i = 0; i < n; ++i) {
    Grain& g = grain_[i];
    if (g.species < 0 || g.species >= n_species_) throw InputError("grain with an unknown species index");
    double bottom = drive_.position(0.0) + grain_radius;
    if (Bowl && bowl_) {
      const double dx = g.position.x() - bowl_->centre_x, dy = g.position.y() - bowl_->centre_y;
      bottom += bowl_->curvature * (dx * dx + dy * dy);
    }
    if (!(g.position.z() >= bottom && g.position.z() <= lid))
      throw InputError("grain " + std::to_string(i) + " is not between the plates at t = 0");
    if (periodic_) {
      g.position.x() -= length_x_ * std::floor(g.position.x() / length_x_);
      g.position.y() -= length_y_ * std::floor(g.position.y() / length_y_);
    } else if (!(g.position.x() >= grain_radius && g.position.x() <= length_x_ - grain_radius &&
                 g.position.y() >= grain_radius && g.position.y() <= length_y_ - grain_radius)) {
      throw InputError("grain " + std::to_string(i) + " is not inside the side walls");
    }
    insert_in_cell(static_cast<int>(i), cell_of(g.position));
  }
  if (overlaps(1e-12) > 0) throw InputError("initial configuration has overlapping grains");
  for (std::size_t i = 0; i < n; ++i) predict(static_cast<int>(i));
  heap_.build(event_time_);
}

template <class Drive, bool Rough, bool Bowl>
ContactCoefficients ShallowBox<Drive, Rough, Bowl>::law_for(const ContactCoefficients& law, int i, int k, double approach_speed) {
  bool elastic = false;
  if (collapse_.model == CollapseModel::tc)
    elastic = now_ - last_collision_[i] < collapse_.tc_time || (k >= 0 && now_ - last_collision_[k] < collapse_.tc_time);
  else if (collapse_.model == CollapseModel::restitution_cutoff)
    elastic = approach_speed < collapse_.cutoff_velocity;
  last_collision_[i] = now_;
  if (k >= 0) last_collision_[k] = now_;
  if (!elastic) return law;
  ++collapse_rule_uses_;
  return ContactCoefficients{1.0, -1.0, 0.0, 0.0};  // elastic and smooth
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::next_period() {
  // The drive is 2 pi periodic: shifting every stored time by -2 pi changes nothing but
  // keeps them small.  Event order is unchanged (a uniform shift), so the heap stands.
  now_ -= drive_period;
  for (std::size_t i = 0; i < grain_.size(); ++i) {
    updated_[i] -= drive_period;
    event_time_[i] -= drive_period;
    last_collision_[i] -= drive_period;
  }
  heap_.shift_keys(-drive_period);
  last_instant_ -= drive_period;
  ++periods_;
}

template <class Drive, bool Rough, bool Bowl>
Vec3 ShallowBox<Drive, Rough, Bowl>::position_at(int i, double t) const {
  const double dt = t - updated_[i];
  Vec3 r = grain_[i].position + grain_[i].velocity * dt;
  r.z() -= 0.5 * gravity_ * dt * dt;
  return r;
}

template <class Drive, bool Rough, bool Bowl>
Vec3 ShallowBox<Drive, Rough, Bowl>::velocity_at(int i, double t) const {
  Vec3 v = grain_[i].velocity;
  v.z() -= gravity_ * (t - updated_[i]);
  return v;
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::synchronise(int i) {
  const double dt = now_ - updated_[i];
  if (dt > 0.0) {  // kinetic energy integrals over the free flight, exact
    const Grain& g = grain_[i];
    const double m = mass_[g.species], vz = g.velocity.z();
    EnergyIntegrals& e = energy_integral_[g.species];
    e.horizontal += 0.5 * m * (g.velocity.x() * g.velocity.x() + g.velocity.y() * g.velocity.y()) * dt;
    e.vertical += 0.5 * m * dt * (vz * vz - vz * gravity_ * dt + gravity_ * gravity_ * dt * dt / 3.0);
    if constexpr (Rough) e.rotational += 0.5 * 0.4 * m * grain_radius * grain_radius * g.spin.squaredNorm() * dt;
  }
  grain_[i].position = position_at(i, now_);
  grain_[i].velocity = velocity_at(i, now_);
  updated_[i] = now_;
}

template <class Drive, bool Rough, bool Bowl>
int ShallowBox<Drive, Rough, Bowl>::cell_of(const Vec3& r) const {
  const int cx = std::clamp(static_cast<int>(r.x() / cell_x_), 0, cells_x_ - 1);
  const int cy = std::clamp(static_cast<int>(r.y() / cell_y_), 0, cells_y_ - 1);
  return cy * cells_x_ + cx;
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::insert_in_cell(int i, int cell) {
  cell_[i] = cell;
  prev_[i] = -1;
  next_[i] = head_[cell];
  if (head_[cell] >= 0) prev_[head_[cell]] = i;
  head_[cell] = i;
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::remove_from_cell(int i) {
  if (prev_[i] >= 0) next_[prev_[i]] = next_[i];
  else head_[cell_[i]] = next_[i];
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
}

template <class Drive, bool Rough, bool Bowl>
template <class F>
void ShallowBox<Drive, Rough, Bowl>::for_each_neighbour(int i, F&& f) const {
  const int cx = cell_[i] % cells_x_, cy = cell_[i] / cells_x_;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = cx + dx, ny = cy + dy;
      if (!periodic_ && (nx < 0 || nx >= cells_x_ || ny < 0 || ny >= cells_y_)) continue;  // walls: no images
      const Vec3 shift(nx < 0 ? -length_x_ : nx >= cells_x_ ? length_x_ : 0.0,
                       ny < 0 ? -length_y_ : ny >= cells_y_ ? length_y_ : 0.0, 0.0);
      for (int k = head_[wrap(ny, cells_y_) * cells_x_ + wrap(nx, cells_x_)]; k >= 0; k = next_[k])
        if (k != i) f(k, shift);
    }
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::predict(int i) {
  Event best;
  double best_time = now_ + options_.horizon;  // re-predict then if nothing comes first
  const Vec3 r = position_at(i, now_), v = velocity_at(i, now_);
  // xy cell walls (straight lines: gravity acts along z only).
  const int cx = cell_[i] % cells_x_, cy = cell_[i] / cells_x_;
  const double cell_lo[2] = {cx * cell_x_, cy * cell_y_}, cell_w[2] = {cell_x_, cell_y_};
  for (int d = 0; d < 2; ++d) {
    if (v(d) == 0.0) continue;
    const double wall = cell_lo[d] + (v(d) > 0.0 ? cell_w[d] : 0.0);
    const double t = now_ + std::max(0.0, (wall - r(d)) / v(d));
    if (t < best_time) best_time = t, best = {d, v(d) > 0.0 ? 1 : -1, 0, EventType::cell};
  }
  // Side walls at x, y = R and L - R (vertical, moving vertically: linear in time).
  if (!periodic_) {
    const double length[2] = {length_x_, length_y_};
    for (int d = 0; d < 2; ++d) {
      if (v(d) == 0.0) continue;
      const double wall = v(d) > 0.0 ? length[d] - grain_radius : grain_radius;
      const double t = now_ + std::max(0.0, (wall - r(d)) / v(d));
      if (t < best_time) best_time = t, best = {d, v(d) > 0.0 ? 1 : -1, 0, EventType::side_wall};
    }
  }
  // Plates: core's first-contact solver, statically specialised to the drive.
  const PlateGap bottom = Bowl && bowl_ ? bottom_gap_bowl(now_, r.x(), r.y(), r.z(), v.x(), v.y(), v.z(), gravity_, *bowl_)
                                : bottom_gap(now_, r.z(), v.z(), gravity_);
  // A search that gave up (iteration_limit, sine drive only) proved no contact before the time
  // it stopped at: the grain is re-predicted from there (EventType::none), never let through.
  const ContactResult b = first_plate_contact(drive_, bottom, best_time, options_.contact);
  if (b.status != ContactStatus::no_contact && b.time < best_time)
    best_time = b.time, best = {-1, 0, 0, b.status == ContactStatus::contact ? EventType::bottom : EventType::none};
  const ContactResult l =
      first_plate_contact(drive_, lid_gap(now_, r.z(), v.z(), gravity_, height_), best_time, options_.contact);
  if (l.status != ContactStatus::no_contact && l.time < best_time)
    best_time = l.time, best = {-1, 0, 0, l.status == ContactStatus::contact ? EventType::lid : EventType::none};
  // Pairs: relative motion is linear under common gravity.
  for_each_neighbour(i, [&](int k, const Vec3& shift) {
    const Vec3 dr = r - (position_at(k, now_) + shift);
    const Vec3 dv = v - velocity_at(k, now_);
    const double bdot = dr.dot(dv);
    if (bdot >= 0.0) return;
    const double gap = dr.squaredNorm() - 1.0;
    const double disc = bdot * bdot - dv.squaredNorm() * gap;
    if (disc < 0.0) return;
    const double t = now_ + (gap <= 0.0 ? 0.0 : gap / (-bdot + std::sqrt(disc)));
    if (t < best_time) best_time = t, best = {k, 0, collision_count_[k], EventType::pair};
  });
  event_[i] = best;
  event_time_[i] = best_time;
}

template <class Drive, bool Rough, bool Bowl>
Vec3 ShallowBox<Drive, Rough, Bowl>::collide_with_plate_or_wall(int i, const Vec3& normal, bool plate) {
  Grain& g = grain_[i];
  const Vec3 wall_velocity(0.0, 0.0, drive_.velocity(now_));
  Vec3 J;
  if constexpr (Rough) {
    GrainMotion m{g.velocity, g.spin};
    const double approach = -wall_contact_velocity(m, wall_velocity, normal).dot(normal);
    const CollisionImpulse impulse =
        collide_with_wall(law_for(wall_law_[g.species], i, -1, approach), mass_[g.species], m, wall_velocity, normal);
    g.velocity = m.velocity;
    g.spin = m.spin;
    J = impulse.normal + impulse.tangential;
  } else {
    const double approach = -(g.velocity - wall_velocity).dot(normal);
    J = collide_with_wall_smooth(law_for(wall_law_[g.species], i, -1, approach).normal_restitution, mass_[g.species],
                                 g.velocity, wall_velocity, normal);
  }
  // The floor of the rebound off a plate (CollapseSettings::plate_floor_velocity).
  const double away = (g.velocity - wall_velocity).dot(normal);
  if (plate && away < collapse_.plate_floor_velocity) {
    const double dv = collapse_.plate_floor_velocity - away;
    g.velocity += dv * normal;
    J += mass_[g.species] * dv * normal;
    ++collapse_rule_uses_;
  }
  return J;
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::process_top() {
  const int i = heap_.top();
  const Event e = event_[i];
  const double t = event_time_[i];
  if (t < now_ - 1e-9) {  // cheap enough to check in every build
    std::ostringstream os;
    os << "engine inconsistency: an event at local time " << t << " predicted in the past (now " << now_ << ") for grain "
       << i;
    throw std::runtime_error(os.str());
  }
  if (t == last_instant_) {
    if (++events_at_instant_ > options_.max_events_at_one_instant) {
      std::ostringstream os;
      os << "event-driven engine stalled: " << events_at_instant_ << " events at t = " << t
         << " (inelastic collapse; a collapse rule is needed)";
      throw std::runtime_error(os.str());
    }
  } else {
    last_instant_ = t;
    events_at_instant_ = 0;
  }
  now_ = std::max(now_, t);
  ++events_;
  switch (e.type) {
    case EventType::none:
      break;
    case EventType::cell: {
      synchronise(i);
      int c[2] = {cell_[i] % cells_x_, cell_[i] / cells_x_};
      const int d = e.partner;
      const double length = d == 0 ? length_x_ : length_y_;
      const int n = d == 0 ? cells_x_ : cells_y_;
      c[d] += e.direction;
      if (c[d] < 0) c[d] += n, grain_[i].position(d) += length;
      else if (c[d] >= n) c[d] -= n, grain_[i].position(d) -= length;
      if (!periodic_ && !(c[d] >= 0 && c[d] < n && std::abs(grain_[i].position(d) - 0.5 * length) < 0.5 * length)) {
        // Cheap enough to check in every build (one comparison per crossing): a state whose
        // predictions were damaged would otherwise carry a grain out of the box unnoticed.
        std::ostringstream os;
        os << "engine inconsistency: grain " << i << " crossed a side wall (axis " << d << ", at " << grain_[i].position(d)
           << " sigma)";
        throw std::runtime_error(os.str());
      }
      remove_from_cell(i);
      insert_in_cell(i, c[1] * cells_x_ + c[0]);
      break;
    }
    case EventType::side_wall: {
      synchronise(i);
      Vec3 normal = Vec3::Zero();
      normal(e.partner) = -static_cast<double>(e.direction);  // into the grain
      collide_with_plate_or_wall(i, normal, false);
      ++collision_count_[i];
      ++wall_collisions_;
      break;
    }
    case EventType::bottom:
    case EventType::lid: {
      synchronise(i);
      const bool lid = e.type == EventType::lid;
      Vec3 normal(0.0, 0.0, lid ? -1.0 : 1.0);
      if (Bowl && bowl_ && !lid) {  // the bowl's surface normal, (-dz/dx, -dz/dy, 1) normalised
        const double c2 = 2.0 * bowl_->curvature;
        normal = Vec3(-c2 * (grain_[i].position.x() - bowl_->centre_x), -c2 * (grain_[i].position.y() - bowl_->centre_y), 1.0)
                     .normalized();
      }
      const Vec3 J = collide_with_plate_or_wall(i, normal, true);
      ++collision_count_[i];
      ++plate_collisions_;
      if (on_plate_impact) on_plate_impact({i, lid, periods_, now_, grain_[i].velocity.z(), J.z()});
      break;
    }
    case EventType::pair: {
      const int k = e.partner;
      if (collision_count_[k] != e.partner_collisions) break;  // stale: re-predict below
      synchronise(i);
      synchronise(k);
      Vec3 dr = grain_[i].position - grain_[k].position;
      if (periodic_) {  // the nearest image (touching grains are cell neighbours)
        if (dr.x() > 0.5 * length_x_) dr.x() -= length_x_;
        else if (dr.x() < -0.5 * length_x_) dr.x() += length_x_;
        if (dr.y() > 0.5 * length_y_) dr.y() -= length_y_;
        else if (dr.y() < -0.5 * length_y_) dr.y() += length_y_;
      }
      const int si = grain_[i].species, sk = grain_[k].species;
      const Vec3 n = dr.normalized();
      if constexpr (Rough) {
        GrainMotion a{grain_[i].velocity, grain_[i].spin}, b{grain_[k].velocity, grain_[k].spin};
        const double approach = -pair_contact_velocity(a, b, n).dot(n);
        collide_pair(law_for(pair_law_[si * n_species_ + sk], i, k, approach), mass_[si], mass_[sk], a, b, n);
        grain_[i].velocity = a.velocity;
        grain_[i].spin = a.spin;
        grain_[k].velocity = b.velocity;
        grain_[k].spin = b.spin;
      } else {  // no spin work: core's smooth limit of the same law
        const double approach = -(grain_[i].velocity - grain_[k].velocity).dot(n);
        collide_pair_smooth(law_for(pair_law_[si * n_species_ + sk], i, k, approach).normal_restitution, mass_[si],
                            mass_[sk], grain_[i].velocity, grain_[k].velocity, n);
      }
      ++collision_count_[i];
      ++collision_count_[k];
      ++pair_collisions_;
      predict(k);
      heap_.update(k, event_time_);
      break;
    }
  }
  predict(i);
  heap_.update(i, event_time_);
#ifdef SHALLOWBOX_CHECKS
  check_no_overlap(i);
  if (e.type == EventType::pair) check_no_overlap(e.partner);
#endif
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::check_no_overlap(int i) const {
  const Vec3 ri = position_at(i, now_);
  for_each_neighbour(i, [&](int k, const Vec3& shift) {
    const double d = (ri - position_at(k, now_) - shift).norm();
    if (d < 1.0 - 1e-9) {
      std::ostringstream os;
      os << "engine inconsistency: grains " << i << " and " << k << " overlap (distance " << d << " sigma) in period "
         << periods_ + 1 << " at local time " << now_;
      throw std::runtime_error(os.str());
    }
  });
  double bottom = drive_.position(now_);
  if (Bowl && bowl_) {
    const double dx = ri.x() - bowl_->centre_x, dy = ri.y() - bowl_->centre_y;
    bottom += bowl_->curvature * (dx * dx + dy * dy);
  }
  const double below = bottom + grain_radius - ri.z(), above = ri.z() - (drive_.position(now_) + height_ - grain_radius);
  if (below > 1e-9 || above > 1e-9) {
    std::ostringstream os;
    os << "engine inconsistency: grain " << i << " reaches " << std::max(below, above) << " sigma into the "
       << (below > above ? "bottom plate" : "lid") << " in period " << periods_ + 1 << " at local time " << now_;
    throw std::runtime_error(os.str());
  }
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::run_until(double t) {
  while (true) {
    // The target in local time; at each period boundary, rebase and go on.
    const double local_target = std::min(t - static_cast<double>(periods_) * drive_period, drive_period);
    while (!heap_.empty() && event_time_[heap_.top()] <= local_target) process_top();
    if (local_target < drive_period) {
      now_ = std::max(now_, local_target);
      return;
    }
    now_ = drive_period;
    next_period();
  }
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::run_to_local_time(double t) {
  SB_ASSERT(t >= now_ && t < drive_period, "run_to_local_time outside the current period");
  while (!heap_.empty() && event_time_[heap_.top()] <= t) process_top();
  now_ = std::max(now_, t);
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::run_periods(std::int64_t n) {
  const std::int64_t target = periods_ + n;
  while (periods_ < target) {
    while (!heap_.empty() && event_time_[heap_.top()] <= drive_period) process_top();
    now_ = drive_period;
    next_period();
  }
}

template <class Drive, bool Rough, bool Bowl>
const std::vector<Grain>& ShallowBox<Drive, Rough, Bowl>::grains() {
  for (int i = 0; i < static_cast<int>(grain_.size()); ++i) synchronise(i);
  return grain_;
}

template <class Drive, bool Rough, bool Bowl>
std::int64_t ShallowBox<Drive, Rough, Bowl>::overlaps(double tolerance) {
  grains();
  std::int64_t count = 0;
  const double limit = (1.0 - tolerance) * (1.0 - tolerance);
  const double z = drive_.position(now_), reach = grain_radius * (1.0 - tolerance);
  for (int i = 0; i < static_cast<int>(grain_.size()); ++i) {
    for_each_neighbour(i, [&](int k, const Vec3& shift) {
      if (k > i && (grain_[i].position - grain_[k].position - shift).squaredNorm() < limit) ++count;
    });
    // Grain-plate and grain-wall overlaps: a centre closer than R (less the tolerance) to a
    // plate's surface or a side wall.
    const Vec3& r = grain_[i].position;
    double bottom = z;
    if (Bowl && bowl_) {
      const double dx = r.x() - bowl_->centre_x, dy = r.y() - bowl_->centre_y;
      bottom += bowl_->curvature * (dx * dx + dy * dy);
    }
    if (r.z() - bottom < reach || z + height_ - r.z() < reach) ++count;
    if (!periodic_ && (r.x() < reach || r.x() > length_x_ - reach || r.y() < reach || r.y() > length_y_ - reach)) ++count;
  }
  return count;
}

template <class Drive, bool Rough, bool Bowl>
typename ShallowBox<Drive, Rough, Bowl>::State ShallowBox<Drive, Rough, Bowl>::state() {
  SB_ASSERT(now_ == 0.0, "state() between periods");
  State st;
  st.periods = periods_;
  st.grains = grains();
  st.last_collision = last_collision_;
  st.pair_collisions = pair_collisions_;
  st.plate_collisions = plate_collisions_;
  st.wall_collisions = wall_collisions_;
  st.events = events_;
  st.collapse_rule_uses = collapse_rule_uses_;
  st.collision_count = collision_count_;
  st.cell.assign(cell_.begin(), cell_.end());
  st.next.assign(next_.begin(), next_.end());
  st.prev.assign(prev_.begin(), prev_.end());
  st.head.assign(head_.begin(), head_.end());
  st.event = event_;
  st.event_time = event_time_;
  st.heap = heap_.nodes();
  st.last_instant = last_instant_;
  st.events_at_instant = events_at_instant_;
  return st;
}

template <class Drive, bool Rough, bool Bowl>
void ShallowBox<Drive, Rough, Bowl>::restore(const State& st) {
  const std::size_t n = grain_.size();
  auto refuse = [](const std::string& why) { throw InputError("checkpoint state " + why); };
  if (st.grains.size() != n || st.last_collision.size() != n || st.collision_count.size() != n || st.cell.size() != n ||
      st.next.size() != n || st.prev.size() != n || st.event.size() != n || st.event_time.size() != n ||
      st.heap.size() != n)
    refuse("holds a different number of grains");
  if (st.head.size() != head_.size()) refuse("holds another cell grid");
  const int cells = static_cast<int>(head_.size()), grains = static_cast<int>(n);
  auto grain_or_none = [&](std::int32_t k) { return k >= -1 && k < grains; };
  for (std::size_t i = 0; i < n; ++i) {
    const Grain& g = st.grains[i];
    if (g.species < 0 || g.species >= n_species_) refuse("has a grain of an unknown species");
    if (!g.position.allFinite() || !g.velocity.allFinite() || !g.spin.allFinite()) refuse("has a non-finite grain");
    if (st.cell[i] < 0 || st.cell[i] >= cells || !grain_or_none(st.next[i]) || !grain_or_none(st.prev[i]))
      refuse("has a corrupt cell list");
    const PredictedEvent& e = st.event[i];
    if (static_cast<int>(e.type) > static_cast<int>(EventType::side_wall) ||
        (e.type == EventType::pair && (e.partner < 0 || e.partner >= grains)) ||
        ((e.type == EventType::cell || e.type == EventType::side_wall) && (e.partner < 0 || e.partner > 1)) ||
        e.direction < -1 || e.direction > 1)
      refuse("has a corrupt event prediction");
  }
  for (int c = 0; c < cells; ++c)
    if (!grain_or_none(st.head[static_cast<std::size_t>(c)])) refuse("has a corrupt cell list");
  grain_ = st.grains;
  last_collision_ = st.last_collision;
  periods_ = st.periods;
  now_ = 0.0;
  updated_.assign(n, 0.0);
  collision_count_ = st.collision_count;
  cell_.assign(st.cell.begin(), st.cell.end());
  next_.assign(st.next.begin(), st.next.end());
  prev_.assign(st.prev.begin(), st.prev.end());
  head_.assign(st.head.begin(), st.head.end());
  // Every grain must be in the list of its cell exactly once.
  std::vector<int> seen(n, 0);
  for (int c = 0; c < cells; ++c) {
    std::size_t steps = 0;
    for (int k = head_[static_cast<std::size_t>(c)], before = -1; k >= 0; before = k, k = next_[k]) {
      if (++steps > n || cell_[k] != c || prev_[k] != before || seen[k]++) refuse("has a corrupt cell list");
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (seen[i] != 1) refuse("has a corrupt cell list");
  event_ = st.event;
  event_time_ = st.event_time;
  if (!heap_.restore(st.heap, event_time_)) refuse("has a corrupt event heap");
  last_instant_ = st.last_instant;
  events_at_instant_ = st.events_at_instant;
  pair_collisions_ = st.pair_collisions;
  plate_collisions_ = st.plate_collisions;
  wall_collisions_ = st.wall_collisions;
  events_ = st.events;
  collapse_rule_uses_ = st.collapse_rule_uses;
  if (overlaps(1e-12) > 0) refuse("has overlapping grains");
  // Horizontally inside the box and inside the cell it is listed in (to rounding: a grain can
  // sit on a cell boundary whose crossing is due now); the cell-crossing events rely on it.
  const double tol = 1e-9;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = grain_[i].position.x(), y = grain_[i].position.y();
    const int cx = cell_[i] % cells_x_, cy = cell_[i] / cells_x_;
    if (!(x >= cx * cell_x_ - tol && x <= (cx + 1) * cell_x_ + tol && y >= cy * cell_y_ - tol &&
          y <= (cy + 1) * cell_y_ + tol))
      refuse("has a grain outside the cell it is listed in");
    // A cell crossing goes the way the grain moves, and between walls never out of the box.
    const PredictedEvent& e = event_[i];
    if (e.type == EventType::cell) {
      const int d = e.partner, c = d == 0 ? cx : cy, cells_d = d == 0 ? cells_x_ : cells_y_;
      if (!(grain_[i].velocity(d) * e.direction > 0.0) || (!periodic_ && (c + e.direction < 0 || c + e.direction >= cells_d)))
        refuse("has a cell crossing against the grain's motion or out of the box");
    }
    // A side wall is met moving towards it, and only between walls.
    if (e.type == EventType::side_wall && (periodic_ || !(grain_[i].velocity(e.partner) * e.direction > 0.0)))
      refuse("has a side-wall collision against the grain's motion");
    // Horizontal flight is straight between events, and leaving the cell (or, between walls,
    // touching one) is always among the events predicted: the grain's next event can come no
    // later than that.  (A later one would carry the grain through a wall unnoticed.)
    double bound = std::numeric_limits<double>::infinity();
    const double lo[2] = {cx * cell_x_, cy * cell_y_}, hi[2] = {(cx + 1) * cell_x_, (cy + 1) * cell_y_};
    const double wall_hi[2] = {length_x_ - grain_radius, length_y_ - grain_radius};
    for (int d = 0; d < 2; ++d) {
      const double r = grain_[i].position(d), v = grain_[i].velocity(d);
      if (v == 0.0) continue;
      bound = std::min(bound, v > 0 ? (hi[d] - r) / v : (r - lo[d]) / -v);
      if (!periodic_) bound = std::min(bound, v > 0 ? (wall_hi[d] - r) / v : (r - grain_radius) / -v);
    }
    if (event_time_[i] > std::max(bound, 0.0) + 1e-6)
      refuse("has an event prediction later than the grain leaves its cell");
  }
}

bool scene_is_smooth(const Scene& scene) {
  for (std::size_t a = 0; a < scene.species.size(); ++a) {
    if (scene.species[a].coefficients.static_friction > 0.0) return false;
    for (std::size_t b = 0; b < scene.species.size(); ++b)
      if (scene.pair_coefficients(static_cast<int>(a), static_cast<int>(b)).static_friction > 0.0) return false;
  }
  return true;
}

template class ShallowBox<SineDrive, true, true>;
template class ShallowBox<SineDrive, true, false>;
template class ShallowBox<SineDrive, false, true>;
template class ShallowBox<SineDrive, false, false>;
template class ShallowBox<BiparabolicDrive, true, true>;
template class ShallowBox<BiparabolicDrive, true, false>;
template class ShallowBox<BiparabolicDrive, false, true>;
template class ShallowBox<BiparabolicDrive, false, false>;

}  // namespace shallowbox::edmd
