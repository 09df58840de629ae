// The unstructured mesh that the mesher writes to mesh.cgns and the solver reads.
//
// This header is the file contract between the mesher and the solver (docs/design.md §1, §3):
// one unstructured zone of HEXA_8 cells (PENTA_6 where hexes collapse at the axis),
// boundary faces as QUAD_4 / TRI_3 sections, one per patch, each with a FamilyName.
// The mesher owns the names below; readers use these constants, never literals.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dynstab::mesh {

/// Index type of nodes, cells and faces (CGNS 3.4 on Debian has a 32-bit cgsize_t).
using index_t = std::int32_t;

inline constexpr std::string_view family_nose = "nose";
inline constexpr std::string_view family_body = "body";
inline constexpr std::string_view family_base = "base";
inline constexpr std::string_view family_farfield = "farfield";
inline constexpr std::string_view family_outlet = "outlet";
/// "fin1", "fin2", ... (1-based, fin k of the geometry stage).
std::string family_fin(int k);

/// What a patch is, physically; the solver maps it to a boundary condition.
enum class PatchKind : std::uint8_t { wall, farfield, outlet };
/// "wall", "farfield", "outlet".
std::string_view patch_kind_name(PatchKind kind);

inline constexpr const char* mesh_file = "mesh.cgns";
inline constexpr const char* quality_file = "mesh_quality.json";
inline constexpr const char* cgns_base_name = "dynstab";
inline constexpr const char* cgns_zone_name = "fluid";

struct Patch {
  std::string family;                    // "nose", "fin1", "farfield", ...
  PatchKind kind = PatchKind::wall;
  std::vector<index_t> face_offsets{0};  // [n_faces + 1] into face_nodes
  std::vector<index_t> face_nodes;       // 0-based node indices; 4 (QUAD_4) or 3 (TRI_3) per
                                         // face, ordered so the right-hand normal points
                                         // out of the fluid domain
  index_t n_faces() const { return static_cast<index_t>(face_offsets.size()) - 1; }
};

/// Nodes, cells (CGNS node ordering) and boundary patches. Coordinates in units of D, in
/// the body frame at the reference attitude (x aft from the nose tip, z up, y starboard).
struct UnstructuredMesh {
  std::vector<double> x, y, z;           // [n_nodes]
  std::vector<index_t> cell_offsets{0};  // [n_cells + 1] into cell_nodes
  std::vector<index_t> cell_nodes;       // 8 (HEXA_8) or 6 (PENTA_6) 0-based nodes per cell,
                                         // CGNS/VTK ordering (positive volume)
  std::vector<Patch> patches;

  index_t n_nodes() const { return static_cast<index_t>(x.size()); }
  index_t n_cells() const { return static_cast<index_t>(cell_offsets.size()) - 1; }
  index_t cell_size(index_t c) const { return cell_offsets[c + 1] - cell_offsets[c]; }
  const Patch* find_patch(std::string_view family) const;
};

}  // namespace dynstab::mesh
