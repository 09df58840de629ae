// dynstab geometry stage: the parametric Basic Finner (docs/design.md §2, paper §2.2, Fig. 2.2).
//
// All lengths are in units of the body diameter D (the solver is non-dimensional in D);
// `diameter_m` only scales dimensional outputs. Axes (README "Conventions"): x along the
// body axis from the nose tip (x = 0) to the base (x = length), z up, y = z × x
// (starboard). x = 0 is the apex of the sharp 10° cone; the spherical bluntness rounds it
// off, so the body's foremost point is at Shape::nose_tip_x() = r_n(1/sin θ − 1)
// (0.019 D for the Basic Finner) and the cone–cylinder junction stays at 0.5/tan θ
// (2.836 D) as in the references (data/reference/geometry.csv: nose 2.836 D, cylinder 7.164 D). Fin k (1-based) points along (0, sin φk, cos φk), φk = φ0 + (k-1)·360°/n,
// with φ0 = 0 for the "+" set and 180°/n for the "x" set (roll right-handed about the
// forward axis −x turns +z towards +y).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dynstab/case_file.hpp"
#include "dynstab/case_schema.hpp"

namespace dynstab::geometry {

enum class FinSet { plus, cross };  // "+" and "x"

/// Parameters of the [geometry] table. Defaults are the Basic Finner.
struct GeometryConfig {
  double diameter_m = 0.03;          // D in metres (dimensional outputs only), > 0
  double length = 10.0;              // nose tip to base, D
  double nose_half_angle_deg = 10.0; // cone half-angle, (0, 45) degrees
  double nose_tip_radius = 0.004;    // spherical bluntness radius, D
  int fin_count = 4;                 // 0 (body of revolution) or >= 2
  FinSet fin_set = FinSet::plus;
  double fin_chord = 1.0;            // root = tip chord (square planform), D
  double fin_span = 1.0;             // from the body surface to the tip, D
  double fin_le_radius = 0.004;      // leading-edge bluntness radius, D
  double fin_te_thickness = 0.08;    // trailing-edge thickness, D
  double fin_te_station = -1.0;      // x of the fin trailing edge; < 0 means "= length" (at the base)
  double cg_x = 5.5;                 // moment reference / centre of gravity, D from the nose tip

  /// Reads and validates the [geometry] table; errors name the file and key.
  static GeometryConfig from_section(Section section);
  /// Checks the parameters fit together (fins inside the body length, ...). Throws InputError.
  void validate(const std::string& where) const;
  /// Canonical text of every parameter (geometry.json round trip).
  std::string canonical() const;
  /// Canonical text of what the shape and the mesh depend on (the geometry and mesh task
  /// hashes): every parameter but diameter_m (dimensional outputs only) and cg_x (the
  /// moment reference), so cases that differ only in those share one geometry and mesh.
  std::string shape_canonical() const;

  double fin_te_x() const { return fin_te_station < 0 ? length : fin_te_station; }
  double fin_le_x() const { return fin_te_x() - fin_chord; }
  double body_radius() const { return 0.5; }
  double fin_tip_radius() const { return body_radius() + fin_span; }
  /// Roll angle φk of fin k (1-based), radians.
  double fin_roll_angle(int k) const;
};

/// The declarations of the [geometry] keys (dynstab/case_schema.hpp).
const KeyTable<GeometryConfig>& geometry_keys();

/// Exact analytic shape of the body and fins, shared with the mesher so that mesh nodes
/// land on the same surfaces the B-rep has. All lengths in D, angles in radians.
///
/// Body of revolution (meridian r(x), θ = nose half-angle, r_n = tip radius, R = 1/2):
///   sharp cone r = x·tan θ with its apex at x = 0; a sphere of radius r_n centred on the
///   axis at x_c = r_n/sin θ touches the cone along the circle x_t = x_c − r_n·sin θ,
///   r_t = r_n·cos θ (tangency); the sphere's front point x_c − r_n is the nose tip.
///   cone to the junction x_n = R/tan θ, cylinder r = R to the flat base at x = length.
///   With r_n = 0 the nose is the sharp cone (x_t = x_c = nose tip = 0).
///
/// Fin k (roll angle φk, see fin_roll_angle) in its own frame: ξ = x, ζ = radial along
/// (0, sin φk, cos φk), η = along (0, cos φk, −sin φk) (normal to the fin plane). The
/// section (ξ, η) is constant along the span: a leading-edge circle of radius r_le centred
/// at (x_le + r_le, 0); two planar wedge faces η = ±h(ξ), tangent to that circle, through
/// the trailing-edge corners (x_te, ±t_te/2); a flat trailing-edge face at ξ = x_te; a flat
/// tip at ζ = R + span. The fin is cut by the cylinder r = R at its root.
struct Shape {
  explicit Shape(const GeometryConfig& config);

