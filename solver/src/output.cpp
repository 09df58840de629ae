// solution.cgns and forces.csv (dynstab/solver/output.hpp).
#include "dynstab/solver/output.hpp"

#include <cgnslib.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/cgns_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"

namespace dynstab::solver {

namespace {

namespace fs = std::filesystem;

using Cgns = mesh::CgnsFile;

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

}  // namespace

std::vector<CellField> flow_fields(const FvMesh& m, const State& u, const FreeStream& fs, const Dimensional& dim,
                                   const RigidFrame& frame, bool inertial_velocity) {
  const std::size_t n = static_cast<std::size_t>(m.n_cells);
  std::vector<CellField> out(7);
  const char* names[7] = {"Density", "VelocityX", "VelocityY", "VelocityZ", "Pressure", "Temperature", "Mach"};
  const std::array<float, 5> ex[7] = {{1, -3, 0, 0, 0}, {0, 1, -1, 0, 0}, {0, 1, -1, 0, 0}, {0, 1, -1, 0, 0},
                                      {1, -1, -2, 0, 0}, {0, 0, 0, 1, 0}, {0, 0, 0, 0, 0}};
  for (int k = 0; k < 7; ++k) {
    out[static_cast<std::size_t>(k)].name = names[k];
    out[static_cast<std::size_t>(k)].values.resize(n);
    out[static_cast<std::size_t>(k)].exponents = ex[k];
  }
  out[6].dimensional = false;
  const double rho_s = dim.density(), u_s = dim.sound_speed(), p_s = dim.pressure_scale();
  const Eigen::Matrix3d rt = inertial_velocity ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(frame.R.transpose());
  parallel_for(m.n_cells, [&](index_t c) {
    const std::size_t i = static_cast<std::size_t>(m.cell_from_mesh[static_cast<std::size_t>(c)]);
    const Primitive q = u.primitive(c, fs.gas);
    const Vec3 v = rt * Vec3(q.u, q.v, q.w);
    out[0].values[i] = q.rho * rho_s;
    out[1].values[i] = v.x() * u_s;
    out[2].values[i] = v.y() * u_s;
    out[3].values[i] = v.z() * u_s;
    out[4].values[i] = q.p * p_s;
    out[5].values[i] = fs.gas.temperature(q.rho, q.p) * dim.temperature_k;
    out[6].values[i] = v.norm() / fs.gas.sound_speed(q.rho, q.p);
  });
  return out;
}

std::vector<double> wall_pressure_coefficient(const FvMesh& m, const State& u, const FreeStream& fs) {
  std::vector<double> cp;
  const double p_inf = fs.pressure(), q = fs.dynamic_pressure();
  for (const FvPatch& p : m.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (index_t f = p.begin; f < p.end; ++f)
      cp.push_back((u.primitive(m.owner[static_cast<std::size_t>(f)], fs.gas).p - p_inf) / q);
  }
  return cp;
}

void write_solution(const fs::path& path, const mesh::UnstructuredMesh& mesh, const FvMesh& fv, const State& u,
                    const FreeStream& free_stream, const Dimensional& dim, const RigidFrame& frame,
                    const SolutionInfo& info, FieldPrecision flow_precision, const ResidualHistory* convergence) {
  if (mesh.n_cells() != fv.n_cells || mesh.patches.size() != fv.patches.size())
    throw IoError(path.string() + ": the mesh given is not the one the solver mesh was built from");
  AtomicOutput out(path);
  mesh::write_cgns(out.temp_path(), mesh);
  {
    Cgns f(out.temp_path(), CG_MODE_MODIFY, path.string());
    const int base = f.base(mesh::cgns_base_name);
    cgsize_t size[3];
    const int zone = f.zone(base, mesh::cgns_zone_name, size);

    // 1. Flow solution (dimensional) and the restart state (non-dimensional, mesh order).
    write_cell_fields(f, base, zone, flow_solution_name, flow_fields(fv, u, free_stream, dim, frame), true,
                      flow_precision);
    std::vector<CellField> cons(5);
    const char* names[5] = {"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"};
    const std::array<float, 5> ex[5] = {{1, -3, 0, 0, 0}, {1, -2, -1, 0, 0}, {1, -2, -1, 0, 0}, {1, -2, -1, 0, 0},
                                        {1, -1, -2, 0, 0}};
    for (int k = 0; k < 5; ++k) {
      cons[static_cast<std::size_t>(k)].name = names[k];
      cons[static_cast<std::size_t>(k)].exponents = ex[k];
      const std::vector<double>& src = *u.vars()[static_cast<std::size_t>(k)];
      std::vector<double>& dst = cons[static_cast<std::size_t>(k)].values;
      dst.resize(src.size());
      for (index_t c = 0; c < fv.n_cells; ++c)
        dst[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(c)])] = src[static_cast<std::size_t>(c)];
    }
    write_cell_fields(f, base, zone, restart_solution_name, cons, false);
    f.check(cg_goto(f.fn(), base, "end"), "go to base");
    const std::string text = "step=" + std::to_string(info.step) + " time=" + fmt(info.time) + " mach=" +
                             fmt(info.mach) + " alpha_deg=" + fmt(info.alpha_deg) + " phi_deg=" +
                             fmt(info.phi_deg) + " gamma=" + fmt(info.gamma);
    f.check(cg_descriptor_write(descriptor_name, text.c_str()), "write descriptor");

