#include "shallowbox/runs/run_directory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/core/units.hpp"

namespace shallowbox::runs {

namespace fs = std::filesystem;

bool RunDirectory::readable() const { return fs::exists(observables()) && fs::exists(scene()); }

namespace {
Snapshot base_snapshot(const Scene& scene) {
  Snapshot s;
  for (const Species& sp : scene.species) {
    s.species_names.push_back(sp.name), s.species_masses.push_back(sp.mass);
    s.species_roles.push_back(sp.role == SpeciesRole::heavy ? "heavy" : sp.role == SpeciesRole::light ? "light" : "none");
  }
  if (scene.box.has_plates()) {
    s.box = Eigen::Vector3d(scene.box.length_x, scene.box.length_y, scene.box.height);
    s.periodic_xy = scene.box.boundaries == HorizontalBoundary::periodic;
    s.time_unit = "1/omega";
  } else {
    s.box = Eigen::Vector3d(scene.box.length_x, scene.box.length_y, scene.box.length_z);
    s.periodic_xy = s.periodic_z = true;
    s.time_unit = "sigma sqrt(m_L/kT)";
  }
  return s;
}

void drop(std::vector<double>& v, long skip) {
  v.erase(v.begin(), v.begin() + std::min<long>(skip, static_cast<long>(v.size())));
}
void check_length(long n, long skip) {
  if (n - skip < 16)
    throw InputError("--skip " + std::to_string(skip) + ": the run has " + std::to_string(n) +
                   " periods; at least 16 must remain for an analysis");
}
}  // namespace

analysis::RunSeries read_series(const RunDirectory& run, long skip) {
  const fs::path table = run.observables();
  analysis::RunSeries s;
  s.E_Hh = read_column(table, "E_Hh");
  check_length(static_cast<long>(s.E_Hh.size()), skip);
  s.E_Hv = read_column(table, "E_Hv");
  if (has_column(table, "E_Lh")) s.E_Lh = read_column(table, "E_Lh");  // a lattice run has none
  s.sigma_Hz = read_column(table, "sigma_Hz");
  s.delta = read_column(table, "delta");
  if (has_column(table, "cluster_size")) {
    s.cluster_size = read_column(table, "cluster_size");
    s.cluster_area_fraction = read_column(table, "cluster_area_fraction");
    s.cluster_offset = read_column(table, "cluster_offset", Values::any_number);  // NaN: a cluster round the box
    s.cluster_light_inside = read_column(table, "cluster_light_inside");
  }
  for (const auto& [v, name] : std::initializer_list<std::pair<const std::vector<double>*, const char*>>{
           {&s.E_Hv, "E_Hv"}, {&s.E_Lh, "E_Lh"}, {&s.sigma_Hz, "sigma_Hz"}, {&s.delta, "delta"},
           {&s.cluster_size, "cluster_size"}, {&s.cluster_area_fraction, "cluster_area_fraction"},
           {&s.cluster_offset, "cluster_offset"}, {&s.cluster_light_inside, "cluster_light_inside"}})
    if (!v->empty() && v->size() != s.E_Hh.size())
      throw InputError(table.string() + ": dataset '" + name + "' has " + std::to_string(v->size()) + " rows, E_Hh " +
                       std::to_string(s.E_Hh.size()));
  for (auto* v : {&s.E_Hh, &s.E_Hv, &s.E_Lh, &s.sigma_Hz, &s.delta, &s.cluster_size, &s.cluster_area_fraction,
                  &s.cluster_offset, &s.cluster_light_inside})
    drop(*v, skip);
  return s;
}

analysis::RunSeries series(const std::vector<edmd::PeriodObservables>& rows, long skip) {
  check_length(static_cast<long>(rows.size()), skip);
  analysis::RunSeries s;
  for (std::size_t t = static_cast<std::size_t>(skip); t < rows.size(); ++t) {
    const auto& r = rows[t];
    s.E_Hh.push_back(r.E_Hh), s.E_Hv.push_back(r.E_Hv), s.E_Lh.push_back(r.E_Lh), s.sigma_Hz.push_back(r.sigma_Hz);
    s.delta.push_back(r.delta);
    s.cluster_size.push_back(static_cast<double>(r.cluster_size));
    s.cluster_area_fraction.push_back(r.cluster_area_fraction);
    s.cluster_offset.push_back(r.cluster_offset);
    s.cluster_light_inside.push_back(static_cast<double>(r.cluster_light_inside));
  }
  return s;
}


namespace {
// One column of `rows`' field: reals, or counts (std::int64_t fields, units "count").
template <class Row>
Column column(const std::vector<Row>& rows, const char* name, const char* units, const char* meaning, double Row::*field) {
  Column col{name, units, meaning, {}, {}};
  for (const Row& r : rows) col.real.push_back(r.*field);
  return col;
}
template <class Row>
Column column(const std::vector<Row>& rows, const char* name, const char* meaning, std::int64_t Row::*field) {
  Column col{name, "count", meaning, {}, {}};
  for (const Row& r : rows) col.count.push_back(r.*field);
  return col;
}
}  // namespace

std::vector<Column> observables_columns(const std::vector<edmd::PeriodObservables>& rows) {
  using R = edmd::PeriodObservables;
  std::vector<Column> c;
  auto real = [&](const char* name, const char* units, const char* meaning, double R::*field) {
    c.push_back(column(rows, name, units, meaning, field));
  };
  auto count = [&](const char* name, const char* meaning, std::int64_t R::*field) {
    c.push_back(column(rows, name, meaning, field));
  };
  constexpr const char* energy = "m_L (sigma omega)^2";
  real("E_Hh", energy, "horizontal kinetic energy per heavy grain, exact period average", &R::E_Hh);
  real("E_Hv", energy, "vertical kinetic energy per heavy grain, exact period average", &R::E_Hv);
  real("E_Lh", energy, "horizontal kinetic energy per light grain, exact period average", &R::E_Lh);
  real("E_Lv", energy, "vertical kinetic energy per light grain, exact period average", &R::E_Lv);
  real("E_rot", energy, "rotational kinetic energy per grain, exact period average", &R::E_rot);
  real("delta", "sigma", "mean quadratic radius of the heavy grains, box lowest", &R::delta);
  real("sigma_Hz", "sigma", "std of heavy-grain heights, box lowest", &R::sigma_Hz);
  real("impulse_H", "m_L sigma omega", "vertical plate impulse on heavy grains in the period", &R::impulse_H);
  real("impulse_L", "m_L sigma omega", "vertical plate impulse on light grains in the period", &R::impulse_L);
  count("pair_collisions", "grain-grain collisions in the period", &R::pair_collisions);
  count("plate_collisions", "grain-plate collisions in the period", &R::plate_collisions);
  count("wall_collisions", "grain-side wall collisions in the period", &R::wall_collisions);
  count("collapse_rule_uses", "collisions made elastic by the collapse rule", &R::collapse_rule_uses);
  count("cluster_size", "heavy grains in the largest heavy cluster (bonds < 1.3 sigma), box lowest", &R::cluster_size);
  real("cluster_area_fraction", "1", "its heavy grains' disc area over its convex hull dilated by sigma/2, box lowest",
       &R::cluster_area_fraction);
  real("cluster_offset", "sigma", "distance of its centre of mass from the box centre (NaN if it wraps), box lowest",
       &R::cluster_offset);
  count("cluster_light_inside", "light grains with >= 4 of its heavy grains within 1.3 sigma, box lowest",
        &R::cluster_light_inside);
  return c;
}

std::vector<Column> observables_columns(const std::vector<edmd::GasObservables>& rows) {
  using R = edmd::GasObservables;
  return {column(rows, "temperature", "kT0", "kT = 2 E_kin / (3 N) at the end of the time unit", &R::temperature),
          column(rows, "pair_collisions", "sphere-sphere collisions in the time unit", &R::collisions),
          column(rows, "events", "events (collisions, cell crossings, re-predictions) in the time unit", &R::events)};
}

Snapshot snapshot(const Scene& scene, edmd::Simulation& sim) {
  Snapshot s = base_snapshot(scene);
  s.period = sim.periods();
  s.time = static_cast<double>(sim.periods()) * drive_period;
  for (const edmd::Grain& g : sim.grains()) {
    s.position.push_back(g.position), s.velocity.push_back(g.velocity), s.spin.push_back(g.spin);
    s.species.push_back(g.species);
  }
  return s;
}

std::vector<edmd::Grain> grains_from_snapshot(const Scene& scene, const Snapshot& s, const std::string& file) {
  auto fail = [&](const std::string& why) { throw InputError(file + ": " + why); };
  if (!scene.box.has_plates()) fail("an initial state needs a shallow box with plates (the scene's box is periodic in 3-D)");
  if (s.time_unit != "1/omega") fail("a snapshot of a periodic gas (time unit " + s.time_unit + "), not of a shallow box");
  const Eigen::Vector3d box(scene.box.length_x, scene.box.length_y, scene.box.height);
  const char* axis[3] = {"box.length_x", "box.length_y", "box.height"};
  for (int d = 0; d < 3; ++d)
    if (std::abs(s.box(d) - box(d)) > 1e-12 * std::max(1.0, box(d)))
      fail("taken in a box with " + std::string(axis[d]) + " = " + number_text(s.box(d)) + ", the scene has " + number_text(box(d)));
  if (s.periodic_xy != (scene.box.boundaries == HorizontalBoundary::periodic))
    fail(std::string("taken with ") + (s.periodic_xy ? "periodic" : "walled") + " sides, the scene has box.boundaries = \"" +
         (s.periodic_xy ? "walls" : "periodic") + "\"");
  std::vector<int> to_scene;  // snapshot species -> scene species
  for (std::size_t k = 0; k < s.species_names.size(); ++k) {
    int found = -1;
    for (std::size_t j = 0; j < scene.species.size(); ++j)
      if (scene.species[j].name == s.species_names[k]) found = static_cast<int>(j);
    if (found < 0) fail("species \"" + s.species_names[k] + "\" is not one of the scene's");
    const double m = scene.species[static_cast<std::size_t>(found)].mass;
    if (std::abs(s.species_masses[k] - m) > 1e-12 * m)
      fail("species \"" + s.species_names[k] + "\" has mass " + number_text(s.species_masses[k]) + ", the scene has species." +
           s.species_names[k] + ".mass = " + number_text(m));
    to_scene.push_back(found);
  }
  std::vector<edmd::Grain> grains(s.position.size());
  for (std::size_t i = 0; i < grains.size(); ++i) {
    grains[i].position = s.position[i], grains[i].velocity = s.velocity[i], grains[i].spin = s.spin[i];
    grains[i].species = to_scene[static_cast<std::size_t>(s.species[i])];
  }
  return grains;
}

Snapshot snapshot(const Scene& scene, edmd::GasSimulation& sim) {
  Snapshot s = base_snapshot(scene);
  s.period = sim.periods();
  s.time = sim.engine().time();
  s.position = sim.engine().positions();
  s.velocity = sim.engine().velocities();
  s.spin.assign(s.position.size(), Eigen::Vector3d::Zero());
  s.species = sim.engine().composition().species;
  return s;
}

void write_snapshot_files(const fs::path& dir, const std::string& stem, const Snapshot& s) {
  fs::create_directories(dir);
  write_snapshot(dir / (stem + ".h5"), s);
  write_extended_xyz(dir / (stem + ".xyz"), s);
}

void write_trajectory(const RunDirectory& run) {
  if (!fs::exists(run.snapshots())) return;
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(run.snapshots()))
    if (entry.path().extension() == ".xyz" && entry.path().stem().string().rfind("snapshot_", 0) == 0)
      frames.push_back(entry.path());
  std::sort(frames.begin(), frames.end());  // snapshot_PPPPPPPP: by period
  std::string text;
  for (const auto& f : frames) {
    std::FILE* in = std::fopen(f.c_str(), "rb");
    if (!in) throw std::runtime_error(f.string() + ": cannot read the snapshot for trajectory.xyz");
    char buffer[65536];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, in)) > 0;) text.append(buffer, n);
    std::fclose(in);
  }
  write_file_atomically(run.trajectory(), text);
}

