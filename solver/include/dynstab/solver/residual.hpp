// The spatial residual of the Euler equations on a (rigidly moving) mesh: dU/dt per cell
// (paper Eqs. 2.4–2.12 on the fixed mesh, Eqs. 2.16–2.18 with the ALE relative velocity).
//
// A named recipe in two passes (docs/design.md, code style items 8–9), each step timed:
//   1. primitives   ρ, U in body axes (Rᵀ ρU/ρ), T = γp/ρ per cell; a cell with ρ ≤ 0 or
//                   p ≤ 0 throws BadStateError (never clipped)
//   2. boundary     boundary face states by each patch's condition (boundary.hpp)
//   3. gradients    Gauss, linear interpolation, of ρ, U, T (Eq. 2.5)
//   4. faces        TVD face values of ρ, U, T on both sides (Eqs. 2.11–2.12) and the KNP
//                   flux (Eqs. 2.6–2.10) into a face array
//   5. boundary     exact flux of the boundary state on boundary faces
//      faces
//   6. gather       dU/dt = −(1/V) Σ_f ±F_f per cell, momentum turned to inertial axes (R)
// No atomics; the result is bitwise the same for any number of threads.
#pragma once

#include <new>
#include <span>
#include <string>
#include <vector>

#include "dynstab/errors.hpp"
#include "dynstab/solver/boundary.hpp"
#include "dynstab/solver/flux.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/limiters.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

/// Allocator of 64-byte aligned blocks (a cell record starts on a cache line).
template <class T>
struct CacheAligned {
  using value_type = T;
  CacheAligned() = default;
  template <class U>
  CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{64}); }
  template <class U>
  bool operator==(const CacheAligned<U>&) const { return true; }
};

/// Spatial scheme: numerical flux and limiter, chosen by name when the case is read.
struct Scheme {
  FluxScheme flux = FluxScheme::knp;
  Limiter limiter = Limiter::minmod;
};

/// A cell whose density or pressure is not positive (or not a number).
class BadStateError : public CheckError {
 public:
  BadStateError(const std::string& what, index_t cell_in_mesh, double rho, double p)
      : CheckError(what), cell(cell_in_mesh), density(rho), pressure(p) {}
  index_t cell;  // index in the input mesh (UnstructuredMesh order)
  double density, pressure;
};

/// The limiter values ψ(r) of every interior face, side and variable (Eq. 2.11; 10 per face:
/// owner side ρ, u, v, w, T, then neighbour side) for one evaluation to record (with the live
/// limiter) or to use in place of the limiter (no gradients then): a frozen limiter
/// (limiter_freeze.hpp). Neither: the live limiter.
struct LimiterValues {
  double* record = nullptr;
  const double* use = nullptr;
  static constexpr int per_face = 10;
};

/// Seconds spent in each step of the recipe, summed over calls.
struct ResidualTimings {
  double primitives = 0, boundary_states = 0, gradients = 0, faces = 0, boundary_faces = 0, gather = 0;
  long calls = 0;
  double total() const { return primitives + boundary_states + gradients + faces + boundary_faces + gather; }
};

/// Boundary condition of a patch from its kind: wall → slip wall, farfield → far field,
/// outlet → outlet.
BoundaryCondition boundary_condition_of(mesh::PatchKind kind);

class Residual {
 public:
  /// `patch_bc` gives one condition per mesh patch (empty: from each patch's kind).
  Residual(const FvMesh& mesh, const FreeStream& free_stream, Scheme scheme,
           std::vector<BoundaryCondition> patch_bc = {});

  /// dudt = dU/dt of every cell (resized to the mesh) at state u on the mesh placed by
  /// `frame`. Also records the wave speeds for time_step()/local_time_steps(). `limiter`:
  /// record the limiter values ψ, or use recorded ones in place of the limiter
  /// (limiter_freeze.hpp).
  void evaluate(const State& u, const RigidFrame& frame, State& dudt, LimiterValues limiter = {});

  /// Largest global Δt at Courant number `cfl`, from the last evaluate():
  ///   Δt = cfl · min_c 2V_c / Σ_f λ_f|S_f|   (rhoCentralFoam's Courant number).
  double time_step(double cfl) const;
  /// Per-cell Δt_c = cfl · 2V_c / Σ_f λ_f|S_f| (local time stepping), into dt.
  void local_time_steps(double cfl, std::vector<double>& dt) const;

  /// Σ_f λ_f|S_f| per cell from the last evaluate() [n_cells], λ the largest wave speed
  /// relative to the moving face.
  std::span<const double> wave_sum() const { return wave_sum_; }
  /// Boundary face states of the last evaluate(): ρ, U (body axes), p [n_boundary_faces].
  Primitive boundary_state(index_t boundary_face) const;

  const FvMesh& mesh() const { return mesh_; }
  const FreeStream& free_stream() const { return free_stream_; }
  const Scheme& scheme() const { return scheme_; }
  const std::vector<BoundaryCondition>& patch_conditions() const { return patch_bc_; }
  const ResidualTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = {}; }
  /// Bytes held by the work arrays (not the mesh).
  std::size_t memory_bytes() const;

 private:
  static constexpr int n_prim = 8;   // per cell: ρ, u, v, w (body axes), T, then the
                                     // centroid x, y, z (one cache line per cell)
  static constexpr int n_grad = 16;  // per cell: ∇ρ, ∇u, ∇v, ∇w, ∇T (x, y, z each), 1 pad
  static constexpr int n_flux = 5;   // per face: mass, momentum (body axes), energy

  void primitives(const State& u, const Eigen::Matrix3d& rt);
  void boundary_states(const Primitive& inf_body, const Eigen::Vector3d& vo, const Eigen::Vector3d& omega, bool moving);
  void gradients();
  template <class Limiter_, class Flux_, bool Moving>
  void interior_faces(const Eigen::Vector3d& vo, const Eigen::Vector3d& omega, LimiterValues limiter);
  void boundary_faces(const Eigen::Vector3d& vo, const Eigen::Vector3d& omega, bool moving);
  void gather(const Eigen::Matrix3d& r, State& dudt);

  const FvMesh& mesh_;
  FreeStream free_stream_;
  Scheme scheme_;
  std::vector<BoundaryCondition> patch_bc_;
  // Cell records are interleaved (AoS), not SoA: the face loop reads all of them for two
  // cells at once. Gradients are stored in single precision: they only enter the limiter
  // ratio r and the limited increment (Eqs. 2.11–2.12); every flux is summed in double, so
  // conservation, free-stream preservation and determinism are unaffected.
  std::vector<double, CacheAligned<double>> prim_;  // [n_cells × n_prim]
  std::vector<float, CacheAligned<float>> grad_;     // [n_cells × n_grad]
  std::vector<double> bstate_;    // [n_boundary_faces × 5] ρ, u, v, w (body), T
  std::vector<double> flux_;      // [n_faces × n_flux]
  std::vector<float> wave_;       // [n_faces] λ|S| (for Δt only: single precision)
  std::vector<double> wave_sum_;  // [n_cells]
  ResidualTimings timings_;
};

/// Free-function form of Residual::evaluate (the name the other stages use).
inline void evaluate_residual(Residual& residual, const State& u, const RigidFrame& frame, State& dudt) {
  residual.evaluate(u, frame, dudt);
}

/// L2 norm of each conservative component of dudt, sqrt(Σ_c r_c² / n_cells)
/// (thread-count independent).
std::array<double, 5> residual_norms(const State& dudt);

}  // namespace dynstab::solver
