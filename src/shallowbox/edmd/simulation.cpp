#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/checkpoint_format.hpp"
#include "shallowbox/edmd/heavy_cluster.hpp"

namespace shallowbox::edmd {

std::vector<Grain> random_mixture(const Scene& scene, std::uint64_t seed) {
  const bool walls = scene.box.boundaries == HorizontalBoundary::walls;
  const double usable_x = scene.box.length_x - (walls ? 1.0 : 0.0), usable_y = scene.box.length_y - (walls ? 1.0 : 0.0);
  const int nx = static_cast<int>(std::floor(usable_x / 1.01)), ny = static_cast<int>(std::floor(usable_y / 1.01));
  const long sites = static_cast<long>(nx) * ny;
  const long n = scene.grain_count();
  if (n > sites)
    throw InputError("cannot place " + std::to_string(n) + " grains on " + std::to_string(sites) +
                                " lattice sites of pitch 1.01 sigma (a denser start is not implemented)");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<long> order(static_cast<std::size_t>(sites));
  for (long k = 0; k < sites; ++k) order[static_cast<std::size_t>(k)] = k;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> species;
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    for (long c = 0; c < scene.species[s].count; ++c) species.push_back(static_cast<int>(s));
  const double px = usable_x / nx, py = usable_y / ny, jitter_x = 0.5 * (px - 1.0), jitter_y = 0.5 * (py - 1.0);
  const double x0 = walls ? 0.5 : 0.0, y0 = walls ? 0.5 : 0.0;
  const BowlShape bowl = scene.box.bowl();
  std::vector<Grain> grains;
  for (long k = 0; k < n; ++k) {
    const long site = order[static_cast<std::size_t>(k)];
    Grain g;
    g.species = species[static_cast<std::size_t>(k)];
    g.position.x() = x0 + (static_cast<double>(site % nx) + 0.5) * px + jitter_x * (2.0 * U(rng) - 1.0);
    g.position.y() = y0 + (static_cast<double>(site / nx) + 0.5) * py + jitter_y * (2.0 * U(rng) - 1.0);
    const double dx = g.position.x() - bowl.centre_x, dy = g.position.y() - bowl.centre_y;
    const double floor = 0.5 + bowl.curvature * (dx * dx + dy * dy), ceiling = scene.box.height - 0.5;
    g.position.z() = floor + (ceiling - floor) * (0.05 + 0.9 * U(rng));  // Z(0) = 0
    g.velocity = Vec3(0.1 * (2.0 * U(rng) - 1.0), 0.1 * (2.0 * U(rng) - 1.0), 0.1 * (2.0 * U(rng) - 1.0));
    grains.push_back(g);
  }
  return grains;
}

namespace {
template <class Drive>
Simulation::Engine engine_for(const Scene& scene, std::vector<Grain> grains, bool rough, bool bowl) {
  using E = Simulation::Engine;
  if (rough && bowl) return E(std::in_place_type<ShallowBox<Drive, true, true>>, scene, std::move(grains));
  if (rough) return E(std::in_place_type<ShallowBox<Drive, true, false>>, scene, std::move(grains));
  if (bowl) return E(std::in_place_type<ShallowBox<Drive, false, true>>, scene, std::move(grains));
  return E(std::in_place_type<ShallowBox<Drive, false, false>>, scene, std::move(grains));
}
}  // namespace

Simulation::Engine Simulation::make_engine(const Scene& scene, std::vector<Grain> grains, bool general) {
  const bool rough = general || !scene_is_smooth(scene), bowl = general || scene.box.bottom == BottomShape::bowl;
  if (scene.drive.waveform == WaveformKind::sine) return engine_for<SineDrive>(scene, std::move(grains), rough, bowl);
  return engine_for<BiparabolicDrive>(scene, std::move(grains), rough, bowl);
}

namespace {
template <class Drive>
LoneGrain lone_grain(const Scene& one, int species, int transient, int average) {
  Grain g;
  g.species = species;
  g.position = Vec3(0.5 * one.box.length_x, 0.5 * one.box.length_y, 0.5 * one.box.height);
  ShallowBox<Drive> box(one, {g});
  box.run_periods(transient);
  LoneGrain out;
  out.state = box.grains()[0];
  box.reset_energy_integrals();
  box.run_periods(average);
  box.grains();
  out.vertical_energy = box.energy_integrals()[species].vertical / (drive_period * average);
  return out;
}
}  // namespace

LoneGrain lone_grain_on_fixed_point(const Scene& scene, int species, int transient, int average) {
  Scene one = scene;
  for (auto& s : one.species) s.count = 0;
  one.species.at(species).count = 1;
  if (scene.drive.waveform == WaveformKind::sine) return lone_grain<SineDrive>(one, species, transient, average);
  return lone_grain<BiparabolicDrive>(one, species, transient, average);
}

double lone_grain_vertical_energy(const Scene& scene, int species, int transient, int average) {
  return lone_grain_on_fixed_point(scene, species, transient, average).vertical_energy;
}

std::string Simulation::engine_variant() const {
  static const char* names[] = {"sine, rough, bowl",        "sine, rough, flat",        "sine, smooth, bowl",
                                "sine, smooth, flat",       "biparabolic, rough, bowl", "biparabolic, rough, flat",
                                "biparabolic, smooth, bowl", "biparabolic, smooth, flat"};
  return names[engine_->index()];
}

Simulation::Simulation(const Scene& scene, std::uint64_t seed, const SimulationOptions& options)
    : scene_(scene), options_(options), seed_(seed), heavy_(scene.heavy_species()), light_(scene.light_species()) {
  engine_.emplace(make_engine(scene, random_mixture(scene, seed), options.general_engine));
  attach();
}

Simulation::Simulation(const Scene& scene, std::vector<Grain> grains, std::uint64_t seed, const std::string& what,
                       const SimulationOptions& options)
    : scene_(scene), options_(options), seed_(seed), heavy_(scene.heavy_species()), light_(scene.light_species()) {
  std::vector<long> count(scene.species.size(), 0);
  for (const Grain& g : grains) {
    if (g.species < 0 || g.species >= static_cast<int>(scene.species.size()))
      throw InputError(what + ": a grain of species index " + std::to_string(g.species) + ", the scene has " +
                       std::to_string(scene.species.size()) + " species");
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(g.position(d)) || !std::isfinite(g.velocity(d)) || !std::isfinite(g.spin(d)))
        throw InputError(what + ": a grain with a position, velocity or spin that is not a finite number");
    // Inside the box seen from above (the cell lists need it; overlaps() below checks the rest).
    if (g.position.x() < 0 || g.position.x() >= scene.box.length_x || g.position.y() < 0 || g.position.y() >= scene.box.length_y)
      throw InputError(what + ": a grain at (x, y) = (" + number_text(g.position.x()) + ", " + number_text(g.position.y()) +
                       ") sigma, outside the box's [0, " + number_text(scene.box.length_x) + ") x [0, " +
                       number_text(scene.box.length_y) + ")");
    ++count[static_cast<std::size_t>(g.species)];
  }
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    if (count[s] != scene.species[s].count)
      throw InputError(what + ": " + std::to_string(count[s]) + " grains of species \"" + scene.species[s].name +
                       "\", the scene has species." + scene.species[s].name + ".count = " +
                       std::to_string(scene.species[s].count));
  try {
    engine_.emplace(make_engine(scene, std::move(grains), options.general_engine));
  } catch (const InputError& e) {  // the engine's own checks (overlapping grains, a grain not between the plates)
    throw InputError(what + ": " + e.what() + ": not a state of this scene's box");
  }
  if (const std::int64_t n = overlaps(); n > 0)
    throw InputError(what + ": " + std::to_string(n) +
                     " overlaps (grain pairs closer than sigma, or grains closer than sigma/2 to a plate or side wall at "
                     "the drive's phase 0): not a state of this scene's box");
  attach();
}

