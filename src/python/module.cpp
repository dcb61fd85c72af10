// The Python module `shallowbox` (its compiled part, _shallowbox; docs/python.md): the libraries'
// own functions on numpy arrays, with the scene loader's validation and messages.  Long
// computations release the GIL (and use the OpenMP threads the library uses); the Python
// package (src/python/shallowbox/__init__.py) adds open_run and the docstrings' examples.
//
// Units as everywhere in shallowbox: lengths sigma, masses m_L, times 1/omega (phases in rad,
// periods in T = 2 pi / omega), velocities sigma omega, energies m_L (sigma omega)^2.

#include <pybind11/complex.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/cluster_probe.hpp"
#include "shallowbox/lattice/chain_reaction.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/continuation.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/scan.hpp"
#include "shallowbox/core/toml_format.hpp"
#include "shallowbox/runs/run_directory.hpp"
#include "shallowbox/runs/run_files.hpp"
#include "shallowbox/runs/simulation_run.hpp"
#include <chrono>
#include <optional>

namespace py = pybind11;
using namespace shallowbox;

namespace {

// A scene and the name its messages give it (the file, or what it was made from).
struct PyScene {
  Scene scene;
  std::string source;
};

// A Python value as the text of a --set assignment's value.
std::string override_text(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  throw py::type_error(key + ": expected a bool, int, float or str value, got " +
                       py::str(py::type::handle_of(v)).cast<std::string>());
}

// {"drive.amplitude": 0.05, ...} (and keyword arguments, "__" standing for ".") as --set
// assignments.
std::vector<std::string> overrides(const py::dict& set, const py::kwargs& kwargs = {}) {
  std::vector<std::string> out;
  for (const auto& [k, v] : set) {
    const std::string key = py::str(k).cast<std::string>();
    out.push_back(key + "=" + override_text(key, v));
  }
  for (const auto& [k, v] : kwargs) {
    std::string key = py::str(k).cast<std::string>();
    for (std::size_t at; (at = key.find("__")) != std::string::npos;) key.replace(at, 2, ".");
    out.push_back(key + "=" + override_text(key, v));
  }
  return out;
}

int species_index(const Scene& scene, const std::string& name) { return maps::maps_species(scene, name); }

template <class T>
py::array_t<T> array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<std::complex<double>> complex_array(const std::array<std::complex<double>, 2>& z) {
  return array(std::vector<std::complex<double>>(z.begin(), z.end()));
}

py::array_t<std::complex<double>> matrix(const Eigen::Matrix2cd& m) {
  py::array_t<std::complex<double>> a({2, 2});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) r(i, j) = m(i, j);
  return a;
}

// The series a function of the analysis is given: any 1-D sequence of finite numbers.
std::vector<double> series(const py::array_t<double, py::array::c_style | py::array::forcecast>& x, const char* what) {
  if (x.ndim() != 1) throw InputError(std::string(what) + ": expected a 1-D array, got " + std::to_string(x.ndim()) + " dimensions");
  std::vector<double> v(x.data(), x.data() + x.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw InputError(std::string(what) + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) + ": expected a finite number");
  return v;
}

// A table's columns as ({name: numpy array}, {name: units}, {name: meaning}).
py::tuple columns_tuple(const std::vector<runs::Column>& columns) {
  py::dict values, units, meanings;
  for (const auto& c : columns) {
    if (!c.count.empty() || c.real.empty()) values[py::str(c.name)] = array(c.count);
    else values[py::str(c.name)] = array(c.real);
    units[py::str(c.name)] = c.units;
    meanings[py::str(c.name)] = c.meaning;
  }
  return py::make_tuple(values, units, meanings);
}

