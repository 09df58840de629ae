// Uses two installed libraries: the mesher builds the level-0 Basic Finner (42 732 cells,
// docs/mesh.md), and postproc's compiled-in reference tables hold the free-flight roll
// damping of DREV-TM-9703 Table VIII shot DA95022010 (Clp = -18.2 at Mach 1.056,
// data/reference/roll_damping.csv). Prints both and exits 0 when they are as published.
#include <cstdio>

#include "dynstab/mesher.hpp"
#include "dynstab/postproc.hpp"

int main() {
  dynstab::mesher::MeshConfig config;
  config.level = 0;
  const dynstab::mesher::MeshBuild build = dynstab::mesher::build_mesh(dynstab::geometry::GeometryConfig{}, config);
  const int cells = build.mesh.n_cells();

  double clp = 0.0;
  for (const dynstab::postproc::ReferencePoint& r : dynstab::postproc::builtin_references())
    if (r.quantity == dynstab::postproc::Quantity::Clp && r.table_fig == "Table VIII shot DA95022010") clp = r.value;

  std::printf("level-0 cells %d, Clp at Mach 1.056 %g\n", cells, clp);
  return cells == 42732 && clp == -18.2 ? 0 : 1;
}
