// geometry.json: volume, areas per component, reference values, CG and every parameter, in
// units of D and dimensional (SI). read_geometry_json reads the parameters back.
#include "geometry_json.hpp"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "dynstab/atomic_file.hpp"

namespace dynstab::geometry {

using nlohmann::json;

std::string geometry_json(const GeometryConfig& c, const GeometryReport& r, const BuildOptions& o) {
  const Shape shape(c);
  const double d = c.diameter_m;
  json j;
  j["format"] = "dynstab geometry 1";
  j["units"] = {{"length", "D"}, {"area", "D^2"}, {"volume", "D^3"}, {"D_m", d}};
  j["parameters"] = {
      {"diameter_m", c.diameter_m},
      {"length", c.length},
      {"nose_half_angle_deg", c.nose_half_angle_deg},
      {"nose_tip_radius", c.nose_tip_radius},
      {"fin_count", c.fin_count},
      {"fin_set", c.fin_set == FinSet::plus ? "+" : "x"},
      {"fin_chord", c.fin_chord},
      {"fin_span", c.fin_span},
      {"fin_le_radius", c.fin_le_radius},
      {"fin_te_thickness", c.fin_te_thickness},
      {"fin_te_station", c.fin_te_x()},
      {"cg_x", c.cg_x},
  };
  json fins = json::array();
  for (int k = 1; k <= c.fin_count; ++k) fins.push_back(c.fin_roll_angle(k) * 180.0 / std::numbers::pi);
  j["derived"] = {
      {"nose_tip_x", shape.nose_tip_x()},
      {"tip_tangent_x", shape.tip_tangent_x()},
      {"nose_length", shape.nose_length()},
      {"cylinder_length", c.length - shape.nose_length()},
      {"fin_le_x", c.fin_le_x()},
      {"fin_te_x", c.fin_te_x()},
      {"fin_le_tangent_x", c.fin_count > 0 ? shape.fin_le_tangent_x() : 0.0},
      {"fin_wedge_half_angle_deg", c.fin_count > 0 ? shape.fin_wedge_half_angle() * 180.0 / std::numbers::pi : 0.0},
      {"fin_roll_angles_deg", fins},
  };
  json area = json::object(), area_stl = json::object(), area_m2 = json::object();
  double wetted_no_base = 0;
  for (std::size_t i = 0; i < r.component_area.size(); ++i) {
    const auto& [name, a] = r.component_area[i];
    area[name] = a;
    area_stl[name] = r.component_stl_area[i].second;
    area_m2[name] = a * d * d;
    if (name != "base") wetted_no_base += a;
  }
  area["total"] = r.wetted_area;
  area["total_without_base"] = wetted_no_base;
  area_m2["total"] = r.wetted_area * d * d;
  area_m2["total_without_base"] = wetted_no_base * d * d;
  j["volume"] = r.volume;
  j["wetted_area"] = area;
  j["reference"] = {{"area", r.reference_area}, {"length", r.reference_length}, {"cg", {c.cg_x, 0.0, 0.0}}};
  j["dimensional"] = {
      {"D_m", d},
      {"volume_m3", r.volume * d * d * d},
      {"wetted_area_m2", area_m2},
      {"reference_area_m2", r.reference_area * d * d},
      {"reference_length_m", r.reference_length * d},
      {"cg_m", {c.cg_x * d, 0.0, 0.0}},
  };
  j["triangulation"] = {
      {"file", stl_file},
      {"triangles", r.n_triangles},
      {"volume", r.stl_volume},
      {"wetted_area", area_stl},
      {"points_per_circle", o.points_per_circle},
      {"max_size", o.max_size},
      {"tolerance", o.tolerance},
  };
  j["wall_s"] = r.wall_s;
  return j.dump(2) + "\n";
}

GeometryConfig read_geometry_json(const std::filesystem::path& path) {
  const std::string where = path.string();
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw IoError(where + ": not JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "dynstab geometry 1" || !j.contains("parameters"))
    throw IoError(where + ": not a dynstab geometry.json (format \"dynstab geometry 1\")");
  const json& p = j["parameters"];
  GeometryConfig c;
  try {
    c.diameter_m = p.at("diameter_m").get<double>();
    c.length = p.at("length").get<double>();
    c.nose_half_angle_deg = p.at("nose_half_angle_deg").get<double>();
    c.nose_tip_radius = p.at("nose_tip_radius").get<double>();
    c.fin_count = p.at("fin_count").get<int>();
    const std::string set = p.at("fin_set").get<std::string>();
    if (set != "+" && set != "x") throw IoError(where + ": parameters.fin_set = \"" + set + "\": expected \"+\" or \"x\"");
    c.fin_set = set == "+" ? FinSet::plus : FinSet::cross;
    c.fin_chord = p.at("fin_chord").get<double>();
    c.fin_span = p.at("fin_span").get<double>();
    c.fin_le_radius = p.at("fin_le_radius").get<double>();
    c.fin_te_thickness = p.at("fin_te_thickness").get<double>();
    c.fin_te_station = p.at("fin_te_station").get<double>();
    c.cg_x = p.at("cg_x").get<double>();
  } catch (const json::exception& e) {
    throw IoError(where + ": parameters: " + e.what());
  }
  if (c.fin_te_station == c.length) c.fin_te_station = -1.0;  // "at the base", as the case file says
  c.validate(where);
  return c;
}

}  // namespace dynstab::geometry
