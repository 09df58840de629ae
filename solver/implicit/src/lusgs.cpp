// Matrix-free LU-SGS on a first-order Jacobian, central-upwind or Rusanov (dynstab/implicit/lusgs.hpp).
#include "dynstab/implicit/lusgs.hpp"

#include <algorithm>
#include <cmath>

#include "dynstab/errors.hpp"
#include "dynstab/solver/flux.hpp"
#include "line_sweeps.hpp"
#include "parallel_tasks.hpp"
#include "operator_blocks.hpp"

namespace dynstab::implicit {

namespace {

using detail::off_diagonal;
using detail::shifted_jacobian_solve;

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }

// |U·S − φ_s| + c|S| of a cell record q (ρ, u, v, w, ρH, c).
inline double spectral_radius(const double* q, double sx, double sy, double sz_, double mag, double phi) {
  return std::abs(q[1] * sx + q[2] * sy + q[3] * sz_ - phi) + q[5] * mag;
}

}  // namespace

LuSgsSettings lusgs_settings(const solver::SolverConfig& config, index_t n_cells) {
  LuSgsSettings s;
  s.block_cells = config.lusgs_block_cells > 0
                      ? static_cast<index_t>(std::min<std::int64_t>(config.lusgs_block_cells, n_cells))
                      : std::max<index_t>(n_cells, 1);
  s.line_aspect = config.lusgs_line_aspect;
  s.op = config.lusgs_operator;
  return s;
}

LuSgs::LuSgs(const solver::FvMesh& mesh, solver::Gas gas, LuSgsSettings settings)
    : mesh_(mesh), gas_(gas), settings_(settings) {
  if (settings_.sweeps < 1) throw InputError("implicit: LU-SGS sweeps must be >= 1, got " + std::to_string(settings_.sweeps));
  if (!(settings_.dissipation >= 1.0))
    throw InputError("implicit: LU-SGS dissipation factor must be >= 1, got " + std::to_string(settings_.dissipation));
  if (settings_.block_cells < 1) throw InputError("implicit: LU-SGS block size must be >= 1");
  const bool cu = settings_.op == LuSgsOperator::central_upwind;
  if (cu && settings_.line_aspect != 0.0)
    throw InputError("implicit: the line-implicit LU-SGS sweeps (lusgs_line_aspect > 0) are the Rusanov split's: "
                     "set implicit.lusgs_operator = \"rusanov\" with them, or lusgs_line_aspect = 0");
  const std::size_t n = sz(mesh_.n_cells);
  q_.assign(n * n_rec, 0.0);
  phi_s_.assign(sz(mesh_.n_faces), 0.0);
  lambda_.assign(sz(mesh_.n_faces), 0.0);
  wave_sum_.assign(n, 0.0);
  diag_.assign(n, 0.0);
  x_.assign(n * 5, 0.0);
  b_.assign(n * 5, 0.0);
  if (cu) {
    a_plus_.assign(sz(mesh_.n_interior_faces), 0.0), a_minus_.assign(sz(mesh_.n_interior_faces), 0.0);
    cell_sum_.assign(n * 5, 0.0);
  }
  if (settings_.line_aspect != 0.0)
    lines_ = std::make_unique<detail::LineSweeps>(mesh_, find_cell_lines(mesh_, settings_.line_aspect),
                                                  settings_.block_cells);
  else  // the point sweep's buffers (the line sweeps keep their own, in line order)
    x_old_.assign(n * 5, 0.0), part_.assign(n * 5, 0.0);
}

LuSgs::~LuSgs() = default;
LuSgs::LuSgs(LuSgs&&) noexcept = default;

const CellLines& LuSgs::lines() const {
  static const CellLines none;
  return lines_ ? lines_->lines() : none;
}

std::size_t LuSgs::memory_bytes() const {
  return (q_.capacity() + phi_s_.capacity() + lambda_.capacity() + wave_sum_.capacity() + diag_.capacity() +
          x_.capacity() + x_old_.capacity() + part_.capacity() + b_.capacity() + factored_inv_dtau_.capacity() +
          a_plus_.capacity() + a_minus_.capacity() + cell_sum_.capacity()) *
             sizeof(double) +
         (lines_ ? lines_->memory_bytes() : 0);
}