py::dict branch_dict(const maps::Branch& b) {
  std::vector<double> param, phase, velocity, energy, t1, t2;
  std::vector<std::complex<double>> m1, m2;
  std::vector<std::uint8_t> stable;
  std::vector<std::string> classification;
  std::vector<int> special;
  for (const auto& p : b.points) {
    const auto& o = p.orbit;
    param.push_back(p.param), phase.push_back(o.bottom_impact_phase()), velocity.push_back(o.impacts[0].velocity);
    energy.push_back(o.vertical_energy), m1.push_back(o.vertical.multipliers[0]), m2.push_back(o.vertical.multipliers[1]);
    t1.push_back(std::abs(o.transverse.multipliers[0])), t2.push_back(std::abs(o.transverse.multipliers[1]));
    stable.push_back(o.stable() ? 1 : 0), classification.push_back(maps::to_string(o.vertical.type));
    special.push_back(p.special);
  }
  py::list specials;
  for (std::size_t k = 0; k < b.special_points.size(); ++k) {
    const auto& s = b.special_points[k];
    py::dict d;
    d["type"] = maps::to_string(s.type);
    d["label"] = s.label;  // fold1, flip1, ... over the diagram, in the order met
    d["param"] = s.param;
    d["bottom_impact_phase"] = s.orbit.bottom_impact_phase();
    d["vertical_energy"] = s.orbit.vertical_energy;
    d["multipliers"] = complex_array(s.orbit.vertical.multipliers);
    d["transverse_multipliers"] = complex_array(s.orbit.transverse.multipliers);
    specials.append(d);
  }
  py::dict d;
  d["sequence"] = b.sequence;
  d["period"] = b.period;
  d["stop_reason"] = b.stop_reason;
  d["param"] = array(param);
  d["bottom_impact_phase"] = array(phase);
  d["bottom_impact_velocity"] = array(velocity);
  d["vertical_energy"] = array(energy);
  d["multipliers"] = py::make_tuple(array(m1), array(m2));
  d["transverse_moduli"] = py::make_tuple(array(t1), array(t2));
  d["stable"] = array(stable).attr("astype")("bool");
  d["classification"] = classification;
  d["special"] = array(special);
  d["special_points"] = specials;
  return d;
}

}  // namespace

