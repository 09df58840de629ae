// [geometry] parameters: reading, cross-checks, canonical text (docs/design.md §2, paper §2.2).
#include <cmath>
#include <numbers>
#include <string>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry {

namespace {

std::string num(double v) { return format_number(v); }

// Same form as Section::fail: "file: geometry.key = value: expected <what>".
[[noreturn]] void fail(const std::string& where, const char* key, double value, const std::string& expected) {
  fail_value(where, "geometry", key, value, expected);
}

}  // namespace

const KeyTable<GeometryConfig>& geometry_keys() {
  using K = Key<GeometryConfig>;
  // Lengths in D. The ranges hold any finned projectile; beyond them a value is a typo,
  // not a shape: 1 mm is a pellet, 10 m a rocket stage; 100 calibres is a wire, longer
  // than the default 90 D domain. The tip radius, the fins' trailing-edge thickness and
  // station are bounded by the cross-checks of validate() (tip radius < 0.5/cos θ,
  // 2 fin_le_radius < fin_te_thickness < 1 D, trailing edge on the body).
  static const KeyTable<GeometryConfig> table{
      "geometry",
      {
          K::number("diameter_m", &GeometryConfig::diameter_m).range(Bounds::closed(1e-3, 10.0)).unit("m")
              .describe("D in metres, dimensional outputs only"),
          K::number("length", &GeometryConfig::length).range(Bounds::closed(1.0, 100.0)).unit("D").describe("nose tip to base"),
          // The detachment angle of a cone's bow shock is ~33° at Mach 1.5: a blunter cone
          // has a detached, curved bow shock over the lower supersonic Mach numbers.
          K::number("nose_half_angle_deg", &GeometryConfig::nose_half_angle_deg).range(Bounds::open(0.0, 45.0))
              .recommend(Recommended::at_most(30.0, "the bow shock detaches from so blunt a cone below about Mach 1.5"))
              .unit("deg").describe("cone half-angle"),
          K::number("nose_tip_radius", &GeometryConfig::nose_tip_radius)
              .range(Bounds::non_negative(), "and < 0.5/cos θ (below)").unit("D")
              .describe("spherical bluntness radius"),
          K::integer("fin_count", &GeometryConfig::fin_count).range(Bounds::closed(0, 16))
              .describe("0 (body of revolution) or 2–16"),
          K::choice("fin_set", &GeometryConfig::fin_set, {{"+", FinSet::plus}, {"x", FinSet::cross}})
              .describe("\"+\" (fin 1 up) or \"x\" (rotated by 180°/n)"),
          // A fin shorter or narrower than 0.05 D (1.5 mm on the Basic Finner) is below what
          // the mesh's fin spacings (0.012–0.05 D at the design level) resolve.
          K::number("fin_chord", &GeometryConfig::fin_chord).range(Bounds::closed(0.05, 100.0), "and < `length`")
              .unit("D").describe("square planform chord"),
          K::number("fin_span", &GeometryConfig::fin_span).range(Bounds::closed(0.05, 10.0)).unit("D")
              .describe("from the body surface to the tip"),
          K::number("fin_le_radius", &GeometryConfig::fin_le_radius)
              .range(Bounds{0.0, 0.5, false, true}, "(> 0 for the mesher)")  // 2r < 1 D
              .unit("D").describe("leading-edge radius of the wedge section"),
          K::number("fin_te_thickness", &GeometryConfig::fin_te_thickness)
              .range(Bounds::positive(), "in (2 `fin_le_radius`, min(`fin_chord`, 1)) (below)").unit("D")
              .describe("trailing-edge thickness"),
          K::number("fin_te_station", &GeometryConfig::fin_te_station).range(Bounds::positive(), "and ≤ `length`")
              .unit("D").shown_default("= length")
              .hash_text([](const GeometryConfig& c) { return hash_number(c.fin_te_x()); })
              .describe("x of the fin trailing edge"),
          // Its range depends on `length`: checked in from_section.
          K::number("cg_x", &GeometryConfig::cg_x).range(Bounds{}, "in (0, `length`)").unit("D")
              .describe("CG / moment reference, from the nose tip"),
      }};
  return table;
}

GeometryConfig GeometryConfig::from_section(Section s) {
  GeometryConfig c;
  read_keys(s, geometry_keys(), c);
  if (!Bounds::open(0.0, c.length).contains(c.cg_x)) s.fail("cg_x", Bounds::open(0.0, c.length).describe());
  c.validate(s.file());
  return c;
}

