// dynstab geometry stage: the parametric Basic Finner (DESIGN §2, paper §2.2, Fig. 2.2).
//
// All lengths are in units of the body diameter D (the solver is non-dimensional in D);
// `diameter_m` only scales dimensional outputs. Axes (README "Conventions"): x along the
// body axis from the nose tip (x = 0) to the base (x = length), z up, y = z × x
// (starboard). Fin k (1-based) points along (0, sin φk, cos φk), φk = φ0 + (k-1)·360°/n,
// with φ0 = 0 for the "+" set and 180°/n for the "x" set (roll right-handed about the
// forward axis −x turns +z towards +y).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dynstab/case_file.hpp"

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
  /// Canonical text of every parameter (for stage hashes).
  std::string canonical() const;

  double fin_te_x() const { return fin_te_station < 0 ? length : fin_te_station; }
  double fin_le_x() const { return fin_te_x() - fin_chord; }
  double body_radius() const { return 0.5; }
  double fin_tip_radius() const { return body_radius() + fin_span; }
  /// Roll angle φk of fin k (1-based), radians.
  double fin_roll_angle(int k) const;
};

/// Exact analytic shape of the body and fins, shared with the mesher so that mesh nodes
/// land on the same surfaces the B-rep has.
struct Shape {
  explicit Shape(const GeometryConfig& config);

  /// x where the spherical tip meets the cone (tangency), D.
  double tip_tangent_x() const;
  /// x of the cone–cylinder junction (nose length ≈ 2.84 D for the Basic Finner).
  double nose_length() const;
  /// Radius of the body of revolution at station x in [0, length].
  double body_radius_at(double x) const;
  /// Half-thickness of fin section at x: the planar wedge faces are at η = ±h(x) in the fin's
  /// frame (η normal to the fin plane). Valid between the leading-edge tangency and the TE.
  double fin_half_thickness(double x) const;
  /// x where the wedge faces touch the leading-edge circle.
  double fin_le_tangent_x() const;

  GeometryConfig config;
};

/// Volumes and areas of one built geometry, as recorded in geometry.json.
struct GeometryReport {
  double volume = 0.0;                          // enclosed volume, D³ (B-rep)
  double stl_volume = 0.0;                      // from the triangulation (CGAL)
  std::vector<std::pair<std::string, double>> component_area;      // "nose", "body", "base", "fin1".. -> D² (B-rep)
  std::vector<std::pair<std::string, double>> component_stl_area;  // same from the triangulation
  double wetted_area = 0.0;                     // sum of component areas, D²
  double reference_area = 0.0;                  // πD²/4 in D² = π/4
  double reference_length = 1.0;                // D
  double wall_s = 0.0;
};

/// File names this stage writes in its output folder (readers use these constants).
inline constexpr const char* step_file = "geometry.step";
inline constexpr const char* stl_file = "surface.stl";
inline constexpr const char* json_file = "geometry.json";

/// Builds the geometry with Gmsh's OpenCASCADE kernel, triangulates it, checks the surface
/// with CGAL and writes geometry.step, surface.stl and geometry.json into `out_dir`
/// atomically. Throws InputError on bad parameters and CheckError on a failed surface check.
GeometryReport build_geometry(const GeometryConfig& config, const std::filesystem::path& out_dir);

/// Reads the parameters back from a geometry.json written by build_geometry.
GeometryConfig read_geometry_json(const std::filesystem::path& json_path);

}  // namespace dynstab::geometry
