// Domain decomposition on paper: the METIS partition of the Basic Finner meshes into many
// parts, what each part would exchange, and the parallel efficiency that implies on a cluster.
//
//   bench_partition [--levels 1,2,3] [--parts 2,8,32,128,512] [--cell-step-us 0.41]
//                   [--latency-us 2] [--bandwidth-gbit 100]
//
// Per level and part count: the partition's time; the largest part against the mean
// (imbalance); the halo, Σ halo cells / Σ cells and the largest part's halo over its cells;
// the neighbour parts (messages) per part, largest and mean; and the modelled efficiency of one
// explicit step. The model: each part computes its cells and, twice, its cut faces' fluxes
// (cost per cell-step `--cell-step-us`, measured on one core, with a cut face a third of a
// cell's three faces' work); per step it exchanges the halo twice (the state, 5 doubles per
// halo cell, then the limited gradients, 15), one message per neighbour part each time, and
// sums the loads (an allreduce, 2 log2 P latencies). Communication time per part:
//   t_comm = (2 n_neighbours + 2 ⌈log2 P⌉) α + 8 · 20 · halo / β,
// efficiency without overlap E = (N c / P) / max_parts(t_comp + t_comm), and with the
// exchange fully hidden behind the interior faces E_overlap = (N c / P) / max(t_comp, t_comm).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_partition.hpp"
#include "dynstab/mesher.hpp"

namespace {

using namespace dynstab;

std::vector<int> int_list(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoi(item));
  return out;
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: bench_partition [--levels 1,2,3] [--parts 2,8,32,128,512] [--cell-step-us 0.41]\n"
               "                       [--latency-us 2] [--bandwidth-gbit 100]\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> levels{1, 2, 3}, parts_list{2, 8, 32, 128, 512};
  double cell_step_us = 0.41, latency_us = 2.0, bandwidth_gbit = 100.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage();
    const std::string v = argv[++i];
    if (a == "--levels") levels = int_list(v);
    else if (a == "--parts") parts_list = int_list(v);
    else if (a == "--cell-step-us") cell_step_us = std::stod(v);
    else if (a == "--latency-us") latency_us = std::stod(v);
    else if (a == "--bandwidth-gbit") bandwidth_gbit = std::stod(v);
    else usage();
  }
  const double bytes_per_s = bandwidth_gbit * 1e9 / 8.0;
  constexpr double doubles_per_halo_cell = 20.0;  // state (5) + limited gradients (15)
  std::printf("model: %.3g us per cell-step, latency %.3g us, %.3g Gbit/s, %g doubles per halo cell and step\n\n",
              cell_step_us, latency_us, bandwidth_gbit, doubles_per_halo_cell);
  std::printf("| level | cells | parts | METIS s | largest/mean | halo/cells all | halo/cells largest | neighbours max | neighbours mean | E no overlap | E overlap |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int level : levels) {
    geometry::GeometryConfig g;
    mesher::MeshConfig c;
    c.level = level;
    const mesher::MeshBuild b = mesher::build_mesh(g, c);
    const mesh::MeshFaces faces = mesh::build_faces(b.mesh);
    const mesh::CellGraph graph = mesh::cell_graph(b.mesh.n_cells(), faces.owner, faces.neighbour);
    const double n_cells = graph.n_cells();
    for (int parts : parts_list) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<mesh::index_t> part = mesh::partition_cells(graph, parts);
      const double t_metis = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto ex = mesh::part_exchanges(graph, part, parts);
      double largest = 0, halo_sum = 0, halo_ratio_max = 0, nb_max = 0, nb_sum = 0, t_comp_max = 0, t_comm_max = 0,
             t_step_max = 0;
      const double log_p = std::ceil(std::log2(static_cast<double>(parts)));
      for (const mesh::PartExchange& x : ex) {
        largest = std::max(largest, double(x.cells));
        halo_sum += x.halo_cells;
        halo_ratio_max = std::max(halo_ratio_max, double(x.halo_cells) / x.cells);
        nb_max = std::max(nb_max, double(x.neighbour_parts));
        nb_sum += x.neighbour_parts;
        const double t_comp = (x.cells + x.cut_faces / 3.0) * cell_step_us * 1e-6;
        const double t_comm = (2.0 * x.neighbour_parts + 2.0 * log_p) * latency_us * 1e-6 +
                              8.0 * doubles_per_halo_cell * x.halo_cells / bytes_per_s;
        t_comp_max = std::max(t_comp_max, t_comp);
        t_comm_max = std::max(t_comm_max, t_comm);
        t_step_max = std::max(t_step_max, t_comp + t_comm);
      }
      const double ideal = n_cells * cell_step_us * 1e-6 / parts;
      std::printf("| %d | %.0f | %d | %.2f | %.3f | %.4f | %.4f | %.0f | %.1f | %.3f | %.3f |\n", level, n_cells, parts,
                  t_metis, largest / (n_cells / parts), halo_sum / n_cells, halo_ratio_max, nb_max, nb_sum / parts,
                  ideal / t_step_max, ideal / std::max(t_comp_max, t_comm_max));
      std::fflush(stdout);
    }
  }
  return 0;
}
