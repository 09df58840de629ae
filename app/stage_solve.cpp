// Steady solve task: mesh.cgns -> solution.cgns, forces.csv at the [flow] attitude.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dynstab/atomic_file.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/postproc.hpp"
#include "dynstab/residual_history.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/steady.hpp"
#include "stages.hpp"

namespace dynstab::app {

SolveMesh::SolveMesh(const std::filesystem::path& mesh_cgns, const TaskContext& ctx)
    : whole_(mesh::read_cgns(mesh_cgns)), whole_fv_(solver::build_fv_mesh(whole_)) {
  if (ctx.processes && ctx.processes->size() > 1) {
    part_ = std::make_unique<distributed::DistributedMesh>(whole_, *ctx.processes);
    rank_ = ctx.processes->rank();
    size_ = ctx.processes->size();
  }
}

solver::Processes SolveMesh::processes(const solver::FreeStream& free_stream, const solver::LoadReference& ref) const {
  return part_ ? part_->process_sums(free_stream, ref, &whole_fv_) : solver::Processes{};
}

std::string SolveMesh::describe() const {
  if (!part_) return {};
  return " over " + std::to_string(size_) + " processes (rank " + std::to_string(rank_) + "'s part: " +
         std::to_string(part_->part().own_cells) + " own cells of " + std::to_string(whole_fv_.n_cells) + ")";
}

void set_work_bound(Task& t, double iterations, const std::string& what, std::int64_t cells, double us_per_cell) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "<= %.0f %s of %lld cells", iterations, what.c_str(), static_cast<long long>(cells));
  t.work = buf;
  t.cpu_s_bound = iterations * static_cast<double>(cells) * us_per_cell * 1e-6;
}

void write_convergence(const std::filesystem::path& dir, bool converged, const std::string& reason) {
  nlohmann::ordered_json j;
  j["converged"] = converged;
  j["reason"] = reason;
  write_file_atomic(dir / convergence_file, j.dump(2) + "\n");
}

bool read_convergence(const std::filesystem::path& dir, std::string* reason) {
  try {
    const auto j = nlohmann::json::parse(read_file(dir / convergence_file));
    if (reason) *reason = j.value("reason", std::string());
    return j.at("converged").get<bool>();
  } catch (const std::exception& e) {
    if (reason) *reason = (dir / convergence_file).string() + " missing or unreadable";
    return false;
  }
}

void record_residual_history(const TaskContext& ctx, const std::string& title) {
  const std::filesystem::path residuals = ctx.task.dir / io::residual_history_file;
  if (!std::filesystem::exists(residuals)) return;
  ctx.also_wrote->push_back(io::residual_history_file);
  try {
    // Its stem is the history's own: the plot's data file is residuals.csv itself.
    for (const auto& f : postproc::plot_convergence(ctx.task.dir / "residuals", residuals, title,
                                                    postproc::gnuplot_available()))
      ctx.also_wrote->push_back(f.filename().string());
  } catch (const std::exception& e) {
    std::fprintf(ctx.out, "warning: no convergence plot: %s\n", e.what());
  }
}

