#pragma once
// Run directories for tests (the runs and calibration tests share them): a fresh directory
// under the test program's SHALLOWBOX_TEST_OUTPUT_DIR, and a lattice run of a scene written as a
// run directory (scene.toml and observables.h5, the files a simulator run's E_Hh and delta are
// read from).
#include <filesystem>
#include <string>
#include <vector>

#include "shallowbox/core/output.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/runs/run_directory.hpp"

namespace shallowbox::test_runs {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(SHALLOWBOX_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

struct LatticeRun {
  runs::RunDirectory run;
  Scene scene;
  std::vector<lattice::LatticeObservables> rows;
};
// `rows` of `scene` written into the fresh directory `name`.
inline LatticeRun write_lattice_run(const std::string& name, const Scene& scene, std::vector<lattice::LatticeObservables> rows) {
  LatticeRun r{{fresh_dir(name)}, scene, std::move(rows)};
  write_resolved_scene(r.run.dir, r.scene);
  runs::write_observables(r.run, r.rows);
  return r;
}
// The lattice model of `scene` (seed 1) run for `periods` and written into `name`.
inline LatticeRun lattice_run(const std::string& name, const Scene& scene, long periods) {
  lattice::ChainReaction model(lattice::lattice_parameters(scene).parameters);
  std::vector<lattice::LatticeObservables> rows;
  model.run(periods, &rows);
  return write_lattice_run(name, scene, std::move(rows));
}

}  // namespace shallowbox::test_runs
