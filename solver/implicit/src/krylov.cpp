// Matrix-free right-preconditioned GMRES (dynstab/implicit/krylov.hpp).
#include "dynstab/implicit/krylov.hpp"

#include <cmath>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/solver/parallel.hpp"

namespace dynstab::implicit {

namespace {

constexpr std::size_t sz(solver::index_t i) { return static_cast<std::size_t>(i); }

/// y ← y + α x (every variable).
void axpy(double alpha, const solver::State& x, solver::State& y) {
  const auto xs = x.vars();
  auto ys = y.vars();
  solver::parallel_for(x.size(), [&](solver::index_t c) {
    for (std::size_t k = 0; k < xs.size(); ++k) (*ys[k])[sz(c)] += alpha * (*xs[k])[sz(c)];
  });
}

/// y ← α x.
void scaled_copy(double alpha, const solver::State& x, solver::State& y) {
  const auto xs = x.vars();
  auto ys = y.vars();
  solver::parallel_for(x.size(), [&](solver::index_t c) {
    for (std::size_t k = 0; k < xs.size(); ++k) (*ys[k])[sz(c)] = alpha * (*xs[k])[sz(c)];
  });
}

}  // namespace

double dot(const solver::State& a, const solver::State& b) {
  const auto as = a.vars();
  const auto bs = b.vars();
  return solver::parallel_sum<1>(a.size(), [&](solver::index_t c, std::array<double, 1>& acc) {
    for (std::size_t k = 0; k < as.size(); ++k) acc[0] += (*as[k])[sz(c)] * (*bs[k])[sz(c)];
  })[0];
}

Gmres::Gmres(solver::index_t n_cells, int vectors) : z_(n_cells), w_(n_cells) {
  if (vectors < 1) throw InputError("implicit: GMRES needs at least 1 Krylov vector, got " + std::to_string(vectors));
  basis_.reserve(static_cast<std::size_t>(vectors) + 1);
  for (int i = 0; i <= vectors; ++i) basis_.emplace_back(n_cells);
}

std::size_t Gmres::memory_bytes() const {
  std::size_t b = z_.memory_bytes() + w_.memory_bytes();
  for (const auto& v : basis_) b += v.memory_bytes();
  return b;
}

KrylovResult Gmres::solve(const StateOperator& a, const StateOperator& precondition, const solver::State& b,
                          solver::State& x, double tolerance) {
  const int m = vectors();
  KrylovResult res;
  const double beta = std::sqrt(inner(b, b));
  if (!(beta > 0.0)) {
    scaled_copy(0.0, b, x);
    res.relative_residual = 0.0;
    return res;
  }
  scaled_copy(1.0 / beta, b, basis_[0]);
  // Hessenberg matrix (column j: h[j][0..j+1]), Givens rotations, rotated right-hand side g.
  std::vector<std::vector<double>> h(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m) + 1, 0.0));
  std::vector<double> cs(static_cast<std::size_t>(m), 0.0), sn(static_cast<std::size_t>(m), 0.0);
  std::vector<double> g(static_cast<std::size_t>(m) + 1, 0.0);
  g[0] = beta;
  for (int j = 0; j < m; ++j) {
    const std::size_t J = static_cast<std::size_t>(j);
    precondition(basis_[J], z_);
    a(z_, w_);
    for (std::size_t i = 0; i <= J; ++i) {  // modified Gram–Schmidt
      h[J][i] = inner(w_, basis_[i]);
      axpy(-h[J][i], basis_[i], w_);
    }
    h[J][J + 1] = std::sqrt(inner(w_, w_));
    if (h[J][J + 1] > 0.0) scaled_copy(1.0 / h[J][J + 1], w_, basis_[J + 1]);
    for (std::size_t i = 0; i < J; ++i) {  // the previous rotations on the new column
      const double t = cs[i] * h[J][i] + sn[i] * h[J][i + 1];
      h[J][i + 1] = -sn[i] * h[J][i] + cs[i] * h[J][i + 1];
      h[J][i] = t;
    }
    const double r = std::hypot(h[J][J], h[J][J + 1]);
    cs[J] = r > 0.0 ? h[J][J] / r : 1.0;
    sn[J] = r > 0.0 ? h[J][J + 1] / r : 0.0;
    h[J][J] = r;
    h[J][J + 1] = 0.0;
    g[J + 1] = -sn[J] * g[J];
    g[J] = cs[J] * g[J];
    res.iterations = j + 1;
    res.relative_residual = std::abs(g[J + 1]) / beta;
    if (res.relative_residual <= tolerance || !(h[J][J] > 0.0)) break;
  }
  // y from the triangular system, then x = P⁻¹ Σ yᵢ vᵢ.
  const int k = res.iterations;
  std::vector<double> y(static_cast<std::size_t>(k), 0.0);
  for (int i = k - 1; i >= 0; --i) {
    const std::size_t I = static_cast<std::size_t>(i);
    double s = g[I];
    for (int c = i + 1; c < k; ++c) s -= h[static_cast<std::size_t>(c)][I] * y[static_cast<std::size_t>(c)];
    y[I] = h[I][I] != 0.0 ? s / h[I][I] : 0.0;
  }
  scaled_copy(0.0, b, w_);
  for (int i = 0; i < k; ++i) axpy(y[static_cast<std::size_t>(i)], basis_[static_cast<std::size_t>(i)], w_);
  precondition(w_, x);
  return res;
}

}  // namespace dynstab::implicit
