#include "shallowbox/runs/run_files.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"

namespace shallowbox::runs {

namespace fs = std::filesystem;

namespace {


void string_attribute(hid_t object, const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(object, name.c_str(), type, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a), H5Sclose(s), H5Tclose(type);
}

void real_attribute(hid_t object, const std::string& name, double value) {
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a), H5Sclose(s);
}

// A dataset of rows x cols values of `type`, with units and meaning.
void dataset(hid_t file, const std::string& name, hid_t type, const void* data, hsize_t rows, hsize_t cols,
             const std::string& units, const std::string& meaning) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  // No modification times in the object headers: the same run gives the same bytes, whenever.
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(create, false);
  // A long table (a row per period) is stored in chunks, byte-shuffled and deflated: a column
  // that barely changes (a lattice run's cluster size, a locked cluster's energies) then costs
  // almost nothing.  Readers see the same values; without the zlib filter, plain storage.
  constexpr hsize_t chunk_rows = 65536;
  if (rows * cols >= 4096 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0) {
    const hsize_t chunk[2] = {std::min(rows, chunk_rows), cols};
    H5Pset_chunk(create, cols > 1 ? 2 : 1, chunk);
    H5Pset_shuffle(create);
    H5Pset_deflate(create, 4);
  }
  const hid_t d = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, create, H5P_DEFAULT);
  H5Pclose(create);
  if (rows > 0) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  string_attribute(d, "units", units);
  string_attribute(d, "meaning", meaning);
  H5Dclose(d);
  H5Sclose(space);
}

// An HDF5 file built in memory (the core driver, no backing store) and written out by
// write_file_atomically: a failed write (disk full, permissions) is reported like every other
// output's, leaves the previous file in place, and leaves HDF5 with no half-written open file
// to flush at exit (closing one whose write failed crashed in HDF5's exit handlers).
struct AtomicHdf5 {
  fs::path path;
  hid_t file = -1;
  explicit AtomicHdf5(const fs::path& p) : path(p) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our messages, not HDF5's stack dumps
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(access, 1 << 20, /*backing_store=*/0);
    file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    if (file < 0) throw std::runtime_error(path.string() + ": cannot create HDF5 file");
  }
  void finish() {
    std::string image;
    bool ok = H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0;
    const ssize_t size = ok ? H5Fget_file_image(file, nullptr, 0) : -1;
    if (size > 0) {
      image.resize(static_cast<std::size_t>(size));
      ok = H5Fget_file_image(file, image.data(), image.size()) == size;
    } else {
      ok = false;
    }
    ok = H5Fclose(file) >= 0 && ok;
    file = -1;
    if (!ok) throw std::runtime_error(path.string() + ": HDF5 could not build the file");
    write_file_atomically(path, image);
  }
  AtomicHdf5(const AtomicHdf5&) = delete;
  AtomicHdf5& operator=(const AtomicHdf5&) = delete;
  ~AtomicHdf5() {
    if (file >= 0) H5Fclose(file);
  }
};

struct ReadHdf5 {
  hid_t file;
  explicit ReadHdf5(const fs::path& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our messages, not HDF5's stack dumps
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": no such file");
    file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) throw InputError(path.string() + ": cannot open as an HDF5 file");
  }
  ~ReadHdf5() { H5Fclose(file); }
};

