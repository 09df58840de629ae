// Line-implicit sweeps of the first-order operator (line_sweeps.hpp).
#include "line_sweeps.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "dynstab/errors.hpp"
#include "parallel_tasks.hpp"
#include "operator_blocks.hpp"

namespace dynstab::implicit::detail {

namespace {

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }

using Block5 = Eigen::Matrix<double, 5, 5, Eigen::RowMajor>;
using Vector5 = Eigen::Matrix<double, 5, 1>;

// out = ½[A(q; S) − βλ] d for the face geometry g = (S, φ_s, βλ|S|) seen from the cell.
inline void apply(const double* q, const double* g, const double* d, double gm1, double* out) {
  off_diagonal(q, g[0], g[1], g[2], g[3], g[4], d, gm1, out);
}

// The same face seen from the other cell: S and φ_s change sign.
inline void reverse(const double* g, double* out) {
  out[0] = -g[0], out[1] = -g[1], out[2] = -g[2], out[3] = -g[3], out[4] = g[4];
}

inline Block5 block_of(const double* q, const double* g, double gm1) {
  Block5 m;
  double unit[5], col[5];
  for (int k = 0; k < 5; ++k) {
    std::fill(unit, unit + 5, 0.0);
    unit[k] = 1.0;
    apply(q, g, unit, gm1, col);
    for (int v = 0; v < 5; ++v) m(v, k) = col[v];
  }
  return m;
}

}  // namespace

LineSweeps::LineSweeps(const solver::FvMesh& mesh, CellLines lines, index_t block_cells)
    : mesh_(mesh), lines_(std::move(lines)) {
  const std::size_t n = sz(mesh_.n_cells);
  if (lines_.cells.size() != n) throw InputError("implicit: the lines do not cover the mesh's cells");
  pos_of_cell_.assign(n, -1);
  for (std::size_t p = 0; p < n; ++p) pos_of_cell_[sz(lines_.cells[p])] = static_cast<index_t>(p);
  block_line_begin_ = {0};
  index_t in_block = 0;
  for (index_t l = 0; l < lines_.n_lines(); ++l) {
    if (in_block >= block_cells) block_line_begin_.push_back(l), in_block = 0;
    in_block += lines_.offsets[sz(l) + 1] - lines_.offsets[sz(l)];
  }
  block_line_begin_.push_back(lines_.n_lines());
  // The couplings off the line: every interior face of the cell but those to the previous
  // and the next cell along it.
  coupling_offsets_.assign(n + 1, 0);
  for (index_t l = 0; l < lines_.n_lines(); ++l) {
    const index_t begin = lines_.offsets[sz(l)], end = lines_.offsets[sz(l) + 1];
    for (index_t p = begin; p < end; ++p) {
      const index_t c = lines_.cells[sz(p)];
      for (index_t e = mesh_.cell_face_offsets[sz(c)]; e < mesh_.cell_face_offsets[sz(c) + 1]; ++e) {
        const index_t entry = mesh_.cell_faces[sz(e)];
        const index_t f = solver::FvMesh::face_of(entry);
        if (f >= mesh_.n_interior_faces) continue;
        const index_t pj = pos_of_cell_[sz(mesh_.cell_across(entry))];
        if ((p > begin && pj == p - 1) || (p + 1 < end && pj == p + 1)) continue;
        coupling_pos_.push_back(pj);
        coupling_entry_.push_back(entry);
      }
      coupling_offsets_[sz(p) + 1] = static_cast<index_t>(coupling_pos_.size());
    }
  }
  q_.assign(n * 6, 0.0);
  prev_geo_.assign(n * 5, 0.0);
  coupling_geo_.assign(coupling_pos_.size() * 5, 0.0);
  diag_.assign(n, 0.0);
  ginv_.assign(n * 25, 0.0);
  b_.assign(n * 5, 0.0);
  x_.assign(n * 5, 0.0);
  x_old_.assign(n * 5, 0.0);
  part_.assign(n * 5, 0.0);
}

std::size_t LineSweeps::memory_bytes() const {
  return (q_.capacity() + prev_geo_.capacity() + coupling_geo_.capacity() + diag_.capacity() + ginv_.capacity() +
          b_.capacity() + x_.capacity() + x_old_.capacity() + part_.capacity()) *
             sizeof(double) +
         (lines_.offsets.capacity() + lines_.cells.capacity() + lines_.link_to_previous.capacity() +
          pos_of_cell_.capacity() + block_line_begin_.capacity() + coupling_offsets_.capacity() +
          coupling_pos_.capacity() + coupling_entry_.capacity()) *
             sizeof(index_t);
}

void LineSweeps::linearise(std::span<const double> q, std::span<const double> phi_s, std::span<const double> lambda,
                           double beta, double gm1) {
  gm1_ = gm1;
  auto geometry = [&](index_t entry, double* g) {
    const index_t f = solver::FvMesh::face_of(entry);
    const double sgn = entry >= 0 ? 1.0 : -1.0;
    g[0] = sgn * mesh_.sx[sz(f)], g[1] = sgn * mesh_.sy[sz(f)], g[2] = sgn * mesh_.sz[sz(f)];
    g[3] = sgn * phi_s[sz(f)], g[4] = beta * lambda[sz(f)];
  };
  solver::parallel_for(mesh_.n_cells, [&](index_t p) {
    const std::size_t c = sz(lines_.cells[sz(p)]);
    std::copy_n(&q[c * 6], 6, &q_[sz(p) * 6]);
    const index_t link = lines_.link_to_previous[sz(p)];
    if (link != CellLines::no_link) geometry(link, &prev_geo_[sz(p) * 5]);
    for (index_t e = coupling_offsets_[sz(p)]; e < coupling_offsets_[sz(p) + 1]; ++e)
      geometry(coupling_entry_[sz(e)], &coupling_geo_[sz(e) * 5]);
  });
}

