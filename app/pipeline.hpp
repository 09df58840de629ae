// The Make-like pipeline behind `dynstab run` (DESIGN §1, issue 6).
//
// A pipeline is a list of tasks in dependency order. Each task is one stage run into its
// own folder. Its inputs hash chains the program version, its stage, its parameter text
// and the inputs hashes of the tasks it depends on; since every stage is a deterministic
// function of those, an unchanged hash with a manifest and all outputs present means the
// outputs are up to date and the task is skipped. A task reruns when it is forced, when
// its manifest is missing or differs, when an output is missing, or when an upstream task
// reruns. Independent tasks run concurrently (-j), splitting the threads between them; a
// failed task stops only what depends on it, and every finished result stays.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <set>
#include <string>
#include <vector>

namespace dynstab::app {

struct Task;

/// What a running task is given.
struct TaskContext {
  const Task& task;
  int threads = 1;  // OpenMP threads this task may use
  std::string inputs_hash;  // of its parameters and upstream results (a checkpoint's tag)
  std::function<bool()> stop_requested;  // a long task asks it and stops (empty: never)
};

struct Task {
  std::string label;                   // shown in progress and errors: "mesh (level 0)"
  std::string stage;                   // manifest name and --force name: "geometry", "mesh", ...
  std::filesystem::path dir;           // output folder of the task
  std::string parameters;              // canonical text of the task's own parameters
  std::vector<int> deps;               // indices of tasks this one reads from (< its own)
  std::vector<std::string> outputs;    // files (relative to dir) that must exist afterwards
  bool exclusive = false;              // uses a process-global library (Gmsh): one at a time
  std::function<void(const TaskContext&)> action;  // writes the outputs atomically; throws on failure
};

struct TaskDecision {
  bool run = false;
  std::string reason;       // "up to date", "no manifest", "parameters or inputs changed", ...
  std::string inputs_hash;
};

struct PipelineResult {
  int ran = 0, skipped = 0, failed = 0, not_run = 0;
  std::vector<std::string> failures;  // "<label>: <error>"
  bool ok() const { return failed == 0 && not_run == 0; }
};

class Pipeline {
 public:
  /// Adds a task; its deps must already be in the pipeline. Returns its index.
  int add(Task task);
  const std::vector<Task>& tasks() const { return tasks_; }

  /// What would run and why. `force` holds stage names to rerun regardless.
  std::vector<TaskDecision> plan(const std::set<std::string>& force) const;

  /// Runs what the plan says, `jobs` tasks at a time, `threads` threads in all; writes a
  /// manifest for each task that succeeds. Progress goes to `log`. Once `stop` returns
  /// true no task starts (those left count as not run), and running tasks see it in
  /// their TaskContext.
  PipelineResult execute(int jobs, int threads, const std::set<std::string>& force, std::ostream& log,
                         const std::function<bool()>& stop = {}) const;

 private:
  std::vector<Task> tasks_;
};

}  // namespace dynstab::app
