// Mesh generation time and peak memory per level.
//
//   bench_mesher [--quality] [--cgns DIR] [LEVEL ...]    (default levels 0 1 2 3)
//   bench_mesher --dump DIR [--level L] [--fins N] [--set +|x]
//
// Each level runs in a child process so that its peak resident memory (getrusage
// ru_maxrss) is its own. --quality adds the quality report's time (dynstab::mesh), --cgns writes
// DIR/mesh_L.cgns. --dump writes gnuplot data of the meridional slice y = 0
// (DIR/slice.dat: x, ±r segments of the azimuthal lines k = 0 and N/2) and of the wall
// patches (DIR/wall.dat: 3-D polygons).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dynstab/mesh_cgns.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_quality.hpp"
#include "dynstab/mesher.hpp"

namespace {

using namespace dynstab;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run_level(int level, bool quality, const std::string& cgns_dir) {
  geometry::GeometryConfig g;
  mesher::MeshConfig c;
  c.level = level;
  const auto t0 = std::chrono::steady_clock::now();
  const mesher::MeshBuild b = mesher::build_mesh(g, c);
  const double t_build = seconds_since(t0);
  double t_quality = 0.0, min_sj = 0.0, max_no = 0.0;
  std::string worst;
  if (quality) {
    const auto t1 = std::chrono::steady_clock::now();
    const mesh::MeshQuality q = mesh::compute_quality(b.mesh);
    t_quality = seconds_since(t1);
    min_sj = q.min_scaled_jacobian;
    max_no = q.max_non_orthogonality;
    worst = b.label(q.min_scaled_jacobian_cell);
    if (std::getenv("BENCH_MESHER_DIAG")) {
      const mesh::MeshFaces faces = mesh::build_faces(b.mesh);
      auto owner = [&](mesh::index_t f) { return b.label(faces.owner[static_cast<std::size_t>(f)]); };
      std::printf("  non-orthogonality %.2f at face of %s\n", q.max_non_orthogonality, owner(q.max_non_orthogonality_face).c_str());
      {
        const mesh::index_t f = q.max_non_orthogonality_face;
        const auto fm = mesh::face_metrics(b.mesh, faces.nodes(f));
        const auto co = mesh::cell_metrics(b.mesh, faces.owner[static_cast<std::size_t>(f)]);
        const auto cn = mesh::cell_metrics(b.mesh, faces.neighbour[static_cast<std::size_t>(f)]);
        std::printf("    face centre %g %g %g normal %g %g %g; owner %g %g %g; neighbour %s %g %g %g\n", fm.centre.x(),
                    fm.centre.y(), fm.centre.z(), fm.area.x(), fm.area.y(), fm.area.z(), co.centre.x(), co.centre.y(),
                    co.centre.z(), b.label(faces.neighbour[static_cast<std::size_t>(f)]).c_str(), cn.centre.x(),
                    cn.centre.y(), cn.centre.z());
      }
      std::printf("  skewness %.3f at face of %s\n", q.max_skewness, owner(q.max_skewness_face).c_str());
      std::printf("  growth %.3f at face of %s\n", q.max_growth_ratio, owner(q.max_growth_ratio_face).c_str());
      std::printf("  aspect %.1f at %s\n", q.max_aspect_ratio, b.label(q.max_aspect_ratio_cell).c_str());
    }
  }
  double t_write = 0.0;
  if (!cgns_dir.empty()) {
    const auto t2 = std::chrono::steady_clock::now();
    std::filesystem::create_directories(cgns_dir);
    mesh::write_cgns(std::filesystem::path(cgns_dir) / ("mesh_" + std::to_string(level) + ".cgns"), b.mesh);
    t_write = seconds_since(t2);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("%5d %10d %10d %9.2f %9.2f %9.2f %10.1f", level, b.mesh.n_cells(), b.mesh.n_nodes(), t_build, t_quality,
              t_write, static_cast<double>(ru.ru_maxrss) / 1024.0);
  if (quality) std::printf("  %7.3f %7.2f (min SJ: %s)", min_sj, max_no, worst.c_str());
  std::printf("   [");
  for (const mesher::BlockSize& s : b.blocks) std::printf(" %s %dx%d", mesher::block_name(s.block), s.ni, s.nj);
  std::printf(", azimuthal %d, line growth %.3f]\n", b.n_azimuthal, b.max_line_growth);
  std::fflush(stdout);
}

void dump(const std::string& dir, int level, int fins, geometry::FinSet set) {
  geometry::GeometryConfig g;
  g.fin_count = fins;
  g.fin_set = set;
  mesher::MeshConfig c;
  c.level = level;
  const mesher::MeshBuild b = mesher::build_mesh(g, c);
  const mesh::UnstructuredMesh& m = b.mesh;
  std::filesystem::create_directories(dir);
  const mesh::MeshFaces faces = mesh::build_faces(m);
  std::ofstream slice(std::filesystem::path(dir) / "slice.dat");
  for (mesh::index_t f = 0; f < faces.n_faces(); ++f) {
    const auto n = faces.nodes(f);
    for (int side : {0, 1}) {  // the azimuthal line k = 0 (up) and k = N/2 (down)
      const int k0 = side == 0 ? 0 : b.n_azimuthal / 2;
      bool on_line = true;
      for (mesh::index_t v : n) {
        const int k = b.node_k[static_cast<std::size_t>(v)];
        on_line = on_line && (k == k0 || k < 0);
      }
      if (!on_line) continue;
      const double sgn = side == 0 ? 1.0 : -1.0;
      for (std::size_t a = 0; a < n.size(); ++a) {
        const auto u = static_cast<std::size_t>(n[a]), v = static_cast<std::size_t>(n[(a + 1) % n.size()]);
        slice << m.x[u] << ' ' << sgn * std::hypot(m.y[u], m.z[u]) << '\n'
              << m.x[v] << ' ' << sgn * std::hypot(m.y[v], m.z[v]) << "\n\n";
      }
    }
  }
  std::ofstream wall(std::filesystem::path(dir) / "wall.dat");
  for (const mesh::Patch& p : m.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (mesh::index_t f = 0; f < p.n_faces(); ++f) {
      const mesh::index_t b0 = p.face_offsets[static_cast<std::size_t>(f)], b1 = p.face_offsets[static_cast<std::size_t>(f) + 1];
      for (mesh::index_t a = b0; a <= b1; ++a) {
        const auto u = static_cast<std::size_t>(p.face_nodes[static_cast<std::size_t>(a == b1 ? b0 : a)]);
        wall << m.x[u] << ' ' << m.y[u] << ' ' << m.z[u] << '\n';
      }
      wall << "\n\n";
    }
  }
  std::printf("level %d: %d cells, slice and wall patches in %s\n", level, m.n_cells(), dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  bool quality = false;
  std::string cgns_dir, dump_dir;
  int dump_level = 1, fins = 4;
  geometry::FinSet set = geometry::FinSet::plus;
  std::vector<int> levels;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quality") quality = true;
    else if (a == "--cgns" && i + 1 < argc) cgns_dir = argv[++i];
    else if (a == "--dump" && i + 1 < argc) dump_dir = argv[++i];
    else if (a == "--level" && i + 1 < argc) dump_level = std::atoi(argv[++i]);
    else if (a == "--fins" && i + 1 < argc) fins = std::atoi(argv[++i]);
    else if (a == "--set" && i + 1 < argc) set = std::strcmp(argv[++i], "x") == 0 ? geometry::FinSet::cross : geometry::FinSet::plus;
    else levels.push_back(std::atoi(a.c_str()));
  }
  try {
    if (!dump_dir.empty()) {
      dump(dump_dir, dump_level, fins, set);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mesher: %s\n", e.what());
    return 1;
  }
  if (levels.empty()) levels = {0, 1, 2, 3};
  std::printf("Basic Finner, default [mesh] parameters; times in s, peak resident memory in MiB\n");
  std::printf("level      cells      nodes     build   quality     write   peak_MiB%s\n",
              quality ? "   min_SJ  max_nonorth" : "");
  std::fflush(stdout);
  int status_all = 0;
  for (int level : levels) {
    const pid_t pid = fork();
    if (pid == 0) {
      try {
        run_level(level, quality, cgns_dir);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_mesher: level %d: %s\n", level, e.what());
        _exit(1);
      }
      _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) status_all = 1;
  }
  return status_all;
}
