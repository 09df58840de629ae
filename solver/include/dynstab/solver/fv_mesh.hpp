// The finite-volume mesh of the solver: an owner/neighbour face list with its geometry,
// built once from an UnstructuredMesh and kept apart from the changing state (docs/design.md, code style item 7).
//
// Numbering is local to this object (no global state), so a partition of a larger mesh is
// just another FvMesh (ghost cells to come with MPI). Cells are renumbered for locality
// (reverse Cuthill–McKee by default); `cell_from_mesh` maps back to the input order.
// Faces: interior faces first, sorted by owner then neighbour (owner < neighbour, S from
// owner to neighbour); then the boundary faces patch by patch, each patch's faces in the
// order of mesh::Patch, S out of the domain. They are mesh::build_faces' faces (the pairing
// and patch checks of the quality report and the polyMesh writer) in the new cell numbering;
// each face's node order is its owner's own outward order.
//
// Geometry (exact for the faces split into triangles about the mean of their nodes,
// mesh::for_each_triangle of dynstab/mesh_metrics.hpp): for face f with triangles t (area
// vector S_t, centroid x̄_t)
//   S_f = Σ_t S_t,   G_f = Σ_t x̄_t × S_t = ∫_f r × n dA (about the body-frame origin),
// and for cell c, V_c and its centroid from the tetrahedra on those triangles. Because each
// face's S_f and G_f are computed once and used with opposite signs by its two cells,
// Σ_f ±S_f = 0 and Σ_f ±G_f = 0 hold for every cell to round-off (the rigid-motion GCL).
#pragma once

#include <string>
#include <vector>

#include "dynstab/mesh.hpp"
#include "dynstab/solver/parallel.hpp"

namespace dynstab::solver {

struct FvPatch {
  std::string family;  // "nose", "farfield", ...
  mesh::PatchKind kind = mesh::PatchKind::wall;
  index_t begin = 0, end = 0;  // faces [begin, end) in FvMesh face numbering
  index_t n_faces() const { return end - begin; }
};

enum class CellOrdering { reverse_cuthill_mckee, as_given };

struct FvMesh {
  index_t n_cells = 0;
  index_t n_faces = 0;           // interior + boundary
  index_t n_interior_faces = 0;

  std::vector<index_t> owner;      // [n_faces]
  std::vector<index_t> neighbour;  // [n_interior_faces]
  std::vector<double> sx, sy, sz;  // [n_faces] area vector S_f, D²
  std::vector<double> gx, gy, gz;  // [n_faces] G_f = ∫ r × n dA about the origin, D³
  std::vector<double> weight;      // [n_interior_faces] linear interpolation weight of the
                                   // owner: Ψ_f = w Ψ_P + (1 − w) Ψ_N
  std::vector<double> volume;      // [n_cells] D³
  std::vector<double> cx, cy, cz;  // [n_cells] centroid, D

  /// Faces of each cell in CSR form: entry e ≥ 0 is face e with the cell as owner (+S),
  /// e < 0 is face ~e with the cell as neighbour (−S). Ascending face order per cell.
  std::vector<index_t> cell_face_offsets;  // [n_cells + 1]
  std::vector<index_t> cell_faces;

  std::vector<FvPatch> patches;             // in mesh order
  std::vector<double> bcx, bcy, bcz;        // [n_boundary_faces] boundary face centroids, D
  std::vector<index_t> cell_from_mesh;      // [n_cells] index of the cell in the input mesh

  index_t n_boundary_faces() const { return n_faces - n_interior_faces; }
  /// The face of a cell_faces entry, and the cell across it (interior faces only).
  static index_t face_of(index_t entry) { return entry >= 0 ? entry : ~entry; }
  index_t cell_across(index_t entry) const {
    return entry >= 0 ? neighbour[static_cast<std::size_t>(entry)] : owner[static_cast<std::size_t>(~entry)];
  }
  /// Bytes held by this object's arrays.
  std::size_t memory_bytes() const;
};

/// Builds the face list and metrics. Throws CheckError ("solver mesh: ...") naming the cell or
/// face when the mesh has no cells, build_faces refuses it (a cell that is not HEXA_8/PENTA_6,
/// a face shared by more than two cells, a cell's face in no patch, a patch face on no cell,
/// listed twice or ordered into the domain), a cell volume is not positive or a cell is not
/// closed.
FvMesh build_fv_mesh(const mesh::UnstructuredMesh& mesh,
                     CellOrdering ordering = CellOrdering::reverse_cuthill_mckee);

}  // namespace dynstab::solver
