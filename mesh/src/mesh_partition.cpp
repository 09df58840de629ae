// The cell graph and its METIS partition (see mesh_partition.hpp).
#include "dynstab/mesh_partition.hpp"

#include <metis.h>

#include <algorithm>
#include <string>

#include "dynstab/errors.hpp"

static_assert(sizeof(idx_t) == sizeof(dynstab::mesh::index_t),
              "METIS idx_t (IDXTYPEWIDTH) must match dynstab::mesh::index_t");

namespace dynstab::mesh {

CellGraph cell_graph(index_t n_cells, std::span<const index_t> owner, std::span<const index_t> neighbour) {
  if (n_cells < 0) throw InputError("cell graph: " + std::to_string(n_cells) + " cells");
  const std::size_t n_faces = neighbour.size();
  if (owner.size() < n_faces)
    throw InputError("cell graph: " + std::to_string(owner.size()) + " owners for " + std::to_string(n_faces) +
                     " internal faces");
  CellGraph g;
  g.offsets.assign(static_cast<std::size_t>(n_cells) + 1, 0);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const index_t a = owner[f], b = neighbour[f];
    if (a < 0 || a >= n_cells || b < 0 || b >= n_cells)
      throw CheckError("cell graph: internal face " + std::to_string(f) + " joins cells " + std::to_string(a) +
                       " and " + std::to_string(b) + ", outside 0.." + std::to_string(n_cells - 1));
    if (a == b) throw CheckError("cell graph: internal face " + std::to_string(f) + " joins cell " + std::to_string(a) + " to itself");
    ++g.offsets[static_cast<std::size_t>(a) + 1];
    ++g.offsets[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(n_cells); ++c) g.offsets[c + 1] += g.offsets[c];
  g.neighbours.resize(static_cast<std::size_t>(g.offsets.back()));
  std::vector<index_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const auto a = static_cast<std::size_t>(owner[f]), b = static_cast<std::size_t>(neighbour[f]);
    g.neighbours[static_cast<std::size_t>(fill[a]++)] = neighbour[f];
    g.neighbours[static_cast<std::size_t>(fill[b]++)] = owner[f];
  }
  // Ascending neighbours, each once (METIS takes no repeated edge).
  index_t kept = 0;
  for (std::size_t c = 0; c < static_cast<std::size_t>(n_cells); ++c) {
    const auto first = g.neighbours.begin() + g.offsets[c], last = g.neighbours.begin() + g.offsets[c + 1];
    std::sort(first, last);
    const auto end = std::unique(first, last);
    g.offsets[c] = kept;
    kept = static_cast<index_t>(std::copy(first, end, g.neighbours.begin() + kept) - g.neighbours.begin());
  }
  g.offsets.back() = kept;
  g.neighbours.resize(static_cast<std::size_t>(kept));
  return g;
}

std::vector<index_t> partition_cells(const CellGraph& graph, int n_parts) {
  const index_t n = graph.n_cells();
  if (n_parts < 1) throw InputError("partition: " + std::to_string(n_parts) + " parts; at least 1");
  if (n_parts > n)
    throw InputError("partition: " + std::to_string(n_parts) + " parts for " + std::to_string(n) +
                     " cells; at most one part per cell");
  std::vector<index_t> part(static_cast<std::size_t>(n), 0);
  if (n_parts == 1) return part;

  idx_t n_vertices = n, n_constraints = 1, parts = n_parts, edge_cut = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;           // the same parts on every run and machine
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_CONTIG] = 1;         // connected parts: no part split in two halos
  // METIS takes non-const arrays but does not change them.
  auto* xadj = const_cast<idx_t*>(graph.offsets.data());
  auto* adjncy = const_cast<idx_t*>(graph.neighbours.data());
  const int status = METIS_PartGraphKway(&n_vertices, &n_constraints, xadj, adjncy, nullptr, nullptr, nullptr, &parts,
                                         nullptr, nullptr, options, &edge_cut, part.data());
  if (status != METIS_OK)
    throw CheckError("partition: METIS_PartGraphKway into " + std::to_string(n_parts) + " parts failed (status " +
                     std::to_string(status) + ")");
  return part;
}

std::vector<PartExchange> part_exchanges(const CellGraph& graph, std::span<const index_t> part, int n_parts) {
  const index_t n = graph.n_cells();
  if (static_cast<index_t>(part.size()) != n)
    throw InputError("partition: " + std::to_string(part.size()) + " part numbers for " + std::to_string(n) + " cells");
  if (n_parts < 1) throw InputError("partition: " + std::to_string(n_parts) + " parts; at least 1");
  for (index_t c = 0; c < n; ++c)
    if (part[static_cast<std::size_t>(c)] < 0 || part[static_cast<std::size_t>(c)] >= n_parts)
      throw InputError("partition: cell " + std::to_string(c) + " is in part " +
                       std::to_string(part[static_cast<std::size_t>(c)]) + ", outside 0.." + std::to_string(n_parts - 1));

  std::vector<PartExchange> out(static_cast<std::size_t>(n_parts));
  // Halo cells and neighbour parts are counted once per part: the (part, cell) and
  // (part, part) pairs, sorted and made unique.
  std::vector<std::pair<index_t, index_t>> halo, links;
  for (index_t c = 0; c < n; ++c) {
    const index_t p = part[static_cast<std::size_t>(c)];
    ++out[static_cast<std::size_t>(p)].cells;
    for (index_t e = graph.offsets[static_cast<std::size_t>(c)]; e < graph.offsets[static_cast<std::size_t>(c) + 1]; ++e) {
      const index_t other = graph.neighbours[static_cast<std::size_t>(e)];
      const index_t q = part[static_cast<std::size_t>(other)];
      if (q == p) continue;
      ++out[static_cast<std::size_t>(p)].cut_faces;
      halo.emplace_back(p, other);
      links.emplace_back(p, q);
    }
  }
  for (auto* pairs : {&halo, &links}) {
    std::sort(pairs->begin(), pairs->end());
    pairs->erase(std::unique(pairs->begin(), pairs->end()), pairs->end());
  }
  for (const auto& [p, c] : halo) ++out[static_cast<std::size_t>(p)].halo_cells;
  for (const auto& [p, q] : links) ++out[static_cast<std::size_t>(p)].neighbour_parts;
  return out;
}

}  // namespace dynstab::mesh