void LineSweeps::factor(std::span<const double> diag) {
  solver::parallel_for(mesh_.n_cells, [&](index_t p) { diag_[sz(p)] = diag[sz(lines_.cells[sz(p)])]; });
  solver::parallel_for(lines_.n_lines(), [&](index_t l) {
    const index_t begin = lines_.offsets[sz(l)], end = lines_.offsets[sz(l) + 1];
    Block5 ginv_prev;
    for (index_t p = begin; p < end; ++p) {
      Block5 g = diag_[sz(p)] * Block5::Identity();
      if (p > begin) {
        double towards_p[5];
        reverse(&prev_geo_[sz(p) * 5], towards_p);  // the face seen from p − 1
        g -= block_of(&q_[sz(p - 1) * 6], &prev_geo_[sz(p) * 5], gm1_) * ginv_prev *
             block_of(&q_[sz(p) * 6], towards_p, gm1_);
      }
      ginv_prev = g.inverse();
      Eigen::Map<Block5> stored(&ginv_[sz(p) * 25]);
      stored = ginv_prev;
    }
  });
}

// One half-sweep over the lines of `block`, forward (ascending) or backward. As in the point
// sweep, the couplings to the lines before (after) this one in the block are computed in a
// forward (backward) half-sweep and kept in part_, whose other half the last half-sweep
// left: those lines have not moved since. Neighbours in other blocks give their increments
// at the start of the half-sweep (x_old_); y is kept apart from x_, so that a coupling
// within a line that is not between neighbours along it (a line closing on itself) uses
// the last sweep's x_. `first`: x_ is zero (the first forward half-sweep of a solve).
void LineSweeps::half_sweep(index_t block, bool forward, bool first) {
  const index_t lb = block_line_begin_[sz(block)], le = block_line_begin_[sz(block) + 1];
  const index_t pos_begin = lines_.offsets[sz(lb)], pos_end = lines_.offsets[sz(le)];
  std::vector<double> y(sz(lines_.longest) * 5);
  double o[5];
  for (index_t k = 0; k < le - lb; ++k) {
    const index_t l = forward ? lb + k : le - 1 - k;
    const index_t begin = lines_.offsets[sz(l)], end = lines_.offsets[sz(l) + 1];
    for (index_t p = begin; p < end; ++p) {
      Vector5 rhs = Eigen::Map<const Vector5>(&b_[sz(p) * 5]);
      Vector5 own = Vector5::Zero();
      for (index_t e = coupling_offsets_[sz(p)]; e < coupling_offsets_[sz(p) + 1]; ++e) {
        const index_t pj = coupling_pos_[sz(e)];
        const bool in_block = pj >= pos_begin && pj < pos_end;
        const bool this_side = in_block && (forward ? pj < begin : pj >= end);
        const bool other_side = in_block && (forward ? pj >= end : pj < begin);
        if (other_side || (first && !this_side)) continue;  // in part_, or zero
        apply(&q_[sz(pj) * 6], &coupling_geo_[sz(e) * 5], in_block ? &x_[sz(pj) * 5] : &x_old_[sz(pj) * 5], gm1_, o);
        if (this_side) own += Eigen::Map<const Vector5>(o);
        else rhs -= Eigen::Map<const Vector5>(o);  // another block, or this line
      }
      rhs -= own;
      Eigen::Map<Vector5> part(&part_[sz(p) * 5]);
      if (!first) rhs -= part;
      part = own;
      if (p > begin) {
        apply(&q_[sz(p - 1) * 6], &prev_geo_[sz(p) * 5], &y[sz(p - 1 - begin) * 5], gm1_, o);
        rhs -= Eigen::Map<const Vector5>(o);
      }
      Eigen::Map<Vector5> yp(&y[sz(p - begin) * 5]);
      yp = Eigen::Map<const Block5>(&ginv_[sz(p) * 25]) * rhs;
    }
    std::copy_n(&y[sz(end - 1 - begin) * 5], 5, &x_[sz(end - 1) * 5]);
    for (index_t p = end - 2; p >= begin; --p) {
      double towards_next[5];
      reverse(&prev_geo_[sz(p + 1) * 5], towards_next);
      apply(&q_[sz(p + 1) * 6], towards_next, &x_[sz(p + 1) * 5], gm1_, o);
      Eigen::Map<Vector5> xp(&x_[sz(p) * 5]);
      xp = Eigen::Map<const Vector5>(&y[sz(p - begin) * 5]) -
           Eigen::Map<const Block5>(&ginv_[sz(p) * 25]) * Eigen::Map<const Vector5>(o);
    }
  }
}

void LineSweeps::solve(std::span<const double> b, int sweeps, std::span<double> x) {
  const index_t n = mesh_.n_cells;
  solver::parallel_for(n, [&](index_t p) { std::copy_n(&b[sz(lines_.cells[sz(p)]) * 5], 5, &b_[sz(p) * 5]); });
  const index_t n_blocks = static_cast<index_t>(block_line_begin_.size()) - 1;
  for (int s = 0; s < sweeps; ++s) {
    for (const bool forward : {true, false}) {
      const bool first = s == 0 && forward;
      if (n_blocks > 1 && !first) std::copy(x_.begin(), x_.end(), x_old_.begin());
      parallel_tasks(n_blocks, [&](index_t blk) { half_sweep(blk, forward, first); });
    }
  }
  solver::parallel_for(n, [&](index_t p) { std::copy_n(&x_[sz(p) * 5], 5, &x[sz(lines_.cells[sz(p)]) * 5]); });
}

}  // namespace dynstab::implicit::detail
