// Domain decomposition of a mesh's cells: the cell graph, its METIS k-way partition and what
// each part would exchange with the others.
//
// The graph has one vertex per cell and one edge per internal face (cells that share a
// face), unit weights: METIS then balances the cell count (the work of a residual, which is
// the same for every cell to a few per cent) and minimises the faces cut (the flux work done
// twice and the halo traffic). A part's halo is the one layer of cells of other parts across
// its cut faces: the cells whose state, limited gradient and limiter a second-order face
// reconstruction needs (paper Eqs. 2.6–2.10 need the cells on both sides of every face).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "dynstab/mesh.hpp"

namespace dynstab::mesh {

/// Cells adjacent through an internal face, in CSR form: the neighbours of cell c are
/// neighbours[offsets[c] .. offsets[c + 1]), ascending, each once (two cells that share more
/// than one face are one edge).
struct CellGraph {
  std::vector<index_t> offsets{0};
  std::vector<index_t> neighbours;
  index_t n_cells() const { return static_cast<index_t>(offsets.size()) - 1; }
  index_t n_edges() const { return static_cast<index_t>(neighbours.size()) / 2; }
};

/// The graph of `n_cells` cells from an owner/neighbour list of internal faces (MeshFaces or
/// FvMesh numbering). Throws CheckError naming the face when a face joins a cell to itself
/// or refers to a cell outside 0..n_cells − 1.
CellGraph cell_graph(index_t n_cells, std::span<const index_t> owner, std::span<const index_t> neighbour);

/// Part of every cell, in [0, n_parts): METIS 5 k-way (minimum edge cut, the default load
/// imbalance of 3 %, a fixed seed so that the same graph always gives the same parts). One
/// part is every cell in part 0. Throws InputError for n_parts < 1 or more parts than cells,
/// CheckError if METIS fails.
std::vector<index_t> partition_cells(const CellGraph& graph, int n_parts);

/// What one part holds and exchanges.
struct PartExchange {
  index_t cells = 0;            // cells of the part
  index_t halo_cells = 0;       // distinct cells of other parts that share a face with it
  index_t cut_faces = 0;        // its graph edges to cells of other parts (its cut faces)
  index_t neighbour_parts = 0;  // parts it exchanges with: one message each way per exchange
};
/// Per part, from the graph and the parts of partition_cells (or any other assignment).
/// Throws InputError when `part` has the wrong length or a value outside 0..n_parts − 1.
std::vector<PartExchange> part_exchanges(const CellGraph& graph, std::span<const index_t> part, int n_parts);

struct MeshFaces;

/// The family of the patch where a part's halo ends (mesh faces to cells it does not hold).
inline constexpr std::string_view family_partition = "partition";

/// One part of a decomposed mesh as a mesh of its own, for a solver process: its own cells
/// first (ascending in the whole mesh), then `halo_layers` layers of the cells around them
/// (layer 1: the cells of other parts that share a face with its cells; layer 2: those that
/// share a face with layer 1 and are not held yet; ...), the nodes they use, every patch face
/// of those cells (its own cells' faces first in each patch), and one more patch,
/// family_partition (kind farfield), of the faces where the halo ends, normals out of it.
///
/// Two layers make the second-order residual of the part's own cells that of the whole
/// mesh: their faces need the limited gradients of the cells across them (layer 1), and
/// those need the layer-1 cells' own neighbours (layer 2); what the cut at the halo's end
/// changes reaches the layer-1 and layer-2 residuals only, which the part does not use.
struct MeshPart {
  UnstructuredMesh mesh;
  index_t own_cells = 0;                // cells 0 .. own_cells − 1 are the part's
  std::vector<index_t> global_cell;     // [mesh.n_cells()] each cell's index in the whole mesh
  std::vector<index_t> layer_end;       // [halo_layers + 1] cells before the end of layer k
                                        // (layer_end[0] = own_cells)
  std::vector<index_t> own_patch_faces; // [patches of the whole mesh] faces of the part's own
                                        // cells in each patch (they come first): its loads
};
/// The halo of part `part_id` of `part`: `layers` ≥ 0 layers of cells around its cells (as
/// MeshPart's), each layer ascending; `layer_end` (optional): as MeshPart's. Throws
/// InputError when `part` does not match the graph or no cell is in part_id.
std::vector<index_t> halo_cells(const CellGraph& graph, std::span<const index_t> part, index_t part_id, int layers,
                                std::vector<index_t>* layer_end = nullptr);

/// Part `part_id` of `part` (partition_cells) with `halo_layers` ≥ 0 layers. `faces` and
/// `graph` are the whole mesh's (build_faces, cell_graph of its internal faces). Throws
/// InputError when `part` does not match the mesh or no cell is in part_id.
MeshPart extract_part(const UnstructuredMesh& mesh, const MeshFaces& faces, const CellGraph& graph,
                      std::span<const index_t> part, index_t part_id, int halo_layers);

}  // namespace dynstab::mesh
