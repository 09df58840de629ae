// The stages of the dynstab executable as pipeline tasks.
//
// Each stage contributes one function `Task <stage>_task(const Case&, const StageFolders&)`
// that describes the task: its parameters (canonical text: what its outputs depend on
// besides its upstream tasks), its outputs, and the action that reads its inputs from
// the upstream folders and writes its outputs (atomically) into its own folder. The
// Pipeline (pipeline.hpp) decides whether it runs, and writes its manifest.
// Every subcommand builds a pipeline of the stage it names and what that stage needs,
// so `dynstab mesh CASE` also (re)builds a missing or stale geometry.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "case.hpp"
#include "dynstab/distributed/distributed.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/processes.hpp"
#include "pipeline.hpp"

namespace dynstab::app {

/// Where each stage of one case (or sweep member) reads and writes.
struct StageFolders {
  std::filesystem::path geometry;  // geometry.step, surface.stl, geometry.json
  std::filesystem::path mesh;      // mesh.cgns, mesh_quality.json
  std::filesystem::path steady;    // the steady starting solution and its load history
  std::filesystem::path derive;    // derivatives.csv / .json, plots

  /// Layout of a single case in `root` (runs/<name>/): geometry and mesh files at the top,
  /// the steady solution in steady/, each motion in motion_<name>/.
  static StageFolders single(const std::filesystem::path& root);
};

/// convergence.json of a solve task: whether it met its convergence criteria (a solve that
/// stops at its iteration limit still writes its results; what is derived from them is
/// marked "not converged", never used as if it had converged).
inline constexpr const char* convergence_file = "convergence.json";
void write_convergence(const std::filesystem::path& dir, bool converged, const std::string& reason);
/// Reads `dir`'s convergence.json: false (and the reason) when it says not converged or is
/// missing or unreadable.
bool read_convergence(const std::filesystem::path& dir, std::string* reason = nullptr);
/// The residual history of a solve task (residuals.csv, written by the solve) into its
/// manifest, with its convergence plot (residuals.gp, and residuals.png when gnuplot is
/// installed). A plot that fails is said on the task's output, never fails the solve.
void record_residual_history(const TaskContext& ctx, const std::string& title);

/// The mesh of a solve task, read from mesh.cgns: the whole mesh and, when the task runs
/// over the processes of an MPI run (TaskContext::processes), this process's part with its
/// halo. The solve runs on fv(); the files are written from the whole mesh by rank 0.
class SolveMesh {
 public:
  SolveMesh(const std::filesystem::path& mesh_cgns, const TaskContext& ctx);
  const mesh::UnstructuredMesh& whole() const { return whole_; }
  const solver::FvMesh& whole_fv() const { return whole_fv_; }
  /// What the solve runs on: this process's part, or the whole mesh.
  const solver::FvMesh& fv() const { return part_ ? part_->fv() : whole_fv_; }
  /// What the solve's loops agree on (empty: one process).
  solver::Processes processes(const solver::FreeStream& free_stream, const solver::LoadReference& ref) const;
  /// Whether this process writes the task's files.
  bool writes() const { return !part_ || rank_ == 0; }
  std::string describe() const;  // " over 2 processes (rank 0's part: 21 366 own cells of 42 732)", or ""

 private:
  mesh::UnstructuredMesh whole_;
  solver::FvMesh whole_fv_;
  std::unique_ptr<distributed::DistributedMesh> part_;
  int rank_ = 0, size_ = 1;
};

/// "cg_x=<x>": the moment reference in the parameters of the tasks whose loads depend on it.
std::string cg_parameter(const Case& c);

Task geometry_task(const Case& c, const StageFolders& folders);
/// The mesh task: geometry.json in folders.geometry -> mesh.cgns, mesh_quality.json (and
/// constant/polyMesh with [mesh] polymesh = true) in folders.mesh; the plan sets its deps.
Task mesh_task(const Case& c, const StageFolders& folders);
/// The steady solve: mesh.cgns in folders.mesh -> solution.cgns, forces.csv in
/// folders.steady at the [flow] attitude; the plan sets its deps. Throws InputError when
/// the case has no [flow].
Task steady_task(const Case& c, const StageFolders& folders);

/// The case's mesh as far as it is known before meshing, for the tasks'
/// output_bytes_estimate. The mesher has no public count short of building the mesh, so
/// the sizes come from the default Basic Finner mesh measured at level 0 (42 732 cells):
/// every level has (L + 1)³ times its cells (exact, docs/mesh.md) and (L + 1)² times its
/// surface (boundary faces, the nodes beyond one per cell), scaled by azimuthal_cells/144.
/// Other spacings or domain sizes change the count by tens of per cent at most.
struct MeshSizeEstimate {
  std::int64_t cells = 0, nodes = 0, wall_faces = 0;
  std::uint64_t cgns_bytes = 0;  // mesh.cgns: also the first part of every solution file
};
MeshSizeEstimate estimate_mesh_size(const Case& c);
/// Bytes of the CGNS nodes that every solution file carries whatever its mesh, measured on
/// the level-0 Basic Finner: the ReferenceState and FlowEquationSet of the volume base and
/// the wall base's ReferenceState (dynstab/cgns_nodes.hpp).
inline constexpr std::uint64_t solution_metadata_bytes = 57000;
/// Measured CPU cost per cell of one iteration on one core of the 2-core machine the
/// benchmarks run on (level-1 Basic Finner, docs/performance.md): what the tasks' CPU bounds
/// for --dry-run and --max-cpu-hours are made of.
namespace cost_per_cell_us {
inline constexpr double residual = 0.25;        // one residual evaluation (an explicit stage)
inline constexpr double lusgs_iteration = 1.55; // a steady LU-SGS iteration, a dual-time inner one
inline constexpr double time_spectral = 2.1;    // a pseudo-time iteration, per instance
inline constexpr double rotating_frame = 1.15;  // a pseudo-time iteration
}  // namespace cost_per_cell_us
/// "≤ N <what> of C cells" and its CPU seconds at `us_per_cell` each.
void set_work_bound(Task& t, double iterations, const std::string& what, std::int64_t cells, double us_per_cell);

/// Bytes of a forces.csv (or instances.csv) of `rows` rows with the case's wall patches.
std::uint64_t history_bytes(const Case& c, std::int64_t rows);

}  // namespace dynstab::app