void LuSgs::linearise(const solver::State& u, const solver::RigidFrame& frame) {
  if (u.size() != mesh_.n_cells)
    throw InputError("implicit: state has " + std::to_string(u.size()) + " cells, mesh " + std::to_string(mesh_.n_cells));
  r_ = frame.R;
  factored_ = false;
  const Eigen::Matrix3d rt = frame.R.transpose();
  const double gm1 = gas_.gamma - 1.0;
  // 1. Body-axis primitive record per cell.
  solver::parallel_for(mesh_.n_cells, [&](index_t c) {
    const std::size_t i = sz(c);
    const double rho = u.rho[i], inv = 1.0 / rho;
    const Eigen::Vector3d m = rt * Eigen::Vector3d(u.mx[i], u.my[i], u.mz[i]);
    const double p = gm1 * (u.energy[i] - 0.5 * m.squaredNorm() * inv);
    double* q = &q_[i * n_rec];
    q[0] = rho, q[1] = m.x() * inv, q[2] = m.y() * inv, q[3] = m.z() * inv, q[4] = u.energy[i] + p;
    q[5] = std::sqrt(std::max(gas_.gamma * p * inv, 0.0));
  });
  // 2. Grid volume flux φ_s = v_o·S + ω·G (exact rigid motion) and λ_f|S_f| per face.
  const bool moving = frame.moving();
  const Eigen::Vector3d vo = frame.origin_velocity_body();
  const Eigen::Vector3d om = frame.omega_body;
  const index_t ni = mesh_.n_interior_faces;
  solver::parallel_for(mesh_.n_faces, [&](index_t fi) {
    const std::size_t f = sz(fi);
    const double sx = mesh_.sx[f], sy = mesh_.sy[f], s_z = mesh_.sz[f];
    const double mag = std::sqrt(sx * sx + sy * sy + s_z * s_z);
    const double phi = moving ? vo.x() * sx + vo.y() * sy + vo.z() * s_z + om.x() * mesh_.gx[f] +
                                    om.y() * mesh_.gy[f] + om.z() * mesh_.gz[f]
                              : 0.0;
    phi_s_[f] = phi;
    double lam = spectral_radius(&q_[sz(mesh_.owner[f]) * n_rec], sx, sy, s_z, mag, phi);
    if (fi < ni) lam = std::max(lam, spectral_radius(&q_[sz(mesh_.neighbour[f]) * n_rec], sx, sy, s_z, mag, phi));
    lambda_[f] = lam;
  });
  // 3. Σ_f λ_f|S_f| per cell (gather, no atomics).
  solver::parallel_for(mesh_.n_cells, [&](index_t c) {
    double s = 0.0;
    for (index_t e = mesh_.cell_face_offsets[sz(c)]; e < mesh_.cell_face_offsets[sz(c) + 1]; ++e) {
      s += lambda_[sz(solver::FvMesh::face_of(mesh_.cell_faces[sz(e)]))];
    }
    wave_sum_[sz(c)] = s;
  });
  // 4. Central-upwind operator: the KNP wave speeds a± of each interior face (Eq. 2.8, the
  // residual's solver::knp_weights on the two cells' states, S from owner to neighbour), then
  // per cell, with S_f out of the cell,
  // Σ_f [α A_i(S_f) − ω I] = A_i(S̃, φ̃) + σI, S̃ = Σ α S_f, φ̃ = Σ α φ_s,f, σ = −Σ ω (A is
  // linear in S and φ_s); a boundary face contributes ½[A_i(S_f) + λ_f I], the Rusanov
  // split's with a ghost increment of zero.
  if (settings_.op == LuSgsOperator::central_upwind) {
    solver::parallel_for(ni, [&](index_t fi) {
      const std::size_t f = sz(fi);
      const double sx = mesh_.sx[f], sy = mesh_.sy[f], s_z = mesh_.sz[f];
      const double mag = std::sqrt(sx * sx + sy * sy + s_z * s_z);
      const double* qo = &q_[sz(mesh_.owner[f]) * n_rec];
      const double* qn = &q_[sz(mesh_.neighbour[f]) * n_rec];
      const solver::KnpWeights k =
          solver::knp_weights(qo[1] * sx + qo[2] * sy + qo[3] * s_z - phi_s_[f], qo[5] * mag,
                              qn[1] * sx + qn[2] * sy + qn[3] * s_z - phi_s_[f], qn[5] * mag);
      a_plus_[f] = k.a_plus, a_minus_[f] = k.a_minus;
    });
    solver::parallel_for(mesh_.n_cells, [&](index_t c) {
      double sum[5] = {0, 0, 0, 0, 0};  // S̃, φ̃, σ
      for (index_t e = mesh_.cell_face_offsets[sz(c)]; e < mesh_.cell_face_offsets[sz(c) + 1]; ++e) {
        const index_t ef = mesh_.cell_faces[sz(e)];
        const index_t fi = solver::FvMesh::face_of(ef);
        const std::size_t f = sz(fi);
        const double sgn = ef >= 0 ? 1.0 : -1.0;  // S out of cell c
        double alpha = 0.5, omega = -0.5 * lambda_[f];
        if (fi < ni) {
          const double ap = sgn > 0 ? a_plus_[f] : -a_minus_[f], am = sgn > 0 ? a_minus_[f] : -a_plus_[f];
          alpha = ap / (ap - am), omega = ap * am / (ap - am);
        }
        const double as = sgn * alpha;
        sum[0] += as * mesh_.sx[f], sum[1] += as * mesh_.sy[f], sum[2] += as * mesh_.sz[f];
        sum[3] += as * phi_s_[f], sum[4] -= omega;
      }
      std::copy(sum, sum + 5, &cell_sum_[sz(c) * 5]);
    });
  }
  if (lines_) lines_->linearise(q_, phi_s_, lambda_, settings_.dissipation, gm1);
}

