// The cell graph, its METIS partition and the exchange counts of each part, against counts
// made by hand on structured boxes and by brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <set>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_partition.hpp"
#include "test_meshes.hpp"

namespace {

using namespace dynstab;
using namespace dynstab::mesh;
using dynstab::mesh::test::box_mesh;
using dynstab::mesh::test::ring_mesh;

CellGraph graph_of(const UnstructuredMesh& m) {
  const MeshFaces faces = build_faces(m);
  return cell_graph(m.n_cells(), faces.owner, faces.neighbour);
}

// Cell (i, j, k) of box_mesh is i + nx (j + ny k).
std::vector<index_t> slabs_along_x(int nx, int ny, int nz, int n_slabs) {
  std::vector<index_t> part;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) part.push_back(static_cast<index_t>(i * n_slabs / nx));
  return part;
}

bool connected(const CellGraph& g, const std::vector<index_t>& part, index_t p) {
  const auto first = std::find(part.begin(), part.end(), p);
  if (first == part.end()) return false;
  std::vector<char> seen(part.size(), 0);
  std::queue<index_t> todo;
  todo.push(static_cast<index_t>(first - part.begin()));
  seen[static_cast<std::size_t>(todo.front())] = 1;
  std::size_t reached = 0;
  while (!todo.empty()) {
    const index_t c = todo.front();
    todo.pop();
    ++reached;
    for (index_t e = g.offsets[static_cast<std::size_t>(c)]; e < g.offsets[static_cast<std::size_t>(c) + 1]; ++e) {
      const index_t n = g.neighbours[static_cast<std::size_t>(e)];
      if (part[static_cast<std::size_t>(n)] == p && !seen[static_cast<std::size_t>(n)]) {
        seen[static_cast<std::size_t>(n)] = 1;
        todo.push(n);
      }
    }
  }
  return reached == static_cast<std::size_t>(std::count(part.begin(), part.end(), p));
}

TEST(CellGraph, HasOneEdgePerInternalFaceOfABox) {
  const int nx = 5, ny = 4, nz = 3;
  const CellGraph g = graph_of(box_mesh(nx, ny, nz));
  ASSERT_EQ(g.n_cells(), nx * ny * nz);
  EXPECT_EQ(g.n_edges(), (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1));
  // A corner cell has 3 neighbours, a cell inside 6: cell (1, 1, 1) = 1 + 5 (1 + 4).
  EXPECT_EQ(g.offsets[1] - g.offsets[0], 3);
  EXPECT_EQ(g.offsets[27] - g.offsets[26], 6);
  const std::vector<index_t> around(g.neighbours.begin() + g.offsets[26], g.neighbours.begin() + g.offsets[27]);
  EXPECT_EQ(around, (std::vector<index_t>{6, 21, 25, 27, 31, 46}));
}

TEST(PartExchanges, CountsTheHaloOfSlabsExactly) {
  const int nx = 8, ny = 5, nz = 3;
  const CellGraph g = graph_of(box_mesh(nx, ny, nz));
  const auto ex = part_exchanges(g, slabs_along_x(nx, ny, nz, 4), 4);
  ASSERT_EQ(ex.size(), 4u);
  for (int p = 0; p < 4; ++p) {
    const bool end = p == 0 || p == 3;
    EXPECT_EQ(ex[static_cast<std::size_t>(p)].cells, 2 * ny * nz) << p;
    EXPECT_EQ(ex[static_cast<std::size_t>(p)].halo_cells, (end ? 1 : 2) * ny * nz) << p;
    EXPECT_EQ(ex[static_cast<std::size_t>(p)].cut_faces, (end ? 1 : 2) * ny * nz) << p;
    EXPECT_EQ(ex[static_cast<std::size_t>(p)].neighbour_parts, end ? 1 : 2) << p;
  }
}

TEST(PartitionCells, BalancesConnectedPartsAndRepeatsItself) {
  const int n = 16;
  const CellGraph g = graph_of(box_mesh(n, n, n));
  for (int parts : {2, 3, 4, 8}) {
    const std::vector<index_t> part = partition_cells(g, parts);
    EXPECT_EQ(part, partition_cells(g, parts)) << parts << " parts: not reproducible";
    const auto ex = part_exchanges(g, part, parts);
    std::set<std::pair<index_t, index_t>> halo;  // brute force: (part, foreign cell) pairs
    for (index_t c = 0; c < g.n_cells(); ++c)
      for (index_t e = g.offsets[static_cast<std::size_t>(c)]; e < g.offsets[static_cast<std::size_t>(c) + 1]; ++e) {
        const index_t o = g.neighbours[static_cast<std::size_t>(e)];
        if (part[static_cast<std::size_t>(o)] != part[static_cast<std::size_t>(c)]) halo.emplace(part[static_cast<std::size_t>(c)], o);
      }
    index_t halo_sum = 0;
    for (int p = 0; p < parts; ++p) {
      const PartExchange& x = ex[static_cast<std::size_t>(p)];
      // METIS's default load imbalance is 3 % of the mean part.
      EXPECT_LE(x.cells, 1.03 * n * n * n / parts + 1) << parts << " parts, part " << p;
      EXPECT_GT(x.cells, 0);
      EXPECT_TRUE(connected(g, part, p)) << parts << " parts, part " << p;
      halo_sum += x.halo_cells;
    }
    EXPECT_EQ(halo_sum, static_cast<index_t>(halo.size())) << parts << " parts";
  }
  // Two parts of a cube: the best cut is one plane of n² faces; METIS comes within 25 %.
  const auto two = part_exchanges(g, partition_cells(g, 2), 2);
  EXPECT_LE(two[0].cut_faces, 1.25 * n * n);
  EXPECT_EQ(two[0].cut_faces, two[1].cut_faces);  // a cut face is cut for both parts
  EXPECT_EQ(two[0].neighbour_parts, 1);
}

TEST(PartitionCells, PartitionsPrismsAtAnAxis) {
  const UnstructuredMesh m = ring_mesh(12, 4, 10);
  const CellGraph g = graph_of(m);
  const std::vector<index_t> part = partition_cells(g, 3);
  for (index_t p = 0; p < 3; ++p) EXPECT_TRUE(connected(g, part, p)) << p;
}

TEST(PartitionCells, RefusesMeaninglessInput) {
  const CellGraph g = graph_of(box_mesh(2, 2, 1));
  EXPECT_THROW(partition_cells(g, 0), InputError);
  EXPECT_THROW(partition_cells(g, 5), InputError);  // 4 cells
  EXPECT_EQ(partition_cells(g, 1), std::vector<index_t>(4, 0));
  EXPECT_THROW(part_exchanges(g, std::vector<index_t>{0, 1, 2, 0}, 2), InputError);
  EXPECT_THROW(part_exchanges(g, std::vector<index_t>{0, 1}, 2), InputError);
  const std::vector<index_t> owner{0, 1}, neighbour{1, 1};
  try {
    cell_graph(2, owner, neighbour);
    FAIL() << "a face joining a cell to itself was accepted";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("internal face 1 joins cell 1 to itself"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cell_graph(2, owner, std::vector<index_t>{1, 2}), CheckError);
}

}  // namespace
