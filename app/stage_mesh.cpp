// Mesh stage task: geometry.json -> mesh.cgns, mesh_quality.json (and constant/polyMesh).
#include <sstream>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "dynstab/load_history.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/polymesh.hpp"
#include "stages.hpp"

namespace dynstab::app {

namespace {

// The default Basic Finner mesh at level 0, measured (dynstab mesh, default [geometry] and
// [mesh]): cells, nodes beyond one per cell, boundary faces, wall faces (nose, body, base,
// fins); and the bytes of mesh.cgns beyond its arrays as written at level 1 (HDF5 nodes,
// families, BCs; 19.82 MB in all there).
constexpr double level0_cells = 42732, level0_extra_nodes = 2418, level0_boundary_faces = 6256,
                 level0_wall_faces = 2656, cgns_overhead_bytes = 45e3;
constexpr double default_azimuthal_cells = 144;
// constant/polyMesh (ASCII points, faces, owner, neighbour) per cell: 7.5 MB at level 0.
constexpr double polymesh_bytes_per_cell = 176;
// A forces.csv value: "%.12g" and its comma, 15 characters on average (measured), and a
// little more for the step and time columns.
constexpr double history_bytes_per_value = 16;

}  // namespace

MeshSizeEstimate estimate_mesh_size(const Case& c) {
  const double refine = c.mesh.level + 1.0;  // h_L = h_0/(L + 1)
  const double around = c.mesh.azimuthal_cells / default_azimuthal_cells;
  const double cells = level0_cells * around * refine * refine * refine;
  const double surface = around * refine * refine;
  MeshSizeEstimate m;
  m.cells = std::llround(cells);
  m.nodes = std::llround(cells + level0_extra_nodes * surface);
  m.wall_faces = std::llround(level0_wall_faces * surface);
  // Coordinates (double), HEXA_8 connectivity (32-bit), boundary QUAD_4 sections.
  const double bytes = 3.0 * sizeof(double) * static_cast<double>(m.nodes) + 8.0 * sizeof(std::int32_t) * cells +
                       4.0 * sizeof(std::int32_t) * level0_boundary_faces * surface + cgns_overhead_bytes;
  m.cgns_bytes = static_cast<std::uint64_t>(bytes);
  return m;
}

std::uint64_t history_bytes(const Case& c, std::int64_t rows) {
  const std::size_t walls = geometry::component_names(c.geometry.fin_count).size();
  const double columns = static_cast<double>(loads::kinematic_columns.size() + loads::coefficient_names.size() * (1 + walls));
  return static_cast<std::uint64_t>(static_cast<double>(std::max<std::int64_t>(rows, 0) + 1) * columns *
                                    history_bytes_per_value);
}

Task mesh_task(const Case& c, const StageFolders& folders) {
  Task t;
  t.label = "mesh (level " + std::to_string(c.mesh.level) + ")";
  t.stage = "mesh";
  t.dir = folders.mesh;
  t.parameters = c.mesh.canonical();
  t.outputs = {mesh::mesh_file, mesh::quality_file};
  if (c.mesh.polymesh) {
    for (const char* f : mesh::foam_polymesh_files) t.outputs.push_back(std::string(mesh::foam_polymesh_dir) + "/" + f);
    for (const char* f : mesh::foam_system_files) t.outputs.push_back(std::string(mesh::foam_system_dir) + "/" + f);
  }
  const MeshSizeEstimate size = estimate_mesh_size(c);
  t.output_bytes_estimate = size.cgns_bytes + (c.mesh.polymesh ? static_cast<std::uint64_t>(
                                                                     polymesh_bytes_per_cell * static_cast<double>(size.cells))
                                                               : 0);
  const mesher::MeshConfig config = c.mesh;
  const std::filesystem::path geometry_dir = folders.geometry;
  t.action = [config, geometry_dir](const TaskContext& ctx) {
    omp_set_num_threads(ctx.threads);
    const mesher::MeshStageReport r = mesher::run_mesh_stage(geometry_dir, config, ctx.task.dir);
    std::fprintf(ctx.out, "mesh: %s\n", (ctx.task.dir / mesh::mesh_file).c_str());
    std::fflush(ctx.out);
    std::ostringstream report;
    mesher::print_mesh_report(report, r);
    std::fputs(report.str().c_str(), ctx.out);
    std::fflush(ctx.out);
  };
  return t;
}

}  // namespace dynstab::app