void GeometryConfig::validate(const std::string& where) const {
  const double R = body_radius();
  const double pi = std::numbers::pi;
  if (!(diameter_m > 0) || !std::isfinite(diameter_m)) fail(where, "diameter_m", diameter_m, "a number > 0");
  if (!(length > 0) || !std::isfinite(length)) fail(where, "length", length, "a number > 0");
  if (!(nose_half_angle_deg > 0 && nose_half_angle_deg < 45))
    fail(where, "nose_half_angle_deg", nose_half_angle_deg, "a number in (0, 45)");
  const double theta = nose_half_angle_deg * pi / 180.0;
  const double nose = R / std::tan(theta);
  if (!(nose < length))
    fail(where, "nose_half_angle_deg", nose_half_angle_deg,
         "a cone that ends inside the body: its nose length 0.5/tan(angle) = " + num(nose) +
             " D is not shorter than length = " + num(length) + " D");
  if (!(nose_tip_radius >= 0) || !std::isfinite(nose_tip_radius))
    fail(where, "nose_tip_radius", nose_tip_radius, "a number >= 0");
  // The sphere touches the cone at radius r_n·cos θ, which must lie on the cone (< R).
  if (!(nose_tip_radius * std::cos(theta) < R))
    fail(where, "nose_tip_radius", nose_tip_radius,
         "a tip radius the cone can take: r_n < 0.5/cos(nose_half_angle_deg) = " + num(R / std::cos(theta)) + " D");
  if (!(cg_x > 0 && cg_x < length))
    fail(where, "cg_x", cg_x, "a CG inside the body: a number in (0, " + num(length) + ")");

  if (fin_count == 0) return;
  if (fin_count < 2 || fin_count > 16)
    fail(where, "fin_count", fin_count, "0 (no fins) or an integer in [2, 16]");
  if (!(fin_span > 0) || !std::isfinite(fin_span)) fail(where, "fin_span", fin_span, "a number > 0");
  if (!(fin_chord > 0) || !std::isfinite(fin_chord)) fail(where, "fin_chord", fin_chord, "a number > 0");
  if (fin_te_station >= 0 && !(fin_te_station <= length))
    fail(where, "fin_te_station", fin_te_station,
         "a trailing edge on the body: a number in (0, " + num(length) + "] (length)");
  if (!(fin_chord < length))
    fail(where, "fin_chord", fin_chord, "fins shorter than the body: a chord < length = " + num(length) + " D");
  // Strictly behind: a fin touching the junction circle would split the cone's faces.
  if (!(fin_le_x() > nose))
    fail(where, "fin_chord", fin_chord,
         "fins on the cylinder: the leading edge at x = " + num(fin_le_x()) +
             " D is not behind the nose-cylinder junction at x = " + num(nose) + " D (chord < " +
             num(fin_te_x() - nose) + " D with the trailing edge at x = " + num(fin_te_x()) + " D)");
  if (!(fin_le_radius >= 0) || !std::isfinite(fin_le_radius))
    fail(where, "fin_le_radius", fin_le_radius, "a number >= 0");
  if (!(fin_te_thickness > 2 * fin_le_radius))
    fail(where, "fin_te_thickness", fin_te_thickness,
         "a wedge that opens from the leading edge: a thickness > 2 fin_le_radius = " + num(2 * fin_le_radius) + " D");
  if (!(fin_te_thickness < fin_chord))
    fail(where, "fin_te_thickness", fin_te_thickness,
         "a trailing edge that fits the chord: a thickness < fin_chord = " + num(fin_chord) + " D");
  if (!(fin_te_thickness < 2 * R))
    fail(where, "fin_te_thickness", fin_te_thickness, "a fin thinner than the body: a thickness < 1 D");
  if (!(fin_count * fin_te_thickness < pi * 2 * R))
    fail(where, "fin_te_thickness", fin_te_thickness,
         "fins that do not overlap at the root: fin_count * thickness < pi D, i.e. a thickness < " +
             num(pi * 2 * R / fin_count) + " D for " + std::to_string(fin_count) + " fins");
}

std::string GeometryConfig::canonical() const { return canonical_text(geometry_keys(), *this); }

std::string GeometryConfig::shape_canonical() const {
  return canonical_text(geometry_keys(), *this, {"diameter_m", "cg_x"});
}

double GeometryConfig::fin_roll_angle(int k) const {
  if (fin_count <= 0) return 0.0;
  const double step = 2.0 * std::numbers::pi / fin_count;
  const double phi0 = fin_set == FinSet::plus ? 0.0 : 0.5 * step;
  return phi0 + (k - 1) * step;
}

}  // namespace dynstab::geometry
