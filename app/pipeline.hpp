// The Make-like pipeline behind `dynstab run` (docs/design.md §1).
//
// A pipeline is a list of tasks in dependency order. Each task is one stage run into its
// own folder. Its inputs hash chains the program version, its stage, its parameter text
// and the inputs hashes of the tasks it depends on; since every stage is a deterministic
// function of those, an unchanged hash with a manifest and all outputs present means the
// outputs are up to date and the task is skipped. A task reruns when it is forced, when
// its manifest is missing or differs, when an output is missing, or when an upstream task
// reruns. Independent tasks run concurrently (-j), splitting the threads between them; a
// failed task stops only what depends on it, and every finished result stays. A task that
// runs after failures (the sweep summary) and ran with an upstream task unfinished keeps no
// manifest: its outputs have gaps, so the next run writes it again.
//
// Two places outside a task's folder can stand in for running it, because its inputs
// hash says all there is to know about its outputs:
//  * the task index (set_task_index): every finished task records its folder under its
//    hash, so another case with the same inputs (a case that differs only in D, p∞ or the
//    CG of the shape) links those outputs instead of computing them again;
//  * the result store (set_result_store): the small results of storable tasks (derive),
//    kept in a folder that outlives the machine (a git repository). A stored result with
//    the same hash is copied in, and the tasks upstream of it are not needed.
// A task that nothing running needs is not run (e.g. the solves behind a stored result).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <set>
#include <string>
#include <vector>

namespace dynstab {
struct Manifest;
namespace distributed {
class Communicator;
}
}

namespace dynstab::app {

struct Task;

/// What a running task is given.
struct TaskContext {
  const Task& task;
  int threads = 1;  // OpenMP threads this task may use
  std::string inputs_hash;  // of its parameters and upstream results (a checkpoint's tag)
  std::function<bool()> stop_requested;  // a long task asks it and stops (empty: never)
  /// Files (relative to the task's folder) the action wrote besides Task::outputs: they go
  /// into the manifest, so they are checked, linked and stored like the outputs.
  std::vector<std::string>* also_wrote = nullptr;
  /// For each of the task's deps: its inputs hash, and whether it finished in this run
  /// (a task that runs after failures reads only what finished).
  std::vector<std::string> upstream_hashes;
  std::vector<bool> upstream_done;
  /// Where the task prints its progress: its log file and the terminal (task_log.hpp).
  std::FILE* out = stdout;
  /// An MPI run (mpi_run.hpp): the processes that run this split task together, this one
  /// among them (null: this process alone). Only rank 0 of them writes files.
  const distributed::Communicator* processes = nullptr;
};

struct Task {
  std::string label;                   // shown in progress and errors: "mesh (level 0)"
  std::string stage;                   // manifest name and --force name: "geometry", "mesh", ...
  std::filesystem::path dir;           // output folder of the task
  std::string parameters;              // canonical text of the task's own parameters
  std::vector<int> deps;               // indices of tasks this one reads from (< its own)
  std::vector<std::string> outputs;    // files (relative to dir) that must exist afterwards
  std::uint64_t output_bytes_estimate = 0;  // an estimate of what the task writes, for --dry-run
  /// The work it will do at most ("≤ 1000 LU-SGS iterations of 341 856 cells") and the CPU
  /// seconds that takes at the measured cost per cell (0: not known before it starts).
  std::string work;
  double cpu_s_bound = 0.0;
  bool exclusive = false;              // uses a process-global library (Gmsh): one at a time
  /// Runs once every dependency has ended, done or not (the sweep summary: a member that
  /// failed is a gap in it, not a reason to write no summary).
  bool after_failures = false;
  /// Its small results go to the result store under this key (a path relative to the
  /// store; empty: not stored). Only CSV and JSON files of the manifest are kept.
  std::string store_key;
  /// Not asked for this time (a sweep member outside --members): it does not run, and
  /// what depends on it does not either, unless it is up to date, linked or stored.
  bool deferred = false;
  /// Asked for by name (`dynstab run --task`): it runs unless up to date, linked or stored,
  /// even though what reads it does not run now.
  bool wanted = false;
  /// Small files outside the folder kept in the store with it: (file, name in the store).
  std::vector<std::pair<std::filesystem::path, std::string>> store_extras;
  /// A solve: in an MPI run every process runs its action on its part of the mesh
  /// (TaskContext::processes); the other tasks run on rank 0 alone.
  bool split = false;
  std::function<void(const TaskContext&)> action;  // writes the outputs atomically; throws on failure
};

/// How the pipeline of an MPI run's rank 0 brings the other processes into its split tasks
/// (mpi_run.hpp). Empty: no other processes.
struct SplitRun {
  /// Before a split task's action: where it runs. Either the processes of this one's group,
  /// told to start the task (its index and hash), to run its action with here; or null once
  /// another group has run it whole (the files it wrote besides the outputs in *also_wrote;
  /// StoppedError when it stopped on request).
  std::function<const distributed::Communicator*(int task, const std::string& inputs_hash,
                                                 std::vector<std::string>* also_wrote)>
      start;
  /// After a split task's action ran here: this group can take the next one.
  std::function<void()> finish;
  /// A split task failed on this process: the others cannot be told where they wait, so
  /// the run ends here (what finished stays); a stop on request is not a failure.
  std::function<void(const std::string& failure)> abort;
};

/// Where a task's outputs come from in this run.
enum class TaskSource {
  run,         // computed now
  up_to_date,  // already in its folder
  linked,      // the same inputs finished in another folder (the task index): linked here
  stored,      // the result store holds it: copied here
  not_needed,  // nothing that runs needs it
  deferred,    // would run, but was not asked for (Task::deferred)
};

struct TaskDecision {
  bool run = false;         // source == run
  std::string reason;       // "up to date", "no manifest", "parameters or inputs changed", ...
  std::string inputs_hash;
  TaskSource source = TaskSource::run;
  std::filesystem::path from = {};  // linked or stored: the folder it comes from
};

struct PipelineResult {
  int ran = 0, skipped = 0, failed = 0, not_run = 0;
  int linked = 0, stored = 0;  // of `skipped`: taken from the task index and the store
  int deferred = 0;            // not asked for (--members), with what only they lead to
  std::vector<std::string> failures;  // "<label>: <error>"
  bool ok() const { return failed == 0 && not_run == 0; }
};

class Pipeline {
 public:
  /// Adds a task; its deps must already be in the pipeline. Returns its index.
  int add(Task task);
  const std::vector<Task>& tasks() const { return tasks_; }
  Task& task(int i) { return tasks_.at(static_cast<std::size_t>(i)); }

