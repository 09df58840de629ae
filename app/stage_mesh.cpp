// Mesh stage task: geometry.json -> mesh.cgns, mesh_quality.json (and constant/polyMesh).
#include <omp.h>

#include <cstdio>
#include <iostream>

#include "dynstab/mesher.hpp"
#include "stages.hpp"

namespace dynstab::app {

Task mesh_task(const Case& c, const StageFolders& folders) {
  Task t;
  t.label = "mesh (level " + std::to_string(c.mesh.level) + ")";
  t.stage = "mesh";
  t.dir = folders.mesh;
  t.parameters = c.mesh.canonical();
  t.outputs = {mesh::mesh_file, mesh::quality_file};
  if (c.mesh.polymesh)
    for (const char* f : {"points", "faces", "owner", "neighbour", "boundary"})
      t.outputs.push_back(std::string("constant/polyMesh/") + f);
  const mesher::MeshConfig config = c.mesh;
  const std::filesystem::path geometry_dir = folders.geometry;
  t.action = [config, geometry_dir](const TaskContext& ctx) {
    omp_set_num_threads(ctx.threads);
    const mesher::MeshStageReport r = mesher::run_mesh_stage(geometry_dir, config, ctx.task.dir);
    std::printf("mesh: %s\n", (ctx.task.dir / mesh::mesh_file).c_str());
    std::fflush(stdout);
    mesher::print_mesh_report(std::cout, r);
    std::cout.flush();
  };
  return t;
}

}  // namespace dynstab::app