PYBIND11_MODULE(_shallowbox, m) {
  m.doc() = "shallowbox's compiled core: scenes, the maps tier, the lattice model and the analysis";
  m.attr("__version__") = SHALLOWBOX_VERSION;

  // ---- errors: the libraries' one error type, and the scene loader's (a subtype) -------------
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<SceneError> scene_error(m, "SceneError", input_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      py::object err = py::reinterpret_borrow<py::object>(scene_error.ptr())(e.what());
      err.attr("messages") = e.messages();
      PyErr_SetObject(scene_error.ptr(), err.ptr());
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  // ---- scenes -------------------------------------------------------------------------------
  py::class_<PyScene>(m, "Scene",
                      "A validated scene (docs/scenes.md): Scene.load(path, set={...}), scene.with_({...}), "
                      "scene.to_toml().  Bad input raises SceneError with the loader's messages.")
      .def_static(
          "load",
          [](const std::string& path, const py::dict& set) {
            return PyScene{load_scene(path, overrides(set)), path};
          },
          py::arg("path"), py::arg("set") = py::dict(),
          "Load and validate a scene file; `set` = {dotted key: value} overrides, checked like the file "
          "(as `shallowbox check PATH --set KEY=VALUE`).")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source, const py::dict& set) {
            return PyScene{parse_scene(text, source, overrides(set)), source};
          },
          py::arg("text"), py::arg("source") = "scene", py::arg("set") = py::dict(), "A scene from TOML text.")
      .def(
          "with_",
          [](const PyScene& s, const py::dict& set, const py::kwargs& kwargs) {
            return PyScene{parse_scene(to_toml(s.scene), s.source + " (resolved)", overrides(set, kwargs)), s.source};
          },
          py::arg("set") = py::dict(),
          "A copy with keys changed ({\"drive.amplitude\": 0.05}, or drive__amplitude=0.05), validated like --set.")
      .def("to_toml", [](const PyScene& s) { return to_toml(s.scene); }, "The resolved scene, as `shallowbox check` prints it.")
      .def_property_readonly("source", [](const PyScene& s) { return s.source; })
      .def_property_readonly("description", [](const PyScene& s) { return s.scene.description; })
      .def_property_readonly(
          "species",
          [](const PyScene& s) {
            py::list out;
            for (const auto& sp : s.scene.species) {
              py::dict d;
              d["name"] = sp.name;
              d["mass"] = sp.mass;
              d["count"] = sp.count;
              d["role"] = sp.role == SpeciesRole::heavy ? "heavy" : sp.role == SpeciesRole::light ? "light" : "none";
              out.append(d);
            }
            return out;
          },
          "Each species: name, mass [m_L], count, role.")
      .def(
          "numbers",
          [](const PyScene& s) {
            py::dict d;
            for (const auto& [k, v] : physics_numbers(s.scene)) d[py::str(k)] = v;
            return d;
          },
          "Every number of the physics by dotted key (species by role: species.heavy.mass, ...).")
      .def(
          "settings",
          [](const PyScene& s) {
            py::dict d;
            for (const auto& [k, v] : physics_settings(s.scene)) d[py::str(k)] = v;
            return d;
          },
          "The physics' other settings by dotted key (box.bottom, drive.waveform, ...).")
      .def("__eq__", [](const PyScene& a, const PyScene& b) { return a.scene == b.scene; })
      .def("__repr__", [](const PyScene& s) { return "<shallowbox.Scene " + s.source + ">"; });

  // ---- maps: fixed points, continuation, scans -------------------------------------------------
  py::class_<maps::PeriodicOrbit>(m, "PeriodicOrbit",
                                  "A periodic orbit of one grain (the fields of `shallowbox fixed-point --json`).")
      .def_readonly("sequence", &maps::PeriodicOrbit::sequence, "impact sequence, b = bottom, t = lid")
      .def_readonly("period", &maps::PeriodicOrbit::period, "drive periods")
      .def_property_readonly("bottom_impact_phase", &maps::PeriodicOrbit::bottom_impact_phase, "rad, in (-pi, pi]")
      .def_property_readonly("bottom_impact_velocity", [](const maps::PeriodicOrbit& o) { return o.impacts[0].velocity; },
                             "just after the bottom impact, sigma omega (lab frame)")
      .def_readonly("vertical_energy", &maps::PeriodicOrbit::vertical_energy, "time-averaged m v^2 / 2, m_L (sigma omega)^2")
      .def_property_readonly("multipliers", [](const maps::PeriodicOrbit& o) { return complex_array(o.vertical.multipliers); })
      .def_property_readonly("eigenvectors", [](const maps::PeriodicOrbit& o) { return matrix(o.vertical.eigenvectors); },
                             "column k belongs to multiplier k")
      .def_property_readonly("transverse_multipliers",
                             [](const maps::PeriodicOrbit& o) { return complex_array(o.transverse.multipliers); },
                             "of the horizontal velocity and spin (v_x, omega_y)")
      .def_property_readonly("transverse_eigenvectors",
                             [](const maps::PeriodicOrbit& o) { return matrix(o.transverse.eigenvectors); })
      .def_property_readonly("stable", &maps::PeriodicOrbit::stable)
      .def_property_readonly("classification", [](const maps::PeriodicOrbit& o) { return maps::to_string(o.vertical.type); })
      .def_property_readonly("transverse_classification",
                             [](const maps::PeriodicOrbit& o) { return maps::to_string(o.transverse.type); })
      .def_property_readonly(
          "stick_radius",
          [](const maps::PeriodicOrbit& o) -> py::object {
            return std::isfinite(o.stick_radius) ? py::object(py::float_(o.stick_radius)) : py::none();
          },
          "slip speed below which every impact sticks, sigma omega (None: unbounded)")
      .def_property_readonly(
          "impacts",
          [](const maps::PeriodicOrbit& o) {
            py::list out;
            for (const auto& i : o.impacts) {
              py::dict d;
              d["plate"] = std::string(1, maps::plate_letter(i.plate));
              d["phase"] = maps::wrap_phase(i.time);
              d["time"] = i.time;
              d["velocity_after"] = i.velocity;
              out.append(d);
            }
            return out;
          })
      .def("__repr__", [](const maps::PeriodicOrbit& o) {
        return "<PeriodicOrbit " + o.sequence + " period " + std::to_string(o.period) + ", E_v " +
               std::to_string(o.vertical_energy) + (o.stable() ? ", stable>" : ", unstable>");
      });

  m.def(
      "fixed_points",
      [](const PyScene& s, const std::string& species, bool gravity, int period, std::vector<std::string> sequences) {
        const int sp = species_index(s.scene, species);
        const maps::SingleGrainModel model = maps::single_grain_model(s.scene, sp, gravity && s.scene.drive.gravity);
        const maps::OrbitOptions options = maps::orbit_options(s.scene);
        py::gil_scoped_release release;
        return maps::find_periodic_orbits(model, period, options, std::move(sequences));
      },
      py::arg("scene"), py::arg("species") = "heavy", py::arg("gravity") = true, py::arg("period") = 1,
      py::arg("sequences") = std::vector<std::string>{},
      "Every periodic orbit of `period` drive periods of one grain of `species` (a name or a role) between the "
      "scene's plates, as `shallowbox fixed-point SCENE --species NAME --json` finds them; [maps] settings apply.");

  m.def(
      "continue_branch",
      [](const PyScene& s, const std::string& param, double start, double to, const std::string& species, bool gravity,
         int period, std::vector<std::string> sequences, bool switch_branches, const std::string& direction) {
        static const std::map<std::string, maps::Direction> directions = {{"toward", maps::Direction::toward_to},
                                                                           {"up", maps::Direction::up},
                                                                           {"down", maps::Direction::down},
                                                                           {"both", maps::Direction::both}};
        if (!directions.count(direction))
          throw InputError("direction = " + direction + ": expected one of toward, up, down, both");
        const Scene scene = parse_scene(to_toml(s.scene), s.source, {param + "=" + detail::shortest_number(start)});
        const int sp = species_index(scene, species);
        const maps::SingleGrainModel model = maps::single_grain_model(scene, sp, gravity && scene.drive.gravity);
        const maps::ModelParameter p(param, scene, sp, s.source);
        if (const std::string why = p.why_not(to); !why.empty()) throw InputError("to:\n" + why);
        maps::DiagramRequest request;
        request.period = period;
        request.sequences = std::move(sequences);
        request.to = to;
        request.switch_branches = switch_branches;
        request.direction = directions.at(direction);
        const maps::ContinuationOptions options = maps::continuation_options(scene);
        maps::Diagram d;
        {
          py::gil_scoped_release release;
          d = maps::bifurcation_diagram(model, p, request, options);
        }
        py::list out;
        for (const auto& b : d.branches) out.append(branch_dict(b));
        return out;
      },
      py::arg("scene"), py::arg("param"), py::arg("start"), py::arg("to"), py::arg("species") = "heavy",
      py::arg("gravity") = true, py::arg("period") = 1, py::arg("sequences") = std::vector<std::string>{},
      py::arg("switch_branches") = false, py::arg("direction") = "toward",
      "Every orbit of the period at param = start continued to `to` (as `shallowbox continue`; direction: the first "
      "step toward `to`, up, down or both, each branch stopping where param leaves [start, to]): one dict per branch "
      "with numpy arrays per point (param, bottom_impact_phase [rad], bottom_impact_velocity [sigma omega], "
      "vertical_energy [m_L (sigma omega)^2], multipliers, transverse_moduli, stable, special) and its special "
      "points. Steps and length from the scene's [maps] (max_points, initial_step, min_step, max_step).");

  m.def(
      "scan",
      [](const PyScene& s, const std::string& key, double start, double stop, int count, const std::string& species,
         std::optional<std::tuple<std::string, double, double, int>> axis2, bool gravity, double initial_phase,
         double initial_velocity, int transient, int max_period) {
        const int sp = species_index(s.scene, species);
        const maps::ScanAxis a1{key, start, stop, count};
        std::optional<maps::ScanAxis> a2;
        if (axis2) a2 = maps::ScanAxis{std::get<0>(*axis2), std::get<1>(*axis2), std::get<2>(*axis2), std::get<3>(*axis2)};
        if (count < 1 || (a2 && a2->count < 1)) throw InputError("scan: expected count >= 1 on every axis");
        maps::AttractorOptions options;
        options.transient_periods = transient;
        options.max_period = max_period;
        std::vector<maps::Attractor> cells;
        {
          py::gil_scoped_release release;
          cells = maps::stability_scan(s.scene, sp, gravity, a1, a2, {initial_phase, initial_velocity, maps::Plate::bottom},
                                       options, {}, {}, s.source);
        }
        const py::ssize_t n1 = count, n2 = a2 ? a2->count : 1;
        py::array_t<double> energy({n1, n2}), phase({n1, n2}), velocity({n1, n2});
        py::array_t<int> per({n1, n2});
        py::list status, sequence;
        auto e = energy.mutable_unchecked<2>(), ph = phase.mutable_unchecked<2>(), v = velocity.mutable_unchecked<2>();
        auto pr = per.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < n1; ++i) {
          py::list srow, qrow;
          for (py::ssize_t j = 0; j < n2; ++j) {
            const maps::Attractor& c = cells[static_cast<std::size_t>(i * n2 + j)];
            e(i, j) = c.vertical_energy, ph(i, j) = c.bottom_impact_phase, v(i, j) = c.bottom_impact_velocity;
            pr(i, j) = c.period;
            srow.append(maps::to_string(c.status));
            qrow.append(c.sequence);
          }
          status.append(srow), sequence.append(qrow);
        }
        std::vector<double> x1, x2;
        for (int i = 0; i < count; ++i) x1.push_back(a1.value(i));
        for (int j = 0; j < n2; ++j) x2.push_back(a2 ? a2->value(j) : 0.0);
        py::dict d;
        d["axis1"] = py::make_tuple(key, array(x1));
        if (a2) d["axis2"] = py::make_tuple(a2->key, array(x2));
        d["status"] = py::module_::import("numpy").attr("array")(status);
        d["period"] = per;
        d["sequence"] = py::module_::import("numpy").attr("array")(sequence);
        d["vertical_energy"] = energy;
        d["bottom_impact_phase"] = phase;
        d["bottom_impact_velocity"] = velocity;
        return d;
      },
      py::arg("scene"), py::arg("key"), py::arg("start"), py::arg("stop"), py::arg("count"), py::arg("species") = "heavy",
      py::arg("axis2") = py::none(), py::arg("gravity") = true, py::arg("initial_phase") = 0.0,
      py::arg("initial_velocity") = 0.3, py::arg("transient") = maps::AttractorOptions{}.transient_periods,
      py::arg("max_period") = maps::AttractorOptions{}.max_period,
      "The attractor of one grain over a grid (as `shallowbox scan --param KEY=START:STOP:COUNT [--param ...]`): "
      "numpy grids [count, count2] of status, period [T], sequence, vertical_energy [m_L (sigma omega)^2], "
      "bottom_impact_phase [rad], bottom_impact_velocity [sigma omega]; axis2 = (key, start, stop, count). "
      "OpenMP over cells, the GIL released.");

  // ---- lattice --------------------------------------------------------------------------------
  m.def(
      "run_lattice",
      [](const PyScene& s, std::optional<long> periods, std::optional<std::uint64_t> seed) {
        Scene scene = s.scene;
        if (!scene.lattice) scene.lattice = LatticeSettings{};
        if (periods) scene.lattice->periods = *periods;
        if (seed) scene.lattice->seed = *seed;
        if (scene.lattice->periods < 1) throw InputError("periods: expected >= 1");
        const lattice::DerivedParameters d = lattice::lattice_parameters(scene);
        std::vector<lattice::LatticeObservables> rows;
        {
          py::gil_scoped_release release;
          lattice::ChainReaction model(d.parameters);
          rows.reserve(static_cast<std::size_t>(scene.lattice->periods));
          model.run(scene.lattice->periods, &rows);
        }
        return columns_tuple(runs::observables_columns(rows));
      },
      py::arg("scene"), py::arg("periods") = py::none(), py::arg("seed") = py::none(),
      "Run the lattice model on the scene (as `shallowbox lattice`, rates derived where [lattice] leaves them unset): "
      "(columns, units, meanings), one row per period T, the columns of its observables.h5.");
  m.def(
      "_read_table", [](const std::string& path) { return columns_tuple(runs::read_table(path)); }, py::arg("path"),
      "Every column of an observables.h5 table: (columns, units, meanings).");

  // ---- the simulator: a run directory, as `shallowbox simulate` writes it -----------------------
  m.def(
      "_simulate",
      [](const PyScene& s, const std::string& out, std::optional<long> periods, bool resume, bool force,
         py::object progress, double progress_every, const std::string& initial) {
        Scene scene = resume ? load_scene(std::filesystem::path(out) / "scene.toml") : s.scene;
        if (!resume && !force) runs::check_feasible(scene);
        if (!scene.simulation) scene.simulation = SimulationSettings{};
        if (periods) scene.simulation->periods = *periods;
        if (scene.simulation->periods < 1) throw InputError("periods: expected >= 1");
        // Ctrl-C and errors of the progress callback stop the run cleanly at the end of a period
        // (a checkpoint there), then reach Python.  Python is asked at most every 50 ms.
        std::optional<py::error_already_set> raised;
        auto last_check = std::chrono::steady_clock::now(), last_report = last_check;
        runs::SimulationHooks hooks;
        hooks.stop = [&] {
          if (raised) return true;
          const auto now = std::chrono::steady_clock::now();
          if (now - last_check < std::chrono::milliseconds(50)) return false;
          last_check = now;
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) raised.emplace();
          return raised.has_value();
        };
        hooks.period_done = [&](long done, long total, double rate) {
          if (progress.is_none() || raised) return;
          const auto now = std::chrono::steady_clock::now();
          if (done < total && std::chrono::duration<double>(now - last_report).count() < progress_every) return;
          last_report = now;
          py::gil_scoped_acquire gil;
          try {
            progress(done, total, rate);
          } catch (py::error_already_set& e) {
            raised.emplace(std::move(e));
          }
        };
        runs::SimulationOutcome outcome;
        {
          py::gil_scoped_release release;
          outcome = runs::simulate(scene, out, resume, hooks, initial);
        }
        if (raised) throw std::move(*raised);
        return py::module_::import("json").attr("loads")(outcome.summary.dump());
      },
      py::arg("scene"), py::arg("out"), py::arg("periods") = py::none(), py::arg("resume") = false,
      py::arg("force") = false, py::arg("progress") = py::none(), py::arg("progress_every") = 1.0, py::arg("initial") = "");

  // ---- the cluster probe (docs/simulator.md, "Cluster probe"), as `shallowbox probe --json` ------
  m.def(
      "probe_cluster",
      [](const PyScene& s, long trapped, int trials, long periods, double spacing, std::optional<double> burst_level,
         std::optional<std::uint64_t> seed, long settle, long follow) {
        edmd::ClusterProbeOptions o = edmd::probe_options_for(s.scene);
        o.trapped_light = trapped, o.trials = trials, o.periods = periods, o.spacing = spacing, o.settle = settle;
        o.follow = follow;
        if (burst_level) o.burst_level = *burst_level;
        if (seed) o.seed = *seed;
        edmd::ClusterProbeResult r;
        {
          py::gil_scoped_release release;
          r = edmd::probe_cluster(s.scene, o);
        }
        std::vector<long> onset;
        std::vector<double> peak, expansion, closed;
        for (const auto& t : r.trials)
          onset.push_back(static_cast<long>(t.burst_period)), peak.push_back(t.peak_energy), expansion.push_back(t.expansion),
              closed.push_back(t.area_fraction_after);
        py::dict out;
        out["heavy"] = r.heavy, out["trapped_light"] = r.light, out["trials"] = o.trials, out["periods"] = o.periods;
        out["spacing"] = o.spacing, out["burst_level"] = o.burst_level, out["seed"] = o.seed, out["settle"] = o.settle;
        out["cluster_radius"] = r.cluster_radius, out["fixed_point_energy"] = r.fixed_point_energy;
        out["bursts"] = r.bursts, out["burst_share"] = r.burst_share, out["burst_share_error"] = r.burst_share_error;
        out["median_onset"] = r.median_onset >= 0 ? py::object(py::float_(r.median_onset)) : py::none();
        out["hazard"] = r.hazard, out["hazard_error"] = r.hazard_error, out["wall_seconds"] = r.wall_seconds;
        out["burst_period"] = array(onset);
        out["peak_energy"] = array(peak);
        out["expansion"] = array(expansion);
        out["follow"] = o.follow;
        out["mean_expansion"] = std::isfinite(r.mean_expansion) ? py::object(py::float_(r.mean_expansion)) : py::none();
        out["mean_expansion_error"] =
            std::isfinite(r.mean_expansion_error) ? py::object(py::float_(r.mean_expansion_error)) : py::none();
        out["expansion_sd"] = std::isfinite(r.expansion_sd) ? py::object(py::float_(r.expansion_sd)) : py::none();
        out["area_fraction_after"] = array(closed);
        out["mean_area_fraction_after"] =
            std::isfinite(r.mean_area_fraction_after) ? py::object(py::float_(r.mean_area_fraction_after)) : py::none();
        out["mean_area_fraction_after_error"] = std::isfinite(r.mean_area_fraction_after_error)
                                                    ? py::object(py::float_(r.mean_area_fraction_after_error))
                                                    : py::none();
        py::dict units;
        units["spacing"] = "sigma", units["cluster_radius"] = "sigma", units["fixed_point_energy"] = "m_L*(sigma*omega)^2";
        units["periods"] = "T", units["median_onset"] = "T", units["hazard"] = "bursts per 10^3 T at risk";
        units["burst_period"] = "T (-1: no burst in the window)", units["peak_energy"] = "period-mean E_Hh over fixed_point_energy";
        units["wall_seconds"] = "s", units["follow"] = "T";
        units["expansion"] = "ln(delta_max^2 / delta_0^2) (NaN: no burst, or no follow)";
        units["mean_expansion"] = "ln(delta_max^2 / delta_0^2)";
        units["area_fraction_after"] = "the largest heavy cluster's area fraction, follow T after the burst (NaN: none)";
        units["mean_area_fraction_after"] = "area fraction";
        out["units"] = units;
        return out;
      },
      py::arg("scene"), py::arg("trapped") = edmd::ClusterProbeOptions{}.trapped_light,
      py::arg("trials") = edmd::ClusterProbeOptions{}.trials, py::arg("periods") = edmd::ClusterProbeOptions{}.periods,
      py::arg("spacing") = edmd::ClusterProbeOptions{}.spacing, py::arg("burst_level") = py::none(),
      py::arg("seed") = py::none(), py::arg("settle") = edmd::ClusterProbeOptions{}.settle, py::arg("follow") = 0L,
      "The cluster probe (as `shallowbox probe --json`): the scene's heavy grains closed on a triangular lattice of "
      "pitch `spacing` [sigma] with `trapped` light grains among them, every grain on its fixed point, no gas; "
      "`trials` draws of the trapped sites, each run until E_Hh passes burst_level x the heavy fixed point's energy "
      "or for `periods` [T]. burst_level None: the scene's fixed-point burst threshold (else 0.01); seed None: the "
      "scene's simulation.seed. A dict: burst_share and its error, median_onset [T], hazard [per 10^3 T at risk], "
      "burst_period and peak_energy per trial (numpy), units; with follow > 0 [T] each trial that burst runs on and "
      "expansion (per trial) and mean_expansion give ln(delta_max^2/delta_0^2). The trials run on every core, the GIL "
      "released.");

  // ---- analysis on any series -------------------------------------------------------------------
  m.def(
      "bursts",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& x, double threshold, double hysteresis,
         long min_gap, double baseline) {
        analysis::BurstOptions o;
        o.threshold = threshold, o.hysteresis = hysteresis, o.min_gap = min_gap, o.baseline = baseline;
        const analysis::BurstDetection d = analysis::detect_bursts(series(x, "bursts"), o);
        std::vector<long> start, peak, end;
        std::vector<double> value, size;
        for (const auto& b : d.bursts)
          start.push_back(b.start), peak.push_back(b.peak), end.push_back(b.end), value.push_back(b.peak_value),
              size.push_back(b.size);
        py::dict out;
        out["baseline"] = d.baseline;
        out["start"] = array(start);
        out["peak"] = array(peak);
        out["end"] = array(end);
        out["peak_value"] = array(value);
        out["size"] = array(size);
        return out;
      },
      py::arg("series"), py::arg("threshold") = analysis::BurstOptions{}.threshold,
      py::arg("hysteresis") = analysis::BurstOptions{}.hysteresis, py::arg("min_gap") = 0L, py::arg("baseline") = 0.0,
      "Bursts of a series (one sample per period): start above threshold x baseline, end below hysteresis x baseline, "
      "merged when closer than min_gap samples; baseline 0: the series' median. Indices in samples.");
  m.def(
      "interval_statistics",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& times) {
        const analysis::IntervalStatistics s = analysis::interval_statistics(series(times, "interval_statistics"));
        py::dict out;
        out["events"] = s.events;
        out["mean"] = s.mean;
        out["cv"] = s.cv;
        out["lv"] = s.lv;
        out["fano"] = s.fano;
        out["fano_window"] = s.fano_window;
        return out;
      },
      py::arg("times"), "Statistics of the intervals between ascending event times: mean, CV, LV, Fano factor.");
  m.def(
      "regularity",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& e_hh, const std::optional<PyScene>& s,
         int surrogates) {
        const std::vector<double> x = series(e_hh, "regularity");
        const Scene scene = s ? s->scene : Scene{};  // no scene: [analysis]'s defaults (median reference)
        calibration::Regularity g;
        {
          py::gil_scoped_release release;
          g = calibration::regularity(x, scene, surrogates);
        }
        py::dict out;
        out["bursts"] = g.bursts;
        out["mean_period"] = g.intervals.events >= 3 ? py::object(py::float_(g.intervals.mean)) : py::none();
        out["cv"] = g.intervals.events >= 3 ? py::object(py::float_(g.intervals.cv)) : py::none();
        out["psd_peak_found"] = g.peak.found;
        out["psd_peak_period"] = g.peak.found ? py::object(py::float_(g.peak.period)) : py::none();
        out["psd_peak_q"] = g.peak.found ? py::object(py::float_(g.peak.q)) : py::none();
        out["psd_peak_p"] = g.peak.surrogate_p;
        return out;
      },
      py::arg("E_Hh"), py::arg("scene") = py::none(), py::arg("surrogates") = 100,
      "The regularity of an E_Hh series (one row per period T) as the scene's [analysis] measures it (as `shallowbox "
      "lattice` reports it; scene None: [analysis]'s defaults, bursts above 5x the series' median): bursts, mean "
      "period [T] and CV of their intervals (None below 3 bursts), the PSD peak (period [T], Q, surrogate p).");
  m.def(
      "welch",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& x, long segment, double sample_interval) {
        const std::vector<double> v = series(x, "welch");
        analysis::WelchOptions o;
        o.segment = segment;
        const analysis::Spectrum sp = analysis::welch_psd(v, sample_interval, analysis::welch_options_for(o, static_cast<long>(v.size())));
        return py::make_tuple(array(sp.frequency), array(sp.power));
      },
      py::arg("series"), py::arg("segment") = analysis::WelchOptions{}.segment, py::arg("sample_interval") = 1.0,
      "Welch power spectral density (Hann, half-overlapping segments; the segment shortened to a quarter of the "
      "series as every tier's spectrum does): (frequency [1/sample_interval], power).");
}