  /// What would run and why. `force` holds stage names to rerun regardless.
  std::vector<TaskDecision> plan(const std::set<std::string>& force) const;

  /// Runs what the plan says, `jobs` tasks at a time, `threads` threads in all; writes a
  /// manifest for each task that succeeds. Progress goes to `log`. Once `stop` returns
  /// true no task starts (those left count as not run), and running tasks see it in
  /// their TaskContext.
  PipelineResult execute(int jobs, int threads, const std::set<std::string>& force, std::ostream& log,
                         const std::function<bool()>& stop = {}) const;

  /// An MPI run's rank 0: split tasks run on every process (SplitRun).
  void set_split_run(SplitRun split) { split_ = std::move(split); }
  /// Any other process of an MPI run: task i's action as one of its processes, with the
  /// inputs hash rank 0 sent; its progress goes nowhere (rank 0 prints and writes).
  /// Its files' progress goes to the task's log (and the terminal) when `leads` (the rank 0
  /// of a group of processes that runs the task away from rank 0), else nowhere. Returns the
  /// files it wrote besides its outputs.
  std::vector<std::string> run_split_task(int i, const std::string& inputs_hash, int threads,
                                          const distributed::Communicator& processes, const std::function<bool()>& stop,
                                          bool leads) const;

  /// Folder of the task index (empty: none). Shared by every case written under one runs/.
  void set_task_index(std::filesystem::path dir) { index_dir_ = std::move(dir); }
  /// Folder of the result store (empty: none).
  void set_result_store(std::filesystem::path dir) { store_dir_ = std::move(dir); }
  const std::filesystem::path& result_store() const { return store_dir_; }

 private:
  /// The folder in the index holding a finished task with this hash (empty: none).
  std::filesystem::path indexed(const Task& t, const std::string& hash) const;
  /// The store folder holding a result of `t` with this hash (empty: none).
  std::filesystem::path in_store(const Task& t, const std::string& hash) const;
  /// Brings a linked or stored task's files into its folder.
  void take(const Task& t, const TaskDecision& d) const;
  /// Records a finished task in the index and (if storable) in the store.
  void record(const Task& t, const Manifest& m) const;
  void record_index_only(const Task& t, const Manifest& m) const;

  std::vector<Task> tasks_;
  std::filesystem::path index_dir_, store_dir_;
  SplitRun split_;
};

}  // namespace dynstab::app