// A numeric dataset of rank 1 or 2 as doubles, checked before anything is allocated or used:
// present, numbers (integer or float), rank 1 or 2, no more values than the file stores, read
// without error, and (unless `values` is any_number) finite.  Anything else is an InputError
// naming the file and dataset: the file is the user's input.
std::vector<double> read_doubles(hid_t file, const fs::path& path, const std::string& name, hsize_t* cols = nullptr,
                                 Values values = Values::finite) {
  auto bad = [&](const std::string& what) -> void {
    throw InputError(path.string() + ": dataset '" + name + "' " + what);
  };
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) bad("is missing");
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) bad("cannot be opened (not a dataset?)");
  const hid_t type = H5Dget_type(d), space = H5Dget_space(d);
  struct Close {
    hid_t d, type, space;
    ~Close() { H5Sclose(space), H5Tclose(type), H5Dclose(d); }
  } close{d, type, space};
  const H5T_class_t kind = H5Tget_class(type);
  if (kind != H5T_INTEGER && kind != H5T_FLOAT) bad("does not hold numbers");
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1 || rank > 2) bad("has rank " + std::to_string(rank) + " (expected 1, or 2 for N x 3)");
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (cols) *cols = dims[1];
  const double claimed = static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(H5Tget_size(type));
  // A deflated dataset stores at least 1/1032 of its bytes (deflate's largest ratio): a header
  // that claims more than that is damaged, and nothing is allocated for it.
  const hid_t plist = H5Dget_create_plist(d);
  bool deflated = false;
  for (int f = 0, filters = H5Pget_nfilters(plist); f < filters; ++f) {
    unsigned flags = 0;
    std::size_t nvalues = 0;
    if (H5Pget_filter2(plist, static_cast<unsigned>(f), &flags, &nvalues, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE)
      deflated = true;
  }
  H5Pclose(plist);
  if (claimed > (deflated ? 1100.0 : 1.0) * static_cast<double>(H5Dget_storage_size(d)) + 0.5)
    bad("claims " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " values but the file stores only " +
        std::to_string(H5Dget_storage_size(d)) + " bytes of them");
  std::vector<double> v(dims[0] * dims[1]);
  if (!v.empty() && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) bad("cannot be read");
  if (values == Values::finite)
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) bad("has a non-finite value at row " + std::to_string(i / dims[1]));
  return v;
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) return {};
  const hid_t a = H5Aopen(object, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(a);
  std::string value(H5Tget_size(type), '\0');
  H5Aread(a, type, value.data());
  H5Tclose(type);
  H5Aclose(a);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

double read_real_attribute(hid_t object, const std::string& name) {
  double x = 0;
  const hid_t a = H5Aopen(object, name.c_str(), H5P_DEFAULT);
  if (a < 0) return 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &x);
  H5Aclose(a);
  return x;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

void write_table(const fs::path& path, const std::vector<Column>& columns,
                 const std::vector<std::pair<std::string, std::string>>& file_attributes) {
  AtomicHdf5 out(path);
  for (const Column& c : columns) {
    if (!c.count.empty() || c.real.empty())
      dataset(out.file, c.name, H5T_NATIVE_INT64, c.count.data(), c.count.size(), 1, c.units, c.meaning);
    else
      dataset(out.file, c.name, H5T_NATIVE_DOUBLE, c.real.data(), c.real.size(), 1, c.units, c.meaning);
  }
  for (const auto& [k, v] : file_attributes) string_attribute(out.file, k, v);
  out.finish();
}

std::vector<double> read_column(const fs::path& path, const std::string& name, Values values) {
  ReadHdf5 in(path);
  hsize_t cols = 1;
  auto v = read_doubles(in.file, path, name, &cols, values);
  if (cols != 1) throw InputError(path.string() + ": dataset '" + name + "' is not a column (it has " + std::to_string(cols) + " per row)");
  return v;
}

std::vector<Column> read_table(const fs::path& path) {
  ReadHdf5 in(path);
  std::vector<std::string> names;
  H5Literate(
      in.file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  std::vector<Column> columns;
  for (const std::string& name : names) {
    hsize_t cols = 1;
    std::vector<double> v = read_doubles(in.file, path, name, &cols, Values::any_number);
    if (cols != 1) continue;  // not a per-period column
    const hid_t d = H5Dopen2(in.file, name.c_str(), H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    Column c{name, read_string_attribute(d, "units"), read_string_attribute(d, "meaning"), {}, {}};
    if (H5Tget_class(type) == H5T_INTEGER) c.count.assign(v.begin(), v.end());
    else c.real = std::move(v);
    H5Tclose(type);
    H5Dclose(d);
    columns.push_back(std::move(c));
  }
  return columns;
}

bool has_column(const fs::path& path, const std::string& name) {
  ReadHdf5 in(path);
  return H5Lexists(in.file, name.c_str(), H5P_DEFAULT) > 0;
}


void write_snapshot(const fs::path& path, const Snapshot& s) {
  AtomicHdf5 out(path);
  const std::size_t n = s.position.size();
  auto rows = [&](const std::vector<Eigen::Vector3d>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const auto& x : v) flat.insert(flat.end(), {x(0), x(1), x(2)});
    return flat;
  };
  const auto r = rows(s.position), v = rows(s.velocity), w = rows(s.spin);
  const bool lab = s.time_unit == "1/omega";
  dataset(out.file, "position", H5T_NATIVE_DOUBLE, r.data(), n, 3, "sigma",
          lab ? "grain centres; z in the lab frame (the bottom plate is at Z(t))" : "sphere centres in [0, L)");
  dataset(out.file, "velocity", H5T_NATIVE_DOUBLE, v.data(), n, 3, lab ? "sigma omega" : "sqrt(kT/m_L)",
          "centre velocities, lab frame");
  dataset(out.file, "spin", H5T_NATIVE_DOUBLE, w.data(), n, 3, lab ? "omega" : "sqrt(kT/m_L)/sigma",
          "angular velocities");
  std::vector<std::int32_t> sp(s.species.begin(), s.species.end());
  dataset(out.file, "species", H5T_NATIVE_INT32, sp.data(), n, 1, "index", "index into the species_names attribute");
  dataset(out.file, "species_mass", H5T_NATIVE_DOUBLE, s.species_masses.data(), s.species_masses.size(), 1, "m_L",
          "mass of each species");
  real_attribute(out.file, "period", static_cast<double>(s.period));
  real_attribute(out.file, "time", s.time);
  string_attribute(out.file, "time_unit", s.time_unit);
  real_attribute(out.file, "length_x", s.box(0));
  real_attribute(out.file, "length_y", s.box(1));
  real_attribute(out.file, "length_z", s.box(2));
  string_attribute(out.file, "periodic", std::string(s.periodic_xy ? "T T " : "F F ") + (s.periodic_z ? "T" : "F"));
  string_attribute(out.file, "species_names", join(s.species_names));
  string_attribute(out.file, "species_roles", join(s.species_roles));
  out.finish();
}

Snapshot read_snapshot(const fs::path& path) {
  ReadHdf5 in(path);
  Snapshot s;
  hsize_t cols = 0;
  auto vectors = [&](const char* name) {
    const auto flat = read_doubles(in.file, path, name, &cols);
    if (cols != 3) throw InputError(path.string() + ": dataset '" + name + "' is not N x 3");
    std::vector<Eigen::Vector3d> v(flat.size() / 3);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = Eigen::Vector3d(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return v;
  };
  s.position = vectors("position");
  s.velocity = vectors("velocity");
  s.spin = vectors("spin");
  for (double x : read_doubles(in.file, path, "species")) {
    if (x < 0 || x > 1e6 || x != std::floor(x)) throw InputError(path.string() + ": dataset 'species' holds a value that is not a species index");
    s.species.push_back(static_cast<int>(x));
  }
  s.species_masses = read_doubles(in.file, path, "species_mass");
  s.period = static_cast<std::int64_t>(read_real_attribute(in.file, "period"));
  s.time = read_real_attribute(in.file, "time");
  s.time_unit = read_string_attribute(in.file, "time_unit");
  s.box = Eigen::Vector3d(read_real_attribute(in.file, "length_x"), read_real_attribute(in.file, "length_y"),
                          read_real_attribute(in.file, "length_z"));
  const std::string periodic = read_string_attribute(in.file, "periodic");
  s.periodic_xy = periodic.rfind("T T", 0) == 0;
  s.periodic_z = !periodic.empty() && periodic.back() == 'T';
  std::stringstream names(read_string_attribute(in.file, "species_names"));
  for (std::string name; std::getline(names, name, ',');) s.species_names.push_back(name);
  // Roles (snapshots written before roles existed: by name, as runs then did).
  std::stringstream roles(read_string_attribute(in.file, "species_roles"));
  for (std::string role; std::getline(roles, role, ',');) s.species_roles.push_back(role);
  if (s.species_roles.size() != s.species_names.size()) {
    s.species_roles.clear();
    for (const auto& n : s.species_names) s.species_roles.push_back(n == "heavy" || n == "light" ? n : "none");
  }
  if (s.species.size() != s.position.size() || s.velocity.size() != s.position.size() || s.spin.size() != s.position.size())
    throw InputError(path.string() + ": species, position, velocity and spin differ in length");
  if (s.species_masses.size() != s.species_names.size())
    throw InputError(path.string() + ": species_mass and the species_names attribute differ in length");
  for (int k : s.species)
    if (k < 0 || static_cast<std::size_t>(k) >= s.species_names.size())
      throw InputError(path.string() + ": species index out of range of species_names");
  for (double x : {s.time, s.box(0), s.box(1), s.box(2)})
    if (!std::isfinite(x)) throw InputError(path.string() + ": non-finite time or box length attribute");
  return s;
}

void write_extended_xyz(const fs::path& path, const Snapshot& s) {
  std::ostringstream o;
  o.precision(12);
  o << s.position.size() << "\n";
  o << "Lattice=\"" << s.box(0) << " 0 0 0 " << s.box(1) << " 0 0 0 " << s.box(2) << "\""
    << " Properties=species:S:1:pos:R:3:velo:R:3:spin:R:3:mass:R:1:radius:R:1"
    << " Time=" << s.time << " period=" << s.period << " pbc=\"" << (s.periodic_xy ? "T T " : "F F ")
    << (s.periodic_z ? "T" : "F") << "\"\n";
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const auto& r = s.position[i];
    const auto& v = s.velocity[i];
    const auto& w = s.spin[i];
    o << s.species_names[s.species[i]] << ' ' << r(0) << ' ' << r(1) << ' ' << r(2) << ' ' << v(0) << ' ' << v(1) << ' '
      << v(2) << ' ' << w(0) << ' ' << w(1) << ' ' << w(2) << ' ' << s.species_masses[s.species[i]] << " 0.5\n";
  }
  write_file_atomically(path, o.str());
}

std::string top_view_svg(const Snapshot& s, double scale) {
  // Layout (pixels): the box drawn at `scale` px per sigma inside margins that hold the tick
  // labels (left, bottom), the axis titles, the colour legend (right) and a two-line caption.
  long counts[3] = {0, 0, 0};
  for (int k : s.species) ++counts[s.species_roles[k] == "heavy" ? 0 : s.species_roles[k] == "light" ? 1 : 2];
  const double left = 52, right = 130, top = 12, box_w = s.box(0) * scale, box_h = s.box(1) * scale;
  std::string unit = s.time_unit;
  for (std::size_t at; (at = unit.find("omega")) != std::string::npos;) unit.replace(at, 5, "\u03c9");
  for (std::size_t at; (at = unit.find("sigma")) != std::string::npos;) unit.replace(at, 5, "\u03c3");
  const std::string line1 = "period " + std::to_string(s.period) + " (t = " + console_number(s.time, 6) + " " + unit +
                            "), top view from above the lid";
  const std::string line2 = std::to_string(counts[0] + counts[1] + counts[2]) + " grains of diameter \u03c3" +
                            (s.periodic_xy ? "; dashed edge: periodic sides" : "; solid edge: walls");
  const double width = std::max(left + box_w + right, 380.0);
  // Caption font: 13 px, or smaller so that the longer line fits the canvas (0.56 em per character).
  const double caption_font =
      std::min(13.0, (width - 16) / (0.56 * static_cast<double>(std::max(line1.size(), line2.size()))));
  const double bottom = 44 + 2.6 * caption_font;
  const double height = top + box_h + bottom;
  std::ostringstream o;
  o.precision(6);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << width << ' ' << height << "\" font-family=\"sans-serif\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto X = [&](double x) { return left + x * scale; };
  auto Y = [&](double y) { return top + (s.box(1) - y) * scale; };  // y up
  o << "<rect x=\"" << X(0) << "\" y=\"" << Y(s.box(1)) << "\" width=\"" << box_w << "\" height=\"" << box_h
    << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"" << (s.periodic_xy ? " stroke-dasharray=\"4 3\"" : "") << "/>\n";
  // Ticks every 1, 2, 5, 10, ... sigma: about six along the longer side.
  const double span = std::max(s.box(0), s.box(1));
  double step = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0})
    if (span / c <= 7) {
      step = c;
      break;
    }
  for (double x = 0; x <= s.box(0) + 1e-9; x += step)
    o << "<line x1=\"" << X(x) << "\" y1=\"" << Y(0) << "\" x2=\"" << X(x) << "\" y2=\"" << Y(0) + 5
      << "\" stroke=\"black\"/><text x=\"" << X(x) << "\" y=\"" << Y(0) + 18 << "\" font-size=\"11\" text-anchor=\"middle\">"
      << number_text(x) << "</text>\n";
  for (double y = 0; y <= s.box(1) + 1e-9; y += step)
    o << "<line x1=\"" << X(0) - 5 << "\" y1=\"" << Y(y) << "\" x2=\"" << X(0) << "\" y2=\"" << Y(y)
      << "\" stroke=\"black\"/><text x=\"" << X(0) - 8 << "\" y=\"" << Y(y) + 4 << "\" font-size=\"11\" text-anchor=\"end\">"
      << number_text(y) << "</text>\n";
  o << "<text x=\"" << X(0.5 * s.box(0)) << "\" y=\"" << Y(0) + 34 << "\" font-size=\"12\" text-anchor=\"middle\">x [\u03c3]</text>\n";
  o << "<text x=\"14\" y=\"" << Y(0.5 * s.box(1)) << "\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
    << Y(0.5 * s.box(1)) << ")\">y [\u03c3]</text>\n";
  const char* const fills[3] = {"#1f4fd8", "#d81f1f", "#888888"};
  const char* const names[3] = {"heavy", "light", "other"};
  auto kind = [&](int k) {
    const std::string& role = s.species_roles[k];
    return role == "heavy" ? 0 : role == "light" ? 1 : 2;
  };
  // Lower grains first, so the picture shows what a camera above the lid sees.
  std::vector<std::size_t> order(s.position.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.position[a](2) < s.position[b](2); });
  for (std::size_t i : order) {
    const int k = kind(s.species[i]);
    o << "<circle class=\"grain " << names[k] << "\" fill=\"" << fills[k] << "\" cx=\"" << X(s.position[i](0)) << "\" cy=\""
      << Y(s.position[i](1)) << "\" r=\"" << 0.5 * scale << "\" stroke=\"black\" stroke-width=\"0.3\"/>\n";
  }
  // The colour legend, with the counts.
  double ly = top + 14;
  for (int k = 0; k < 3; ++k) {
    if (counts[k] == 0) continue;
    o << "<circle class=\"legend\" fill=\"" << fills[k] << "\" cx=\"" << X(s.box(0)) + 20 << "\" cy=\"" << ly
      << "\" r=\"6\" stroke=\"black\" stroke-width=\"0.3\"/><text x=\"" << X(s.box(0)) + 32 << "\" y=\"" << ly + 4
      << "\" font-size=\"12\">" << counts[k] << " " << names[k] << "</text>\n";
    ly += 20;
  }
  const double cy = Y(0) + 44 + caption_font;
  o << "<text x=\"8\" y=\"" << cy << "\" font-size=\"" << caption_font << "\">" << line1 << "</text>\n";
  o << "<text x=\"8\" y=\"" << cy + 1.3 * caption_font << "\" font-size=\"" << caption_font << "\">" << line2 << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace shallowbox::runs
