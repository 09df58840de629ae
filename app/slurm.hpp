// Batch scripts that run a case's plan on a Slurm cluster: one job array per wave of
// independent tasks (a wave's tasks depend only on earlier waves), each array element running
// `dynstab run CASE --task ID` (the task the pipeline would run, with what it reads already
// done) under srun, each wave after the one before it succeeded (--dependency=afterok).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace dynstab::app {

struct SlurmOptions {
  int threads = 1;             // --cpus-per-task and the task's OpenMP threads
  int ranks = 1;               // MPI processes per task (srun --ntasks, --mpi=pmix when > 1)
  std::string partition;       // --partition (empty: the cluster's default)
  std::string time_limit;      // --time per array element, "HH:MM:SS" (empty: the partition's)
  std::string account;         // --account (empty: none)
  std::filesystem::path dynstab;  // the executable the elements run (absolute)
  std::vector<std::string> run_arguments;  // after `run`: the case file, --out, --store (absolute paths)
};

/// The tasks that run in `plan`, in waves: wave k holds the tasks whose running
/// dependencies are all in waves < k, ascending task index.
std::vector<std::vector<int>> task_waves(const Pipeline& pipeline, const std::vector<TaskDecision>& plan);

/// Writes `dir`/wave<k>.sbatch for every wave and `dir`/submit.sh, which submits them in
/// order, each after the last succeeded (sbatch --parsable, --dependency=afterok; afterany for
/// a wave of tasks that run after failures, the sweep summary), and prints the job ids. Returns the waves (empty: nothing to run, and no script is written). Each file is
/// written atomically. Throws InputError for ranks > 1 (no task runs under MPI yet) or
/// threads < 1.
std::vector<std::vector<int>> write_slurm_scripts(const Pipeline& pipeline, const std::vector<TaskDecision>& plan,
                                                  const std::string& job_name, const SlurmOptions& options,
                                                  const std::filesystem::path& dir);

}  // namespace dynstab::app
