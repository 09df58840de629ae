// The frozen scheme's Jacobian, by coloured finite differences, and its block ILU(0)
// (dynstab/implicit/jacobian_ilu.hpp).
#include "dynstab/implicit/jacobian_ilu.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "dynstab/errors.hpp"

namespace dynstab::implicit {

namespace {

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
using Block = Eigen::Matrix<double, 5, 5, Eigen::RowMajor>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using BlockMap = Eigen::Map<Block>;
using ConstBlockMap = Eigen::Map<const Block>;

Vec5 gather(const solver::State& s, std::size_t i) { return Vec5(s.rho[i], s.mx[i], s.my[i], s.mz[i], s.energy[i]); }
void scatter(solver::State& s, std::size_t i, const Vec5& v) {
  s.rho[i] = v[0], s.mx[i] = v[1], s.my[i] = v[2], s.mz[i] = v[3], s.energy[i] = v[4];
}

}  // namespace

FrozenJacobianIlu::FrozenJacobianIlu(const solver::FvMesh& mesh) : mesh_(mesh) {
  const index_t n = mesh.n_cells;
  const index_t ni = mesh.n_interior_faces;
  const auto& off = mesh.cell_face_offsets;
  // The entry of each interior face seen from the other side.
  std::vector<index_t> own_entry(sz(ni), -1), nei_entry(sz(ni), -1);
  for (index_t c = 0; c < n; ++c)
    for (index_t e = off[sz(c)]; e < off[sz(c) + 1]; ++e) {
      const index_t ef = mesh.cell_faces[sz(e)];
      const index_t f = solver::FvMesh::face_of(ef);
      if (f >= ni) continue;
      (ef >= 0 ? own_entry : nei_entry)[sz(f)] = e;
    }
  twin_.assign(mesh.cell_faces.size(), -1);
  for (std::size_t e = 0; e < mesh.cell_faces.size(); ++e) {
    const index_t ef = mesh.cell_faces[e];
    const index_t f = solver::FvMesh::face_of(ef);
    if (f < ni) twin_[e] = ef >= 0 ? nei_entry[sz(f)] : own_entry[sz(f)];
  }
  // Greedy distance-2 colouring in cell order.
  colour_.assign(sz(n), -1);
  std::vector<index_t> seen;  // seen[colour] = the last cell that found it taken
  auto take = [&](index_t c, index_t cell) {
    const int k = colour_[sz(c)];
    if (k >= 0) seen[sz(k)] = cell;
  };
  for (index_t c = 0; c < n; ++c) {
    for (index_t e = off[sz(c)]; e < off[sz(c) + 1]; ++e) {
      if (twin_[sz(e)] < 0) continue;
      const index_t j = mesh.cell_across(mesh.cell_faces[sz(e)]);
      take(j, c);
      for (index_t e2 = off[sz(j)]; e2 < off[sz(j) + 1]; ++e2)
        if (twin_[sz(e2)] >= 0) take(mesh.cell_across(mesh.cell_faces[sz(e2)]), c);
    }
    int k = 0;
    while (k < n_colours_ && seen[sz(k)] == c) ++k;
    if (k == n_colours_) {
      ++n_colours_;
      seen.push_back(-1);
    }
    colour_[sz(c)] = k;
  }
}

void FrozenJacobianIlu::assemble(const solver::State& u, const solver::State& r0, const PseudoRhs& rhs,
                                 double perturbation) {
  const index_t n = mesh_.n_cells;
  if (u.size() != n || r0.size() != n) throw InputError("implicit: Jacobian assembly: state and mesh differ in size");
  diag_.assign(sz(n) * 25, 0.0);
  off_.assign(mesh_.cell_faces.size() * 25, 0.0);
  std::vector<std::vector<index_t>> cells(sz(n_colours_));
  for (index_t c = 0; c < n; ++c) cells[sz(colour_[sz(c)])].push_back(c);
  solver::State up = u, rp(n);
  const auto u_vars = u.vars();
  auto up_vars = up.vars();
  const auto r0_vars = r0.vars();
  const auto rp_vars = rp.vars();
  for (int k = 0; k < 5; ++k) {
    double ss = 0.0;
    for (double v : *u_vars[sz(k)]) ss += v * v;
    const double eps = perturbation * (1.0 + std::sqrt(ss / std::max<double>(1.0, double(n))));
    for (const auto& list : cells) {
      for (index_t j : list) (*up_vars[sz(k)])[sz(j)] += eps;
      rhs(up, rp);
      const index_t m = static_cast<index_t>(list.size());
      solver::parallel_for(m, [&](index_t p) {
        const index_t j = list[sz(p)];
        (*up_vars[sz(k)])[sz(j)] = (*u_vars[sz(k)])[sz(j)];
        for (int v = 0; v < 5; ++v)
          diag_[sz(j) * 25 + sz(v) * 5 + sz(k)] = -((*rp_vars[sz(v)])[sz(j)] - (*r0_vars[sz(v)])[sz(j)]) / eps;
        for (index_t e = mesh_.cell_face_offsets[sz(j)]; e < mesh_.cell_face_offsets[sz(j) + 1]; ++e) {
          const index_t t = twin_[sz(e)];  // row i's entry for column j
          if (t < 0) continue;
          const index_t i = mesh_.cell_across(mesh_.cell_faces[sz(e)]);
          for (int v = 0; v < 5; ++v)
            off_[sz(t) * 25 + sz(v) * 5 + sz(k)] = -((*rp_vars[sz(v)])[sz(i)] - (*r0_vars[sz(v)])[sz(i)]) / eps;
        }
      });
    }
  }
}

void FrozenJacobianIlu::factorise(std::span<const double> inv_dtau, std::span<const double> face_waves, double sigma) {
  if (!assembled()) throw InputError("implicit: factorise before the Jacobian is assembled");
  const index_t n = mesh_.n_cells;
  const bool dissipate = sigma > 0.0 && !face_waves.empty();
  // The scalar coupling σ½λ|S|/V of each entry (0 without dissipation).
  auto extra = [&](index_t i, index_t e) {
    if (!dissipate) return 0.0;
    return sigma * 0.5 * face_waves[sz(solver::FvMesh::face_of(mesh_.cell_faces[sz(e)]))] / mesh_.volume[sz(i)];
  };
  shift_.assign(inv_dtau.begin(), inv_dtau.end());
  extra_.assign(dissipate ? mesh_.cell_faces.size() : 0, 0.0);
  if (dissipate)
    solver::parallel_for(n, [&](index_t i) {
      for (index_t e = mesh_.cell_face_offsets[sz(i)]; e < mesh_.cell_face_offsets[sz(i) + 1]; ++e) {
        const double x = extra(i, e);
        shift_[sz(i)] += x;                        // boundary faces too: a ghost increment of zero
        if (twin_[sz(e)] >= 0) extra_[sz(e)] = -x;
      }
    });
  inv_.assign(sz(n) * 25, 0.0);
  auto lower = [&](index_t e) {  // M_ij of entry e
    Block b = ConstBlockMap(&off_[sz(e) * 25]);
    if (dissipate) b.diagonal().array() += extra_[sz(e)];
    return b;
  };
  for (index_t i = 0; i < n; ++i) {
    Block d = ConstBlockMap(&diag_[sz(i) * 25]);
    d.diagonal().array() += shift_[sz(i)];
    for (index_t e = mesh_.cell_face_offsets[sz(i)]; e < mesh_.cell_face_offsets[sz(i) + 1]; ++e) {
      const index_t t = twin_[sz(e)];
      if (t < 0) continue;
      const index_t j = mesh_.cell_across(mesh_.cell_faces[sz(e)]);
      if (j >= i) continue;
      d.noalias() -= lower(e) * ConstBlockMap(&inv_[sz(j) * 25]) * lower(t);
    }
    BlockMap inv(&inv_[sz(i) * 25]);
    inv = d.partialPivLu().inverse();
  }
}

void FrozenJacobianIlu::solve(const solver::State& v, solver::State& z) const {
  const index_t n = mesh_.n_cells;
  auto coupling = [&](index_t e) { return extra_.empty() ? 0.0 : extra_[sz(e)]; };
  if (z.size() != n) z.resize(n);
  const auto& off = mesh_.cell_face_offsets;
  for (index_t i = 0; i < n; ++i) {  // (D̃ + L) y = v, y in z
    Vec5 w = gather(v, sz(i));
    for (index_t e = off[sz(i)]; e < off[sz(i) + 1]; ++e) {
      if (twin_[sz(e)] < 0) continue;
      const index_t j = mesh_.cell_across(mesh_.cell_faces[sz(e)]);
      if (j < i) w.noalias() -= ConstBlockMap(&off_[sz(e) * 25]) * gather(z, sz(j)) + coupling(e) * gather(z, sz(j));
    }
    scatter(z, sz(i), ConstBlockMap(&inv_[sz(i) * 25]) * w);
  }
  for (index_t i = n - 1; i >= 0; --i) {  // (I + D̃⁻¹U) z = y
    Vec5 s = Vec5::Zero();
    for (index_t e = off[sz(i)]; e < off[sz(i) + 1]; ++e) {
      if (twin_[sz(e)] < 0) continue;
      const index_t j = mesh_.cell_across(mesh_.cell_faces[sz(e)]);
      if (j > i) s.noalias() += ConstBlockMap(&off_[sz(e) * 25]) * gather(z, sz(j)) + coupling(e) * gather(z, sz(j));
    }
    scatter(z, sz(i), gather(z, sz(i)) - ConstBlockMap(&inv_[sz(i) * 25]) * s);
  }
}

void FrozenJacobianIlu::multiply(const solver::State& z, solver::State& y) const {
  const index_t n = mesh_.n_cells;
  auto coupling = [&](index_t e) { return extra_.empty() ? 0.0 : extra_[sz(e)]; };
  if (y.size() != n) y.resize(n);
  solver::parallel_for(n, [&](index_t i) {
    Vec5 s = ConstBlockMap(&diag_[sz(i) * 25]) * gather(z, sz(i)) + shift_[sz(i)] * gather(z, sz(i));
    for (index_t e = mesh_.cell_face_offsets[sz(i)]; e < mesh_.cell_face_offsets[sz(i) + 1]; ++e) {
      if (twin_[sz(e)] < 0) continue;
      const Vec5 zj = gather(z, sz(mesh_.cell_across(mesh_.cell_faces[sz(e)])));
      s.noalias() += ConstBlockMap(&off_[sz(e) * 25]) * zj + coupling(e) * zj;
    }
    scatter(y, sz(i), s);
  });
}

}  // namespace dynstab::implicit
