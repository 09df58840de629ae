// The conservative state of the solver, one array per variable (structure of arrays).
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/parallel.hpp"

namespace dynstab::solver {

/// Conservative variables per cell, non-dimensional (ρ∞ = 1, c∞ = 1). Momentum in
/// inertial axes (the body frame's metrics are rotated by RigidFrame::R). Filled with NaN
/// when allocated, so a value never written shows at once.
struct State {
  static constexpr int n_vars = 5;
  std::vector<double> rho;         // [n_cells] ρ
  std::vector<double> mx, my, mz;  // [n_cells] ρU, inertial axes
  std::vector<double> energy;      // [n_cells] ρE = p/(γ − 1) + ½ρ|U|²

  State() = default;
  explicit State(index_t n_cells) { resize(n_cells); }
  void resize(index_t n_cells) {
    for (auto* v : vars()) v->assign(static_cast<std::size_t>(n_cells), std::numeric_limits<double>::quiet_NaN());
  }
  index_t size() const { return static_cast<index_t>(rho.size()); }
  std::array<std::vector<double>*, n_vars> vars() { return {&rho, &mx, &my, &mz, &energy}; }
  std::array<const std::vector<double>*, n_vars> vars() const { return {&rho, &mx, &my, &mz, &energy}; }

  /// Sets cell i from a primitive state whose velocity is in inertial axes.
  void set(index_t i, const Primitive& q, const Gas& gas) {
    const std::size_t k = static_cast<std::size_t>(i);
    rho[k] = q.rho;
    mx[k] = q.rho * q.u;
    my[k] = q.rho * q.v;
    mz[k] = q.rho * q.w;
    energy[k] = gas.total_energy(q);
  }
  /// Primitive state of cell i, velocity in inertial axes.
  Primitive primitive(index_t i, const Gas& gas) const {
    const std::size_t k = static_cast<std::size_t>(i);
    const double r = rho[k];
    return {r, mx[k] / r, my[k] / r, mz[k] / r, gas.pressure(r, mx[k], my[k], mz[k], energy[k])};
  }
  std::size_t memory_bytes() const { return 5 * rho.capacity() * sizeof(double); }
};

/// A state with every cell at q (velocity in inertial axes).
inline State uniform_state(index_t n_cells, const Primitive& q, const Gas& gas) {
  State s(n_cells);
  parallel_for(n_cells, [&](index_t i) { s.set(i, q, gas); });
  return s;
}

}  // namespace dynstab::solver
