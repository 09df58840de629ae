// Lines of strongly coupled cells (dynstab/implicit/cell_lines.hpp).
#include "dynstab/implicit/cell_lines.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "dynstab/errors.hpp"

namespace dynstab::implicit {

namespace {

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
using solver::FvMesh;

struct LineBuilder {
  const solver::FvMesh& m;
  double ratio;
  std::vector<double> area;      // [n_faces] |S_f|
  std::vector<double> smallest;  // [n_cells] the cell's smallest face area
  std::vector<char> taken;       // [n_cells]

  Eigen::Vector3d centroid(index_t c) const { return {m.cx[sz(c)], m.cy[sz(c)], m.cz[sz(c)]}; }

  // The free neighbour of `cur` across its strongest face that is strong for both cells;
  // with a direction of travel, only faces whose step keeps within 60° of it. −1 if none.
  index_t next(index_t cur, const Eigen::Vector3d* travel) const {
    index_t best = -1;
    double best_area = 0.0;
    for (index_t e = m.cell_face_offsets[sz(cur)]; e < m.cell_face_offsets[sz(cur) + 1]; ++e) {
      const index_t entry = m.cell_faces[sz(e)];
      const index_t f = FvMesh::face_of(entry);
      if (f >= m.n_interior_faces) continue;
      const index_t j = m.cell_across(entry);
      const double a = area[sz(f)];
      if (taken[sz(j)] || a < ratio * smallest[sz(cur)] || a < ratio * smallest[sz(j)] || a <= best_area) continue;
      if (travel && (centroid(j) - centroid(cur)).normalized().dot(*travel) < 0.5) continue;
      best = j, best_area = a;
    }
    return best;
  }

  // Grows a line from `start` (taken) while a next cell exists; returns the cells after start.
  std::vector<index_t> grow(index_t start, const Eigen::Vector3d* first_travel) {
    std::vector<index_t> out;
    index_t cur = start;
    Eigen::Vector3d travel;
    const Eigen::Vector3d* dir = first_travel;
    for (index_t j; (j = next(cur, dir)) >= 0; cur = j) {
      taken[sz(j)] = 1;
      out.push_back(j);
      travel = (centroid(j) - centroid(cur)).normalized();
      dir = &travel;
    }
    return out;
  }
};

}  // namespace

index_t CellLines::cells_in_lines() const {
  index_t n = 0;
  for (index_t l = 0; l < n_lines(); ++l) {
    const index_t len = offsets[sz(l) + 1] - offsets[sz(l)];
    if (len > 1) n += len;
  }
  return n;
}

CellLines find_cell_lines(const solver::FvMesh& m, double min_ratio) {
  if (!(min_ratio > 1.0)) throw InputError("implicit: line-implicit aspect ratio must be > 1, got " + std::to_string(min_ratio));
  const std::size_t n = sz(m.n_cells);
  LineBuilder b{m, min_ratio, std::vector<double>(sz(m.n_faces)), std::vector<double>(n), std::vector<char>(n, 0)};
  for (index_t f = 0; f < m.n_faces; ++f)
    b.area[sz(f)] = std::sqrt(m.sx[sz(f)] * m.sx[sz(f)] + m.sy[sz(f)] * m.sy[sz(f)] + m.sz[sz(f)] * m.sz[sz(f)]);
  std::vector<double> aspect(n);
  for (index_t c = 0; c < m.n_cells; ++c) {
    double lo = INFINITY, hi = 0.0;
    for (index_t e = m.cell_face_offsets[sz(c)]; e < m.cell_face_offsets[sz(c) + 1]; ++e) {
      const index_t f = FvMesh::face_of(m.cell_faces[sz(e)]);
      lo = std::min(lo, b.area[sz(f)]);
      if (f < m.n_interior_faces) hi = std::max(hi, b.area[sz(f)]);
    }
    b.smallest[sz(c)] = lo;
    aspect[sz(c)] = hi / lo;
  }
  // Most anisotropic cells first (ties by index: deterministic).
  std::vector<index_t> order(n);
  std::iota(order.begin(), order.end(), index_t{0});
  std::stable_sort(order.begin(), order.end(), [&](index_t a, index_t c) { return aspect[sz(a)] > aspect[sz(c)]; });

  std::vector<std::vector<index_t>> lines;
  for (const index_t s : order) {
    if (b.taken[sz(s)]) continue;
    b.taken[sz(s)] = 1;
    std::vector<index_t> ahead = aspect[sz(s)] >= min_ratio ? b.grow(s, nullptr) : std::vector<index_t>{};
    std::vector<index_t> behind;
    if (!ahead.empty()) {
      const Eigen::Vector3d back = (b.centroid(s) - b.centroid(ahead.front())).normalized();
      behind = b.grow(s, &back);
    }
    std::vector<index_t> line(behind.rbegin(), behind.rend());
    line.push_back(s);
    line.insert(line.end(), ahead.begin(), ahead.end());
    lines.push_back(std::move(line));
  }
  std::vector<index_t> first(lines.size());
  for (std::size_t l = 0; l < lines.size(); ++l) first[l] = *std::min_element(lines[l].begin(), lines[l].end());
  std::vector<std::size_t> by_first(lines.size());
  std::iota(by_first.begin(), by_first.end(), std::size_t{0});
  std::sort(by_first.begin(), by_first.end(), [&](std::size_t a, std::size_t c) { return first[a] < first[c]; });

  CellLines out;
  out.offsets.reserve(lines.size() + 1);
  out.offsets.push_back(0);
  out.cells.reserve(n);
  out.link_to_previous.reserve(n);
  for (const std::size_t l : by_first) {
    const std::vector<index_t>& line = lines[l];
    for (std::size_t k = 0; k < line.size(); ++k) {
      index_t link = CellLines::no_link;
      if (k > 0) {
        const index_t c = line[k];
        for (index_t e = m.cell_face_offsets[sz(c)]; e < m.cell_face_offsets[sz(c) + 1]; ++e) {
          const index_t entry = m.cell_faces[sz(e)];
          if (FvMesh::face_of(entry) < m.n_interior_faces && m.cell_across(entry) == line[k - 1]) link = entry;
        }
      }
      out.cells.push_back(line[k]);
      out.link_to_previous.push_back(link);
    }
    out.offsets.push_back(static_cast<index_t>(out.cells.size()));
    out.longest = std::max(out.longest, static_cast<index_t>(line.size()));
  }
  return out;
}

}  // namespace dynstab::implicit
