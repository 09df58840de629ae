// Motion stage tasks: one task per motion run of the case's [motion] table.
//
// A run reads mesh.cgns and the steady solution at the run's initial attitude (the steady
// task of a copy of the case whose [flow] attitude is that attitude — the plan shares it
// with the [flow] steady task when they are the same) and writes, into
// <root>/motion_<run name>/, forces.csv (every step) and solution.cgns (a time series of
// the moved mesh that ParaView plays back). docs/theory.md has the details.
#pragma once

#include <filesystem>
#include <string>

#include "case.hpp"
#include "dynstab/motion.hpp"
#include "pipeline.hpp"
#include "stages.hpp"

namespace dynstab::app {

/// Folder of a motion run: <root>/motion_<run name>.
std::filesystem::path motion_folder(const std::filesystem::path& root, const std::string& run_name);
/// The checkpoint of a motion run in its folder, while it runs.
inline constexpr const char* motion_checkpoint_file = "checkpoint.bin";
/// The last finite state of an explicit or dual-time run that stopped at a bad state, for
/// inspection (beside the checkpoint, never over it).
inline constexpr const char* last_finite_state_file = "last_finite_state.cgns";

/// The case whose [flow] attitude is the initial attitude of run `run` of `m` (the steady
/// solution that run starts from), and the folder of that steady solution: `steady` when
/// the attitude is the case's own, else steady_alpha<α>_phi<φ> beside it.
Case steady_case_for(const Case& c, const motion::MotionConfig& m, std::size_t run);
std::filesystem::path steady_folder_for(const Case& c, const StageFolders& folders,
                                        const motion::MotionConfig& m, std::size_t run);

/// Motion run `run` of `m`: mesh.cgns in folders.mesh and solution.cgns in `steady_dir`
/// -> forces.csv, solution.cgns in motion_folder(root, run name); the plan sets its deps
/// (mesh and steady tasks). Throws InputError when the case has no [flow].
Task motion_task(const Case& c, const StageFolders& folders, const motion::MotionConfig& m,
                 std::size_t run, const std::filesystem::path& steady_dir);

}  // namespace dynstab::app
