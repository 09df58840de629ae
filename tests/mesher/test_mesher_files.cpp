// The mesh stage's files: mesh.cgns read back, accepted by cgnscheck and by VTK's
// vtkCGNSReader (ParaView) with every cell and patch; mesh_quality.json; the OpenFOAM case,
// whose checkMesh report is the quality report's.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "dynstab/atomic_file.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/mesher.hpp"
#include "checkmesh.hpp"
#include "geometry_fixture.hpp"
#include "test_support.hpp"

namespace dynstab::mesher {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path stage_dir(const std::string& name = "stage") {
  const fs::path d = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "mesher" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(MeshStage, WritesAMeshThatCgnscheckAndVtkReadWithEveryCellAndPatch) {
  test::basic_finner_report();  // geometry.json
  const fs::path out = stage_dir();
  MeshConfig c;
  c.level = 0;
  c.polymesh = true;
  const MeshStageReport r = run_mesh_stage(test::geometry_dir(), c, out);
  ASSERT_TRUE(fs::exists(out / mesh::mesh_file));

  // Read back: the same cells and patches.
  const mesh::UnstructuredMesh m = mesh::read_cgns(out / mesh::mesh_file);
  EXPECT_EQ(m.n_cells(), r.quality.n_cells);
  const std::vector<std::string> families = {"nose", "body", "base", "fin1", "fin2", "fin3", "fin4", "farfield", "outlet"};
  ASSERT_EQ(m.patches.size(), families.size());
  for (std::size_t p = 0; p < families.size(); ++p) {
    EXPECT_EQ(m.patches[p].family, families[p]);
    EXPECT_GT(m.patches[p].n_faces(), 0) << families[p];
  }

  // cgnscheck prints ERROR lines (and exits 0 either way).
  if (mesh::test::have_program("cgnscheck")) {
    const auto check = mesh::test::run_command("cgnscheck -w3 " + (out / mesh::mesh_file).string());
    EXPECT_EQ(check.output.find("ERROR"), std::string::npos) << check.output;
  }
  // ParaView's reader: one zone with every cell, one block per patch with its faces.
  if (fs::exists("/usr/bin/python3")) {
    const auto probe = mesh::test::run_command(std::string("/usr/bin/python3 ") + MESH_IO_VTK_PROBE + " " +
                                               (out / mesh::mesh_file).string());
    ASSERT_EQ(probe.status, 0) << probe.output;
    const json j = json::parse(probe.output.substr(probe.output.find('{')));
    ASSERT_EQ(j["zones"].size(), 1u) << probe.output;
    EXPECT_EQ(j["zones"][0]["cells"].get<int>(), m.n_cells());
    std::map<std::string, int> seen;
    for (const auto& p : j["patches"]) seen[p["name"].get<std::string>()] = p["cells"].get<int>();
    for (const mesh::Patch& p : m.patches) EXPECT_EQ(seen[p.family], p.n_faces()) << p.family << "\n" << probe.output;
  }

  // Quality report: counts, per-patch faces, areas against geometry.json.
  const json q = json::parse(read_file(out / mesh::quality_file));
  EXPECT_EQ(q["n_cells"].get<int>(), m.n_cells());
  EXPECT_EQ(q["mesher"]["level"].get<int>(), 0);
  EXPECT_LT(std::abs(q["mesher"]["patch_area"]["fin1"]["relative_error"].get<double>()), 5e-3);
  EXPECT_LT(std::abs(q["mesher"]["fluid_volume_relative_error"].get<double>()), 5e-3);
  EXPECT_GT(q["min_scaled_jacobian"].get<double>(), 0.0);

  // The OpenFOAM case on request, which checkMesh runs on as written and reports as the
  // quality report does. The default level 0 fails one of its checks: 92 prisms on the axis
  // of the far wake (centroids at x = 74 D; 32 D long, 0.22 D in radius) have aspect ratios
  // up to 2202, above its threshold of 1000.
  for (const char* f : mesh::foam_polymesh_files) EXPECT_TRUE(fs::exists(out / mesh::foam_polymesh_dir / f)) << f;
  for (const char* f : mesh::foam_system_files) EXPECT_TRUE(fs::exists(out / mesh::foam_system_dir / f)) << f;
  const auto check = mesh::test::run_checkmesh(out);
  mesh::test::expect_report_matches_checkmesh(r.quality, check);
  EXPECT_DOUBLE_EQ(q["mean_non_orthogonality_deg"].get<double>(), r.quality.mean_non_orthogonality);
  EXPECT_DOUBLE_EQ(q["max_skewness"].get<double>(), r.quality.max_skewness);
  EXPECT_GT(r.quality.max_aspect_ratio, 1000.0);
  EXPECT_TRUE(check.high_aspect_ratio) << check.output;
  EXPECT_EQ(check.failed_checks, 1) << check.output;
}

// Capping the wake spacing (wake_max_spacing = 1.3 D, 3.9 D at level 0) shortens those prisms
// to aspect ratios of 305: checkMesh passes the level-0 mesh in either format, with the
// report's figures.
TEST(MeshStage, WritesAnOpenFoamCaseThatCheckMeshPassesInEitherFormat) {
  test::basic_finner_report();  // geometry.json
  MeshConfig c;
  c.level = 0;
  c.wake_max_spacing = 1.3;
  c.polymesh = true;
  for (const mesh::FoamFormat format : {mesh::FoamFormat::ascii, mesh::FoamFormat::binary}) {
    c.polymesh_format = format;
    const fs::path out = stage_dir(std::string("openfoam_") + std::string(mesh::foam_format_name(format)));
    const MeshStageReport r = run_mesh_stage(test::geometry_dir(), c, out);
    EXPECT_NE(read_file(out / mesh::foam_polymesh_dir / "owner").find(
                  "format      " + std::string(mesh::foam_format_name(format)) + ";"),
              std::string::npos);
    EXPECT_NE(read_file(out / mesh::foam_system_dir / "controlDict").find(
                  "writeFormat     " + std::string(mesh::foam_format_name(format)) + ";"),
              std::string::npos);
    const auto check = mesh::test::run_checkmesh(out);
    EXPECT_TRUE(check.mesh_ok) << mesh::foam_format_name(format) << "\n" << check.output;
    mesh::test::expect_report_matches_checkmesh(r.quality, check);
  }
}

}  // namespace
}  // namespace dynstab::mesher
