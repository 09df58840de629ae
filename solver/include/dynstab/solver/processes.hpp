// A solve split over several processes, as the solver's loops see it (the MPI side is
// dynstab/distributed): each process holds its part of the mesh with a halo, and the loops
// ask these functions for what the processes must agree on. Empty: one process, the local
// values, and this process writes every file.
//
// Every process takes part in every call (they are collective): a loop calls them at the
// same points on every process, with decisions made only from values they return (the same
// on every process), so the processes never wait for one another at different calls.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

struct Processes {
  std::function<void(State& u)> exchange;  // the halo of u from its owners, before each evaluation
  /// The halo's entries of per-cell values, `width` doubles per cell one after the other
  /// (FvMesh order), from their owners: the LU-SGS increments between half-sweeps.
  std::function<void(std::span<double> values, std::size_t width)> exchange_values;
  /// 1 for this process's own cells, 0 for its halo (FvMesh order).
  const std::vector<char>* own = nullptr;
  std::function<void(State& r)> mask;      // zeroes the halo's entries of r(u) (not this process's)
  std::function<std::array<double, 5>(const State& r)> residual_norms;  // over the own cells of all
  std::function<double(const State& a, const State& b)> dot;  // Σ a·b over the own cells of all
  std::function<bool(bool)> all;                 // true when it is true on every process
  std::function<double(double)> min;             // the smallest of every process's value
  std::function<Loads(const State& u)> loads;    // the whole body's, summed in rank order
  /// The whole mesh's state (whole-mesh FvMesh order) from every process's own cells, on
  /// the writer (an empty State elsewhere).
  std::function<State(const State& part)> gather;
  /// This process's part (halo included) of a whole-mesh state every process has read.
  std::function<State(const State& whole)> part_of;
  /// The whole mesh (for the files the writer writes, and the states every process reads).
  const FvMesh* whole = nullptr;
  int count = 1;        // processes
  index_t cells = 0;    // cells of the whole mesh
  bool writer = true;   // this process writes the files
  explicit operator bool() const { return static_cast<bool>(residual_norms); }
  /// Whether this process writes the files (one process: always).
  bool writes() const { return !*this || writer; }
  /// True when x is true on some process (a stop request, a checkpoint due by one's clock).
  bool any(bool x) const { return *this ? !all(!x) : x; }
  /// The largest of every process's value.
  double max(double x) const { return *this ? -min(-x) : x; }
  /// The mesh of the files and of the states read: the whole mesh, or this process's on one.
  const FvMesh& files_mesh(const FvMesh& this_process) const { return *this ? *whole : this_process; }
  /// This process's part of a state read for the whole mesh (one process: all of it).
  State own_part(State whole_state) const { return *this ? part_of(whole_state) : whole_state; }
  /// The loads of the whole body: summed over the processes, or integrated on `fv`.
  Loads whole_loads(const FvMesh& fv, const State& u, const FreeStream& fs, const LoadReference& ref) const {
    return *this ? loads(u) : integrate_loads(fv, u, fs, ref);
  }
  /// The L2 norms of a residual over the whole mesh.
  std::array<double, 5> whole_norms(const State& r) const {
    return *this ? residual_norms(r) : solver::residual_norms(r);
  }
};

/// The states a file is written from, on the process that writes it. Collective when split
/// (every process makes one at the same point): the whole mesh's states gathered from every
/// process's own cells, on the writer, none elsewhere (writes() false). One process: the
/// states themselves, not copied.
class StatesToWrite {
 public:
  StatesToWrite(const Processes& processes, std::span<const State* const> states) { take(processes, states); }
  StatesToWrite(const Processes& processes, const State& state) {
    const State* const one[] = {&state};
    take(processes, one);
  }
  bool writes() const { return writes_; }
  std::span<const State* const> states() const { return pointers_; }
  const State& operator[](std::size_t k) const { return *pointers_[k]; }

 private:
  void take(const Processes& processes, std::span<const State* const> states) {
    if (!processes) {
      pointers_.assign(states.begin(), states.end());
      return;
    }
    for (const State* u : states) gathered_.push_back(processes.gather(*u));
    writes_ = processes.writer;
    if (writes_)
      for (const State& w : gathered_) pointers_.push_back(&w);
  }
  std::vector<State> gathered_;
  std::vector<const State*> pointers_;
  bool writes_ = true;
};

/// r = R(u) through `residual` (a Residual, or a LimiterFreeze over one), u's halo already
/// taken from its owners: on several processes the halo's entries of r are zeroed, and a bad
/// state on any process is thrown on every process (BadStateError), so that none waits.
template <class AnyResidual>
void evaluate_agreed(AnyResidual& residual, const Processes& processes, const State& u, const RigidFrame& frame,
                     State& r) {
  if (!processes) return residual.evaluate(u, frame, r);
  std::optional<BadStateError> bad;
  try {
    residual.evaluate(u, frame, r);
  } catch (const BadStateError& e) {
    bad = e;
  }
  if (!processes.all(!bad)) {
    if (bad) throw *bad;
    throw BadStateError("a bad state on another process", -1, 0.0, 0.0);
  }
  processes.mask(r);
}

}  // namespace dynstab::solver
