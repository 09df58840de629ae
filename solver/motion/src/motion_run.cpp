// The prescribed-motion time loop (dynstab/motion_run.hpp; paper §2.4, Chapter 3).
#include "dynstab/motion_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/solution_series.hpp"

namespace dynstab::motion {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
constexpr double rad_to_deg = 180.0 / std::numbers::pi;

// forces.csv, written as "<path>.partial" row by row and renamed when the run ends.
class HistoryWriter {
 public:
  HistoryWriter(fs::path path, const solver::FvMesh& mesh) : path_(std::move(path)) {
    if (path_.empty()) return;
    if (path_.has_parent_path()) fs::create_directories(path_.parent_path());
    partial_ = path_;
    partial_ += ".partial";
    out_.open(partial_, std::ios::trunc);
    if (!out_) throw IoError(partial_.string() + ": cannot open for writing");
    std::vector<std::string> columns(loads::kinematic_columns.begin(), loads::kinematic_columns.end());
    columns.insert(columns.end(), loads::coefficient_names.begin(), loads::coefficient_names.end());
    for (const auto& p : mesh.patches)
      if (p.kind == mesh::PatchKind::wall)
        for (auto c : loads::coefficient_names) columns.push_back(loads::patch_column(p.family, c));
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << '\n';
  }

  void row(long step, double t, const Attitude& a, const solver::Loads& l) {
    if (path_.empty()) return;
    char buf[64];
    std::string line;
    auto put = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.12g", v);
      line += buf;
    };
    line = std::to_string(step);
    put(t);
    put(a.alpha * rad_to_deg);
    put(a.phi * rad_to_deg);
    put(a.p_star);
    put(a.q_star);
    put(a.r_star);
    for (double c : l.total.coefficients) put(c);
    for (const auto& p : l.patches)
      for (double c : p.coefficients) put(c);
    out_ << line << '\n';
    if (++rows_ % 256 == 0) out_.flush();
    if (!out_) throw IoError(partial_.string() + ": write failed");
  }

  void commit() {
    if (path_.empty()) return;
    out_.close();
    if (!out_) throw IoError(partial_.string() + ": write failed");
    fs::rename(partial_, path_);
  }

 private:
  fs::path path_, partial_;
  std::ofstream out_;
  long rows_ = 0;
};

// Cell-centred fields in the input mesh's cell order: ρ, U (inertial axes), p, Mach.
struct FrameFields {
  std::vector<double> rho, u, v, w, p, mach;

  void fill(const solver::State& s, const solver::FvMesh& mesh, const solver::Gas& gas) {
    const auto n = static_cast<std::size_t>(mesh.n_cells);
    for (auto* f : {&rho, &u, &v, &w, &p, &mach}) f->resize(n);
    solver::parallel_for(mesh.n_cells, [&](solver::index_t c) {
      const solver::Primitive q = s.primitive(c, gas);
      const auto k = static_cast<std::size_t>(mesh.cell_from_mesh[static_cast<std::size_t>(c)]);
      rho[k] = q.rho;
      u[k] = q.u;
      v[k] = q.v;
      w[k] = q.w;
      p[k] = q.p;
      mach[k] = std::sqrt(q.u * q.u + q.v * q.v + q.w * q.w) / gas.sound_speed(q.rho, q.p);
    });
  }
  std::vector<CellField> views() const {
    using E = std::array<float, 5>;  // exponents of mass, length, time, temperature, angle
    return {{"Density", rho, E{1, -3, 0, 0, 0}},  {"VelocityX", u, E{0, 1, -1, 0, 0}},
            {"VelocityY", v, E{0, 1, -1, 0, 0}},  {"VelocityZ", w, E{0, 1, -1, 0, 0}},
            {"Pressure", p, E{1, -1, -2, 0, 0}}, {"Mach", mach}};
  }
};

}  // namespace

solver::RigidFrame rigid_frame(const Attitude& a, const Eigen::Vector3d& cg_body) {
  solver::RigidFrame f;
  f.R = a.R;
  f.omega_body = a.omega_body;
  f.cg_velocity_inertial = Eigen::Vector3d::Zero();
  f.cg_body = cg_body;
  return f;
}

solver::RigidFrame static_frame(const Attitude& a, const Eigen::Vector3d& cg_body) {
  solver::RigidFrame f;
  f.R = a.R;
  f.cg_body = cg_body;
  return f;
}

