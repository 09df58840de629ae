// Outputs shared by every motion-run method (run_recorder.hpp).
#include "run_recorder.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/parallel.hpp"

namespace dynstab::motion::detail {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double rad_to_deg = 180.0 / std::numbers::pi;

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

HistoryWriter::HistoryWriter(fs::path path, const solver::FvMesh& mesh, long resume_step) : path_(std::move(path)) {
  if (path_.empty()) return;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path());
  partial_ = path_;
  partial_ += ".partial";
  pending_ = io::make_load_history(solver::wall_families(mesh), 0);
  const std::string header = io::format_load_history_header(pending_);
  if (resume_step >= 0) {
    // The rows up to the checkpoint's step; later ones were written after it.
    std::ifstream in(partial_);
    if (!in) throw IoError(partial_.string() + ": no history to resume");
    std::string line, kept;
    if (!std::getline(in, line) || line + '\n' != header)
      throw IoError(partial_.string() + ": its columns are not this run's");
    kept = header;
    long last = -1;
    while (std::getline(in, line)) {
      const long step = std::strtol(line.c_str(), nullptr, 10);
      if (step > resume_step || line.find(',') == std::string::npos) break;
      kept += line + '\n', last = step, ++rows_;
    }
    if (last != resume_step)
      throw IoError(partial_.string() + ": its rows end at step " + std::to_string(last) + ", not at the checkpoint's " +
                    std::to_string(resume_step));
    in.close();
    write_file_atomic(partial_, kept);
    out_.open(partial_, std::ios::app);
    if (!out_) throw IoError(partial_.string() + ": cannot open for writing");
    return;
  }
  out_.open(partial_, std::ios::trunc);
  if (!out_) throw IoError(partial_.string() + ": cannot open for writing");
  out_ << header;
}

void HistoryWriter::flush() {
  if (path_.empty()) return;
  out_.flush();
  if (!out_) throw IoError(partial_.string() + ": write failed");
}

void HistoryWriter::row(long step, double t, const Attitude& a, const solver::Loads& l) {
  if (path_.empty()) return;
  solver::append_loads(pending_, step, t, a.alpha * rad_to_deg, a.phi * rad_to_deg, a.p_star, a.q_star, a.r_star, l);
  out_ << io::format_load_history_rows(pending_);
  pending_.clear_rows();
  if (++rows_ % 256 == 0) out_.flush();
  if (!out_) throw IoError(partial_.string() + ": write failed");
}

void HistoryWriter::commit() {
  if (path_.empty()) return;
  out_.close();
  if (!out_) throw IoError(partial_.string() + ": write failed");
  fs::rename(partial_, path_);
}

Recorder::Recorder(const Motion& motion, solver::Residual& residual, const solver::LoadReference& ref,
                   const RunOutputs& outputs, int frames, long steps_planned, long last_step, RunStats& stats,
                   const std::function<void(const StepRecord&)>& on_step, const solver::Processes& processes,
                   bool resumable, long resume_step)
    : motion_(motion),
      residual_(residual),
      ref_(ref),
      outputs_(outputs),
      stride_(std::max(1L, steps_planned / std::max(1, frames))),
      last_step_(last_step),
      stats_(stats),
      on_step_(on_step),
      processes_(processes),
      history_(processes.writes() ? outputs.forces_csv : std::filesystem::path(), processes.files_mesh(residual.mesh()),
               resume_step) {
  if (frames > 0 && !outputs.solution_cgns.empty() && processes.writes()) {
    if (!outputs.mesh) throw InputError("motion " + motion.name() + ": writing solutions needs the mesh");
    series_ = resume_step >= 0
                  ? SolutionSeries::resume(outputs.solution_cgns, *outputs.mesh, resume_step, outputs.field_precision)
                  : std::make_unique<SolutionSeries>(
                        outputs.solution_cgns, *outputs.mesh, resumable, outputs.field_precision,
                        solver::FlowReference::in_inertial_axes(residual.free_stream(), outputs.dimensional));
  }
}

void Recorder::record(long k, double t, const Attitude& a, const solver::State& u, const solver::Loads* given,
                      int inner_iterations) {
  const auto t0 = Clock::now();
  const solver::Loads loads =
      given ? *given : processes_.whole_loads(residual_.mesh(), u, residual_.free_stream(), ref_);
  history_.row(k, t, a, loads);
  if (frame_due(k)) frame(k, t, a, u);
  if (on_step_) on_step_({k, t, &a, &loads, &u, inner_iterations});
  stats_.output_s += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Recorder::row(long k, double t, const Attitude& a, const solver::Loads& loads) { history_.row(k, t, a, loads); }

void Recorder::frame(long k, double t, const Attitude& a, const solver::State& own) {
  if (outputs_.solution_cgns.empty()) return;
  const solver::StatesToWrite state(processes_, own);  // split: every process sends its cells
  if (series_ && state.writes()) write_frame(k, t, a, state[0], processes_.files_mesh(residual_.mesh()));
}

void Recorder::write_frame(long k, double t, const Attitude& a, const solver::State& u, const solver::FvMesh& mesh) {
  Placement pl;
  pl.R = a.R;
  pl.cg_body = ref_.cg_body;
  // Cp on the wall faces, for the series' wall base (none without a wall).
  const std::vector<double> cp = solver::wall_pressure_coefficient(mesh, u, residual_.free_stream());
  const CellField cp_field[] = {{solver::pressure_coefficient_name, cp}};
  const std::span<const CellField> wall = cp.empty() ? std::span<const CellField>() : cp_field;
  if (outputs_.dimensional) {
    const auto f = solver::flow_fields(mesh, u, residual_.free_stream(), *outputs_.dimensional,
                                       rigid_frame(a, ref_.cg_body), true);
    std::vector<CellField> views;
    for (const auto& field : f)
      views.push_back({field.name, field.values,
                       field.dimensional ? std::optional<std::array<float, 5>>(field.exponents) : std::nullopt});
    series_->add_frame(static_cast<int>(k), t, pl, views, FieldUnits::si, wall);
  } else {
    FrameFields fields;
    fields.fill(u, mesh, residual_.free_stream().gas);
    series_->add_frame(static_cast<int>(k), t, pl, fields.views(), FieldUnits::solver, wall);
  }
}

void Recorder::commit() {
  history_.commit();
  if (series_) series_->close();
}

}  // namespace dynstab::motion::detail
