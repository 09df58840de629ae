// Geometry stage task: builds geometry.step, surface.stl and geometry.json.
#include <cstdio>

#include "stages.hpp"

namespace dynstab::app {

StageFolders StageFolders::single(const std::filesystem::path& root) {
  return {root, root, root / "steady", root};
}

std::string cg_parameter(const Case& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "cg_x=%.17g", c.geometry.cg_x);
  return buf;
}

Task geometry_task(const Case& c, const StageFolders& folders) {
  Task t;
  t.label = "geometry";
  t.stage = "geometry";
  t.dir = folders.geometry;
  t.parameters = c.geometry.shape_canonical();  // not D or the CG: they change no shape
  t.outputs = {geometry::step_file, geometry::stl_file, geometry::json_file};
  t.exclusive = true;  // Gmsh keeps process-global state
  // The Basic Finner's files, measured: surface.stl (ASCII, 47 k triangles) 14.5 MB,
  // geometry.step 0.17 MB, geometry.json 2 kB; the triangle count hardly depends on the shape.
  t.output_bytes_estimate = 14'702'000;
  const geometry::GeometryConfig config = c.geometry;
  t.action = [config](const TaskContext& ctx) {
    const geometry::GeometryReport r = geometry::build_geometry(config, ctx.task.dir);
    std::fprintf(ctx.out, "geometry: %s\n", (ctx.task.dir / geometry::json_file).c_str());
    std::fprintf(ctx.out, "  volume          %.6f D^3 (triangulation %.6f, %+.3f %%)\n", r.volume, r.stl_volume,
                100 * (r.stl_volume / r.volume - 1));
    for (std::size_t i = 0; i < r.component_area.size(); ++i) {
      const double a = r.component_area[i].second, a_stl = r.component_stl_area[i].second;
      std::fprintf(ctx.out, "  area %-10s %.6f D^2 (triangulation %+.3f %%)\n", r.component_area[i].first.c_str(), a,
                  100 * (a_stl / a - 1));
    }
    std::fprintf(ctx.out, "  surface.stl     %zu triangles, closed, manifold, outward, no self-intersection (CGAL)\n",
                r.n_triangles);
    std::fprintf(ctx.out, "  wetted area     %.6f D^2, reference area %.6f D^2, reference length 1 D\n",
                r.wetted_area, r.reference_area);
    std::fprintf(ctx.out, "  time            %.2f s\n", r.wall_s);
    std::fflush(ctx.out);
  };
  return t;
}

}  // namespace dynstab::app
