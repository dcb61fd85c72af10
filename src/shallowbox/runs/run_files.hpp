#pragma once
// The files of a run directory, shared by the commands that write or read them (simulate,
// picture, analyze, lattice): HDF5 tables of one row per period with units as attributes,
// snapshots (HDF5 and extended XYZ for OVITO) and top-view pictures (SVG).  Every file is
// written to a temporary and renamed (nothing half-written).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace shallowbox::runs {

// One column of a per-period table: a name, its units and meaning, and its values.
struct Column {
  std::string name, units, meaning;
  std::vector<double> real;         // either this ...
  std::vector<std::int64_t> count;  // ... or this is filled
};
// Writes the columns as 1-D datasets with "units" and "meaning" attributes, plus file
// attributes (name, value) such as the time unit.
void write_table(const std::filesystem::path& path, const std::vector<Column>& columns,
                 const std::vector<std::pair<std::string, std::string>>& file_attributes);
// A double dataset of a table (integer datasets are converted), checked: present, numeric,
// 1-D, fully stored, and finite unless `values` is any_number (columns where NaN means
// "undefined"); throws InputError naming the file and dataset.
enum class Values { finite, any_number };
std::vector<double> read_column(const std::filesystem::path& path, const std::string& name,
                                Values values = Values::finite);
bool has_column(const std::filesystem::path& path, const std::string& name);
// Every column of a table (1-D datasets, in name order) with its units and meaning; integer
// datasets in `count`, the others in `real` (NaN kept: it means "undefined" where it appears).
std::vector<Column> read_table(const std::filesystem::path& path);

// The grains at one instant.
struct Snapshot {
  std::int64_t period = 0;
  double time = 0;                           // in the run's time unit
  std::string time_unit;                     // "1/omega" or "sigma sqrt(m_L/kT)"
  Eigen::Vector3d box = Eigen::Vector3d::Zero();  // L_x, L_y, L_z (shallow: the height)
  bool periodic_xy = false, periodic_z = false;
  std::vector<std::string> species_names;
  std::vector<std::string> species_roles;  // "heavy", "light" or "none" per species (Scene's roles)
  std::vector<double> species_masses;
  std::vector<Eigen::Vector3d> position, velocity, spin;
  std::vector<int> species;
};
void write_snapshot(const std::filesystem::path& path, const Snapshot& s);  // HDF5
Snapshot read_snapshot(const std::filesystem::path& path);                // HDF5
// Extended XYZ (one frame): Lattice, Properties=species:S:1:pos:R:3:velo:R:3:spin:R:3:mass:R:1.
void write_extended_xyz(const std::filesystem::path& path, const Snapshot& s);
// Top view (x right, y up), grains as discs of diameter sigma: the heavy species blue, the
// light one red (as the paper's Figure 1), any other grey; the box outline; a caption.
std::string top_view_svg(const Snapshot& s, double pixels_per_sigma = 12.0);

}  // namespace shallowbox::runs
