// Limiter freezing, a wrapper of the residual for steady solves (docs/performance.md
// "Limiter freezing"): the minmod limiter's switching between its branches leaves the
// residual a non-smooth function of u, and the steady iterations end in a limit cycle
// (the density residual stalls near 2e-7 of its first value on the Basic Finner).
// freeze() makes the next evaluate() record the limiter value ψ(r) of every interior face,
// side and variable (Eq. 2.11), and every later one use those values: the residual is then
// smooth (the face values linear in the cell values) and equal, at the state it was frozen
// at, to the live one (to round-off; 80 bytes per interior face while frozen). release()
// returns to the live limiter. Motion runs evaluate the Residual itself, never frozen.
#pragma once

#include <cstddef>
#include <vector>

#include "dynstab/solver/residual.hpp"

namespace dynstab::solver {

class LimiterFreeze {
 public:
  explicit LimiterFreeze(Residual& residual) : residual_(residual) {}

  /// Residual::evaluate with the live limiter, recording ψ (the first evaluation after
  /// freeze()), or with the recorded ψ.
  void evaluate(const State& u, const RigidFrame& frame, State& dudt);

  /// From the next evaluate() on (a no-op when already frozen).
  void freeze();
  void release();
  bool frozen() const { return state_ != Limiter::live; }
  /// Frozen, and the next evaluate() records ψ (at the state it is given).
  bool recording() const { return state_ == Limiter::recording; }

  Residual& residual() { return residual_; }
  const Residual& residual() const { return residual_; }
  std::size_t memory_bytes() const { return psi_.capacity() * sizeof(double); }

 private:
  enum class Limiter { live, recording, frozen };
  Residual& residual_;
  Limiter state_ = Limiter::live;
  std::vector<double> psi_;  // [n_interior_faces × LimiterValues::per_face]
};

}  // namespace dynstab::solver