double motion_time_step(const Motion& motion, solver::Residual& residual, const solver::State& u,
                        const Eigen::Vector3d& cg_body, const RunSettings& s, long* n_steps) {
  const double duration = motion.duration();
  double dt = s.time_step;
  long n = 0;
  if (dt > 0.0) {
    n = std::max(1L, std::lround(duration / dt));
  } else {
    if (!(s.cfl > 0.0)) throw InputError("motion " + motion.name() + ": CFL number must be > 0");
    solver::State dudt(u.size());
    double dt_min = std::numeric_limits<double>::infinity();
    const int samples = std::max(1, s.cfl_samples);
    for (int k = 0; k <= samples; ++k) {
      const double t = duration * k / samples;
      residual.evaluate(u, rigid_frame(motion.at(t), cg_body), dudt);
      dt_min = std::min(dt_min, residual.time_step(s.cfl));
    }
    if (!(dt_min > 0.0) || !std::isfinite(dt_min))
      throw CheckError("motion " + motion.name() + ": no positive CFL time step");
    n = static_cast<long>(std::ceil(duration / dt_min * (1.0 - 1e-12)));
    n = std::max(1L, n);
  }
  if (n_steps) *n_steps = n;
  return duration / static_cast<double>(n);
}

RunStats run_motion(const Motion& motion, solver::Residual& residual, solver::State& u,
                    const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                    const std::function<void(const StepRecord&)>& on_step) {
  const auto t_start = Clock::now();
  const solver::FvMesh& mesh = residual.mesh();
  const solver::Gas& gas = residual.free_stream().gas;
  const Eigen::Vector3d cg = ref.cg_body;
  if (u.size() != mesh.n_cells)
    throw InputError("motion " + motion.name() + ": state has " + std::to_string(u.size()) +
                     " cells, the mesh " + std::to_string(mesh.n_cells));

  RunStats stats;
  stats.dt = motion_time_step(motion, residual, u, cg, s, &stats.steps_planned);
  const double dt = stats.dt;
  const long n_steps = s.max_steps > 0 ? std::min(s.max_steps, stats.steps_planned) : stats.steps_planned;

  HistoryWriter history(outputs.forces_csv, mesh);
  std::unique_ptr<SolutionSeries> series;
  const bool write_solution = s.frames > 0 && !outputs.solution_cgns.empty();
  if (write_solution) {
    if (!outputs.mesh) throw InputError("motion " + motion.name() + ": writing solutions needs the mesh");
    series = std::make_unique<SolutionSeries>(outputs.solution_cgns, *outputs.mesh);
  }
  const long stride = std::max(1L, stats.steps_planned / std::max(1, s.frames));
  FrameFields fields;

  // Loads, history row, solution frame and callback of the state at step k.
  auto record = [&](long k, double t, const Attitude& a) {
    const auto t0 = Clock::now();
    const solver::Loads loads = solver::integrate_loads(mesh, u, residual.free_stream(), ref);
    history.row(k, t, a, loads);
    if (series && (k % stride == 0 || k == n_steps)) {
      Placement pl;
      pl.R = a.R;
      pl.cg_body = cg;
      if (outputs.dimensional) {
        const auto f = solver::flow_fields(mesh, u, residual.free_stream(), *outputs.dimensional,
                                           rigid_frame(a, cg), true);
        std::vector<CellField> views;
        for (const auto& field : f)
          views.push_back({field.name, field.values,
                           field.dimensional ? std::optional<std::array<float, 5>>(field.exponents) : std::nullopt});
        series->add_frame(static_cast<int>(k), t, pl, views, FieldUnits::si);
      } else {
        fields.fill(u, mesh, gas);
        series->add_frame(static_cast<int>(k), t, pl, fields.views());
      }
    }
    if (on_step) on_step({k, t, &a, &loads, &u});
    stats.output_s += seconds_since(t0);
  };

  solver::TimeIntegrator integrator(s.time_scheme);
  const solver::RhsFunction rhs = [&](const solver::State& v, double tau, solver::State& dvdt) {
    residual.evaluate(v, rigid_frame(motion.at(tau), cg), dvdt);
  };
  solver::State dudt(mesh.n_cells);
  record(0, 0.0, motion.at(0.0));
  for (long k = 0; k < n_steps; ++k) {
    const auto t0 = Clock::now();
    const double t = static_cast<double>(k) * dt;
    rhs(u, t, dudt);  // first stage, also the wave speeds of the Courant number
    stats.max_courant = std::max(stats.max_courant, dt / residual.time_step(1.0));
    integrator.step(u, t, solver::StepSize{dt, {}}, dudt, rhs);
    stats.step_s += seconds_since(t0);
    ++stats.steps;
    const double t1 = static_cast<double>(k + 1) * dt;
    record(k + 1, t1, motion.at(t1));
  }
  history.commit();
  if (series) series->close();
  stats.wall_s = seconds_since(t_start);
  return stats;
}

}  // namespace dynstab::motion