void LuSgs::split_over(const solver::Processes& processes) {
  if (!processes) return;
  if (lines_) throw InputError("implicit: line-implicit LU-SGS sweeps (lusgs_line_aspect > 0) do not run over several "
                               "processes yet: set lusgs_line_aspect = 0, or run without mpirun");
  exchange_ = processes.exchange_values;
  own_ = processes.own;
}

// One half-sweep over the cells of block `block`: forward (ascending, computes the lower
// triangle's terms, reuses the upper ones of the last backward half-sweep) or backward.
// Neighbours in other blocks contribute with their increments at the start of the
// half-sweep (x_old_), which is zero in the first forward half-sweep.
void LuSgs::half_sweep(index_t block, bool forward, bool first) {
  const index_t bs = settings_.block_cells;
  const index_t begin = block * bs, end = std::min(mesh_.n_cells, begin + bs);
  const index_t ni = mesh_.n_interior_faces;
  const double gm1 = gas_.gamma - 1.0;
  const double beta = settings_.dissipation;
  const index_t* off = mesh_.cell_face_offsets.data();
  const index_t* cf = mesh_.cell_faces.data();
  const index_t n = end - begin;
  const char* own = own_ ? own_->data() : nullptr;  // split: halo cells are another process's
  const bool cu = settings_.op == LuSgsOperator::central_upwind;
  for (index_t k = 0; k < n; ++k) {
    const index_t i = forward ? begin + k : end - 1 - k;
    if (own && !own[i]) continue;
    double tri[5] = {0, 0, 0, 0, 0}, cross[5] = {0, 0, 0, 0, 0}, o[5];
    for (index_t e = off[i]; e < off[i + 1]; ++e) {
      const index_t ef = cf[e];
      const index_t f = solver::FvMesh::face_of(ef);
      if (f >= ni) continue;  // boundary face: ghost increment zero
      const index_t j = mesh_.cell_across(ef);
      const bool in_block = j >= begin && j < end && (!own || own[j]);
      const bool lower = j < i;
      double* acc;
      const double* d;
      if (in_block) {
        if (lower != forward) continue;  // the other triangle: from part_
        acc = tri;
        d = &x_[sz(j) * 5];
      } else {
        if (first && forward) continue;  // x_old_ = 0
        acc = cross;
        d = &x_old_[sz(j) * 5];
      }
      const double sgn = ef >= 0 ? 1.0 : -1.0;  // S_ij out of cell i
      const double sx = sgn * mesh_.sx[sz(f)], sy = sgn * mesh_.sy[sz(f)], s_z = sgn * mesh_.sz[sz(f)];
      const double phi = sgn * phi_s_[sz(f)];
      if (cu) {  // [(1 − α) A_j + ω I] d, a± seen from cell i
        const double ap = sgn > 0 ? a_plus_[sz(f)] : -a_minus_[sz(f)], am = sgn > 0 ? a_minus_[sz(f)] : -a_plus_[sz(f)];
        const double w = 1.0 / (ap - am), one_minus_alpha = -am * w, omega = ap * am * w;
        off_diagonal(&q_[sz(j) * n_rec], sx, sy, s_z, phi, 0.0, d, gm1, o);
        for (int v = 0; v < 5; ++v) acc[v] += 2.0 * one_minus_alpha * o[v] + omega * d[v];
      } else {
        off_diagonal(&q_[sz(j) * n_rec], sx, sy, s_z, phi, beta * lambda_[sz(f)], d, gm1, o);
        for (int v = 0; v < 5; ++v) acc[v] += o[v];
      }
    }
    const std::size_t ii = sz(i) * 5;
    double rhs[5];
    for (int v = 0; v < 5; ++v) {
      const double other = (first && forward) ? 0.0 : part_[ii + sz(v)];
      rhs[v] = b_[ii + sz(v)] - tri[v] - other - cross[v];
      part_[ii + sz(v)] = tri[v];
    }
    if (cu) {  // D_i = A_i(S̃, φ̃) + μ_i I, μ_i = V(1/Δτ + a) + σ in diag_
      const double* cs = &cell_sum_[sz(i) * 5];
      shifted_jacobian_solve(&q_[sz(i) * n_rec], cs[0], cs[1], cs[2], cs[3], diag_[sz(i)], rhs, gm1, &x_[ii]);
    } else {
      const double inv_d = 1.0 / diag_[sz(i)];
      for (int v = 0; v < 5; ++v) x_[ii + sz(v)] = rhs[v] * inv_d;
    }
  }
}

