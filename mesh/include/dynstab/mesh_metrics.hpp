// Geometric metrics and face topology of an UnstructuredMesh.
//
// One convention everywhere: a face (quad or triangle) is split into triangles about the
// mean of its nodes, x̄_f. Face area vectors, centres, cell volumes and the boundary-enclosed
// volume are all sums over these triangles, so the discrete divergence theorem holds to
// round-off for warped (non-planar) quads:
//   closure      Σ_f S_f = 0 for every cell (S_f = Σ_t S_t, outward),
//   volume       V_c = ⅓ Σ_f Σ_t (x̄_t − x̄_c)·S_t, x̄_t the triangle centroid,
//   enclosed     Σ_c V_c = ⅓ Σ_boundary Σ_t x̄_t·S_t (Gauss: ∮ x·n dA = 3V).
// Because a face's triangles do not depend on which node the face list starts at, the two
// cells sharing a face see the same triangles with opposite normals.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products of Vec3
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "dynstab/mesh.hpp"

namespace dynstab::mesh {

using Vec3 = Eigen::Vector3d;

/// A face of a reference cell: node positions within the cell's node list.
struct LocalFace {
  int n_nodes;               // 4 (quad) or 3 (triangle)
  std::array<int, 4> nodes;  // outward right-hand order (CGNS SIDS face definitions)
};

/// The faces of a HEXA_8 (n_cell_nodes = 8, 6 faces) or PENTA_6 (6, 5 faces: 3 quads then
/// 2 triangles) cell, outward. Throws CheckError for any other node count.
std::span<const LocalFace> local_faces(index_t n_cell_nodes);

inline Vec3 node_position(const UnstructuredMesh& mesh, index_t n) {
  return {mesh.x[n], mesh.y[n], mesh.z[n]};
}

/// One triangle of a face's split, vertices in the face's right-hand order.
struct FaceTriangle {
  Vec3 a, b, c;
  Vec3 area() const { return 0.5 * (b - a).cross(c - a); }  // S_t
  Vec3 centroid() const { return (a + b + c) / 3.0; }       // x̄_t
};

/// Calls fn(const FaceTriangle&) for each triangle of the face with points p[0..n), n = 3
/// or 4: the triangle itself, or the fan (x̄_f, p_i, p_i+1) of 4 triangles about the node
/// mean x̄_f of a quad. Every face and cell metric here and in the solver's FvMesh is a sum
/// over these triangles, so the two agree to the last bit. Callers may pass points relative
/// to a reference point of their own to keep round-off small far from x = 0.
template <class Fn>
void for_each_triangle(const Vec3* p, int n, Fn&& fn) {
  if (n == 3) {
    fn(FaceTriangle{p[0], p[1], p[2]});
    return;
  }
  const Vec3 mean = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  for (int i = 0; i < 4; ++i) fn(FaceTriangle{mean, p[i], p[(i + 1) % 4]});
}

struct FaceMetrics {
  Vec3 area = Vec3::Zero();    // area vector Σ_t S_t, right-hand normal, |area| = face area
  Vec3 centre = Vec3::Zero();  // area-weighted centroid of the triangles (OpenFOAM's face centre)
  double x_flux = 0.0;         // ∫ x·n dA = Σ_t x̄_t·S_t over the triangulated face
  double mag_area = 0.0;       // Σ_t |S_t| (≥ |area|; equal for a planar face)
};
/// Metrics of the face with the given node indices (3 or 4, right-hand order).
FaceMetrics face_metrics(const UnstructuredMesh& mesh, std::span<const index_t> nodes);

struct CellMetrics {
  double volume = 0.0;          // V_c (negative for an inverted cell)
  Vec3 centre = Vec3::Zero();   // volume-weighted centroid of the tetrahedra (x̄_c, t)
  Vec3 closure = Vec3::Zero();  // Σ_f S_f over the outward faces (zero for a closed cell)
  double area_sum = 0.0;        // Σ_f |S_f|, the scale for a relative closure
};
/// Metrics of cell c, from its local faces.
CellMetrics cell_metrics(const UnstructuredMesh& mesh, index_t c);

/// Scaled Jacobian of cell c (Verdict's definition): the smallest over the corners (and, for
/// a hex, the centre) of det(e1, e2, e3)/(|e1||e2||e3|) of the edges meeting there; 1 for a
/// cube and an equilateral right prism (prism corners scaled by 2/√3), ≤ 0 for an inverted
/// corner.
double scaled_jacobian(const UnstructuredMesh& mesh, index_t c);

/// Volume enclosed by the patches, ⅓ Σ_patch faces Σ_t x̄_t·S_t (patch normals point out of
/// the domain). Equals Σ_c V_c to round-off for a mesh whose patches cover its boundary.
double boundary_enclosed_volume(const UnstructuredMesh& mesh);

/// Face list in OpenFOAM's owner/neighbour form: internal faces first, ordered by owner then
/// neighbour (owner < neighbour, normal from owner to neighbour), then the boundary faces
/// patch by patch, each patch's faces in its own order with its own node order.
struct MeshFaces {
  std::vector<index_t> face_offsets{0};  // [n_faces + 1] into face_nodes
  std::vector<index_t> face_nodes;       // 0-based nodes, right-hand normal owner → out
  std::vector<index_t> owner;            // [n_faces] cell on the normal's tail side
  std::vector<index_t> neighbour;        // [n_internal] cell on the normal's head side
  std::vector<index_t> patch_start;      // [n_patches + 1] boundary face k of patch p is
                                         // face n_internal + patch_start[p] + k
  // Which of local_faces() the face is in its owner and in its neighbour: a caller that
  // renumbers the cells (and so may swap owner and neighbour) takes the face's node order
  // from the cell that owns it then, in that cell's own outward order.
  std::vector<std::uint8_t> owner_local_face;      // [n_faces]
  std::vector<std::uint8_t> neighbour_local_face;  // [n_internal]
  index_t n_faces() const { return static_cast<index_t>(face_offsets.size()) - 1; }
  index_t n_internal() const { return static_cast<index_t>(neighbour.size()); }
  std::span<const index_t> nodes(index_t f) const {
    return {face_nodes.data() + face_offsets[f],
            static_cast<std::size_t>(face_offsets[f + 1] - face_offsets[f])};
  }
};

/// Pairs the faces of neighbouring cells (by their sorted node keys; linear time) and maps
/// the unpaired ones onto the patch faces. Throws CheckError naming the cell or patch face
/// when a cell is not HEXA_8/PENTA_6 or refers to a node that does not exist, a face is
/// shared by more than two cells, a cell's boundary face is in no patch, a patch face is no
/// boundary face of any cell (or is listed twice), or a patch face is ordered into the domain.
MeshFaces build_faces(const UnstructuredMesh& mesh);

/// Cell and face metrics of the whole mesh, as structures of arrays.
struct MeshGeometry {
  std::vector<double> cell_volume;                // [n_cells]
  std::vector<double> cell_cx, cell_cy, cell_cz;  // [n_cells] centroid
  std::vector<double> face_sx, face_sy, face_sz;  // [n_faces] area vector, as MeshFaces orients
  std::vector<double> face_cx, face_cy, face_cz;  // [n_faces] centre
};
/// Computes every cell's and face's metrics (OpenMP over cells and faces).
MeshGeometry compute_geometry(const UnstructuredMesh& mesh, const MeshFaces& faces);

}  // namespace dynstab::mesh
