// The mesh stage: geometry.json → mesh.cgns, mesh_quality.json (and the OpenFOAM case).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "dynstab/mesh_cgns.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/polymesh.hpp"

namespace dynstab::mesher {

using nlohmann::json;

namespace {

// Volume and component areas that geometry.json records (absent ones are left out).
void read_geometry_reference(const std::filesystem::path& path, MeshStageReport& r) {
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw IoError(path.string() + ": not JSON: " + e.what());
  }
  r.body_volume = j.value("volume", 0.0);
  if (j.contains("wetted_area") && j["wetted_area"].is_object())
    for (const auto& [name, v] : j["wetted_area"].items())
      if (v.is_number() && name.rfind("total", 0) != 0) r.geometry_area.emplace_back(name, v.get<double>());
}

const double* find_area(const std::vector<std::pair<std::string, double>>& v, const std::string& name) {
  for (const auto& [n, a] : v)
    if (n == name) return &a;
  return nullptr;
}

}  // namespace

MeshStageReport run_mesh_stage(const std::filesystem::path& geometry_dir, const MeshConfig& config,
                               const std::filesystem::path& out_dir) {
  const std::filesystem::path gjson = geometry_dir / geometry::json_file;
  const geometry::GeometryConfig g = geometry::read_geometry_json(gjson);
  MeshStageReport r;
  r.level = config.level;
  read_geometry_reference(gjson, r);

  const auto t0 = std::chrono::steady_clock::now();
  const MeshBuild b = build_mesh(g, config);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  r.quality = mesh::compute_quality(b.mesh);
  mesh::check_cells(b.mesh, r.quality, [&b](mesh::index_t c) { return b.label(c); });
  r.blocks = b.blocks;
  r.n_azimuthal = b.n_azimuthal;
  r.n_fin_gap = b.n_fin_gap;
  r.max_line_growth = b.max_line_growth;
  r.patch_area = patch_areas(b.mesh);
  r.domain_volume = domain_volume(config);

  std::filesystem::create_directories(out_dir);
  mesh::write_cgns(out_dir / mesh::mesh_file, b.mesh);
  if (config.polymesh) mesh::write_foam_case(out_dir, b.mesh, config.polymesh_format);

  json q = json::parse(mesh::quality_json(r.quality));
  json blocks = json::object();
  for (const BlockSize& s : r.blocks) blocks[block_name(s.block)] = {s.ni, s.nj};
  json areas = json::object();
  for (const auto& [name, a] : r.patch_area) {
    json e = {{"mesh", a}};
    if (const double* ga = find_area(r.geometry_area, name)) {
      e["geometry"] = *ga;
      e["relative_error"] = (a - *ga) / *ga;
    }
    areas[name] = e;
  }
  json parameters = json::object();
  {
    const std::string text = config.canonical();
    std::size_t a = 0;
    while (a < text.size()) {
      const std::size_t end = text.find('\n', a), eq = text.find('=', a);
      const std::string key = text.substr(a, eq - a), value = text.substr(eq + 1, end - eq - 1);
      if (value == "true" || value == "false") parameters[key] = value == "true";
      else if (key == "polymesh_format") parameters[key] = value;
      else if (key == "level" || key == "azimuthal_cells" || key == "fin_thickness_cells") parameters[key] = std::stoi(value);
      else parameters[key] = std::stod(value);
      a = end + 1;
    }
  }
  const double fluid = r.domain_volume - r.body_volume;
  q["mesher"] = {
      {"parameters", parameters},
      {"level", r.level},
      {"blocks_ij", blocks},
      {"azimuthal_cells", r.n_azimuthal},
      {"fin_gap_cells", r.n_fin_gap},
      {"max_line_growth", r.max_line_growth},
      {"generation_s", r.seconds},
      {"patch_area", areas},
      {"domain_volume_analytic", r.domain_volume},
      {"body_volume_geometry", r.body_volume},
      {"fluid_volume_relative_error", r.body_volume > 0 ? (r.quality.total_volume - fluid) / fluid : 0.0},
  };
  write_file_atomic(out_dir / mesh::quality_file, q.dump(2) + "\n");
  return r;
}

void print_mesh_report(std::ostream& os, const MeshStageReport& r) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  level %d: blocks (i x j) ", r.level);
  os << buf;
  for (const BlockSize& s : r.blocks) os << block_name(s.block) << ' ' << s.ni << 'x' << s.nj << "  ";
  std::snprintf(buf, sizeof buf, "\n  azimuthal cells %d (fin gap %d), largest growth along grid lines %.3f\n",
                r.n_azimuthal, r.n_fin_gap, r.max_line_growth);
  os << buf;
  mesh::print_quality(os, r.quality);
  os << "  patch areas (mesh vs geometry.json):\n";
  for (const auto& [name, a] : r.patch_area) {
    const double* ga = find_area(r.geometry_area, name);
    if (ga) std::snprintf(buf, sizeof buf, "    %-9s %14.6f D^2  %12.6f  (%+.3f %%)\n", name.c_str(), a, *ga, 100.0 * (a - *ga) / *ga);
    else std::snprintf(buf, sizeof buf, "    %-9s %14.6f D^2\n", name.c_str(), a);
    os << buf;
  }
  if (r.body_volume > 0) {
    const double fluid = r.domain_volume - r.body_volume;
    std::snprintf(buf, sizeof buf, "  fluid volume %.6g D^3 vs analytic domain - body %.6g D^3 (%+.4f %%)\n",
                  r.quality.total_volume, fluid, 100.0 * (r.quality.total_volume - fluid) / fluid);
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  generated in %.2f s\n", r.seconds);
  os << buf;
}

}  // namespace dynstab::mesher
