#include <cstdio>

#include "dynstab/manifest.hpp"
#include "dynstab/version.hpp"
#include "stages.hpp"

namespace dynstab::app {

bool run_geometry_stage(const Case& c, const StageOptions& options) {
  StageInputs inputs;
  inputs.parameters = c.geometry.canonical();
  const std::string hash = inputs.combined_hash();
  if (!options.force && stage_up_to_date(c.out_dir, "geometry", hash)) {
    std::printf("geometry: up to date (%s)\n", c.out_dir.c_str());
    return false;
  }
  Stopwatch clock;
  const geometry::GeometryReport r = geometry::build_geometry(c.geometry, c.out_dir);

  Manifest m;
  m.stage = "geometry";
  m.version = std::string(version());
  m.inputs_hash = hash;
  m.outputs = {geometry::step_file, geometry::stl_file, geometry::json_file};
  m.wall_s = clock.seconds();
  m.finished_utc = utc_now_iso8601();
  write_manifest(c.out_dir, m);

  std::printf("geometry: %s\n", (c.out_dir / geometry::json_file).c_str());
  std::printf("  volume          %.6f D^3 (triangulation %.6f)\n", r.volume, r.stl_volume);
  for (std::size_t i = 0; i < r.component_area.size(); ++i)
    std::printf("  area %-10s %.6f D^2\n", r.component_area[i].first.c_str(), r.component_area[i].second);
  std::printf("  wetted area     %.6f D^2, reference area %.6f D^2, reference length 1 D\n",
              r.wetted_area, r.reference_area);
  std::printf("  time            %.2f s\n", m.wall_s);
  return true;
}

}  // namespace dynstab::app