void Simulation::attach() {
  species_of_.clear();
  role_.clear();
  for (const Grain& g : grains()) {
    species_of_.push_back(g.species);
    role_.push_back(g.species == heavy_ ? 1 : g.species == light_ ? 2 : 0);
  }
  std::visit(
      [&](auto& e) {
        e.on_plate_impact = [this](const PlateImpactRecord& r) {
          const int s = species_of_[static_cast<std::size_t>(r.grain)];
          if (s == heavy_) impulse_H_ += r.impulse_z;
          if (s == light_) impulse_L_ += r.impulse_z;
        };
      },
      *engine_);
}

namespace {

// delta and sigma_Hz of the heavy grains (physics.md): mean quadratic radius about their
// centre (circular mean and minimum images with periodic sides), std of their heights.
void heavy_cluster_shape(const Scene& scene, const std::vector<Grain>& gs, int heavy, PeriodObservables& row) {
  const bool periodic = scene.box.boundaries == HorizontalBoundary::periodic;
  const double Lx = scene.box.length_x, Ly = scene.box.length_y;
  double sx = 0, cx = 0, sy = 0, cy = 0, mx = 0, my = 0, z = 0, z2 = 0;
  long n = 0;
  for (const Grain& g : gs) {
    if (g.species != heavy) continue;
    ++n;
    sx += std::sin(2 * pi * g.position.x() / Lx), cx += std::cos(2 * pi * g.position.x() / Lx);
    sy += std::sin(2 * pi * g.position.y() / Ly), cy += std::cos(2 * pi * g.position.y() / Ly);
    mx += g.position.x(), my += g.position.y();
    z += g.position.z(), z2 += g.position.z() * g.position.z();
  }
  if (n == 0) return;
  const double nn = static_cast<double>(n);
  const double centre_x = periodic ? Lx * (std::atan2(-sx, -cx) + pi) / (2 * pi) : mx / nn;
  const double centre_y = periodic ? Ly * (std::atan2(-sy, -cy) + pi) / (2 * pi) : my / nn;
  double r2 = 0;
  for (const Grain& g : gs) {
    if (g.species != heavy) continue;
    double dx = g.position.x() - centre_x, dy = g.position.y() - centre_y;
    if (periodic) dx -= Lx * std::round(dx / Lx), dy -= Ly * std::round(dy / Ly);
    r2 += dx * dx + dy * dy;
  }
  row.delta = std::sqrt(r2 / nn);
  row.sigma_Hz = std::sqrt(std::max(0.0, z2 / nn - (z / nn) * (z / nn)));
}

}  // namespace

