#include "shallowbox/maps/impact_map.hpp"

#include <cmath>

namespace shallowbox::maps {

char plate_letter(Plate p) { return p == Plate::bottom ? 'b' : 't'; }

std::string to_string(FlightStatus s) {
  switch (s) {
    case FlightStatus::ok: return "ok";
    case FlightStatus::no_impact: return "no_impact";
    case FlightStatus::grazing: return "grazing";
    case FlightStatus::wrong_way: return "wrong_way";
  }
  return "?";
}

namespace {

template <class Drive>
double plate_height(const Drive& d, const SingleGrainModel& m, Plate p, double t) {
  return d.position(t) + (p == Plate::bottom ? grain_radius : m.box_height - grain_radius);
}

Vec3 plate_normal(Plate p) { return {0.0, 0.0, p == Plate::bottom ? 1.0 : -1.0}; }

template <class Drive>
ContactResult contact_with(const Drive& d, const SingleGrainModel& m, Plate p, double t, double z, double v,
                           double t_end, const FlightOptions& o) {
  const PlateGap gap = p == Plate::bottom ? bottom_gap(t, z, v, m.gravity) : lid_gap(t, z, v, m.gravity, m.box_height);
  return first_plate_contact(d, gap, t_end, o.contact);
}

}  // namespace

template <class Drive>
Flight next_impact(const Drive& d, const SingleGrainModel& m, const ImpactPoint& from, std::optional<Plate> target,
                   const FlightOptions& o) {
  Flight f;
  const double t = from.time, v = from.velocity;
  const double z = plate_height(d, m, from.plate, t);
  // A grain "just after an impact" must not move into that plate.
  const double w0 = v - d.velocity(t);
  if ((from.plate == Plate::bottom && w0 < 0.0) || (from.plate == Plate::lid && w0 > 0.0)) {
    f.status = FlightStatus::wrong_way;
    return f;
  }
  ContactResult hit;
  Plate plate = Plate::bottom;
  if (target) {
    plate = *target;
    hit = contact_with(d, m, plate, t, z, v, t + o.horizon, o);
  } else {
    // The opposite plate first (usually the next one), then the plate just left, searched
    // only up to that contact: the same first contact at less cost.
    const Plate other = from.plate == Plate::bottom ? Plate::lid : Plate::bottom;
    const ContactResult far = contact_with(d, m, other, t, z, v, t + o.horizon, o);
    const double limit = far.status == ContactStatus::contact ? far.time : t + o.horizon;
    const ContactResult near = contact_with(d, m, from.plate, t, z, v, limit, o);
    const bool back = near.status == ContactStatus::contact && (far.status != ContactStatus::contact || near.time < far.time);
    hit = back ? near : far;
    plate = back ? from.plate : other;
  }
  if (hit.status != ContactStatus::contact) {
    f.status = FlightStatus::no_impact;
    return f;
  }
  const double t1 = hit.time, u = t1 - t;
  const double v_minus = v - m.gravity * u;
  const double zdot1 = d.velocity(t1);
  const double w = v_minus - zdot1;
  f.flight_time = u;
  f.pre_impact_velocity = v_minus;
  f.relative_impact_velocity = w;
  f.kinetic_integral = v * v * u - v * m.gravity * u * u + m.gravity * m.gravity * u * u * u / 3.0;
  if (std::abs(w) < o.grazing_velocity) {
    f.status = FlightStatus::grazing;
    f.next = {t1, v_minus, plate};
    return f;
  }
  // The post-impact velocity from core's collision law (normal part against a flat plate).
  GrainMotion grain{Vec3(0.0, 0.0, v_minus), Vec3::Zero()};
  collide_with_wall(m.wall, m.mass, grain, Vec3(0.0, 0.0, zdot1), plate_normal(plate));
  f.next = {t1, grain.velocity.z(), plate};

  const double alpha = m.wall.normal_restitution;
  const double dt1_dt = (v_minus - d.velocity(t)) / w;
  const double dt1_dv = -u / w;
  const double dvm_dt = -m.gravity * (dt1_dt - 1.0);
  const double dvm_dv = 1.0 - m.gravity * dt1_dv;
  const double zddot1 = d.acceleration(t1);
  f.jacobian << dt1_dt, dt1_dv, (1.0 + alpha) * zddot1 * dt1_dt - alpha * dvm_dt,
      (1.0 + alpha) * zddot1 * dt1_dv - alpha * dvm_dv;
  f.status = FlightStatus::ok;
  return f;
}

template Flight next_impact(const SineDrive&, const SingleGrainModel&, const ImpactPoint&, std::optional<Plate>,
                            const FlightOptions&);
template Flight next_impact(const BiparabolicDrive&, const SingleGrainModel&, const ImpactPoint&, std::optional<Plate>,
                            const FlightOptions&);

Flight next_impact(const SingleGrainModel& model, const ImpactPoint& from, std::optional<Plate> target,
                   const FlightOptions& options) {
  return std::visit([&](const auto& d) { return next_impact(d, model, from, target, options); }, model.drive());
}

Flight next_bottom_impact(const SingleGrainModel& model, const ImpactPoint& from, const FlightOptions& options,
                          int max_impacts) {
  Flight total;
  total.jacobian = Eigen::Matrix2d::Identity();
  ImpactPoint at = from;
  for (int k = 0; k < max_impacts; ++k) {
    const Flight f = next_impact(model, at, std::nullopt, options);
    if (f.status != FlightStatus::ok) {
      total.status = f.status;
      return total;
    }
    total.jacobian = f.jacobian * total.jacobian;
    total.kinetic_integral += f.kinetic_integral;
    total.flight_time += f.flight_time;
    total.pre_impact_velocity = f.pre_impact_velocity;
    total.relative_impact_velocity = f.relative_impact_velocity;
    total.next = f.next;
    if (f.next.plate == Plate::bottom) {
      total.status = FlightStatus::ok;
      return total;
    }
    at = f.next;
  }
  total.status = FlightStatus::no_impact;  // only lid impacts: no bottom impact within the cap
  return total;
}

FullFlight next_impact_full(const SingleGrainModel& model, const FullState& from, const FlightOptions& options) {
  FullFlight out;
  const Flight f = next_impact(model, from.vertical, std::nullopt, options);
  out.status = f.status;
  if (f.status != FlightStatus::ok) return out;
  FullState s = from;
  s.position += from.horizontal_velocity * f.flight_time;
  GrainMotion grain{Vec3(from.horizontal_velocity.x(), from.horizontal_velocity.y(), f.pre_impact_velocity), from.spin};
  const Vec3 wall_velocity(0.0, 0.0, velocity(model.drive(), f.next.time));
  const CollisionImpulse J = collide_with_wall(model.wall, model.mass, grain, wall_velocity, plate_normal(f.next.plate));
  s.vertical = f.next;
  s.vertical.velocity = grain.velocity.z();  // the same value as the vertical map's
  s.horizontal_velocity = {grain.velocity.x(), grain.velocity.y()};
  s.spin = grain.spin;
  s.sticking = J.sticking;
  out.next = s;
  return out;
}

}  // namespace shallowbox::maps
