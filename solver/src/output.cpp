// solution.cgns and forces.csv (dynstab/solver/output.hpp).
#include "dynstab/solver/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/solution_cgns.hpp"

namespace dynstab::solver {

namespace {

namespace fs = std::filesystem;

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
                    const SolutionInfo& info, FieldPrecision flow_precision, const io::ResidualHistory* convergence) {
  if (mesh.n_cells() != fv.n_cells || mesh.patches.size() != fv.patches.size())
    throw IoError(path.string() + ": the mesh given is not the one the solver mesh was built from");
  io::SolutionContents c;
  // 1. Flow solution (dimensional) and the restart state (non-dimensional, mesh order).
  const std::vector<CellField> flow = flow_fields(fv, u, free_stream, dim, frame);
  for (const CellField& f : flow)
    c.flow.emplace_back(f.name, f.values, f.dimensional ? std::optional<io::Exponents>(f.exponents) : std::nullopt);
  c.flow_precision = flow_precision;
  const io::Exponents ex[5] = {{1, -3, 0, 0, 0}, {1, -2, -1, 0, 0}, {1, -2, -1, 0, 0}, {1, -2, -1, 0, 0},
                               {1, -1, -2, 0, 0}};
  std::array<std::vector<double>, 5> cons;
  for (std::size_t k = 0; k < cons.size(); ++k) {
    const std::vector<double>& src = *u.vars()[k];
    cons[k].resize(src.size());
    for (index_t i = 0; i < fv.n_cells; ++i)
      cons[k][static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(i)])] = src[static_cast<std::size_t>(i)];
    c.restart.emplace_back(io::restart_field_names[k], cons[k], ex[k]);
  }
  c.descriptor = "step=" + std::to_string(info.step) + " time=" + fmt(info.time) + " mach=" + fmt(info.mach) +
                 " alpha_deg=" + fmt(info.alpha_deg) + " phi_deg=" + fmt(info.phi_deg) + " gamma=" + fmt(info.gamma);

  // 2. What the fields refer to (velocity in body axes, SI) and how the solve converged.
  c.reference = FlowReference::in_body_axes(free_stream, dim, frame.R).values();
  c.convergence = convergence;

  // 3. Cp and p on the wall faces.
  const std::vector<double> cp = wall_pressure_coefficient(fv, u, free_stream);
  std::vector<double> p;
  p.reserve(cp.size());
  for (const double x : cp) p.push_back((x * free_stream.dynamic_pressure() + free_stream.pressure()) * dim.pressure_scale());
  if (!cp.empty()) {
    c.wall.emplace_back(pressure_coefficient_name, cp);
    c.wall.emplace_back("Pressure", p, io::Exponents{1, -1, -2, 0, 0});
  }
  io::write_solution_cgns(path, mesh, c);
}

State read_solution(const fs::path& path, const FvMesh& fv, SolutionInfo* info) {
  const io::RestartState saved = io::read_restart_state(path, fv.n_cells, info != nullptr);
  State u(fv.n_cells);
  for (std::size_t k = 0; k < saved.fields.size(); ++k) {
    std::vector<double>& dst = *u.vars()[k];
    for (index_t c = 0; c < fv.n_cells; ++c)
      dst[static_cast<std::size_t>(c)] = saved.fields[k][static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(c)])];
  }
  if (info && saved.descriptor) {
    std::istringstream in(*saved.descriptor);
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