void Simulation::run_period() {
  PeriodObservables row;
  impulse_H_ = impulse_L_ = 0.0;
  std::visit(
      [&](auto& e) {
        const std::int64_t pc = e.pair_collisions(), lc = e.plate_collisions(), wc = e.wall_collisions(),
                           cu = e.collapse_rule_uses();
        // Energies: exact time integrals over the period / T.  delta and sigma_Hz at the
        // instant the box is lowest (3 pi/2, both waveforms).
        e.grains();  // every grain at the period start, so the integrals cover exactly this period
        e.reset_energy_integrals();
        e.run_to_local_time(1.5 * pi);
        const std::vector<Grain>& lowest = e.grains();
        heavy_cluster_shape(scene_, lowest, heavy_, row);
        positions_.resize(lowest.size());
        for (std::size_t k = 0; k < lowest.size(); ++k) positions_[k] = lowest[k].position;
        const HeavyCluster cluster = largest_heavy_cluster(positions_, role_, scene_.box.length_x, scene_.box.length_y,
                                                           scene_.box.boundaries == HorizontalBoundary::periodic);
        row.cluster_size = cluster.size;
        row.cluster_light_inside = cluster.light_inside;
        row.cluster_area_fraction = cluster.area_fraction;
        row.cluster_offset = cluster.centre_offset;
        e.run_periods(1);
        e.grains();
        const auto& integral = e.energy_integrals();
        auto per_grain = [&](int s, double EnergyIntegrals::*part) {
          const long n = s >= 0 ? scene_.species[s].count : 0;
          return n > 0 ? integral[s].*part / (drive_period * static_cast<double>(n)) : 0.0;
        };
        row.E_Hh = per_grain(heavy_, &EnergyIntegrals::horizontal);
        row.E_Hv = per_grain(heavy_, &EnergyIntegrals::vertical);
        row.E_Lh = per_grain(light_, &EnergyIntegrals::horizontal);
        row.E_Lv = per_grain(light_, &EnergyIntegrals::vertical);
        double rotation = 0.0;
        for (const EnergyIntegrals& x : integral) rotation += x.rotational;
        if (!species_of_.empty()) row.E_rot = rotation / (drive_period * static_cast<double>(species_of_.size()));
        row.pair_collisions = e.pair_collisions() - pc;
        row.plate_collisions = e.plate_collisions() - lc;
        row.wall_collisions = e.wall_collisions() - wc;
        row.collapse_rule_uses = e.collapse_rule_uses() - cu;
        row.impulse_H = impulse_H_;
        row.impulse_L = impulse_L_;
        rows_.push_back(row);
      },
      *engine_);
}

