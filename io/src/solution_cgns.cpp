// solution.cgns (dynstab/solution_cgns.hpp), libcgns 3.4 mid-level API.
#include "dynstab/solution_cgns.hpp"

#include <cgnslib.h>

#include "cgns_file.hpp"
#include "cgns_writers.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh_cgns.hpp"

namespace dynstab::io {

namespace fs = std::filesystem;

void write_solution_cgns(const fs::path& path, const mesh::UnstructuredMesh& mesh, const SolutionContents& c) {
  AtomicOutput out(path);
  mesh::write_cgns(out.temp_path(), mesh);
  {
    mesh::CgnsFile f(out.temp_path(), CG_MODE_MODIFY, path.string());
    const int base = f.base(mesh::cgns_base_name);
    cgsize_t size[3];
    const int zone = f.zone(base, mesh::cgns_zone_name, size);

    // 1. Flow solution (dimensional) and the restart state (non-dimensional, mesh order).
    write_cell_fields(f, base, zone, flow_solution_name, c.flow, FieldUnits::si, c.flow_precision);
    write_cell_fields(f, base, zone, restart_solution_name, c.restart, FieldUnits::solver,
                      FieldPrecision::real_double);
    f.check(cg_goto(f.fn(), base, "end"), "go to base");
    f.check(cg_descriptor_write(descriptor_name, c.descriptor.c_str()), "write descriptor");

    // 2. What the fields refer to and how the solve converged.
    write_reference_state(f, base, c.reference);
    write_flow_equation_set(f, base, c.reference);
    if (c.convergence) write_convergence_history(f, base, *c.convergence);

    // 3. The wall surface with its fields, as a 2-D base.
    const WallSurface wall = wall_surface(mesh);
    if (wall.n_elements() > 0 && !c.wall.empty()) {
      const int wall_base = write_wall_base(f, wall_base_name, wall_zone_name, wall, mesh);
      write_reference_state(f, wall_base, c.reference);
      std::vector<std::vector<double>> values;
      for (const CellField& w : c.wall) {
        if (w.values.size() != wall.n_elements())
          f.fail("wall field " + w.name + " has " + std::to_string(w.values.size()) + " values for " +
                 std::to_string(wall.n_elements()) + " wall faces");
        values.push_back(wall.in_element_order(w.values));
      }
      std::vector<CellField> in_element_order;
      for (std::size_t k = 0; k < c.wall.size(); ++k)
        in_element_order.emplace_back(c.wall[k].name, values[k], c.wall[k].exponents);
      write_cell_fields(f, wall_base, 1, flow_solution_name, in_element_order, FieldUnits::si,
                        FieldPrecision::real_double);
    }
    f.close();
  }
  out.commit();
}

RestartState read_restart_state(const fs::path& path, mesh::index_t n_cells, bool with_descriptor) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError(path.string() + ": no such solution file");
  mesh::CgnsFile f(path, CG_MODE_READ, path.string());
  const int base = f.base(mesh::cgns_base_name);
  cgsize_t size[3];
  const int zone = f.zone(base, mesh::cgns_zone_name, size);
  if (size[1] != n_cells) f.fail("has " + std::to_string(size[1]) + " cells, the mesh " + std::to_string(n_cells));
  int n_sols = 0, sol = 0;
  f.check(cg_nsols(f.fn(), base, zone, &n_sols), "count solutions");
  for (int s = 1; s <= n_sols; ++s) {
    char nm[33];
    CGNS_ENUMT(GridLocation_t) loc;
    f.check(cg_sol_info(f.fn(), base, zone, s, nm, &loc), "read solution info");
    if (std::string(nm) == restart_solution_name) sol = s;
  }
  if (sol == 0) f.fail(std::string("no FlowSolution '") + restart_solution_name + "' to restart from");
  RestartState r;
  for (std::size_t k = 0; k < restart_field_names.size(); ++k) {
    cgsize_t lo = 1, hi = n_cells;
    r.fields[k].resize(static_cast<std::size_t>(n_cells));
    f.check(cg_field_read(f.fn(), base, zone, sol, restart_field_names[k], CGNS_ENUMV(RealDouble), &lo, &hi,
                          r.fields[k].data()),
            std::string("read ") + restart_solution_name + "/" + restart_field_names[k]);
  }
  if (with_descriptor) {
    f.check(cg_goto(f.fn(), base, "end"), "go to base");
    int nd = 0;
    f.check(cg_ndescriptors(&nd), "count descriptors");
    for (int d = 1; d <= nd; ++d) {
      char nm[33];
      char* text = nullptr;
      f.check(cg_descriptor_read(d, nm, &text), "read descriptor");
      if (std::string(nm) == descriptor_name && text && !r.descriptor) r.descriptor = text;
      if (text) cg_free(text);
    }
  }
  return r;
}

}  // namespace dynstab::io
