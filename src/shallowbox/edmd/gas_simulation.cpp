#include "shallowbox/edmd/gas_simulation.hpp"
#include "shallowbox/core/errors.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/checkpoint_format.hpp"

namespace shallowbox::edmd {

GasComposition GasSimulation::composition(const Scene& scene) {
  if (scene.box.has_plates()) throw InputError("GasSimulation needs a box.kind = \"periodic_3d\" scene");
  GasComposition c;
  const int n = static_cast<int>(scene.species.size());
  for (int s = 0; s < n; ++s) {
    c.masses.push_back(scene.species[s].mass);
    for (long k = 0; k < scene.species[s].count; ++k) c.species.push_back(s);
  }
  for (int s = 0; s < n; ++s)
    for (int t = 0; t < n; ++t) c.restitution.push_back(scene.pair_coefficients(s, t).normal_restitution);
  return c;
}

namespace {
Eigen::Vector3d box_of(const Scene& s) { return {s.box.length_x, s.box.length_y, s.box.length_z}; }
std::vector<double> sphere_masses(const GasComposition& c) {
  std::vector<double> m;
  for (int s : c.species) m.push_back(c.masses[s]);
  return m;
}
}  // namespace

GasSimulation::GasSimulation(const Scene& scene, std::uint64_t seed, std::int64_t checkpoint_every)
    : scene_(scene), checkpoint_every_(checkpoint_every) {
  GasComposition c = composition(scene);
  GasState g = random_gas(box_of(scene), sphere_masses(c), seed);
  engine_.emplace(g.box, std::move(g.positions), std::move(g.velocities), std::move(c));
}

void GasSimulation::run_period() {
  const std::int64_t c0 = engine_->collisions(), e0 = engine_->events();
  engine_->run_until(static_cast<double>(periods() + 1));
  GasObservables row;
  row.temperature = 2.0 * engine_->kinetic_energy() / (3.0 * static_cast<double>(engine_->size()));
  row.collisions = engine_->collisions() - c0;
  row.events = engine_->events() - e0;
  rows_.push_back(row);
  if (checkpoint_due()) engine_->rebuild_events();  // the same in every run: resumes stay bitwise equal
}

double GasSimulation::mean_free_time() const {
  const double c = static_cast<double>(engine_->collisions());
  return c > 0 ? static_cast<double>(engine_->size()) * engine_->time() / (2.0 * c) : 0.0;
}

double GasSimulation::enskog_mean_free_time() const { return 1.0 / enskog_collision_frequency(scene_.packing_fraction()); }

// Checkpoint: "SBGC" v1, time, counters, positions and velocities by sphere, the rows.
namespace {
constexpr char magic[4] = {'S', 'B', 'G', 'C'};
constexpr std::uint32_t version = 1;
using checkpoint::get;
using checkpoint::put;
}  // namespace

void GasSimulation::write_checkpoint(const std::filesystem::path& path) {
  std::string out = checkpoint::header(magic, version);
  const std::vector<Vec3> r = engine_->positions(), v = engine_->velocities();
  put(out, engine_->time());
  put(out, engine_->collisions());
  put(out, engine_->events());
  put(out, static_cast<std::uint64_t>(r.size()));
  for (std::size_t i = 0; i < r.size(); ++i)
    for (int d = 0; d < 3; ++d) put(out, r[i](d)), put(out, v[i](d));
  put(out, static_cast<std::uint64_t>(rows_.size()));
  for (const GasObservables& row : rows_) put(out, row);
  write_file_atomically(path, out);
}

GasSimulation::GasSimulation(const Scene& scene, const std::filesystem::path& checkpoint, std::int64_t checkpoint_every)
    : scene_(scene), checkpoint_every_(checkpoint_every) {
  std::ifstream in(checkpoint, std::ios::binary);
  auto fail = [&](const std::string& why) { throw std::runtime_error(checkpoint.string() + ": " + why); };
  if (!in) fail("cannot open checkpoint");
  if (!checkpoint::read_header(in, magic, version)) fail("not a shallowbox gas checkpoint (version 1)");
  double time = 0;
  std::int64_t collisions = 0, events = 0;
  std::uint64_t n = 0;
  get(in, time), get(in, collisions), get(in, events), get(in, n);
  if (!in || n != static_cast<std::uint64_t>(scene.grain_count())) fail("checkpoint is for another number of spheres");
  std::vector<Vec3> r(n), u(n);
  for (std::uint64_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) get(in, r[i](d)), get(in, u[i](d));
  std::uint64_t rows = 0;
  get(in, rows);
  if (!in || static_cast<double>(rows) != time) fail("truncated or inconsistent checkpoint");
  rows_.resize(rows);
  for (auto& row : rows_) get(in, row);
  if (!in) fail("truncated checkpoint");
  engine_.emplace(box_of(scene), std::move(r), std::move(u), composition(scene), time);
  engine_->restore_counts(collisions, events);
}

}  // namespace shallowbox::edmd