    // 2. What the fields refer to (velocity in body axes, SI) and how the solve converged.
    const FlowReference reference = FlowReference::in_body_axes(free_stream, dim, frame.R);
    write_reference_state(f, base, reference);
    write_flow_equation_set(f, base, reference);
    if (convergence) write_convergence_history(f, base, *convergence);

    // 3. The wall surface with Cp and p, as a 2-D base.
    const WallSurface wall = wall_surface(mesh);
    if (wall.n_elements() > 0) {
      const int wall_base = write_wall_base(f, wall_base_name, wall_zone_name, wall, mesh);
      write_reference_state(f, wall_base, reference);
      std::vector<CellField> wf(2);
      wf[0].name = pressure_coefficient_name;
      wf[0].values = wall.in_element_order(wall_pressure_coefficient(fv, u, free_stream));
      wf[0].dimensional = false;
      wf[1].name = "Pressure";
      wf[1].values.reserve(wf[0].values.size());
      for (const double c : wf[0].values)
        wf[1].values.push_back((c * free_stream.dynamic_pressure() + free_stream.pressure()) * dim.pressure_scale());
      wf[1].exponents = {1, -1, -2, 0, 0};
      write_cell_fields(f, wall_base, 1, flow_solution_name, wf, true);
    }
    f.close();
  }
  out.commit();
}

State read_solution(const fs::path& path, const FvMesh& fv, SolutionInfo* info) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError(path.string() + ": no such solution file");
  Cgns f(path, CG_MODE_READ, path.string());
  const int base = f.base(mesh::cgns_base_name);
  cgsize_t size[3];
  const int zone = f.zone(base, mesh::cgns_zone_name, size);
  if (size[1] != fv.n_cells)
    f.fail("has " + std::to_string(size[1]) + " cells, the mesh " + std::to_string(fv.n_cells));
  int n_sols = 0, sol = 0;
  f.check(cg_nsols(f.fn(), base, zone, &n_sols), "count solutions");
  for (int s = 1; s <= n_sols; ++s) {
    char nm[33];
    CGNS_ENUMT(GridLocation_t) loc;
    f.check(cg_sol_info(f.fn(), base, zone, s, nm, &loc), "read solution info");
    if (std::string(nm) == restart_solution_name) sol = s;
  }
  if (sol == 0) f.fail(std::string("no FlowSolution '") + restart_solution_name + "' to restart from");
  State u(fv.n_cells);
  const char* names[5] = {"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"};
  std::vector<double> buf(static_cast<std::size_t>(fv.n_cells));
  for (int k = 0; k < 5; ++k) {
    cgsize_t lo = 1, hi = fv.n_cells;
    f.check(cg_field_read(f.fn(), base, zone, sol, names[k], CGNS_ENUMV(RealDouble), &lo, &hi, buf.data()),
            std::string("read ") + restart_solution_name + "/" + names[k]);
    std::vector<double>& dst = *u.vars()[static_cast<std::size_t>(k)];
    for (index_t c = 0; c < fv.n_cells; ++c)
      dst[static_cast<std::size_t>(c)] = buf[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(c)])];
  }
  if (info) {
    f.check(cg_goto(f.fn(), base, "end"), "go to base");
    int nd = 0;
    f.check(cg_ndescriptors(&nd), "count descriptors");
    for (int d = 1; d <= nd; ++d) {
      char nm[33];
      char* text = nullptr;
      f.check(cg_descriptor_read(d, nm, &text), "read descriptor");
      if (std::string(nm) == descriptor_name && text) {
        std::istringstream in(text);
        std::string item;
        while (in >> item) {
          const auto eq = item.find('=');
          if (eq == std::string::npos) continue;
          const std::string key = item.substr(0, eq);
          const double v = std::strtod(item.c_str() + eq + 1, nullptr);
          if (key == "step") info->step = static_cast<long>(v);
          else if (key == "time") info->time = v;
          else if (key == "mach") info->mach = v;
          else if (key == "alpha_deg") info->alpha_deg = v;
          else if (key == "phi_deg") info->phi_deg = v;
          else if (key == "gamma") info->gamma = v;
        }
      }
      if (text) cg_free(text);
    }
  }
  return u;
}

// ---- forces.csv ------------------------------------------------------------------------

std::vector<std::string> wall_families(const FvMesh& mesh) {
  std::vector<std::string> f;
  for (const FvPatch& p : mesh.patches)
    if (p.kind == mesh::PatchKind::wall) f.push_back(p.family);
  return f;
}

void append_loads(io::LoadHistory& history, long step, double time, double alpha_deg, double phi_deg, double p_star,
                  double q_star, double r_star, const Loads& loads) {
  io::LoadRow row{step, time, alpha_deg, phi_deg, p_star, q_star, r_star, loads.total.coefficients, {}};
  row.patches.reserve(loads.patches.size());
  for (const PatchLoads& p : loads.patches) row.patches.push_back(p.coefficients);
  history.append(row);
}

}  // namespace dynstab::solver
