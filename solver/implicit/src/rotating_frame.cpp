// Steady rotating-frame residual (dynstab/implicit/rotating_frame.hpp).
#include "dynstab/implicit/rotating_frame.hpp"

#include <cmath>

#include "dynstab/errors.hpp"

namespace dynstab::implicit {

namespace {
constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
}  // namespace

RotatingFrameResidual::RotatingFrameResidual(solver::LimiterFreeze& residual, const Eigen::Vector3d& omega_body,
                                             const Eigen::Vector3d& cg_body)
    : residual_(residual) {
  if (std::hypot(omega_body.y(), omega_body.z()) > 1e-12 * std::max(1.0, std::abs(omega_body.x())))
    throw InputError("implicit: the rotating frame needs the rotation along the free stream (body x at alpha = 0), got "
                     "omega = (" + std::to_string(omega_body.x()) + ", " + std::to_string(omega_body.y()) + ", " +
                     std::to_string(omega_body.z()) + ")");
  frame_.R = Eigen::Matrix3d::Identity();
  frame_.omega_body = omega_body;
  frame_.cg_body = cg_body;
}

void RotatingFrameResidual::evaluate(const solver::State& u, solver::State& r) {
  residual_.evaluate(u, frame_, r);
  const double wx = frame_.omega_body.x(), wy = frame_.omega_body.y(), wz = frame_.omega_body.z();
  solver::parallel_for(u.size(), [&](index_t c) {
    const std::size_t i = sz(c);
    const double mx = u.mx[i], my = u.my[i], mz = u.mz[i];
    r.mx[i] -= wy * mz - wz * my;
    r.my[i] -= wz * mx - wx * mz;
    r.mz[i] -= wx * my - wy * mx;
  });
}

solver::State rotate_momentum(const solver::State& u, const Eigen::Matrix3d& rm) {
  solver::State out = u;
  solver::parallel_for(u.size(), [&](index_t c) {
    const std::size_t i = sz(c);
    const Eigen::Vector3d m = rm * Eigen::Vector3d(u.mx[i], u.my[i], u.mz[i]);
    out.mx[i] = m.x(), out.my[i] = m.y(), out.mz[i] = m.z();
  });
  return out;
}

Eigen::Vector3d roll_rate_omega(double p_star, double mach) { return {-2.0 * p_star * mach, 0.0, 0.0}; }

SteadyResult solve_rotating_frame(solver::Residual& residual, solver::State& u_body, double p_star,
                                  const solver::LoadReference& ref, const SteadySettings& settings,
                                  const std::function<void(const SteadyIteration&)>& on_iteration,
                                  const PseudoTimeResume& resume) {
  solver::LimiterFreeze limiter(residual);
  RotatingFrameResidual rot(limiter, roll_rate_omega(p_star, residual.free_stream().mach), ref.cg_body);
  const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) { rot.evaluate(v, r); };
  return solve_steady(residual.mesh(), residual.free_stream(), rhs, u_body, rot.frame(), ref, settings, on_iteration,
                      &limiter, resume);
}

}  // namespace dynstab::implicit
