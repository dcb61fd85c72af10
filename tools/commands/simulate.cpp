// shallowbox simulate SCENE --periods N --out DIR   |   shallowbox simulate --resume DIR --periods N
#include <hdf5.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "../cli_common.hpp"
#include "../progress.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/simulation.hpp"

namespace shallowbox::cli {

namespace {

namespace fs = std::filesystem;

// observables.h5: one dataset per observable, one row per period, units as attributes.
void write_observables(const fs::path& path, const std::vector<edmd::PeriodObservables>& rows) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(path.string() + ": cannot create HDF5 file");
  const hsize_t n = rows.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  auto attribute = [](hid_t object, const char* name, const std::string& value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    const hid_t s = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(object, name, type, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value.c_str());
    H5Aclose(a), H5Sclose(s), H5Tclose(type);
  };
  auto column = [&](const char* name, const char* units, const char* meaning, auto field) {
    using T = std::remove_cvref_t<decltype(field(rows.front()))>;
    std::vector<T> data;
    for (const auto& r : rows) data.push_back(field(r));
    const hid_t type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    const hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (n > 0) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    attribute(d, "units", units);
    attribute(d, "meaning", meaning);
    H5Dclose(d);
  };
  using R = edmd::PeriodObservables;
  column("E_Hh", "m_L (sigma omega)^2", "horizontal kinetic energy per heavy grain, period average", [](const R& r) { return r.E_Hh; });
  column("E_Hv", "m_L (sigma omega)^2", "vertical kinetic energy per heavy grain, period average", [](const R& r) { return r.E_Hv; });
  column("E_Lh", "m_L (sigma omega)^2", "horizontal kinetic energy per light grain, period average", [](const R& r) { return r.E_Lh; });
  column("E_Lv", "m_L (sigma omega)^2", "vertical kinetic energy per light grain, period average", [](const R& r) { return r.E_Lv; });
  column("E_rot", "m_L (sigma omega)^2", "rotational kinetic energy per grain, period average", [](const R& r) { return r.E_rot; });
  column("delta", "sigma", "mean quadratic radius of the heavy grains, box lowest", [](const R& r) { return r.delta; });
  column("sigma_Hz", "sigma", "std of heavy-grain heights, box lowest", [](const R& r) { return r.sigma_Hz; });
  column("impulse_H", "m_L sigma omega", "vertical plate impulse on heavy grains in the period", [](const R& r) { return r.impulse_H; });
  column("impulse_L", "m_L sigma omega", "vertical plate impulse on light grains in the period", [](const R& r) { return r.impulse_L; });
  column("pair_collisions", "count", "grain-grain collisions in the period", [](const R& r) { return r.pair_collisions; });
  column("plate_collisions", "count", "grain-plate collisions in the period", [](const R& r) { return r.plate_collisions; });
  column("wall_collisions", "count", "grain-side wall collisions in the period", [](const R& r) { return r.wall_collisions; });
  column("collapse_rule_uses", "count", "collisions made elastic by the collapse rule", [](const R& r) { return r.collapse_rule_uses; });
  attribute(file, "time_unit", "one row per drive period T = 2 pi / omega");
  H5Sclose(space);
  if (H5Fclose(file) < 0) throw std::runtime_error(path.string() + ": HDF5 write failed");
  fs::rename(tmp, path);
}

}  // namespace

