// Limiter freezing (dynstab/solver/limiter_freeze.hpp).
#include "dynstab/solver/limiter_freeze.hpp"

namespace dynstab::solver {

void LimiterFreeze::evaluate(const State& u, const RigidFrame& frame, State& dudt) {
  switch (state_) {
    case Limiter::live: residual_.evaluate(u, frame, dudt); return;
    case Limiter::recording:
      residual_.evaluate(u, frame, dudt, {psi_.data(), nullptr});
      state_ = Limiter::frozen;
      return;
    case Limiter::frozen: residual_.evaluate(u, frame, dudt, {nullptr, psi_.data()}); return;
  }
}

void LimiterFreeze::freeze() {
  if (state_ != Limiter::live) return;
  psi_.assign(static_cast<std::size_t>(residual_.mesh().n_interior_faces) * LimiterValues::per_face, 0.0);
  state_ = Limiter::recording;
}

void LimiterFreeze::release() {
  state_ = Limiter::live;
  std::vector<double>().swap(psi_);
}

}  // namespace dynstab::solver
