// Checkpoints of the time-marching motion runs (checkpoint.hpp).
#include "checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::motion::detail {

namespace {

constexpr const char* magic = "dynstab motion checkpoint 1";

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ';';
  return s;
}

}  // namespace

Checkpointer::Checkpointer(const Motion& motion, const RunSettings& s, const RunOutputs& outputs, double dt,
                           long steps_planned, solver::index_t n_cells)
    : enabled_(!outputs.checkpoint.empty() && s.checkpoint_interval_s > 0.0),
      path_(outputs.checkpoint),
      n_cells_(n_cells),
      interval_s_(s.checkpoint_interval_s),
      last_(std::chrono::steady_clock::now()) {
  // Everything that fixes the sequence of states; the caller's tag covers the start.
  fingerprint_ = one_line(outputs.checkpoint_tag) + "|motion " + motion.name() + "|method " +
                 std::string(implicit::method_name(s.method)) + "|scheme " +
                 std::string(solver::time_scheme_name(s.time_scheme)) + "|dt " + number(dt) + "|steps " +
                 std::to_string(steps_planned) + "|max_steps " + std::to_string(s.max_steps) + "|cells " +
                 std::to_string(n_cells) + "|max_inner " + std::to_string(s.max_inner) + "|frames " +
                 std::to_string(s.frames);
}

std::optional<Checkpoint> Checkpointer::load(std::size_t levels, std::string& note) const {
  note.clear();
  if (!enabled_ || !std::filesystem::exists(path_)) return std::nullopt;
  const std::string bytes = read_file(path_);
  std::istringstream in(bytes);
  std::string line;
  auto fail = [&](const std::string& why) {
    note = path_.string() + ": not resumed: " + why;
    return std::nullopt;
  };
  if (!std::getline(in, line) || line != magic) return fail("not a dynstab motion checkpoint");
  Checkpoint c;
  std::string fingerprint;
  std::size_t n_levels = 0;
  long cells = -1;
  while (std::getline(in, line) && line != "data") {
    const auto sp = line.find(' ');
    const std::string key = line.substr(0, sp), value = sp == std::string::npos ? "" : line.substr(sp + 1);
    if (key == "fingerprint") fingerprint = value;
    else if (key == "step") c.step = std::stol(value);
    else if (key == "dt_previous") c.dt_previous = std::stod(value);
    else if (key == "wall_s") c.wall_s = std::stod(value);
    else if (key == "step_s") c.step_s = std::stod(value);
    else if (key == "output_s") c.output_s = std::stod(value);
    else if (key == "max_courant") c.max_courant = std::stod(value);
    else if (key == "inner_iterations") c.inner_iterations = std::stol(value);
    else if (key == "unconverged_steps") c.unconverged_steps = std::stol(value);
    else if (key == "levels") n_levels = std::stoul(value);
    else if (key == "cells") cells = std::stol(value);
  }
  if (line != "data") return fail("truncated header");
  if (fingerprint != fingerprint_) return fail("it is of another run (" + fingerprint + ")");
  if (n_levels != levels || cells != n_cells_) return fail("its time levels or cell count differ");
  const std::size_t n = static_cast<std::size_t>(n_cells_);
  const std::size_t offset = static_cast<std::size_t>(in.tellg());
  if (bytes.size() != offset + levels * solver::State::n_vars * n * sizeof(double))
    return fail("its data has " + std::to_string(bytes.size() - offset) + " bytes, not the expected size");
  const char* p = bytes.data() + offset;
  for (std::size_t l = 0; l < levels; ++l) {
    solver::State u(n_cells_);
    for (auto* v : u.vars()) {
      std::memcpy(v->data(), p, n * sizeof(double));
      p += n * sizeof(double);
    }
    c.levels.push_back(std::move(u));
  }
  return c;
}

bool Checkpointer::due() const {
  return enabled_ && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= interval_s_;
}