std::int64_t Simulation::events() const {
  return std::visit([](const auto& e) { return e.events(); }, *engine_);
}

std::int64_t Simulation::overlaps() {
  return std::visit([](auto& e) { return e.overlaps(); }, *engine_);
}

const std::vector<Grain>& Simulation::grains() {
  return std::visit([](auto& e) -> const std::vector<Grain>& { return e.grains(); }, *engine_);
}

// Checkpoint file: "SBCK" v2.  Identity first (seed, grain count, the resolved physics of the
// scene as TOML), then the engine's whole state (EngineState: grains and every piece of event
// bookkeeping), then the observable rows, then a CRC-32 of all of it.  Raw doubles of this
// machine: checkpoints are for resuming here, not for exchange.
namespace {
constexpr char magic[4] = {'S', 'B', 'C', 'K'};
constexpr std::uint32_t version = 2;
using checkpoint::put;

// What makes two runs the same run: everything but the tiers' sections, the description and
// the run's length and I/O cadence (which resuming may change).
std::string physics_text(const Scene& scene) {
  Scene physics = scene;
  physics.description.clear();
  physics.maps.reset();
  physics.lattice.reset();
  physics.analysis.reset();
  physics.simulation.reset();
  return to_toml(physics);
}

// The first line where two TOML texts differ, for a message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string lx, ly;
  while (true) {
    const bool gx = static_cast<bool>(std::getline(x, lx)), gy = static_cast<bool>(std::getline(y, ly));
    if (!gx && !gy) return "";
    if (!gx) lx = "(nothing)";
    if (!gy) ly = "(nothing)";
    if (lx != ly) return "'" + lx + "' in the checkpoint, '" + ly + "' in the scene";
  }
}
}  // namespace

void Simulation::write_checkpoint(const std::filesystem::path& path) {
  std::string out = checkpoint::header(magic, version);
  put(out, seed_);
  put(out, static_cast<std::uint64_t>(scene_.grain_count()));
  checkpoint::put_string(out, physics_text(scene_));
  std::visit(
      [&](auto& e) {
        const EngineState st = e.state();
        put(out, st.periods);
        for (std::size_t i = 0; i < st.grains.size(); ++i) {
          const Grain& g = st.grains[i];
          for (int d = 0; d < 3; ++d) put(out, g.position(d)), put(out, g.velocity(d)), put(out, g.spin(d));
          put(out, static_cast<std::int32_t>(g.species));
          put(out, st.last_collision[i]);
          put(out, st.collision_count[i]);
          put(out, st.cell[i]), put(out, st.next[i]), put(out, st.prev[i]);
          const PredictedEvent& ev = st.event[i];
          put(out, ev.partner), put(out, ev.direction), put(out, ev.partner_collisions), put(out, static_cast<std::uint8_t>(ev.type));
          put(out, st.event_time[i]);
          put(out, st.heap[i].key), put(out, st.heap[i].particle);
        }
        checkpoint::put_vector(out, st.head);
        put(out, st.pair_collisions), put(out, st.plate_collisions), put(out, st.wall_collisions);
        put(out, st.events), put(out, st.collapse_rule_uses);
        put(out, st.last_instant), put(out, st.events_at_instant);
      },
      *engine_);
  put(out, static_cast<std::uint64_t>(rows_.size()));
  for (const PeriodObservables& r : rows_) put(out, r);
  checkpoint::seal(out);
  write_file_atomically(path, out);
}

