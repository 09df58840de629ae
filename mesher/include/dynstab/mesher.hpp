// dynstab mesher stage: the structured CH-topology hex mesh of a finned body of revolution
// (docs/design.md §3, paper §2.3, Fig. 2.3), written as one unstructured zone (mesh.hpp).
//
// Topology (docs/mesh.md has pictures). A 2-D structured grid of the meridional (x, r)
// half-plane in four blocks,
//   nose  C-block around the nose: i along the wall from the nose tip to the cone–cylinder
//         junction, j from the wall to the far field; its i = 0 line is the axis upstream
//         of the tip, its far field the hemisphere of radius farfield_radius about the tip.
//         j-lines are cubic Hermite curves that leave the wall along its normal.
//   body  H-block x ∈ [junction, base], r ∈ [R, far field] (a tensor grid, with grid
//         lines at the fin leading and trailing edges and at the fin tip radius).
//   wake  H-block behind the base above r = R, x up to the outlet.
//   core  the wake core on the axis behind the base, r ∈ [0, R].
// is revolved about the x axis. The azimuthal lines are clustered at each fin; the two
// lines that bound fin k lie at θ = φk ± asin(h(x)/r), so their nodes are on the planar
// wedge faces η = ±h(x) exactly; the cells between them inside the fin box are removed and
// the faces they leave are fin k's wall patch. Nodes on the leading-edge station are moved
// onto the leading-edge circle and the tip nodes onto the flat tip plane, so every wall
// node lies on the geometry. Hexes that touch the axis are PENTA_6 prisms.
//
// Levels: every 1-D distribution is a fixed map ξ ↦ s(ξ) designed at level 1 (≈0.3 M cells,
// the level where max_growth holds); level L samples it with (L + 1)/2 times the level-1
// cell count, so h_L = h_0/(L + 1): levels 0, 1, 2, 3 ≈ 40 k, 0.3 M, 1 M, 2.5 M cells,
// nested (each level's nodes contain the coarser ones along every block edge).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dynstab/case_file.hpp"
#include "dynstab/geometry.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_quality.hpp"
#include "dynstab/polymesh.hpp"

namespace dynstab::mesher {

/// The level at which the spacings and counts of MeshConfig hold and whose grid lines
/// grow by at most max_growth: level L has (L + 1)/(design_level + 1) times its cells along
/// every edge and spacings scaled by the inverse.
inline constexpr int design_level = 2;

/// Parameters of the [mesh] table. Lengths in D; spacings and counts are those of
/// design_level (level L scales spacings by (design_level + 1)/(L + 1)).
struct MeshConfig {
  int level = 1;                      // resolution number, 0 (tests) .. 5
  double farfield_radius = 45.0;      // upstream hemisphere about the nose tip, D
  double downstream_length = 90.0;    // cylinder from the nose-tip plane to the outlet, D
  double max_growth = 1.2;            // largest size ratio of neighbouring cells along a grid line
  double wall_spacing = 0.035;        // first cell normal to the body, fin root and base corner
  double nose_tip_spacing = 0.001;    // along the wall at the nose tip
  double junction_spacing = 0.06;     // along the wall at the cone–cylinder junction
  double fin_le_spacing = 0.012;      // along x at the fin leading edge
  double fin_te_spacing = 0.02;       // along x at the fin trailing edge
  double fin_tip_spacing = 0.05;      // along r at the fin tip (both sides)
  double fin_surface_spacing = 0.02;  // first cell normal to the fin faces (azimuthal)
  double base_spacing = 0.02;         // along x behind the base
  double body_max_spacing = 0.35;     // largest cell along the body
  double wake_max_spacing = 0.0;      // largest cell along x in the wake (0: no cap, growth to the outlet)
  int azimuthal_cells = 144;          // at least this many cells around the axis
  int fin_thickness_cells = 3;        // cells across each fin's gap
  bool polymesh = false;              // also write the OpenFOAM case: constant/polyMesh, system/
  mesh::FoamFormat polymesh_format = mesh::FoamFormat::ascii;  // its files' format

  /// Reads and validates the [mesh] table; errors name the file and key.
  static MeshConfig from_section(Section section);
  /// Checks the values (ranges, farfield_radius vs the body). Throws InputError.
  void validate(const std::string& where, const geometry::GeometryConfig& geometry) const;
  /// Canonical text of every parameter that changes the mesh (for stage hashes).
  std::string canonical() const;
};

/// The declarations of the [mesh] keys (dynstab/case_schema.hpp).
const KeyTable<MeshConfig>& mesh_keys();

/// The meridional blocks, in the order their cells are numbered.
enum class Block : std::uint8_t { nose, body, wake, core };
const char* block_name(Block b);

/// Size of one meridional block (cells along i and j).
struct BlockSize {
  Block block;
  int ni = 0, nj = 0;
};

/// A built mesh with the structured origin of every cell (for messages and checks).
struct MeshBuild {
  mesh::UnstructuredMesh mesh;
  std::vector<BlockSize> blocks;
  int n_azimuthal = 0;        // cells around the axis
  int n_fin_gap = 0;          // cells across each fin's gap
  double max_line_growth = 0; // largest neighbour size ratio of the 1-D distributions at this
                              // level (block edges, azimuthal sectors in the fin box; the
                              // step from the thin fin-gap cells to their neighbours excluded)
  // Per cell: meridional block, i, j and azimuthal index k.
  std::vector<Block> cell_block;
  std::vector<std::int32_t> cell_i, cell_j, cell_k;
  // Per node: the azimuthal line it is on (−1 on the axis).
  std::vector<std::int32_t> node_k;

  /// "block body, i=3 j=0 k=17" for cell c.
  std::string label(mesh::index_t c) const;
};

/// Builds the mesh of `geometry` at `config.level`. Throws InputError for parameters that
/// cannot make a valid mesh (naming them).
MeshBuild build_mesh(const geometry::GeometryConfig& geometry, const MeshConfig& config);

/// Analytic volume of the domain (hemisphere + cylinder), D³; subtract the body volume to
/// compare with the mesh volume.
double domain_volume(const MeshConfig& config);

/// Sum of the face areas of each patch, in mesh.patches order.
std::vector<std::pair<std::string, double>> patch_areas(const mesh::UnstructuredMesh& mesh);

/// What the mesh stage wrote.
struct MeshStageReport {
  int level = 0;
  mesh::MeshQuality quality;
  std::vector<BlockSize> blocks;
  int n_azimuthal = 0;
  int n_fin_gap = 0;
  double max_line_growth = 0.0;
  std::vector<std::pair<std::string, double>> patch_area;     // D², mesh patches in order
  std::vector<std::pair<std::string, double>> geometry_area;  // D², geometry.json wetted_area
  double domain_volume = 0.0;  // analytic hemisphere + cylinder, D³
  double body_volume = 0.0;    // geometry.json volume, D³
  double seconds = 0.0;        // mesh generation (without quality and output)
};

/// The mesh stage: reads geometry.json in `geometry_dir`, builds the mesh, checks every cell
/// (CheckError naming block and index), and writes mesh.cgns, mesh_quality.json and (if
/// config.polymesh) the OpenFOAM case, constant/polyMesh and system/, into `out_dir`,
/// atomically.
MeshStageReport run_mesh_stage(const std::filesystem::path& geometry_dir, const MeshConfig& config,
                               const std::filesystem::path& out_dir);

/// The summary printed by `dynstab mesh`.
void print_mesh_report(std::ostream& os, const MeshStageReport& report);

}  // namespace dynstab::mesher