void Checkpointer::save(const Checkpoint& c, std::initializer_list<const solver::State*> levels) {
  std::ostringstream head;
  head << magic << "\nfingerprint " << fingerprint_ << "\nstep " << c.step << "\ndt_previous " << number(c.dt_previous)
       << "\nwall_s " << number(c.wall_s) << "\nstep_s " << number(c.step_s) << "\noutput_s " << number(c.output_s)
       << "\nmax_courant " << number(c.max_courant) << "\ninner_iterations " << c.inner_iterations
       << "\nunconverged_steps " << c.unconverged_steps << "\nlevels " << levels.size() << "\ncells " << n_cells_
       << "\ndata\n";
  std::string bytes = head.str();
  const std::size_t n = static_cast<std::size_t>(n_cells_);
  bytes.reserve(bytes.size() + levels.size() * solver::State::n_vars * n * sizeof(double));
  for (const solver::State* u : levels) {
    if (u->size() != n_cells_) throw InputError(path_.string() + ": checkpoint state does not match the mesh");
    for (const auto* v : u->vars()) bytes.append(reinterpret_cast<const char*>(v->data()), n * sizeof(double));
  }
  write_file_atomic(path_, bytes);
  last_ = std::chrono::steady_clock::now();
}

void Checkpointer::remove() const {
  if (path_.empty()) return;  // also a stale one when checkpoints are off now
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::unique_ptr<Recorder> start_recorder(const Motion& motion, solver::Residual& residual,
                                         const solver::LoadReference& ref, const RunOutputs& outputs,
                                         const RunSettings& s, long last_step, RunStats& stats,
                                         const std::function<void(const StepRecord&)>& on_step,
                                         Checkpointer& checkpoints, std::optional<Checkpoint>& start) {
  const bool resumable = checkpoints.enabled();
  if (start) {
    try {
      auto r = std::make_unique<Recorder>(motion, residual, ref, outputs, s.frames, stats.steps_planned, last_step,
                                          stats, on_step, resumable, start->step);
      stats.resumed_from_step = stats.steps = start->step;
      stats.wall_s = start->wall_s, stats.step_s = start->step_s, stats.output_s = start->output_s;
      stats.max_courant = start->max_courant;
      stats.inner_iterations = start->inner_iterations, stats.unconverged_steps = start->unconverged_steps;
      return r;
    } catch (const IoError& e) {
      stats.resume_note = std::string("checkpoint at step ") + std::to_string(start->step) + " not resumed: " + e.what();
      start.reset();
    }
  }
  return std::make_unique<Recorder>(motion, residual, ref, outputs, s.frames, stats.steps_planned, last_step, stats,
                                    on_step, resumable);
}

void checkpoint_or_stop(const Motion& motion, const RunSettings& s, Checkpointer& checkpoints, Recorder& recorder,
                        RunStats& stats, long last_step, double wall_s, double dt_previous,
                        std::initializer_list<const solver::State*> levels) {
  if (stats.steps >= last_step) return;  // the run ends here anyway
  const bool stop = s.stop_requested && s.stop_requested();
  if (checkpoints.enabled() && (stop || checkpoints.due())) {
    recorder.flush();
    Checkpoint c;
    c.step = stats.steps;
    c.dt_previous = dt_previous;
    c.wall_s = wall_s, c.step_s = stats.step_s, c.output_s = stats.output_s, c.max_courant = stats.max_courant;
    c.inner_iterations = stats.inner_iterations, c.unconverged_steps = stats.unconverged_steps;
    checkpoints.save(c, levels);
    ++stats.checkpoints;
  }
  if (stop)
    throw StoppedError("motion " + motion.name() + ": stopped on request after step " + std::to_string(stats.steps) +
                       " of " + std::to_string(last_step) +
                       (checkpoints.enabled() ? "; its checkpoint is saved: the same command continues from it"
                                              : " (no checkpoint: it starts afresh)"));
}

}  // namespace dynstab::motion::detail
