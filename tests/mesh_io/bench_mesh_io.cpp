// Times the mesh I/O on a large distorted box: mesh_io_bench [N] builds N³ hexes
// (N = 136: 2.5 M cells, the level-3 size) and reports the seconds of build_faces,
// compute_geometry, compute_quality, write_cgns, read_cgns and write_polymesh.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "dynstab/mesh_cgns.hpp"
#include "dynstab/mesh_quality.hpp"
#include "dynstab/polymesh.hpp"
#include "test_meshes.hpp"

int main(int argc, char** argv) {
  using namespace dynstab::mesh;
  using clock = std::chrono::steady_clock;
  const int n = argc > 1 ? std::atoi(argv[1]) : 64;
  const auto out = std::filesystem::path(argc > 2 ? argv[2] : ".");
  auto t = clock::now();
  auto lap = [&](const char* what) {
    const auto now = clock::now();
    std::printf("%-18s %8.2f s\n", what, std::chrono::duration<double>(now - t).count());
    t = now;
  };
  const auto mesh = test::distorted_box_mesh(n, n, n, 0.1, 1);
  std::printf("cells %d, nodes %d\n", mesh.n_cells(), mesh.n_nodes());
  lap("make mesh");
  const MeshFaces faces = build_faces(mesh);
  lap("build_faces");
  const MeshGeometry geometry = compute_geometry(mesh, faces);  // the solver's metrics
  lap("compute_geometry");
  const MeshQuality q = compute_quality(mesh, faces);
  lap("compute_quality");
  check_cells(mesh, q);
  print_quality(std::cout, q);
  write_cgns(out / "bench_mesh.cgns", mesh);
  lap("write_cgns");
  const auto back = read_cgns(out / "bench_mesh.cgns");
  lap("read_cgns");
  if (argc > 3) {
    write_polymesh(out / "bench_polyMesh", mesh, faces);
    lap("write_polymesh");
  }
  return back.n_cells() == mesh.n_cells() ? 0 : 1;
}