  /// x of the sphere's front point (the body's foremost point): r_n(1/sin θ − 1), D.
  double nose_tip_x() const;
  /// x of the sphere's centre on the axis: r_n/sin θ, D.
  double tip_center_x() const;
  /// x where the spherical tip meets the cone (tangency): r_n·cos²θ/sin θ, D.
  double tip_tangent_x() const;
  /// Radius of the tangency circle: r_n·cos θ, D.
  double tip_tangent_radius() const;
  /// x of the cone–cylinder junction: R/tan θ (nose length 2.836 D for the Basic Finner).
  double nose_length() const;
  /// Radius of the body of revolution at station x: 0 ahead of the nose tip, the sphere,
  /// the cone, then R; 0 behind the base (x > length).
  double body_radius_at(double x) const;

  /// Half-thickness of fin section at x: the planar wedge faces are at η = ±h(x) in the fin's
  /// frame (η normal to the fin plane). Valid between the leading-edge tangency and the TE.
  /// h(x) = t_te/2 − (x_te − x)·tan β, β = fin_wedge_half_angle(); this is the plane's
  /// equation, so it may also be evaluated ahead of the tangency (it stays > 0 there).
  double fin_half_thickness(double x) const;
  /// Actual section half-thickness at x in [x_le, x_te]: the leading-edge circle ahead of
  /// fin_le_tangent_x(), the wedge faces behind it; 0 outside the chord.
  double fin_section_half_thickness(double x) const;
  /// x where the wedge faces touch the leading-edge circle: x_le + r_le − r_le·sin β.
  double fin_le_tangent_x() const;
  /// x of the leading-edge circle's centre: x_le + r_le.
  double fin_le_center_x() const;
  /// Half-angle β of the wedge: the angle between a wedge face and the fin's plane, radians.
  /// Solves (t_te/2)·cos β − (c − r_le)·sin β = r_le (the face's distance from the circle's
  /// centre is r_le), c = chord.
  double fin_wedge_half_angle() const;

