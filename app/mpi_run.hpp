// A run of the pipeline over the processes of an MPI job (`mpirun -n N dynstab run CASE`):
// every process plans the same pipeline from the same case file; rank 0 runs it (geometry,
// mesh, derive, the summary and every file write happen there, once), and before each solve
// task (Task::split) it tells the other processes, which run the same task on their part of
// the mesh with it (dynstab/distributed: METIS parts, halo exchange, loads summed in rank
// order). The others wait for the next task until rank 0 says the pipeline has ended.
//
// The control messages go over their own communicator (a duplicate of the world's), so they
// never meet a solve's collectives. A failure inside a split task on one process cannot be
// told to the others where they wait, so it ends the job (MPI_Abort) with its message; what
// finished before stays, and the same command continues. A stop (SIGINT, SIGTERM: mpirun
// passes them to every process) is agreed by the solves and ends the run normally.
#pragma once

#include <memory>
#include <string>

#include "dynstab/distributed/distributed.hpp"
#include "pipeline.hpp"

namespace dynstab::app {

/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI)
/// among several: its environment says so. Without one, dynstab runs without MPI.
bool launched_by_mpi();

class MpiRun {
 public:
  /// MPI_Init_thread (rank 0's pipeline calls MPI from its task threads, one at a time).
  MpiRun(int* argc, char*** argv);
  ~MpiRun();
  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;

  int rank() const { return world_->rank(); }
  int size() const { return world_->size(); }
  const distributed::Communicator& world() const { return *world_; }
  /// Processes of this job on this process's node (they share its cores).
  int processes_on_node() const { return on_node_; }

  /// Rank 0: `p` runs its split tasks on every process.
  void lead(Pipeline& p) const;
  /// Rank 0, after the pipeline (also after a failure): the others stop following.
  void finish() const;
  /// Any other rank: runs the split tasks rank 0 starts, until it finishes.
  void follow(const Pipeline& p, int threads) const;

 private:
  std::unique_ptr<distributed::Communicator> world_;
  MPI_Comm control_ = MPI_COMM_NULL;
  int on_node_ = 1;
};

}  // namespace dynstab::app