Simulation::Simulation(const Scene& scene, const std::filesystem::path& checkpoint, const SimulationOptions& options)
    : scene_(scene), options_(options), heavy_(scene.heavy_species()), light_(scene.light_species()) {
  auto fail = [&](const std::string& why) { throw CheckpointError(checkpoint.string() + ": " + why); };
  std::ifstream in(checkpoint, std::ios::binary | std::ios::ate);
  if (!in) fail("cannot open checkpoint");
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) fail("cannot read checkpoint");
  {
    std::istringstream head(bytes.substr(0, 8));
    if (!checkpoint::read_header(head, magic, version)) fail("not a shallowbox checkpoint of version 2");
  }
  if (!checkpoint::seal_intact(bytes)) fail("corrupt checkpoint (its CRC-32 does not match: truncated or altered)");
  checkpoint::Reader r(std::string_view(bytes).substr(8, bytes.size() - 8 - sizeof(std::uint32_t)));
  std::uint64_t n = 0;
  std::string physics;
  if (!r.get(seed_) || !r.get(n) || !r.get_string(physics)) fail("truncated checkpoint");
  if (n != static_cast<std::uint64_t>(scene.grain_count()))
    fail("written for " + std::to_string(n) + " grains, the scene has " + std::to_string(scene.grain_count()));
  if (const std::string here = physics_text(scene); physics != here)
    fail("written for another scene: " + first_difference(physics, here));
  EngineState st;
  bool ok = r.get(st.periods) && st.periods >= 0;
  if (ok && n > r.remaining()) ok = false;  // before allocating: each grain takes far more than a byte
  if (ok) {
    st.grains.resize(n), st.last_collision.resize(n), st.collision_count.resize(n), st.cell.resize(n), st.next.resize(n),
        st.prev.resize(n), st.event.resize(n), st.event_time.resize(n), st.heap.resize(n);
  }
  for (std::uint64_t i = 0; ok && i < n; ++i) {
    Grain& g = st.grains[i];
    for (int d = 0; d < 3; ++d) ok = ok && r.get(g.position(d)) && r.get(g.velocity(d)) && r.get(g.spin(d));
    std::int32_t species = 0;
    std::uint8_t type = 0;
    PredictedEvent& ev = st.event[i];
    ok = ok && r.get(species) && r.get(st.last_collision[i]) && r.get(st.collision_count[i]) && r.get(st.cell[i]) &&
         r.get(st.next[i]) && r.get(st.prev[i]) && r.get(ev.partner) && r.get(ev.direction) &&
         r.get(ev.partner_collisions) && r.get(type) && r.get(st.event_time[i]) && r.get(st.heap[i].key) &&
         r.get(st.heap[i].particle);
    g.species = species;
    ev.type = static_cast<PredictedEventType>(type);
  }
  ok = ok && r.get_vector(st.head) && r.get(st.pair_collisions) && r.get(st.plate_collisions) && r.get(st.wall_collisions) &&
       r.get(st.events) && r.get(st.collapse_rule_uses) && r.get(st.last_instant) && r.get(st.events_at_instant);
  std::uint64_t rows = 0;
  ok = ok && r.get(rows);
  if (!ok) fail("truncated checkpoint");
  if (rows != static_cast<std::uint64_t>(st.periods) || r.remaining() != rows * sizeof(PeriodObservables))
    fail("inconsistent checkpoint (" + std::to_string(rows) + " observable rows for " + std::to_string(st.periods) + " periods)");
  rows_.resize(rows);
  for (auto& row : rows_) r.get(row);
  try {
    engine_.emplace(make_engine(scene, st.grains, options.general_engine));
    std::visit([&](auto& e) { e.restore(st); }, *engine_);
  } catch (const InputError& e) {
    fail(e.what());
  }
  attach();
}

}  // namespace shallowbox::edmd
