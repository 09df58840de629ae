// OpenFOAM polyMesh export: the files are read back by an independent little parser and
// checked for consistent counts, OpenFOAM's ordering rules and closed, positive cells; the
// binary files against OpenFOAM's own conversion; the case against checkMesh.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_quality.hpp"
#include "dynstab/polymesh.hpp"
#include "checkmesh.hpp"
#include "test_meshes.hpp"
#include "test_support.hpp"

namespace dynstab::mesh {
namespace {

namespace fs = std::filesystem;

// The text after the FoamFile header dictionary, without // comment lines.
std::string body_of(const fs::path& file) {
  const std::string s = read_file(file);
  const auto foam = s.find("FoamFile");
  EXPECT_NE(foam, std::string::npos) << file;
  std::istringstream is(s.substr(s.find('}', foam) + 1));
  std::string body;
  for (std::string line; std::getline(is, line);)
    if (line.rfind("//", 0) != 0) body += line + "\n";
  return body;
}

std::string header_entry(const fs::path& file, const std::string& key) {
  const std::string s = read_file(file);
  const auto k = s.find("    " + key + " ");
  if (k == std::string::npos) return {};
  const auto b = s.find_first_not_of(' ', k + 4 + key.size());
  return s.substr(b, s.find(';', b) - b);
}

// The whole header line of `key` (its value may hold ';', as arch does).
std::string header_line(const fs::path& file, const std::string& key) {
  const std::string s = read_file(file);
  const auto k = s.find("    " + key + " ");
  return k == std::string::npos ? std::string{} : s.substr(k, s.find('\n', k) - k);
}

// "N ( a b c ... )" with the brackets of faces and points read as separators.
std::vector<double> numbers_of(const std::string& body) {
  std::string t = body;
  for (char& c : t)
    if (c == '(' || c == ')') c = ' ';
  std::istringstream is(t);
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  return v;
}

struct PolyMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
  std::vector<int> owner, neighbour;
  struct Boundary {
    std::string name, type;
    int n_faces, start_face;
  };
  std::vector<Boundary> boundary;
};

PolyMesh read_polymesh(const fs::path& dir) {
  PolyMesh pm;
  {
    const auto v = numbers_of(body_of(dir / "points"));
    const auto n = static_cast<std::size_t>(v.at(0));
    EXPECT_EQ(v.size(), 1 + 3 * n);
    for (std::size_t i = 0; i < n; ++i) pm.points.emplace_back(v[1 + 3 * i], v[2 + 3 * i], v[3 + 3 * i]);
  }
  {
    const auto v = numbers_of(body_of(dir / "faces"));
    std::size_t k = 1;
    for (std::size_t f = 0; f < static_cast<std::size_t>(v.at(0)); ++f) {
      const auto n = static_cast<std::size_t>(v.at(k++));
      std::vector<int> face;
      for (std::size_t i = 0; i < n; ++i) face.push_back(static_cast<int>(v.at(k++)));
      pm.faces.push_back(face);
    }
    EXPECT_EQ(k, v.size());
  }
  for (auto [name, list] : {std::pair{"owner", &pm.owner}, std::pair{"neighbour", &pm.neighbour}}) {
    const auto v = numbers_of(body_of(dir / name));
    EXPECT_EQ(v.size(), 1 + static_cast<std::size_t>(v.at(0))) << name;
    for (std::size_t i = 1; i < v.size(); ++i) list->push_back(static_cast<int>(v[i]));
  }
  {
    std::istringstream is(body_of(dir / "boundary"));
    std::string tok;
    int n = 0;
    is >> n >> tok;  // count, "("
    for (int p = 0; p < n; ++p) {
      PolyMesh::Boundary b;
      is >> b.name >> tok;  // name, "{"
      while (is >> tok && tok != "}") {
        std::string value;
        std::getline(is, value, ';');
        value = value.substr(value.find_first_not_of(' '));
        if (tok == "type") b.type = value;
        if (tok == "nFaces") b.n_faces = std::stoi(value);
        if (tok == "startFace") b.start_face = std::stoi(value);
      }
      pm.boundary.push_back(b);
    }
  }
  return pm;
}

void check_polymesh(const UnstructuredMesh& m, const fs::path& dir) {
  const PolyMesh pm = read_polymesh(dir);
  ASSERT_EQ(pm.points.size(), static_cast<std::size_t>(m.n_nodes()));
  for (index_t n = 0; n < m.n_nodes(); ++n) {
    EXPECT_EQ(pm.points[n].x(), m.x[n]);  // shortest round-trip decimal: exact
    EXPECT_EQ(pm.points[n].z(), m.z[n]);
  }
  const int n_faces = static_cast<int>(pm.faces.size());
  const int n_internal = static_cast<int>(pm.neighbour.size());
  ASSERT_EQ(pm.owner.size(), pm.faces.size());
  EXPECT_EQ(header_entry(dir / "owner", "note"),
            "\"nPoints:" + std::to_string(m.n_nodes()) + "  nCells:" + std::to_string(m.n_cells()) +
                "  nFaces:" + std::to_string(n_faces) +
                "  nInternalFaces:" + std::to_string(n_internal) + "\"");
  // Internal faces: owner < neighbour, upper-triangular order.
  for (int f = 0; f < n_internal; ++f) {
    ASSERT_LT(pm.owner[f], pm.neighbour[f]);
    if (f > 0) {
      ASSERT_TRUE(pm.owner[f - 1] < pm.owner[f] ||
                  (pm.owner[f - 1] == pm.owner[f] && pm.neighbour[f - 1] < pm.neighbour[f]));
    }
  }
  // Boundary: patches in order, contiguous, covering every boundary face.
  ASSERT_EQ(pm.boundary.size(), m.patches.size());
  int start = n_internal;
  for (std::size_t p = 0; p < m.patches.size(); ++p) {
    EXPECT_EQ(pm.boundary[p].name, m.patches[p].family);
    EXPECT_EQ(pm.boundary[p].type, m.patches[p].kind == PatchKind::wall ? "wall" : "patch");
    EXPECT_EQ(pm.boundary[p].start_face, start);
    EXPECT_EQ(pm.boundary[p].n_faces, m.patches[p].n_faces());
    start += pm.boundary[p].n_faces;
  }
  EXPECT_EQ(start, n_faces);
  // Every cell closed and of the right volume, from the polyMesh alone: Σ ±S_f = 0 and
  // V = ⅓ Σ ±x̄_f·S_f with the node-mean fan (S_f = ½ Σ x_i × x_{i+1} for the loop).
  std::vector<Vec3> closure(static_cast<std::size_t>(m.n_cells()), Vec3::Zero());
  std::vector<double> volume(static_cast<std::size_t>(m.n_cells()), 0.0);
  std::vector<int> n_cell_faces(static_cast<std::size_t>(m.n_cells()), 0);
  for (int f = 0; f < n_faces; ++f) {
    const auto& face = pm.faces[f];
    Vec3 mean = Vec3::Zero(), s = Vec3::Zero();
    for (int v : face) mean += pm.points[v];
    mean /= static_cast<double>(face.size());
    for (std::size_t i = 0; i < face.size(); ++i)
      s += 0.5 * pm.points[face[i]].cross(pm.points[face[(i + 1) % face.size()]]);
    const double flux = mean.dot(s) / 3.0;
    closure[pm.owner[f]] += s;
    volume[pm.owner[f]] += flux;
    ++n_cell_faces[pm.owner[f]];
    if (f < n_internal) {
      closure[pm.neighbour[f]] -= s;
      volume[pm.neighbour[f]] -= flux;
      ++n_cell_faces[pm.neighbour[f]];
    }
  }
  for (index_t c = 0; c < m.n_cells(); ++c) {
    EXPECT_EQ(n_cell_faces[c], m.cell_size(c) == 8 ? 6 : 5);
    const CellMetrics cm = cell_metrics(m, c);
    EXPECT_LT(closure[c].norm(), 1e-12 * cm.area_sum) << "cell " << c;
    EXPECT_NEAR(volume[c], cm.volume, 1e-11 * std::abs(cm.volume)) << "cell " << c;
  }
}

TEST(PolyMesh, ExportOfADistortedBoxHasConsistentCountsOrderAndClosedCells) {
  const auto dir = test::scratch_dir() / "constant" / "polyMesh";
  const auto m = test::distorted_box_mesh(5, 4, 3, 0.2, 5);
  write_polymesh(dir, m);
  check_polymesh(m, dir);
}

TEST(PolyMesh, ExportOfTheRingWithPrismsHasConsistentCountsOrderAndClosedCells) {
  const auto dir = test::scratch_dir() / "constant" / "polyMesh";
  const auto m = test::ring_mesh(12, 3, 4, 1.0, 2.0, true);
  write_polymesh(dir, m);
  check_polymesh(m, dir);
}

TEST(PolyMesh, RewritingReplacesTheFolderAndLeavesNoTemporaries) {
  const auto root = test::scratch_dir();
  const auto dir = root / "polyMesh";
  write_polymesh(dir, test::box_mesh(4, 4, 4));
  { std::ofstream(dir / "stale") << "left from an older export"; }
  const auto m = test::box_mesh(2, 2, 2);
  write_polymesh(dir, m);
  EXPECT_FALSE(fs::exists(dir / "stale"));
  check_polymesh(m, dir);
  int n_entries = 0;
  for (const auto& e : fs::directory_iterator(root)) {
    ++n_entries;
    EXPECT_EQ(e.path().filename(), "polyMesh");
  }
  EXPECT_EQ(n_entries, 1);
}

// The lists of an OpenFOAM binary file after its header: each one's raw entries (n × bytes).
std::vector<std::string> binary_lists(const fs::path& file, std::size_t entry_bytes) {
  const std::string s = read_file(file);
  std::size_t at = s.find("//", s.find('}', s.find("FoamFile")));
  at = s.find('\n', at);
  std::vector<std::string> lists;
  while (true) {
    at = s.find_first_not_of(" \n", at);
    if (at == std::string::npos || s[at] < '0' || s[at] > '9') break;
    std::size_t len = 0;
    const std::size_t n = std::stoul(s.substr(at), &len);
    at = s.find_first_not_of(" \n", at + len);
    if (n == 0) {
      lists.emplace_back();
      continue;
    }
    EXPECT_EQ(s.at(at), '(') << file;
    lists.push_back(s.substr(at + 1, n * entry_bytes));
    at += 1 + n * entry_bytes;
    EXPECT_EQ(s.at(at), ')') << file;
    ++at;
  }
  return lists;
}

// The words and numbers of a text file after its header, comments and layout dropped.
std::vector<std::string> tokens_of(const fs::path& file) {
  std::string t = body_of(file);
  for (char& c : t)
    if (c == '(' || c == ')' || c == '{' || c == '}' || c == ';') c = ' ';
  std::istringstream is(t);
  std::vector<std::string> v;
  for (std::string w; is >> w;) v.push_back(w);
  return v;
}

std::string openfoam_env() { return "env WM_PROJECT_DIR=/usr/share/openfoam "; }

// OpenFOAM's own binary writer as the reference: foamFormatConvert rewrites the ASCII export
// in the format of the case's controlDict (binary: write_foam_system's), and the result must
// be the binary export, list by list and byte by byte. The ring has prisms (triangles among
// the faces); the single cube has no internal face (an empty neighbour list: its size alone).
TEST(PolyMesh, BinaryExportIsWhatOpenFoamWritesFromTheAsciiOne) {
  ASSERT_TRUE(test::have_program("foamFormatConvert")) << "install Debian's openfoam package";
  const auto root = test::scratch_dir();
  const std::pair<const char*, UnstructuredMesh> meshes[] = {
      {"ring", test::ring_mesh(12, 3, 4, 1.0, 2.0, true)}, {"cube", test::box_mesh(1, 1, 1)}};
  for (const auto& [mesh_name, m] : meshes) {
    SCOPED_TRACE(mesh_name);
    const fs::path converted = root / mesh_name / "converted", binary = root / mesh_name / "binary";
    write_foam_case(converted, m, FoamFormat::binary);
    write_polymesh(converted / foam_polymesh_dir, m, FoamFormat::ascii);
    EXPECT_EQ(header_entry(converted / foam_polymesh_dir / "owner", "format"), "ascii");
    const auto r = test::run_command(openfoam_env() + "foamFormatConvert -constant -case " + converted.string());
    ASSERT_EQ(r.status, 0) << r.output;
    write_foam_case(binary, m, FoamFormat::binary);
    const std::pair<const char*, std::size_t> lists[] = {
        {"points", 3 * sizeof(double)}, {"faces", sizeof(index_t)}, {"owner", sizeof(index_t)},
        {"neighbour", sizeof(index_t)}};
    for (const auto& [name, entry_bytes] : lists) {
      const fs::path ours = binary / foam_polymesh_dir / name, theirs = converted / foam_polymesh_dir / name;
      for (const char* key : {"format", "class", "arch", "note"})
        EXPECT_EQ(header_line(ours, key), header_line(theirs, key)) << name << " " << key;
      const auto a = binary_lists(ours, entry_bytes), b = binary_lists(theirs, entry_bytes);
      EXPECT_EQ(a.size(), std::string_view(name) == "faces" ? 2u : 1u) << name;
      EXPECT_TRUE(a == b) << name;
    }
    EXPECT_EQ(header_entry(binary / foam_polymesh_dir / "faces", "class"), "faceCompactList");
    EXPECT_EQ(header_entry(binary / foam_polymesh_dir / "points", "format"), "binary");
    const fs::path boundary = fs::path(foam_polymesh_dir) / "boundary";
    EXPECT_EQ(tokens_of(binary / boundary), tokens_of(converted / boundary));
    EXPECT_EQ(header_entry(binary / boundary, "format"), "ascii");  // as OpenFOAM keeps it
    const auto check = test::run_checkmesh(binary);
    EXPECT_TRUE(check.mesh_ok) << check.output;
  }
}

// checkMesh (OpenFOAM v1912) on the exported case as written: the system/ dictionaries are
// enough for it to run, it accepts the mesh in either format and prints the quality report's
// figures.
class PolyMeshCheckMesh : public ::testing::TestWithParam<FoamFormat> {};

TEST_P(PolyMeshCheckMesh, AcceptsTheRingWithPrismsAndPrintsTheReportsFigures) {
  const auto root = test::scratch_dir();
  const auto m = test::ring_mesh(12, 3, 4, 1.0, 2.0, true);
  write_foam_case(root, m, GetParam());
  for (const char* f : foam_system_files) EXPECT_TRUE(fs::exists(root / foam_system_dir / f)) << f;
  EXPECT_EQ(header_entry(root / foam_polymesh_dir / "owner", "format"), foam_format_name(GetParam()));
  const auto r = test::run_checkmesh(root);
  EXPECT_TRUE(r.mesh_ok) << r.output;
  test::expect_report_matches_checkmesh(compute_quality(m), r);
}

// Random node displacements warp every quad, so checkMesh's face centres (area-magnitude
// weights) and cell centres (face pyramids) differ from mesh_metrics' (projected weights,
// tetrahedra): the report must use checkMesh's to print its figures.
TEST_P(PolyMeshCheckMesh, PrintsTheReportsFiguresOnWarpedFaces) {
  const auto root = test::scratch_dir();
  const auto m = test::distorted_box_mesh(5, 4, 3, 0.2, 5);
  write_foam_case(root, m, GetParam());
  const auto r = test::run_checkmesh(root);
  EXPECT_TRUE(r.mesh_ok) << r.output;
  test::expect_report_matches_checkmesh(compute_quality(m), r);
}

INSTANTIATE_TEST_SUITE_P(Formats, PolyMeshCheckMesh,
                         ::testing::Values(FoamFormat::ascii, FoamFormat::binary),
                         [](const auto& format) { return std::string(foam_format_name(format.param)); });

}  // namespace
}  // namespace dynstab::mesh