  GeometryConfig config;
};

/// Volumes and areas of one built geometry, as recorded in geometry.json.
struct GeometryReport {
  double volume = 0.0;                          // enclosed volume, D³ (B-rep)
  double stl_volume = 0.0;                      // from the triangulation (CGAL)
  std::vector<std::pair<std::string, double>> component_area;      // "nose", "body", "base", "fin1".. -> D² (B-rep)
  std::vector<std::pair<std::string, double>> component_stl_area;  // same from the triangulation
  double wetted_area = 0.0;                     // sum of component areas (base included), D²
  double reference_area = 0.0;                  // πD²/4 in D² = π/4
  double reference_length = 1.0;                // D
  std::size_t n_triangles = 0;                  // triangles in surface.stl
  double wall_s = 0.0;
};

/// File names this stage writes in its output folder (readers use these constants).
///
/// geometry.step  the fused solid (one volume), OpenCASCADE B-rep, lengths in D (a CAD tool
///                reads them as mm: scale by diameter_m·1000 for a dimensional model).
/// surface.stl    ASCII STL, lengths in D, body frame. One `solid <name>` … `endsolid <name>`
///                block per component, in the order of component_names(): nose (spherical
///                tip and cone, x < nose_length), body (the cylinder), base (the flat disk at
///                x = length), fin1 … finN (every face of fin k: leading edge, wedge faces,
///                trailing-edge face, tip). Facets are oriented outward (counter-clockwise
///                seen from outside; the facet normal points out of the body); the blocks
///                together form one closed, manifold surface once vertices are welded by
///                position (shared vertices are written with identical digits).
/// geometry.json  (format "dynstab geometry 1") keys: parameters (every [geometry] key,
///                fin_te_station written out), derived (nose_tip_x, tip_tangent_x,
///                nose_length, cylinder_length, fin_le_x, fin_te_x, fin_le_tangent_x,
///                fin_wedge_half_angle_deg, fin_roll_angles_deg), volume (D³, B-rep),
///                wetted_area (per component, total, total_without_base; D²), reference
///                (area π/4, length 1, cg [x, 0, 0]; D units), dimensional (D_m, volume_m3,
///                wetted_area_m2, reference_area_m2, reference_length_m, cg_m), triangulation
///                (triangles, volume, wetted_area, settings), wall_s. read_geometry_json reads
///                the parameters back.
inline constexpr const char* step_file = "geometry.step";
inline constexpr const char* stl_file = "surface.stl";
inline constexpr const char* json_file = "geometry.json";

/// Component names in surface.stl order: "nose", "body", "base", "fin1" … "fin<n>".
std::vector<std::string> component_names(int fin_count);

/// A triangulated surface with one component index per triangle (surface.stl in memory).
struct TriangleSurface {
  std::vector<std::array<double, 3>> points;           // [point][x, y, z], D
  std::vector<std::array<std::size_t, 3>> triangles;   // [triangle][3 point indices], outward
  std::vector<std::size_t> component;                  // [triangle] index into component_names
  std::vector<std::string> component_names;
};

/// ASCII STL text of `surface`, one solid block per component (see stl_file).
std::string format_stl(const TriangleSurface& surface);
/// Parses ASCII STL text (any number of solids, each a component) and welds vertices that
/// have identical coordinates. `where` names the source in errors (IoError).
TriangleSurface parse_stl(std::string_view text, const std::string& where);
TriangleSurface read_stl(const std::filesystem::path& path);

/// What check_surface measured.
struct SurfaceMeasures {
  double volume = 0.0;               // enclosed volume, D³ (CGAL::Polygon_mesh_processing::volume)
  double area = 0.0;                 // total area, D²
  std::vector<double> component_area;  // [component] area, D²
};

/// Checks with CGAL::Polygon_mesh_processing that `surface` is a valid solid boundary and
/// measures it. The checks, in order: no degenerate triangle; closed (every edge shared by
/// two triangles); manifold (no edge shared by more than two triangles, every vertex's
/// triangles form one fan); consistently oriented (the two triangles of an edge traverse it
/// in opposite directions); no self-intersection; outward orientation (positive enclosed
/// volume). A failure throws CheckError "<where>: surface check '<check>' failed at
/// (x, y, z) in <component>: …".
SurfaceMeasures check_surface(const TriangleSurface& surface, const std::string& where);

/// Triangulation settings of build_geometry. The defaults give B-rep and triangulation
/// volumes and areas that agree within 0.05 % for the Basic Finner; the check tolerance is
/// `tolerance`.
struct BuildOptions {
  int points_per_circle = 120;   // segments per full turn of any curved edge
  double max_size = 0.1;         // largest triangle edge, D
  double tolerance = 1e-3;       // relative: triangulation vs B-rep volume and component areas
  bool write_files = true;       // false: build and check only (tests)
};

/// Builds the geometry with Gmsh's OpenCASCADE kernel, triangulates it, checks the surface
/// with CGAL and writes geometry.step, surface.stl and geometry.json into `out_dir`
/// atomically. Throws InputError on bad parameters and CheckError on a failed surface check.
/// Gmsh is initialised and finalised inside (Gmsh keeps global state: one call at a time per
/// process); the OpenMP thread count, which gmsh::initialize() sets to 1, is restored.
GeometryReport build_geometry(const GeometryConfig& config, const std::filesystem::path& out_dir);
GeometryReport build_geometry(const GeometryConfig& config, const std::filesystem::path& out_dir,
                              const BuildOptions& options);

/// Reads the parameters back from a geometry.json written by build_geometry.
GeometryConfig read_geometry_json(const std::filesystem::path& json_path);

}  // namespace dynstab::geometry
