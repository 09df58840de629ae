// CGNS time series of a moving-mesh run (layout in dynstab/series_cgns.hpp), libcgns 3.4
// mid-level API. Each frame opens the file in modify mode, appends, and closes it again.
#include "dynstab/series_cgns.hpp"

#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

#include "cgns_file.hpp"
#include "cgns_writers.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/solution_cgns.hpp"

namespace dynstab::io {

namespace {

constexpr int name_width = 32;  // CGNS names and the *Pointers arrays: char[32] each
constexpr const char* reference_grid_name = "GridCoordinates";  // the mesh's own nodes

CGNS_ENUMT(DataType_t) data_type(FieldPrecision p) {
  return p == FieldPrecision::real_single ? CGNS_ENUMV(RealSingle) : CGNS_ENUMV(RealDouble);
}

std::vector<char> pointer_array(const std::vector<std::string>& names) {
  std::vector<char> out(names.size() * name_width, ' ');
  for (std::size_t k = 0; k < names.size(); ++k)
    std::memcpy(out.data() + k * name_width, names[k].data(), std::min<std::size_t>(names[k].size(), name_width));
  return out;
}

// GridCoordinates_t `name` of the zone, in `precision`, lengths in D as the mesh's own.
void write_grid(const mesh::CgnsFile& file, int base, int zone, const std::string& name, const Coordinates& xyz,
                FieldPrecision precision) {
  const int fn = file.fn();
  const cgsize_t n = static_cast<cgsize_t>(xyz[0].size());
  int grid = 0;
  file.check(cg_grid_write(fn, base, zone, name.c_str(), &grid), "write " + name);
  file.check(cg_goto(fn, base, "Zone_t", zone, "GridCoordinates_t", grid, "end"), "go to " + name);
  const char* coord_names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  std::vector<float> single;
  for (int d = 0; d < 3; ++d) {
    const void* data = xyz[static_cast<std::size_t>(d)].data();
    if (precision == FieldPrecision::real_single) {
      single.assign(xyz[static_cast<std::size_t>(d)].begin(), xyz[static_cast<std::size_t>(d)].end());
      data = single.data();
    }
    file.check(cg_array_write(coord_names[d], data_type(precision), 1, &n, data), "write " + name + "/" + coord_names[d]);
  }
  for (int d = 0; d < 3; ++d) {
    file.check(cg_goto(fn, base, "Zone_t", zone, "GridCoordinates_t", grid, "DataArray_t", d + 1, "end"),
               "go to " + name + "/" + coord_names[d]);
    const float length[5] = {0, 1, 0, 0, 0};
    file.check(cg_exponents_write(CGNS_ENUMV(RealSingle), length), "write exponents of " + name + "/" + coord_names[d]);
  }
}

// The names of `fields`, checked: `n_values` values each, 1 to 32 characters.
std::vector<std::string> field_names(std::span<const CellField> fields, std::size_t n_values, const char* what,
                                     const std::string& shown) {
  std::vector<std::string> names;
  for (const CellField& f : fields) {
    if (f.values.size() != n_values)
      throw InputError(shown + ": field " + f.name + " has " + std::to_string(f.values.size()) + " values for " +
                       std::to_string(n_values) + " " + what);
    if (f.name.empty() || f.name.size() > name_width)
      throw InputError(shown + ": field name '" + f.name + "' must have 1 to 32 characters");
    names.push_back(f.name);
  }
  return names;
}

// The index of base `name`, 0 when there is none.
int find_base(const mesh::CgnsFile& file, const char* name) {
  int n = 0;
  file.check(cg_nbases(file.fn(), &n), "count the bases");
  for (int b = 1; b <= n; ++b) {
    char base_name[name_width + 1];
    int cell_dim = 0, phys_dim = 0;
    file.check(cg_base_read(file.fn(), b, base_name, &cell_dim, &phys_dim), "read a base");
    if (std::string(base_name) == name) return b;
  }
  return 0;
}

// The field names of the first frame's solution of zone 1, each checked to be stored in
// `precision`.
std::vector<std::string> first_frame_fields(const mesh::CgnsFile& file, int base, FieldPrecision precision,
                                            const std::string& shown) {
  const int fn = file.fn(), zone = 1;
  char name[name_width + 1];
  int n_sols = 0, sol = 0;
  file.check(cg_nsols(fn, base, zone, &n_sols), "count the solutions");
  for (int i = 1; i <= n_sols && sol == 0; ++i) {
    CGNS_ENUMT(GridLocation_t) loc;
    file.check(cg_sol_info(fn, base, zone, i, name, &loc), "read a solution's name");
    if (name == SeriesFile::solution_name(0)) sol = i;
  }
  if (sol == 0) throw IoError(shown + ": no " + SeriesFile::solution_name(0));
  int n_fields = 0;
  file.check(cg_nfields(fn, base, zone, sol, &n_fields), "count the fields");
  std::vector<std::string> names;
  for (int f = 1; f <= n_fields; ++f) {
    CGNS_ENUMT(DataType_t) type;
    file.check(cg_field_info(fn, base, zone, sol, f, &type, name), "read a field's name");
    if (type != data_type(precision))
      throw IoError(shown + ": field " + name + " is not stored in the run's precision (" +
                    cg_DataTypeName(data_type(precision)) + ")");
    names.emplace_back(name);
  }
  return names;
}

}  // namespace

std::string SeriesFile::grid_name(int frame) {
  char buf[name_width + 1];
  std::snprintf(buf, sizeof buf, "GridCoordinates_%06d", frame);
  return buf;
}

std::string SeriesFile::solution_name(int frame) {
  char buf[name_width + 1];
  std::snprintf(buf, sizeof buf, "FlowSolution_%06d", frame);
  return buf;
}

std::uint64_t SeriesFile::frame_bytes(std::int64_t n_nodes, std::int64_t n_cells, std::size_t n_fields,
                                          FieldPrecision precision, bool reference_placement, std::int64_t n_wall_nodes,
                                          std::int64_t n_wall_faces, std::size_t n_wall_fields) {
  const std::uint64_t value = precision == FieldPrecision::real_single ? sizeof(float) : sizeof(double);
  const auto zone_bytes = [&](std::int64_t nodes, std::int64_t elements, std::size_t fields) {
    const std::uint64_t coordinates = reference_placement ? 0 : 3 * value * static_cast<std::uint64_t>(nodes);
    return coordinates + fields * value * static_cast<std::uint64_t>(elements);
  };
  return zone_bytes(n_nodes, n_cells, n_fields) +
         (n_wall_fields > 0 ? zone_bytes(n_wall_nodes, n_wall_faces, n_wall_fields) : 0);
}

std::uint64_t SeriesFile::wall_base_bytes(std::int64_t n_wall_nodes, std::int64_t n_wall_faces) {
  return 3 * sizeof(double) * static_cast<std::uint64_t>(n_wall_nodes) +
         4 * sizeof(mesh::index_t) * static_cast<std::uint64_t>(n_wall_faces);
}

SeriesFile::SeriesFile(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, bool resumable,
                       FieldPrecision precision, std::optional<ReferenceValues> reference)
    : mesh_(mesh),
      out_(std::make_unique<AtomicOutput>(path, resumable ? AtomicOutput::Temporary::resumable
                                                          : AtomicOutput::Temporary::unique)),
      shown_(path.string()),
      precision_(precision),
      reference_(std::move(reference)),
      wall_(wall_surface(mesh)) {
  mesh::write_cgns(out_->temp_path(), mesh_);
  if (reference_) {
    mesh::CgnsFile file(out_->temp_path(), CG_MODE_MODIFY, shown_);
    write_reference_state(file, 1, *reference_);
    write_flow_equation_set(file, 1, *reference_);
    file.close();
  }
}

SeriesFile::SeriesFile(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                       FieldPrecision precision, Reopen)
    : mesh_(mesh),
      out_(std::make_unique<AtomicOutput>(path, AtomicOutput::Temporary::resumable)),
      shown_(path.string()),
      precision_(precision),
      wall_(wall_surface(mesh)) {}

std::unique_ptr<SeriesFile> SeriesFile::resume(const std::filesystem::path& path,
                                                       const mesh::UnstructuredMesh& mesh, long last_step,
                                                       FieldPrecision precision) {
  std::unique_ptr<SeriesFile> s(new SeriesFile(path, mesh, precision, Reopen{}));
  const std::filesystem::path temp = s->out_->temp_path();
  if (!std::filesystem::exists(temp)) throw IoError(temp.string() + ": no series to resume");
  mesh::CgnsFile file(temp, CG_MODE_MODIFY, temp.string());
  const int fn = file.fn(), base = 1, zone = 1;
  // The frames written so far: BaseIterativeData's steps and times.
  char name[name_width + 1];
  int n = 0;
  file.check(cg_biter_read(fn, base, name, &n), "read BaseIterativeData");
  std::vector<double> times(static_cast<std::size_t>(n));
  std::vector<int> steps(static_cast<std::size_t>(n));
  file.check(cg_goto(fn, base, "BaseIterativeData_t", 1, "end"), "go to BaseIterativeData");
  int n_arrays = 0, found = 0;
  file.check(cg_narrays(&n_arrays), "count BaseIterativeData's arrays");
  for (int a = 1; a <= n_arrays; ++a) {
    CGNS_ENUMT(DataType_t) type;
    int dim = 0;
    cgsize_t len = 0;
    file.check(cg_array_info(a, name, &type, &dim, &len), "read BaseIterativeData's arrays");
    if (dim != 1 || len != n) continue;
    if (std::string(name) == "TimeValues") {
      file.check(cg_array_read_as(a, CGNS_ENUMV(RealDouble), times.data()), "read TimeValues"), ++found;
    } else if (std::string(name) == "IterationValues") {
      file.check(cg_array_read_as(a, CGNS_ENUMV(Integer), steps.data()), "read IterationValues"), ++found;
    }
  }
  if (found != 2) throw IoError(temp.string() + ": no TimeValues and IterationValues of " + std::to_string(n) + " frames");
  cgsize_t zone_size[3];
  file.check(cg_zone_read(fn, base, zone, name, zone_size), "read the zone");
  if (zone_size[0] != mesh.n_nodes() || zone_size[1] != mesh.n_cells())
    throw IoError(temp.string() + ": its zone is not the run's mesh");
  // The grid of each frame: ZoneIterativeData's GridCoordinatesPointers.
  std::vector<std::string> grids;
  file.check(cg_goto(fn, base, "Zone_t", zone, "ZoneIterativeData_t", 1, "end"), "go to ZoneIterativeData");
  file.check(cg_narrays(&n_arrays), "count ZoneIterativeData's arrays");
  for (int a = 1; a <= n_arrays && grids.empty(); ++a) {
    CGNS_ENUMT(DataType_t) type;
    int dim = 0;
    cgsize_t dims[2] = {0, 0};
    file.check(cg_array_info(a, name, &type, &dim, dims), "read ZoneIterativeData's arrays");
    if (std::string(name) != "GridCoordinatesPointers" || dim != 2 || dims[0] != name_width || dims[1] != n) continue;
    std::vector<char> chars(static_cast<std::size_t>(name_width) * static_cast<std::size_t>(n));
    file.check(cg_array_read(a, chars.data()), "read GridCoordinatesPointers");
    for (int k = 0; k < n; ++k) {
      std::string g(chars.data() + static_cast<std::size_t>(k) * name_width, name_width);
      g.erase(g.find_last_not_of(std::string(" \0", 2)) + 1);
      grids.push_back(g);
    }
  }
  if (grids.empty()) throw IoError(temp.string() + ": no GridCoordinatesPointers of " + std::to_string(n) + " frames");
  // The field names of the first frame: every later frame must carry the same, stored in
  // the same precision (checked before anything is removed); the wall base's too.
  s->field_names_ = first_frame_fields(file, base, precision, temp.string());
  s->wall_base_ = find_base(file, wall_base_name);
  if (s->wall_base_ > 0) s->wall_field_names_ = first_frame_fields(file, s->wall_base_, precision, temp.string());
  // Keep the frames up to last_step; drop the later ones (their grid and solution nodes).
  int keep = 0;
  while (keep < n && steps[static_cast<std::size_t>(keep)] <= last_step) ++keep;
  if (keep == 0) throw IoError(temp.string() + ": no frame at or before step " + std::to_string(last_step));
  for (const int b : {base, s->wall_base_}) {
    if (b == 0) continue;
    file.check(cg_goto(fn, b, "Zone_t", zone, "end"), "go to the zone");
    for (int k = keep; k < n; ++k) {
      const std::string& grid = grids[static_cast<std::size_t>(k)];
      if (grid != reference_grid_name) file.check(cg_delete_node(grid.c_str()), "remove " + grid);
      file.check(cg_delete_node(solution_name(k).c_str()), "remove " + solution_name(k));
    }
  }
  s->steps_.assign(steps.begin(), steps.begin() + keep);
  s->times_.assign(times.begin(), times.begin() + keep);
  s->grids_.assign(grids.begin(), grids.begin() + keep);
  s->write_iterative_data(fn);
  file.close();
  return s;
}

SeriesFile::~SeriesFile() = default;

void SeriesFile::add_frame(int step, double time, const Coordinates* nodes, std::span<const CellField> fields,
                           FieldUnits units, std::span<const CellField> wall_fields, const Coordinates* wall_nodes) {
  if (!out_) throw IoError(shown_ + ": time series already closed");
  const std::vector<std::string> names =
      field_names(fields, static_cast<std::size_t>(mesh_.n_cells()), "cells", shown_);
  const std::vector<std::string> wall_names = field_names(wall_fields, wall_.n_elements(), "wall faces", shown_);
  if (!wall_fields.empty() && wall_.n_elements() == 0) throw InputError(shown_ + ": wall fields for a mesh without walls");
  if (!steps_.empty() && (names != field_names_ || wall_names != wall_field_names_))
    throw InputError(shown_ + ": every frame must carry the same fields");
  if (reference_ && (units == FieldUnits::si) != reference_->dimensional)
    throw InputError(shown_ + ": the frames' units must be those of the reference state");
  const auto has_nodes = [](const Coordinates* xyz, std::size_t n) {
    return xyz && xyz->at(0).size() == n && xyz->at(1).size() == n && xyz->at(2).size() == n;
  };
  if (nodes && !has_nodes(nodes, static_cast<std::size_t>(mesh_.n_nodes())))
    throw InputError(shown_ + ": the moved coordinates are not those of the mesh's nodes");
  if (nodes && !wall_fields.empty() && !has_nodes(wall_nodes, wall_.nodes.size()))
    throw InputError(shown_ + ": the moved wall coordinates are not those of the wall's nodes");
  field_names_ = names;
  wall_field_names_ = wall_names;

  const int frame = frames();
  mesh::CgnsFile file(out_->temp_path(), CG_MODE_MODIFY, shown_);
  const int base = 1, zone = 1;

  // 1. Moved coordinates; at the reference placement the mesh's own.
  const std::string gname = nodes ? grid_name(frame) : std::string(reference_grid_name);
  if (nodes) write_grid(file, base, zone, gname, *nodes, precision_);

  // 2. Cell-centred fields.
  const std::string sname = solution_name(frame);
  write_cell_fields(file, base, zone, sname.c_str(), fields, units, precision_);

  // 3. The wall: its base with the first frame, then its nodes moved as the mesh's and its
  //    fields in element order.
  if (!wall_fields.empty()) {
    if (wall_base_ == 0) {
      wall_base_ = write_wall_base(file, wall_base_name, wall_zone_name, wall_, mesh_);
      if (reference_) write_reference_state(file, wall_base_, *reference_);
    }
    if (nodes) write_grid(file, wall_base_, zone, gname, *wall_nodes, precision_);
    std::vector<std::vector<double>> values;
    std::vector<CellField> in_element_order;
    for (const CellField& f : wall_fields) values.push_back(wall_.in_element_order(f.values));
    for (std::size_t k = 0; k < wall_fields.size(); ++k)
      in_element_order.emplace_back(wall_fields[k].name, values[k], wall_fields[k].exponents);
    write_cell_fields(file, wall_base_, zone, sname.c_str(), in_element_order, units, precision_);
  }

  steps_.push_back(step);
  times_.push_back(time);
  grids_.push_back(gname);
  write_iterative_data(file.fn());
  file.close();
}

void SeriesFile::write_iterative_data(int fn) {
  const int zone = 1;
  auto check = [&](int status, const std::string& what) {
    if (status != CG_OK) throw IoError(shown_ + ": CGNS: cannot " + what + ": " + cg_get_error());
  };
  const int n = frames();
  std::vector<std::string> sols;
  for (int k = 0; k < n; ++k) sols.push_back(solution_name(k));
  const cgsize_t len = n;
  // 32-bit integers (CGNS "Integer"): VTK's reader needs IterationValues so.
  const std::vector<int> iterations(steps_.begin(), steps_.end());
  const cgsize_t dims[2] = {name_width, n};
  const auto sol_chars = pointer_array(sols), grid_chars = pointer_array(grids_);
  for (const int base : {1, wall_base_}) {  // the wall's frames have the volume's names
    if (base == 0) continue;
    // Replace what the previous frame wrote.
    check(cg_goto(fn, base, "end"), "go to the base");
    char name[name_width + 1];
    int n_steps = 0;
    if (cg_biter_read(fn, base, name, &n_steps) == CG_OK) check(cg_delete_node(name), "replace BaseIterativeData");
    check(cg_goto(fn, base, "Zone_t", zone, "end"), "go to the zone");
    if (cg_ziter_read(fn, base, zone, name) == CG_OK) check(cg_delete_node(name), "replace ZoneIterativeData");

    check(cg_simulation_type_write(fn, base, CGNS_ENUMV(TimeAccurate)), "write SimulationType");
    check(cg_biter_write(fn, base, "BaseIterativeData", n), "write BaseIterativeData");
    check(cg_goto(fn, base, "BaseIterativeData_t", 1, "end"), "go to BaseIterativeData");
    check(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &len, times_.data()), "write TimeValues");
    check(cg_array_write("IterationValues", CGNS_ENUMV(Integer), 1, &len, iterations.data()),
          "write IterationValues");
    check(cg_ziter_write(fn, base, zone, "ZoneIterativeData"), "write ZoneIterativeData");
    check(cg_goto(fn, base, "Zone_t", zone, "ZoneIterativeData_t", 1, "end"), "go to ZoneIterativeData");
    check(cg_array_write("FlowSolutionPointers", CGNS_ENUMV(Character), 2, dims, sol_chars.data()),
          "write FlowSolutionPointers");
    check(cg_array_write("GridCoordinatesPointers", CGNS_ENUMV(Character), 2, dims, grid_chars.data()),
          "write GridCoordinatesPointers");
  }
}

void SeriesFile::close() {
  if (!out_) return;
  out_->commit();
  out_.reset();
}

}  // namespace dynstab::io