void LuSgs::solve(const solver::State& r, std::span<const double> inv_dtau, double a, solver::State& du) {
  const index_t n = mesh_.n_cells;
  if (r.size() != n || inv_dtau.size() != sz(n))
    throw InputError("implicit: LU-SGS right-hand side or time steps do not match the mesh");
  if (du.size() != n) du.resize(n);
  const Eigen::Matrix3d rt = r_.transpose();
  const double half_beta = 0.5 * settings_.dissipation;
  // 1. b = V r in body axes, D = V(1/Δτ + a) + ½βΣλ|S|.
  solver::parallel_for(n, [&](index_t c) {
    const std::size_t i = sz(c);
    const double v = mesh_.volume[i];
    const Eigen::Vector3d m = rt * Eigen::Vector3d(r.mx[i], r.my[i], r.mz[i]);
    double* b = &b_[i * 5];
    b[0] = v * r.rho[i], b[1] = v * m.x(), b[2] = v * m.y(), b[3] = v * m.z(), b[4] = v * r.energy[i];
    // Rusanov: the scalar diagonal; central-upwind: the shift μ of its diagonal block.
    diag_[i] = v * (inv_dtau[i] + a) + (cell_sum_.empty() ? half_beta * wave_sum_[i] : cell_sum_[i * 5 + 4]);
  });
  // 2. Symmetric Gauss–Seidel sweeps, blocks concurrently.
  if (lines_) {
    // The factors depend on D: made again only when the linearisation, 1/Δτ or a changed
    // (Newton–Krylov applies the preconditioner many times with the same ones).
    if (!factored_ || a != factored_a_ || !std::equal(inv_dtau.begin(), inv_dtau.end(), factored_inv_dtau_.begin())) {
      lines_->factor(diag_);
      factored_inv_dtau_.assign(inv_dtau.begin(), inv_dtau.end());
      factored_a_ = a, factored_ = true;
    }
    lines_->solve(b_, settings_.sweeps, x_);
  } else {
    const index_t bs = settings_.block_cells;
    const index_t n_blocks = (n + bs - 1) / bs;
    const bool several = n_blocks > 1 || exchange_;
    for (int s = 0; s < settings_.sweeps; ++s) {
      for (const bool forward : {true, false}) {
        const bool first = s == 0 && forward;
        if (several && !first) {
          std::copy(x_.begin(), x_.end(), x_old_.begin());
          if (exchange_) exchange_(x_old_, 5);  // the halo's: their owners' at this point
        }
        parallel_tasks(n_blocks, [&](index_t b) { half_sweep(b, forward, first); });
      }
    }
    if (exchange_) exchange_(x_, 5);  // the halo's final increments: their owners'
  }
  // 3. Back to inertial axes.
  solver::parallel_for(n, [&](index_t c) {
    const std::size_t i = sz(c);
    const double* x = &x_[i * 5];
    const Eigen::Vector3d m = r_ * Eigen::Vector3d(x[1], x[2], x[3]);
    du.rho[i] = x[0], du.mx[i] = m.x(), du.my[i] = m.y(), du.mz[i] = m.z(), du.energy[i] = x[4];
  });
}

}  // namespace dynstab::implicit
