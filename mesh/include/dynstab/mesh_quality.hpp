// Mesh quality report: the numbers the mesher prints and saves as mesh_quality.json
// (docs/design.md §3). Non-orthogonality, skewness and aspect ratio are OpenFOAM v1912
// checkMesh's, computed as checkMesh computes them on the exported polyMesh (its own face and
// cell centres included), so that a checkMesh run prints the same figures to round-off.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "dynstab/mesh.hpp"
#include "dynstab/mesh_metrics.hpp"

namespace dynstab::mesh {

struct MeshQuality {
  index_t n_nodes = 0, n_cells = 0, n_hexa = 0, n_penta = 0;
  index_t n_faces = 0, n_internal_faces = 0;
  // Volumes as the solver has them (mesh_metrics.hpp); checkMesh's face pyramids give the
  // same volumes to round-off (for triangles and quads, warped or not).
  double total_volume = 0.0;  // Σ_c V_c
  double min_volume = 0.0, max_volume = 0.0;
  index_t min_volume_cell = -1;
  double min_scaled_jacobian = 0.0;  // see scaled_jacobian()
  index_t min_scaled_jacobian_cell = -1;
  // Angle between the owner → neighbour centre vector and the face normal, degrees, over
  // the internal faces: checkMesh's "Mesh non-orthogonality Max" and "average". Its average
  // is the angle whose cosine is the mean cosine, acos(Σ_f cos θ_f / n_internal), not the
  // mean angle (3.80° against 2.02° on the level-0 Basic Finner).
  double max_non_orthogonality = 0.0, mean_non_orthogonality = 0.0;
  index_t max_non_orthogonality_face = -1;
  // checkMesh's face skewness: the distance from the face centre to where the owner →
  // neighbour centre line crosses the face, over the face's extent in that direction, at
  // least 0.2 × the line's length. A boundary face is skewed as if its owner were mirrored in
  // it: the line is the face normal through the owner centre, and the extent at least 0.4 ×
  // the centre's distance from the face (the same 0.2 of the mirrored line).
  double max_skewness = 0.0;
  index_t max_skewness_face = -1;
  // checkMesh's cell aspect ratio: max(max_k A_k / min_k A_k, Σ_k A_k / (6 V^(2/3))),
  // A_k = Σ_f |S_f,k| the cell's face areas projected along axis k, V checkMesh's volume.
  // checkMesh calls a cell with an aspect ratio above 1000 a failed check.
  double max_aspect_ratio = 0.0;
  index_t max_aspect_ratio_cell = -1;
  // Largest volume ratio max(V_o/V_n, V_n/V_o) across an internal face.
  double max_growth_ratio = 0.0;
  index_t max_growth_ratio_face = -1;
  // Cells with V ≤ 0 or scaled Jacobian ≤ 0: their count and the first few (by index).
  index_t n_invalid_cells = 0;
  std::vector<index_t> invalid_cells;
  std::vector<std::pair<std::string, index_t>> faces_per_patch;  // family, n_faces
};

/// Computes the report (builds the face list; throws CheckError as build_faces does).
MeshQuality compute_quality(const UnstructuredMesh& mesh);
/// Same, with the face list already built.
MeshQuality compute_quality(const UnstructuredMesh& mesh, const MeshFaces& faces);

/// Describes cell c for error messages, e.g. "block wake, i=3 j=0 k=17" (the mesher's map).
using CellLabel = std::function<std::string(index_t)>;

/// Throws CheckError if any cell has a volume ≤ 0 or a scaled Jacobian ≤ 0, naming the
/// count and the first cells by index (and by `label` if given), with their values.
void check_cells(const UnstructuredMesh& mesh, const MeshQuality& quality,
                 const CellLabel& label = {});

/// The same check straight from the mesh (volumes and scaled Jacobians only, no face list):
/// for the mesher to reject a bad mesh before anything else is computed.
void check_cell_validity(const UnstructuredMesh& mesh, const CellLabel& label = {});

/// The report as a JSON object (keys as the member names, faces_per_patch an object).
std::string quality_json(const MeshQuality& quality);
/// A short human-readable summary, one quantity per line.
void print_quality(std::ostream& os, const MeshQuality& quality);

}  // namespace dynstab::mesh
