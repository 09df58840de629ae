// A run of the pipeline over the processes of an MPI job (`mpirun -n N dynstab run CASE
// [-j J]`): every process plans the same pipeline from the same case file; rank 0 runs it
// (geometry, mesh, derive, the summary and the manifests happen there, once), and each solve
// task (Task::split) runs on a group of processes split over its mesh (dynstab/distributed:
// METIS parts, halo exchange, loads summed in rank order). The N processes form J groups of
// consecutive ranks (MPI_Comm_split), so that J independent solves run at once; group 0
// holds rank 0, whose task threads take part in its solves. The rank 0 of each group writes
// the files of the tasks its group runs.
//
// Control messages go over communicators of their own (duplicates), so they never meet a
// solve's collectives; processes waiting for their next task poll every 20 ms rather than
// spin in MPI. A failure inside a split task on one process cannot be told to the others
// where they wait, so it ends the job (MPI_Abort) with its message; what finished before
// stays, and the same command continues. A stop (SIGINT, SIGTERM: mpirun passes them to
// every process) is agreed by the solves and ends the run normally.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dynstab/distributed/distributed.hpp"
#include "pipeline.hpp"

namespace dynstab::app {

/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI):
/// its environment says so. Without one, dynstab runs without MPI. Throws InputError when
/// srun started several tasks without an MPI plugin (each would run the whole command).
bool launched_by_mpi();

class MpiRun {
 public:
  /// MPI_Init_thread (rank 0's task threads call MPI at once when `groups` > 1) and the
  /// split of the processes into `groups` groups. Throws InputError when there are fewer
  /// processes than groups.
  MpiRun(int* argc, char*** argv, int groups);
  ~MpiRun();
  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;

  int rank() const { return world_->rank(); }
  int size() const { return world_->size(); }
  int groups() const { return static_cast<int>(leaders_.size()); }
  /// Whether this process is the rank 0 of its group (it prints and writes its group's tasks).
  bool leads_group() const { return group_->rank() == 0; }
  /// Processes of this job on this process's node (they share its cores).
  int processes_on_node() const { return on_node_; }

  /// Rank 0: `p` runs its split tasks on the groups.
  void lead(Pipeline& p);
  /// Rank 0, after the pipeline (also after a failure): the others stop.
  void finish() const;
  /// Any other rank: runs the split tasks its group is given, until rank 0 finishes.
  void follow(const Pipeline& p, int threads) const;

 private:
  /// Blocks (polling) until the request completes.
  static void wait(MPI_Request& request);
  /// A group's rank 0 (not rank 0 itself): the tasks rank 0 sends, each with its group.
  void serve(const Pipeline& p, int threads) const;
  /// A group's other processes: the tasks its rank 0 starts.
  void join(const Pipeline& p, int threads) const;

  std::unique_ptr<distributed::Communicator> world_, group_;
  MPI_Comm control_ = MPI_COMM_NULL;        // rank 0 and the groups' rank 0s
  MPI_Comm group_comm_ = MPI_COMM_NULL;     // this process's group: its solves
  MPI_Comm group_control_ = MPI_COMM_NULL;  // this process's group: its task starts
  std::vector<int> leaders_;                // world rank of each group's rank 0
  int on_node_ = 1;
  // Rank 0: which groups are running a task.
  std::mutex mu_;
  std::condition_variable freed_;
  std::vector<char> busy_;
};

}  // namespace dynstab::app
