// One solve over several MPI processes (docs/design.md §4, "Parallelism and data"): the
// mesh partitioned by METIS (mesh::partition_cells), each process holding its part with two
// layers of halo cells (mesh::extract_part), the halo's state exchanged with non-blocking
// point-to-point messages before each residual evaluation, the loads summed over the
// processes in rank order (so a run is reproducible for a given process count).
//
// Every process reads (or builds) the whole mesh and partitions it the same way (METIS with
// a fixed seed); its part's residual on its own cells is the whole mesh's to round-off. The
// halo cells' residuals are not used: exchange() replaces their states before every
// evaluation.
#pragma once

#include <mpi.h>

#include <array>
#include <vector>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/mesh_partition.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/processes.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::distributed {

/// The processes of one solve.
class Communicator {
 public:
  explicit Communicator(MPI_Comm comm = MPI_COMM_WORLD);
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  /// The smallest of every process's x (a global time step).
  double min(double x) const;

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};

/// This process's part of the whole mesh and what it exchanges with the others.
class DistributedMesh {
 public:
  /// Partitions `whole` into comm.size() parts (the same on every process) and builds this
  /// process's part with its halo and the exchange lists.
  DistributedMesh(const mesh::UnstructuredMesh& whole, const Communicator& comm);

  const solver::FvMesh& fv() const { return fv_; }
  const mesh::MeshPart& part() const { return part_; }
  /// Whether FvMesh cell i is one of the part's own (not a halo cell).
  bool own(solver::index_t i) const { return own_[static_cast<std::size_t>(i)] != 0; }
  /// The whole-mesh index (UnstructuredMesh order) of FvMesh cell i.
  solver::index_t whole_cell(solver::index_t i) const { return whole_cell_[static_cast<std::size_t>(i)]; }
  /// Processes this one exchanges with.
  std::size_t neighbours() const { return links_.size(); }

  /// Sets the state of every halo cell of u (FvMesh order) to its owner's.
  void exchange(solver::State& u) const;
  /// The same for per-cell values, `width` doubles per cell one after the other.
  void exchange_values(std::span<double> values, std::size_t width) const;
  /// Zeroes the halo cells' entries of a residual (theirs are not the whole mesh's): a time
  /// step then leaves the halo states as exchanged, valid, until the next exchange.
  void zero_halo(solver::State& dudt) const;
  /// The loads of the whole mesh: each process's own wall faces, summed over the processes
  /// in rank order, patch by patch (the same on every process).
  solver::Loads integrate_loads(const solver::State& u, const solver::FreeStream& free_stream,
                                const solver::LoadReference& ref) const;
  /// L2 norm of each component of a residual over the own cells of every process,
  /// sqrt(Σ r² / N) over the whole mesh (the same on every process).
  std::array<double, 5> residual_norms(const solver::State& r) const;
  /// Σ a·b over the own cells of every process, summed in rank order (the same on every process).
  double dot(const solver::State& a, const solver::State& b) const;
  /// The whole mesh's state (`whole`'s cell order) on rank 0 from every process's own
  /// cells (an empty State on the others). Collective.
  solver::State gather(const solver::State& u, const solver::FvMesh& whole) const;
  /// This process's part, halo included, of a state of the whole mesh (`whole`'s order).
  solver::State part_of(const solver::State& u_whole, const solver::FvMesh& whole) const;

  /// What the loops of a solve on this mesh agree on (solver::Processes): set it in
  /// PseudoTimeSettings::processes of a steady, time-spectral or rotating-frame solve on fv(),
  /// and the solve is the whole mesh's. With `whole` (the FvMesh of the whole mesh, built the
  /// same way on every process) it also gathers states for the files rank 0 writes.
  solver::Processes process_sums(const solver::FreeStream& free_stream, const solver::LoadReference& ref,
                                 const solver::FvMesh* whole = nullptr) const;


 private:
  struct Link {
    int rank = 0;
    std::vector<solver::index_t> send;  // FvMesh cells of ours in its halo, by whole-mesh index
    std::vector<solver::index_t> recv;  // our halo cells it owns, by whole-mesh index
    mutable std::vector<double> send_buffer, recv_buffer;  // kept between exchanges
  };
  /// One exchange with every neighbour of `width` doubles per cell: pack(cell, out) fills
  /// what we send of our cell, unpack(cell, in) takes what came for our halo cell.
  template <class Pack, class Unpack>
  void exchange_cells(std::size_t width, const Pack& pack, const Unpack& unpack) const;

  const Communicator& comm_;
  mesh::MeshPart part_;
  solver::FvMesh fv_;
  std::vector<char> own_;
  std::vector<solver::index_t> whole_cell_;
  std::vector<solver::index_t> own_list_;  // the own cells (FvMesh order), for gathers
  std::vector<Link> links_;
  mutable std::vector<MPI_Request> requests_;
};

}  // namespace dynstab::distributed