Task steady_task(const Case& c, const StageFolders& folders) {
  if (!c.flow)
    throw InputError(c.file.file() + ": the solve stage needs a [flow] table with at least mach = <M>");
  Task t;
  char label[96];
  std::snprintf(label, sizeof label, "steady (M %g, alpha %g, phi %g)", c.flow->mach, c.flow->alpha_deg, c.flow->phi_deg);
  t.label = label;
  t.stage = "steady";
  t.dir = folders.steady;
  // The CG is the loads' moment reference; D, p and T scale dimensional outputs only and
  // stay out, so cases that differ only in them share the solution.
  t.parameters = c.flow->nondimensional_canonical() + "\n" + c.solver.canonical() + "\n" + cg_parameter(c);
  t.outputs = {solver::solution_file, loads::history_file, convergence_file};
  // solution.cgns: the mesh, 7 flow fields in field_precision and the 5 of the restart
  // state in double, the reference state, and the wall zone (its nodes, quads and 2 fields:
  // ≈ 56 bytes per wall face); forces.csv counted at max_steps rows, the most it can have.
  const MeshSizeEstimate mesh_size = estimate_mesh_size(c);
  const std::uint64_t flow_value =
      c.solver.field_precision == solver::FieldPrecision::real_single ? sizeof(float) : sizeof(double);
  t.output_bytes_estimate = mesh_size.cgns_bytes + solution_metadata_bytes +
                            (7 * flow_value + 5 * sizeof(double)) * static_cast<std::uint64_t>(mesh_size.cells) +
                            56 * static_cast<std::uint64_t>(mesh_size.wall_faces) +
                            history_bytes(c, c.solver.max_steps);
  // At most max_steps iterations (explicit: SSP-RK2's two residuals per step by default).
  if (c.solver.steady_method == solver::SteadyMethod::implicit)
    set_work_bound(t, static_cast<double>(c.solver.max_steps), "LU-SGS iterations", mesh_size.cells,
                   cost_per_cell_us::lusgs_iteration);
  else
    set_work_bound(t, static_cast<double>(c.solver.max_steps), "explicit steps", mesh_size.cells,
                   cost_per_cell_us::residual * (c.solver.time_integrator == solver::TimeScheme::euler     ? 1
                                                 : c.solver.time_integrator == solver::TimeScheme::ssp_rk2 ? 2
                                                                                                           : 3));
  const solver::FlowConfig flow = *c.flow;
  const solver::SolverConfig config = c.solver;
  const double cg_x = c.geometry.cg_x, diameter_m = c.geometry.diameter_m;
  const std::filesystem::path mesh_path = folders.mesh / mesh::mesh_file;
  t.split = true;
  t.action = [=](const TaskContext& ctx) {
    const SolveMesh sm(mesh_path, ctx);
    const solver::FvMesh& fv = sm.fv();
    solver::SteadyInputs in;
    in.mesh = &sm.whole();
    in.fv = &fv;
    in.flow = flow;
    in.solver = config;
    in.cg_body = Eigen::Vector3d(cg_x, 0.0, 0.0);
    in.diameter_m = diameter_m;
    in.out_dir = ctx.task.dir;
    in.threads = ctx.threads;
    in.stop_requested = ctx.stop_requested;
    in.checkpoint_tag = ctx.inputs_hash;  // a stopped solve with the same inputs resumes
    in.checkpoint_interval_s = 60.0 * config.checkpoint_minutes;
    solver::LoadReference ref;
    ref.cg_body = in.cg_body;
    in.processes = sm.processes(flow.free_stream(), ref);
    if (config.steady_method == solver::SteadyMethod::implicit) {
      // LU-SGS pseudo-time iterations, library defaults (CFL ramp, two symmetric sweeps;
      // docs/performance.md), one per step of the solver's loop.
      implicit::PseudoTimeSettings pseudo;
      pseudo.lusgs = implicit::lusgs_settings(config, fv.n_cells);
      pseudo.processes = in.processes;
      implicit::NewtonKrylovSwitch nk;
      nk.settings.vectors = config.newton_krylov;
      nk.drop = config.newton_krylov_drop;
      nk.after = static_cast<long>(config.newton_krylov_after);
      nk.freeze = !(config.freeze_limiter_drop > 0.0);  // else the loop freezes it at that drop
      in.update = implicit::steady_update(fv, flow.free_stream().gas, pseudo, nk);
      in.update_name = "implicit LU-SGS (CFL " + format_number(pseudo.cfl_start) + " -> " +
                       format_number(pseudo.cfl_max) + (pseudo.lusgs.line_aspect > 0.0 ? ", line-implicit" : "") + ")" +
                       (nk.settings.vectors > 0 ? ", Newton-Krylov (" + std::to_string(nk.settings.vectors) +
                                                      " Krylov vectors) from a drop of " + format_number(nk.drop) +
                                                      " or iteration " + std::to_string(nk.after)
                                                : std::string());
    }
    if (!sm.describe().empty()) std::fprintf(ctx.out, "steady:%s\n", sm.describe().c_str());
    const solver::SteadyReport r = solver::solve_steady(in, ctx.out);
    if (!r.resume_note.empty()) std::fprintf(ctx.out, "steady: %s\n", r.resume_note.c_str());
    if (!sm.writes()) return;
    write_convergence(ctx.task.dir, r.converged, r.reason);
    record_residual_history(ctx, ctx.task.label);
    std::fprintf(ctx.out, "steady: %s (%s%s)\n", (ctx.task.dir / solver::solution_file).c_str(), r.converged ? "" : "NOT converged: ",
                r.reason.c_str());
    std::fflush(ctx.out);
  };
  return t;
}

}  // namespace dynstab::app