void register_simulate(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Event-driven simulation of the whole box (the scene's grains, randomly mixed with the\n"
      "seed of [simulation]): exact collision times, core's collision law, the scene's drive\n"
      "and collapse rule. Writes in DIR: scene.toml (resolved), observables.h5 (one row per\n"
      "period T: E_Hh, E_Hv, E_Lh, E_Lv, E_rot in m_L (sigma omega)^2, delta and sigma_Hz in\n"
      "sigma, plate impulses in m_L sigma omega, collision counts; units as attributes),\n"
      "checkpoint.bin every [simulation] checkpoint_every periods (atomic), summary.json at the\n"
      "end. --resume DIR continues a run to --periods in total, bitwise as if uninterrupted.\n"
      "Progress (period, events/s, ETA) on a terminal.");
  struct Args {
    SceneArguments scene;
    std::string out, resume;
    long periods = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene.path, "Scene file (TOML); not with --resume");
  cmd->add_option("--set", a->scene.overrides, "Override a scene key (as for check); not with --resume")
      ->type_name("KEY=VALUE")
      ->take_all();
  cmd->add_option("--periods", a->periods, "Periods to run (in total, with --resume); default [simulation] periods")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", a->out, "Run directory (created; must be empty or absent)");
  cmd->add_option("--resume", a->resume, "Continue the run in this directory from its checkpoint");
  cmd->callback([&run, a] {
    run = [a] {
      const bool resuming = !a->resume.empty();
      if (resuming == !a->out.empty()) throw BadInput("give either SCENE --out DIR or --resume DIR");
      if (resuming && (!a->scene.path.empty() || !a->scene.overrides.empty()))
        throw BadInput("--resume takes the run's own scene.toml: no SCENE or --set");
      if (!resuming && a->scene.path.empty()) throw BadInput("SCENE is required (or --resume DIR)");
      const fs::path dir = resuming ? fs::path(a->resume) : fs::path(a->out);
      Scene scene = resuming ? load_scene(dir / "scene.toml") : a->scene.load();
      if (!scene.simulation) scene.simulation = SimulationSettings{};
      if (a->periods > 0) scene.simulation->periods = a->periods;
      const long target = scene.simulation->periods;
      if (!resuming) {
        if (fs::exists(dir) && !fs::is_empty(dir)) throw BadInput("--out " + dir.string() + ": exists and is not empty");
        fs::create_directories(dir);
      }
      edmd::SimulationOptions options;
      options.checkpoint_every = scene.simulation->checkpoint_every;
      std::optional<edmd::Simulation> sim;
      try {
        if (resuming) sim.emplace(scene, dir / "checkpoint.bin", options);
        else sim.emplace(scene, scene.simulation->seed, options);
      } catch (const std::invalid_argument& e) {
        throw BadInput(e.what());
      }
      write_resolved_scene(dir, scene);
      const auto start = std::chrono::steady_clock::now();
      const std::int64_t events0 = sim->events(), periods0 = sim->periods();
      const bool tty = ::isatty(2) != 0;
      while (sim->periods() < target) {
        sim->run_period();
        if (sim->checkpoint_due() || sim->periods() == target) {
          sim->write_checkpoint(dir / "checkpoint.bin");
          write_observables(dir / "observables.h5", sim->observables());
        }
        if (tty && (sim->periods() % 10 == 0 || sim->periods() == target)) {
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double rate = static_cast<double>(sim->events() - events0) / std::max(s, 1e-9);
          const double per_period = s / static_cast<double>(sim->periods() - periods0);
          std::fprintf(stderr, "\rsimulate: period %lld/%ld, %.3g events/s, ETA %s   ", static_cast<long long>(sim->periods()),
                       target, rate, Progress::duration(per_period * static_cast<double>(target - sim->periods())).c_str());
        }
      }
      if (tty) std::fprintf(stderr, "\n");
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::int64_t overlaps = sim->overlaps();
      std::int64_t collapse = 0;
      for (const auto& r : sim->observables()) collapse += r.collapse_rule_uses;
      const nlohmann::json summary = {{"periods", sim->periods()},
                                      {"grains", scene.grain_count()},
                                      {"events", sim->events()},
                                      {"events_this_invocation", sim->events() - events0},
                                      {"wall_seconds", wall},
                                      {"events_per_second", static_cast<double>(sim->events() - events0) / std::max(wall, 1e-9)},
                                      {"overlaps", overlaps},
                                      {"collapse_rule_uses", collapse},
                                      {"collapse_model", scene.collapse.model == CollapseModel::none ? "none"
                                                         : scene.collapse.model == CollapseModel::tc ? "tc"
                                                                                                     : "restitution_cutoff"}};
      write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
      std::printf("%lld periods, %lld events, %.3g events/s, %lld overlaps: %s\n", static_cast<long long>(sim->periods()),
                  static_cast<long long>(sim->events()), summary["events_per_second"].get<double>(),
                  static_cast<long long>(overlaps), dir.c_str());
      return overlaps == 0 ? exit_ok : exit_failure;
    };
  });
}

}  // namespace shallowbox::cli
