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

#include <filesystem>
#include <map>
#include <string>

#include "case.hpp"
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

Task geometry_task(const Case& c, const StageFolders& folders);
/// The mesh task: geometry.json in folders.geometry -> mesh.cgns, mesh_quality.json (and
/// constant/polyMesh with [mesh] polymesh = true) in folders.mesh; the plan sets its deps.
Task mesh_task(const Case& c, const StageFolders& folders);
/// The steady solve: mesh.cgns in folders.mesh -> solution.cgns, forces.csv in
/// folders.steady at the [flow] attitude; the plan sets its deps. Throws InputError when
/// the case has no [flow].
Task steady_task(const Case& c, const StageFolders& folders);

}  // namespace dynstab::app
