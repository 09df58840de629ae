// A run of the pipeline over the processes of an MPI job (mpi_run.hpp).
#include "mpi_run.hpp"

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dynstab/errors.hpp"
#include "stop_request.hpp"

namespace dynstab::app {

namespace {
constexpr int finished = -1;  // the task index that tells the others the pipeline has ended
}  // namespace

bool launched_by_mpi() {
  // Open MPI's mpirun, MPICH and Intel MPI's hydra (PMI), Slurm's srun (PMIx, PMI2).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "SLURM_PMIX_MAPPING_SERV"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

MpiRun::MpiRun(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    std::fprintf(stderr, "dynstab: error: this MPI library gives no MPI_THREAD_SERIALIZED (%d)\n", provided);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  world_ = std::make_unique<distributed::Communicator>(MPI_COMM_WORLD);
  MPI_Comm_dup(MPI_COMM_WORLD, &control_);
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &on_node_);
  MPI_Comm_free(&node);
}

MpiRun::~MpiRun() {
  world_.reset();
  if (control_ != MPI_COMM_NULL) MPI_Comm_free(&control_);
  MPI_Finalize();
}

void MpiRun::lead(Pipeline& p) const {
  SplitRun split;
  split.processes = world_.get();
  split.start = [this](int task, const std::string& hash) {
    int header[2] = {task, static_cast<int>(hash.size())};
    MPI_Bcast(header, 2, MPI_INT, 0, control_);
    std::string text = hash;
    MPI_Bcast(text.data(), header[1], MPI_CHAR, 0, control_);
  };
  split.abort = [](const std::string& failure) {
    std::fprintf(stderr,
                 "dynstab: error: %s\ndynstab: the other processes of this split task cannot be told where they "
                 "wait: ending the MPI job (what finished stays; the same command continues)\n",
                 failure.c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  };
  p.set_split_run(std::move(split));
}

void MpiRun::finish() const {
  int header[2] = {finished, 0};
  MPI_Bcast(header, 2, MPI_INT, 0, control_);
}

void MpiRun::follow(const Pipeline& p, int threads) const {
  for (;;) {
    int header[2] = {finished, 0};
    MPI_Bcast(header, 2, MPI_INT, 0, control_);
    if (header[0] == finished) return;
    std::string hash(static_cast<std::size_t>(header[1]), '\0');
    MPI_Bcast(hash.data(), header[1], MPI_CHAR, 0, control_);
    try {
      p.run_split_task(header[0], hash, threads, *world_, stop_requested);
    } catch (const StoppedError&) {
      // Every process stopped at the same iteration; rank 0 ends the pipeline.
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dynstab: error (rank %d): %s: %s\ndynstab: ending the MPI job\n", rank(),
                   p.tasks().at(static_cast<std::size_t>(header[0])).label.c_str(), e.what());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
}

}  // namespace dynstab::app