std::string snapshot_stem(std::int64_t period) {
  char name[32];
  std::snprintf(name, sizeof name, "snapshot_%08lld", static_cast<long long>(period));
  return name;
}


std::vector<Column> observables_columns(const std::vector<lattice::LatticeObservables>& rows) {
  using R = lattice::LatticeObservables;
  std::vector<Column> c;
  auto real = [&](const char* name, const char* units, const char* meaning, double R::*field) {
    c.push_back(column(rows, name, units, meaning, field));
  };
  constexpr const char* energy = "m_L (sigma omega)^2";
  real("E_Hh", energy, "lattice model: excited fraction x excitation energy + quiescent energy, per heavy grain", &R::E_Hh);
  real("E_Hv", energy, "lattice model: quiescent fraction x excitation energy, per heavy grain", &R::E_Hv);
  real("delta", "sigma", "lattice model: cluster radius delta_0 / sqrt(mean compaction)", &R::delta);
  real("sigma_Hz", "sigma", "lattice model proxy: excited fraction x (L_z - sigma) / 2", &R::sigma_Hz);
  real("excited_fraction", "1", "heavy grains excited at the end of the period", &R::excited_fraction);
  real("mean_compaction", "1", "mean compaction of the heavy sites", &R::mean_compaction);
  c.push_back(column(rows, "newly_excited", "heavy grains excited in the period", &R::newly_excited));
  c.push_back(column(rows, "trapped_light", "light grains trapped in the cluster (0 without lattice.trap_intake)",
                     &R::trapped_light));
  // The simulator's cluster columns, so that `analyze` bins the lattice's density and trapped
  // light grains by the time since a burst as it does the simulator's.
  c.push_back(column(rows, "cluster_size", "lattice model: heavy sites (one cluster, all of them)", &R::cluster_size));
  real("cluster_area_fraction", "1",
       "lattice model: the close-packed sites' area fraction (dilated convex hull, as the simulator's) x mean compaction",
       &R::area_fraction);
  real("cluster_offset", "sigma", "lattice model: 0, the cluster stays at the box centre", &R::cluster_offset);
  c.push_back(column(rows, "cluster_light_inside", "lattice model: impurity sites plus trapped light grains", &R::light_inside));
  return c;
}

