// [mesh] parameters: reading, cross-checks against the geometry, canonical text.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "dynstab/mesher.hpp"
#include "meridional.hpp"

namespace dynstab::mesher {

namespace {

std::string num(double v) { return format_number(v); }

[[noreturn]] void fail(const std::string& where, const char* key, double value, const std::string& expected) {
  fail_value(where, "mesh", key, value, expected);
}

}  // namespace

const KeyTable<MeshConfig>& mesh_keys() {
  using K = Key<MeshConfig>;
  const Bounds wall = Bounds::closed(1e-5, 2.0);  // a wall cell larger than 2 D is larger than the body
  static const KeyTable<MeshConfig> table{
      "mesh",
      {
          K::integer("level", &MeshConfig::level).range(Bounds::closed(0, 5))
              .describe("0 (tests, ≈ 43 k cells) … 5: h_L = h_0/(L + 1)"),
          K::number("farfield_radius", &MeshConfig::farfield_radius)
              .range(Bounds::closed(1.0, 1000.0), "and ≥ 4 × the largest body radius")
              .recommend(Recommended::at_least(10.0, "the far field is within a body length: the bow shock meets it "
                                                     "beside the body and subsonic flow feels it as a wall"))
              .unit("D").describe("upstream hemisphere about the nose tip"),
          K::number("downstream_length", &MeshConfig::downstream_length)
              .range(Bounds::closed(1.0, 2000.0), "and the outlet ≥ 2 D behind the base").unit("D")
              .describe("cylinder from the nose-tip plane to the outlet"),
          K::number("max_growth", &MeshConfig::max_growth).range(Bounds::left_open(1.0, 2.0))
              .describe("largest size ratio of neighbouring cells along a grid line"),
          K::number("wall_spacing", &MeshConfig::wall_spacing).range(wall, "and fits its block edge").unit("D").describe("first cell normal to the body, at the fin root and at the base corner"),
          K::number("nose_tip_spacing", &MeshConfig::nose_tip_spacing).range(wall, "and fits its block edge").unit("D").describe("along the wall at the nose tip"),
          K::number("junction_spacing", &MeshConfig::junction_spacing).range(wall, "and fits its block edge").unit("D").describe("along the wall at the cone–cylinder junction"),
          K::number("fin_le_spacing", &MeshConfig::fin_le_spacing).range(wall, "and fits its block edge").unit("D").describe("along x at the fin leading edge"),
          K::number("fin_te_spacing", &MeshConfig::fin_te_spacing).range(wall, "and fits its block edge").unit("D").describe("along x at the fin trailing edge"),
          K::number("fin_tip_spacing", &MeshConfig::fin_tip_spacing).range(wall, "and fits its block edge").unit("D").describe("along r at the fin tip, both sides"),
          K::number("fin_surface_spacing", &MeshConfig::fin_surface_spacing).range(wall, "and fits its block edge").unit("D").describe("first cell normal to the fin faces"),
          K::number("base_spacing", &MeshConfig::base_spacing).range(wall, "and fits its block edge").unit("D").describe("along x behind the base"),
          K::number("body_max_spacing", &MeshConfig::body_max_spacing)
              .range(Bounds::closed(1e-5, 10.0), "and ≥ the junction, fin and base spacings").unit("D")
              .describe("largest cell along the body"),
          K::number("wake_max_spacing", &MeshConfig::wake_max_spacing)
              .range(Bounds::left_open(0.0, 100.0), "and ≥ `max_growth` × `base_spacing`").off_at_zero().unit("D")
              .hash(HashRule::unless_default)
              .describe("largest cell along x in the wake, then uniform to the outlet (0: no cap, the wake grows at "
                        "`max_growth` to the outlet); with 1.3 Newton–Krylov takes the level-2 steady state 8 orders "
                        "down in 240 iterations (+32 % cells; `docs/performance.md` §8.5)"),
          K::integer("azimuthal_cells", &MeshConfig::azimuthal_cells).range(Bounds::closed(8, 4096))
              .describe("at least this many cells around the axis"),
          K::integer("fin_thickness_cells", &MeshConfig::fin_thickness_cells).range(Bounds::closed(1, 64))
              .describe("cells across each fin's gap"),
          K::boolean("polymesh", &MeshConfig::polymesh)
              .describe("also write the mesh as an OpenFOAM case: `constant/polyMesh` and a `system/` (controlDict, "
                        "fvSchemes, fvSolution) that `checkMesh -case DIR` runs on as written, whose figures are "
                        "`mesh_quality.json`'s (checkMesh's definitions, `docs/mesh.md`)"),
          K::choice("polymesh_format", &MeshConfig::polymesh_format,
                    {{"ascii", mesh::FoamFormat::ascii}, {"binary", mesh::FoamFormat::binary}})
              .only_when([](const MeshConfig& c) { return c.polymesh; }, "polymesh = true", 1)
              .hash(HashRule::unless_default)
              .describe("raw lists with \"binary\": 4.7 MB against 7.5 MB at level 0, the same doubles either way"),
      }};
  return table;
}

MeshConfig MeshConfig::from_section(Section s) { return read_config(s, mesh_keys()); }

void MeshConfig::validate(const std::string& where, const geometry::GeometryConfig& g) const {
  if (level < 0 || level > 5) fail(where, "level", level, "an integer in [0, 5]");
  if (!(max_growth > 1.0 && max_growth <= 2.0)) fail(where, "max_growth", max_growth, "a number in (1, 2]");
  const std::pair<const char*, double> spacings[] = {
      {"wall_spacing", wall_spacing},       {"nose_tip_spacing", nose_tip_spacing},
      {"junction_spacing", junction_spacing}, {"fin_le_spacing", fin_le_spacing},
      {"fin_te_spacing", fin_te_spacing},   {"fin_tip_spacing", fin_tip_spacing},
      {"fin_surface_spacing", fin_surface_spacing}, {"base_spacing", base_spacing},
      {"body_max_spacing", body_max_spacing}};
  for (const auto& [key, v] : spacings)
    if (!(v > 0) || !std::isfinite(v)) fail(where, key, v, "a spacing > 0 (D)");
  const double r_max = g.fin_count > 0 ? g.fin_tip_radius() : g.body_radius();
  if (!(farfield_radius >= 4.0 * r_max) || !std::isfinite(farfield_radius))
    fail(where, "farfield_radius", farfield_radius,
         "a far field well outside the body: a radius >= 4 x its largest radius " + num(r_max) + " D, i.e. >= " +
             num(4.0 * r_max) + " D");
  const double tip = geometry::Shape(g).nose_tip_x();
  const double past_base = tip + downstream_length - g.length;
  if (!(past_base >= 2.0) || !std::isfinite(downstream_length))
    fail(where, "downstream_length", downstream_length,
         "an outlet behind the base: the outlet at x = nose tip + downstream_length must lie >= 2 D behind the base, "
         "i.e. downstream_length >= " + num(g.length + 2.0 - tip) + " D");
  if (!(body_max_spacing >= std::max({junction_spacing, fin_le_spacing, fin_te_spacing, base_spacing})))
    fail(where, "body_max_spacing", body_max_spacing,
         "a largest body spacing >= junction_spacing, fin_le_spacing, fin_te_spacing and base_spacing");
  if (!(wake_max_spacing == 0.0 || wake_max_spacing >= max_growth * base_spacing) || !std::isfinite(wake_max_spacing))
    fail(where, "wake_max_spacing", wake_max_spacing,
         "0 (no cap) or a largest wake spacing >= max_growth x base_spacing = " + num(max_growth * base_spacing) + " D");
  if (azimuthal_cells < 8) fail(where, "azimuthal_cells", azimuthal_cells, "an integer >= 8");
  if (fin_thickness_cells < 1) fail(where, "fin_thickness_cells", fin_thickness_cells, "an integer >= 1");
  if (g.fin_count > 0 && !(g.fin_le_radius > 0))
    throw InputError(where + ": geometry.fin_le_radius = " + num(g.fin_le_radius) +
                     ": the mesher needs a rounded fin leading edge (the cells ahead of it keep the leading-edge "
                     "width); expected a radius > 0");
  // Every block edge must take the spacings within the growth bound (cheap: 1-D only).
  try {
    detail::make_design(geometry::Shape(g), *this);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

std::string MeshConfig::canonical() const { return canonical_text(mesh_keys(), *this); }

const char* block_name(Block b) {
  switch (b) {
    case Block::nose: return "nose";
    case Block::body: return "body";
    case Block::wake: return "wake";
    case Block::core: return "core";
  }
  return "?";
}

}  // namespace dynstab::mesher
