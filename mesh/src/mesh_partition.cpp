// The cell graph and its METIS partition (see mesh_partition.hpp).
#include "dynstab/mesh_partition.hpp"

#include <metis.h>

#include <algorithm>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"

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

std::vector<index_t> halo_cells(const CellGraph& graph, std::span<const index_t> part, index_t part_id, int layers,
                                std::vector<index_t>* layer_end) {
  const index_t n = graph.n_cells();
  if (static_cast<index_t>(part.size()) != n)
    throw InputError("mesh part: " + std::to_string(part.size()) + " part numbers for a graph of " + std::to_string(n) +
                     " cells");
  if (layers < 0) throw InputError("mesh part: halo_layers must be >= 0, got " + std::to_string(layers));
  std::vector<char> held(static_cast<std::size_t>(n), 0);
  std::vector<index_t> last;  // the cells of the last layer (first: the part's own)
  for (index_t c = 0; c < n; ++c)
    if (part[static_cast<std::size_t>(c)] == part_id) held[static_cast<std::size_t>(c)] = 1, last.push_back(c);
  if (last.empty()) throw InputError("mesh part: no cell is in part " + std::to_string(part_id));
  std::vector<index_t> out;
  if (layer_end) layer_end->assign(1, static_cast<index_t>(last.size()));
  for (int k = 1; k <= layers; ++k) {
    std::vector<index_t> next;  // the neighbours of the last layer not held yet, ascending
    for (index_t c : last)
      for (index_t e = graph.offsets[static_cast<std::size_t>(c)]; e < graph.offsets[static_cast<std::size_t>(c) + 1]; ++e) {
        const index_t d = graph.neighbours[static_cast<std::size_t>(e)];
        if (!held[static_cast<std::size_t>(d)]) next.push_back(d);
      }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    for (index_t d : next) held[static_cast<std::size_t>(d)] = 1;
    out.insert(out.end(), next.begin(), next.end());
    if (layer_end) layer_end->push_back(layer_end->front() + static_cast<index_t>(out.size()));
    last = std::move(next);
  }
  return out;
}

MeshPart extract_part(const UnstructuredMesh& mesh, const MeshFaces& faces, const CellGraph& graph,
                      std::span<const index_t> part, index_t part_id, int halo_layers) {
  const index_t n = mesh.n_cells();
  if (graph.n_cells() != n)
    throw InputError("mesh part: a graph of " + std::to_string(graph.n_cells()) + " cells for a mesh of " +
                     std::to_string(n));
  constexpr index_t none = -1;
  MeshPart out;
  const std::vector<index_t> halo = halo_cells(graph, part, part_id, halo_layers, &out.layer_end);
  for (index_t c = 0; c < n; ++c)
    if (part[static_cast<std::size_t>(c)] == part_id) out.global_cell.push_back(c);
  out.own_cells = static_cast<index_t>(out.global_cell.size());
  out.global_cell.insert(out.global_cell.end(), halo.begin(), halo.end());
  std::vector<index_t> local(static_cast<std::size_t>(n), none);  // whole-mesh cell -> part cell
  for (std::size_t i = 0; i < out.global_cell.size(); ++i) local[static_cast<std::size_t>(out.global_cell[i])] = static_cast<index_t>(i);

  // Nodes: those the held cells use, in the whole mesh's order.
  std::vector<index_t> node_local(static_cast<std::size_t>(mesh.n_nodes()), none);
  for (index_t c : out.global_cell)
    for (index_t i = mesh.cell_offsets[static_cast<std::size_t>(c)]; i < mesh.cell_offsets[static_cast<std::size_t>(c) + 1]; ++i)
      node_local[static_cast<std::size_t>(mesh.cell_nodes[static_cast<std::size_t>(i)])] = 0;
  UnstructuredMesh& m = out.mesh;
  for (index_t v = 0; v < mesh.n_nodes(); ++v) {
    if (node_local[static_cast<std::size_t>(v)] == none) continue;
    node_local[static_cast<std::size_t>(v)] = m.n_nodes();
    m.x.push_back(mesh.x[static_cast<std::size_t>(v)]);
    m.y.push_back(mesh.y[static_cast<std::size_t>(v)]);
    m.z.push_back(mesh.z[static_cast<std::size_t>(v)]);
  }
  for (index_t c : out.global_cell) {
    for (index_t i = mesh.cell_offsets[static_cast<std::size_t>(c)]; i < mesh.cell_offsets[static_cast<std::size_t>(c) + 1]; ++i)
      m.cell_nodes.push_back(node_local[static_cast<std::size_t>(mesh.cell_nodes[static_cast<std::size_t>(i)])]);
    m.cell_offsets.push_back(static_cast<index_t>(m.cell_nodes.size()));
  }
  auto add_face = [&](Patch& patch, index_t f, bool reversed) {
    const auto begin = faces.face_nodes.begin() + faces.face_offsets[static_cast<std::size_t>(f)];
    const auto end = faces.face_nodes.begin() + faces.face_offsets[static_cast<std::size_t>(f) + 1];
    std::vector<index_t> nodes(begin, end);
    if (reversed) std::reverse(nodes.begin(), nodes.end());
    for (index_t v : nodes) patch.face_nodes.push_back(node_local[static_cast<std::size_t>(v)]);
    patch.face_offsets.push_back(static_cast<index_t>(patch.face_nodes.size()));
  };

  // The whole mesh's patches, restricted to the held cells' faces (the part's own first).
  const index_t n_internal = faces.n_internal();
  for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
    Patch patch;
    patch.family = mesh.patches[p].family;
    patch.kind = mesh.patches[p].kind;
    const index_t first = n_internal + faces.patch_start[p], last = n_internal + faces.patch_start[p + 1];
    index_t own = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (index_t f = first; f < last; ++f) {
        const index_t c = local[static_cast<std::size_t>(faces.owner[static_cast<std::size_t>(f)])];
        if (c == none || (pass == 0) != (c < out.own_cells)) continue;
        add_face(patch, f, false);
        if (pass == 0) ++own;
      }
    out.own_patch_faces.push_back(own);
    m.patches.push_back(std::move(patch));
  }
  // Where the halo ends: internal faces with one side held, the normal out of the held cell.
  Patch cut;
  cut.family = std::string(family_partition);
  cut.kind = PatchKind::farfield;
  for (index_t f = 0; f < n_internal; ++f) {
    const bool owner_held = local[static_cast<std::size_t>(faces.owner[static_cast<std::size_t>(f)])] != none;
    const bool neighbour_held = local[static_cast<std::size_t>(faces.neighbour[static_cast<std::size_t>(f)])] != none;
    if (owner_held != neighbour_held) add_face(cut, f, neighbour_held);
  }
  if (cut.n_faces() > 0) m.patches.push_back(std::move(cut));
  return out;
}

}  // namespace dynstab::mesh
