// Batch scripts for a Slurm cluster (slurm.hpp).
#include "slurm.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::app {

namespace {

/// `s` quoted for bash (single quotes, a quote inside closed and reopened).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

std::vector<std::vector<int>> task_waves(const Pipeline& pipeline, const std::vector<TaskDecision>& plan) {
  const auto& tasks = pipeline.tasks();
  std::vector<int> wave(tasks.size(), -1);
  std::vector<std::vector<int>> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) {  // deps precede their tasks
    if (!plan[i].run) continue;
    int w = 0;
    for (int d : tasks[i].deps)
      if (wave[static_cast<std::size_t>(d)] >= 0) w = std::max(w, wave[static_cast<std::size_t>(d)] + 1);
    wave[i] = w;
    if (out.size() <= static_cast<std::size_t>(w)) out.resize(static_cast<std::size_t>(w) + 1);
    out[static_cast<std::size_t>(w)].push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<std::vector<int>> write_slurm_scripts(const Pipeline& pipeline, const std::vector<TaskDecision>& plan,
                                                  const std::string& job_name, const SlurmOptions& o,
                                                  const std::filesystem::path& dir) {
  if (o.threads < 1) throw InputError("slurm: --threads must be >= 1, got " + std::to_string(o.threads));
  if (o.ranks < 1) throw InputError("slurm: --ranks must be >= 1, got " + std::to_string(o.ranks));
  const std::vector<std::vector<int>> waves = task_waves(pipeline, plan);
  if (waves.empty()) return waves;
  std::filesystem::create_directories(dir / "logs");
  std::string run_args;
  for (const std::string& a : o.run_arguments) {
    run_args += ' ';
    run_args += quoted(a);
  }
  for (std::size_t w = 0; w < waves.size(); ++w) {
    std::string s = "#!/bin/bash\n";
    s += "# dynstab: wave " + std::to_string(w) + " of " + std::to_string(waves.size()) + ", " +
         std::to_string(waves[w].size()) + " independent task(s) of the plan; one array element each.\n";
    s += "#SBATCH --job-name=" + job_name + "-w" + std::to_string(w) + "\n";
    s += "#SBATCH --array=0-" + std::to_string(waves[w].size() - 1) + "\n";
    s += "#SBATCH --ntasks=" + std::to_string(o.ranks) + "\n";
    s += "#SBATCH --cpus-per-task=" + std::to_string(o.threads) + "\n";
    s += "#SBATCH --output=";
    s += (dir / "logs" / ("wave" + std::to_string(w) + "-%a.out")).string();
    s += "\n";
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
    if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
    s += "set -euo pipefail\n";
    s += "tasks=(";
    for (std::size_t k = 0; k < waves[w].size(); ++k) {
      if (k > 0) s += ' ';
      s += std::to_string(waves[w][k]);
    }
    s += ")\n";
    s += "# task labels:";
    for (int t : waves[w]) {
      s += "\n#   ";
      s += std::to_string(t);
      s += ' ';
      s += pipeline.tasks()[static_cast<std::size_t>(t)].label;
    }
    s += "\n";
    s += "export OMP_NUM_THREADS=" + std::to_string(o.threads) + "\n";
    // Several processes per task: an MPI run of it (mpi_run.hpp), started through PMIx so
    // that each process knows the others.
    s += "exec srun --ntasks=" + std::to_string(o.ranks) + (o.ranks > 1 ? " --mpi=pmix" : "") +
         " --cpus-per-task=" + std::to_string(o.threads) + " " +
         quoted(o.dynstab.string()) + " run" + run_args + " --task \"${tasks[$SLURM_ARRAY_TASK_ID]}\" --threads " +
         std::to_string(o.threads) + "\n";
    write_file_atomic(dir / ("wave" + std::to_string(w) + ".sbatch"), s);
  }
  std::string submit = "#!/bin/bash\n";
  submit += "# dynstab: submits the " + std::to_string(waves.size()) +
            " waves of the plan, each after the one before it succeeded. Prints the job ids.\n";
  submit += "set -euo pipefail\nhere=$(cd \"$(dirname \"$0\")\" && pwd)\n";
  for (std::size_t w = 0; w < waves.size(); ++w) {
    // A wave of tasks that run after failures too (the sweep summary) waits for the last to
    // end, not to succeed.
    const bool after_any = std::all_of(waves[w].begin(), waves[w].end(), [&](int t) {
      return pipeline.tasks()[static_cast<std::size_t>(t)].after_failures;
    });
    submit += "job" + std::to_string(w) + "=$(sbatch --parsable";
    if (w > 0)
      submit += std::string(" --dependency=") + (after_any ? "afterany" : "afterok") + ":\"${job" +
                std::to_string(w - 1) + "%%;*}\"";
    submit += " \"$here/wave" + std::to_string(w) + ".sbatch\")\n";
  }
  submit += "echo";
  for (std::size_t w = 0; w < waves.size(); ++w) submit += " \"${job" + std::to_string(w) + "%%;*}\"";
  submit += "\n";
  write_file_atomic(dir / "submit.sh", submit);
  std::filesystem::permissions(dir / "submit.sh", std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec,
                               std::filesystem::perm_options::add);
  return waves;
}

}  // namespace dynstab::app
