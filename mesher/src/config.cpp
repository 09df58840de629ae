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

MeshConfig MeshConfig::from_section(Section s) {
  MeshConfig c;
  // Lengths in D; validate() binds them to the geometry and to each other. The ceilings
  // keep the cell count finite: a spacing of 1e-5 D (0.3 µm on a 30 mm body) is far below
  // anything an Euler solution resolves, and beyond 1000 D a far field adds cells only.
  const Bounds wall = Bounds::closed(1e-5, 2.0);  // a wall cell larger than 2 D is larger than the body
  c.level = static_cast<int>(s.integer("level", c.level, Bounds::closed(0, 5)));
  // Within one body length of the axis the far field is part of the problem: the bow
  // shock at Mach 1.2 (Mach angle 56°) meets a 10 D far field 7 D from the nose, beside
  // the body, and the characteristic boundary, exact only for waves normal to it, reflects
  // some of it; subsonic flow feels the boundary as a wind-tunnel wall (blockage).
  c.farfield_radius = s.number("farfield_radius", c.farfield_radius, Bounds::closed(1.0, 1000.0),
                               Recommended::at_least(10.0, "the far field is within a body length: the bow shock "
                                                           "meets it beside the body and subsonic flow feels it "
                                                           "as a wall"));
  c.downstream_length = s.number("downstream_length", c.downstream_length, Bounds::closed(1.0, 2000.0));
  c.max_growth = s.number("max_growth", c.max_growth, Bounds::left_open(1.0, 2.0));
  c.wall_spacing = s.number("wall_spacing", c.wall_spacing, wall);
  c.nose_tip_spacing = s.number("nose_tip_spacing", c.nose_tip_spacing, wall);
  c.junction_spacing = s.number("junction_spacing", c.junction_spacing, wall);
  c.fin_le_spacing = s.number("fin_le_spacing", c.fin_le_spacing, wall);
  c.fin_te_spacing = s.number("fin_te_spacing", c.fin_te_spacing, wall);
  c.fin_tip_spacing = s.number("fin_tip_spacing", c.fin_tip_spacing, wall);
  c.fin_surface_spacing = s.number("fin_surface_spacing", c.fin_surface_spacing, wall);
  c.base_spacing = s.number("base_spacing", c.base_spacing, wall);
  c.body_max_spacing = s.number("body_max_spacing", c.body_max_spacing, Bounds::closed(1e-5, 10.0));
  c.wake_max_spacing = s.number("wake_max_spacing", c.wake_max_spacing, Bounds::closed(0.0, 100.0));
  c.azimuthal_cells = static_cast<int>(s.integer("azimuthal_cells", c.azimuthal_cells, Bounds::closed(8, 4096)));
  c.fin_thickness_cells = static_cast<int>(s.integer("fin_thickness_cells", c.fin_thickness_cells, Bounds::closed(1, 64)));
  c.polymesh = s.boolean("polymesh", c.polymesh);
  c.polymesh_format = s.choice("polymesh_format", c.polymesh_format,
                               {{"ascii", mesh::FoamFormat::ascii}, {"binary", mesh::FoamFormat::binary}});
  if (s.has("polymesh_format") && !c.polymesh)
    s.fail("polymesh_format", "polymesh = true as well (the format of the OpenFOAM export)");
  s.finish();
  return c;
}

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

std::string MeshConfig::canonical() const {
  std::string s;
  auto put = [&s](const char* key, double v) {
    char buf[80];
    std::snprintf(buf, sizeof buf, "%s=%.17g\n", key, v);
    s += buf;
  };
  put("level", level);
  put("farfield_radius", farfield_radius);
  put("downstream_length", downstream_length);
  put("max_growth", max_growth);
  put("wall_spacing", wall_spacing);
  put("nose_tip_spacing", nose_tip_spacing);
  put("junction_spacing", junction_spacing);
  put("fin_le_spacing", fin_le_spacing);
  put("fin_te_spacing", fin_te_spacing);
  put("fin_tip_spacing", fin_tip_spacing);
  put("fin_surface_spacing", fin_surface_spacing);
  put("base_spacing", base_spacing);
  put("body_max_spacing", body_max_spacing);
  if (wake_max_spacing > 0) put("wake_max_spacing", wake_max_spacing);  // absent when off: older hashes hold
  put("azimuthal_cells", azimuthal_cells);
  put("fin_thickness_cells", fin_thickness_cells);
  s += std::string("polymesh=") + (polymesh ? "true" : "false") + "\n";
  // Absent for ASCII, so that older hashes hold.
  if (polymesh_format != mesh::FoamFormat::ascii)
    s += "polymesh_format=" + std::string(mesh::foam_format_name(polymesh_format)) + "\n";
  return s;
}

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