namespace {
const char* time_unit_text(const Scene& scene) {
  return scene.box.has_plates() ? "one row per drive period T = 2 pi / omega" : "one row per time unit sigma sqrt(m_L/kT0)";
}
}  // namespace

void write_observables(const RunDirectory& run, const Scene& scene, const std::vector<edmd::PeriodObservables>& rows) {
  write_table(run.observables(), observables_columns(rows), {{"time_unit", time_unit_text(scene)}});
}
void write_observables(const RunDirectory& run, const Scene& scene, const std::vector<edmd::GasObservables>& rows) {
  write_table(run.observables(), observables_columns(rows), {{"time_unit", time_unit_text(scene)}});
}

void write_observables(const RunDirectory& run, const std::vector<lattice::LatticeObservables>& rows) {
  write_table(run.observables(), observables_columns(rows),
              {{"time_unit", "one row per drive period T = 2 pi / omega"}, {"model", "lattice chain reaction"}});
}

bool same_simulated_scene(Scene a, Scene b) {
  for (Scene* s : {&a, &b}) {
    s->description.clear();
    s->maps.reset();
    s->lattice.reset();
    s->simulation.reset();
  }
  return to_toml(a) == to_toml(b);
}

bool is_ensemble(const std::filesystem::path& dir) { return std::filesystem::exists(dir / "ensemble.json"); }

EnsembleRuns ensemble_runs(const std::filesystem::path& dir) {
  std::ifstream in(dir / "ensemble.json");
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  if (!meta.is_object() || !meta.contains("seeds") || !meta["seeds"].is_array() || meta["seeds"].size() != 2)
    throw InputError((dir / "ensemble.json").string() + ": not an ensemble's record (no \"seeds\": [first, last])");
  const long first = meta["seeds"][0].get<long>(), last = meta["seeds"][1].get<long>();
  EnsembleRuns e;
  std::string missing;
  for (long s = first; s <= last; ++s) {
    const std::filesystem::path run = dir / ("seed_" + std::to_string(s));
    if (!std::filesystem::exists(run / "observables.h5")) {
      missing += (missing.empty() ? "" : ", ") + run.filename().string();
      continue;
    }
    e.seeds.push_back(s);
    e.dirs.push_back(run);
  }
  if (!missing.empty())
    throw InputError(dir.string() + ": the ensemble's runs " + missing +
                     " are missing (rerun the same simulate --seeds command to complete it)");
  return e;
}

nlohmann::json read_summary(const RunDirectory& run) {
  std::ifstream in(run.summary());
  if (!in) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

}  // namespace shallowbox::runs
