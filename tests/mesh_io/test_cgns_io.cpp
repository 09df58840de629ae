// CGNS file contract: exact round trip, the file's layout, error messages, atomic writes,
// cgnscheck, and what VTK's vtkCGNSReader (ParaView) sees.
#include <cgnslib.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "test_meshes.hpp"
#include "test_support.hpp"

namespace dynstab::mesh {
namespace {

namespace fs = std::filesystem;

void expect_same_mesh(const UnstructuredMesh& a, const UnstructuredMesh& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.cell_offsets, b.cell_offsets);
  EXPECT_EQ(a.cell_nodes, b.cell_nodes);
  ASSERT_EQ(a.patches.size(), b.patches.size());
  for (std::size_t p = 0; p < a.patches.size(); ++p) {
    EXPECT_EQ(a.patches[p].family, b.patches[p].family);
    EXPECT_EQ(a.patches[p].kind, b.patches[p].kind) << a.patches[p].family;
    EXPECT_EQ(a.patches[p].face_offsets, b.patches[p].face_offsets) << a.patches[p].family;
    EXPECT_EQ(a.patches[p].face_nodes, b.patches[p].face_nodes) << a.patches[p].family;
  }
}

// The test meshes with the contract's family names, so the files look like the mesher's.
UnstructuredMesh named_ring(bool interleave) {
  auto m = test::ring_mesh(12, 3, 4, 1.0, 2.0, interleave);
  m.patches[0].family = std::string(family_body);
  m.patches[1].family = std::string(family_farfield);
  m.patches[2].family = std::string(family_outlet);
  // Split the body into a nose and a fin to have several walls.
  Patch& body = m.patches[0];
  Patch nose = test::make_patch(std::string(family_nose), PatchKind::wall);
  Patch fin = test::make_patch(family_fin(1), PatchKind::wall);
  Patch rest = test::make_patch(std::string(family_body), PatchKind::wall);
  for (index_t f = 0; f < body.n_faces(); ++f) {
    Patch& to = f < 12 ? nose : f < 15 ? fin : rest;
    to.face_nodes.insert(to.face_nodes.end(), body.face_nodes.begin() + body.face_offsets[f],
                         body.face_nodes.begin() + body.face_offsets[f + 1]);
    to.face_offsets.push_back(static_cast<index_t>(to.face_nodes.size()));
  }
  m.patches = {nose, rest, fin, m.patches[1], m.patches[2]};
  return m;
}

TEST(CgnsIo, RoundTripOfADistortedBoxIsExact) {
  const auto dir = test::scratch_dir();
  const auto m = test::distorted_box_mesh(5, 4, 3, 0.2, 11);
  write_cgns(dir / mesh_file, m);
  expect_same_mesh(m, read_cgns(dir / mesh_file));
}

TEST(CgnsIo, RoundTripOfHexasAndPentasWithMixedPatchesIsExact) {
  const auto dir = test::scratch_dir();
  for (bool interleave : {false, true}) {
    const auto m = named_ring(interleave);
    write_cgns(dir / mesh_file, m);
    expect_same_mesh(m, read_cgns(dir / mesh_file));
  }
}

struct SectionRow {
  std::string name;
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start, end;
};

TEST(CgnsIo, FileHasTypedSectionsFamilyBcsWithFaceCenterRangesAndFamilies) {
  const auto dir = test::scratch_dir();
  const auto m = named_ring(false);
  const index_t n_hexa = 12 * 2 * 4, n_penta = 12 * 4;
  write_cgns(dir / mesh_file, m);

  int fn = 0;
  ASSERT_EQ(cg_open((dir / mesh_file).c_str(), CG_MODE_READ, &fn), CG_OK);
  int file_type = 0;
  cg_get_file_type(fn, &file_type);
  EXPECT_EQ(file_type, CG_FILE_HDF5);
  char name[33];
  int cell_dim = 0, phys_dim = 0;
  ASSERT_EQ(cg_base_read(fn, 1, name, &cell_dim, &phys_dim), CG_OK);
  EXPECT_STREQ(name, cgns_base_name);
  EXPECT_EQ(cell_dim, 3);
  EXPECT_EQ(phys_dim, 3);
  cgsize_t size[3];
  ASSERT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
  EXPECT_STREQ(name, cgns_zone_name);
  EXPECT_EQ(size[0], m.n_nodes());
  EXPECT_EQ(size[1], m.n_cells());

  int n_sections = 0;
  cg_nsections(fn, 1, 1, &n_sections);
  std::vector<SectionRow> rows;
  for (int s = 1; s <= n_sections; ++s) {
    SectionRow r;
    int nb, pf;
    ASSERT_EQ(cg_section_read(fn, 1, 1, s, name, &r.type, &r.start, &r.end, &nb, &pf), CG_OK);
    r.name = name;
    rows.push_back(r);
  }
  // Cells, then per patch its quads and (farfield, outlet) its axis triangles.
  const std::vector<std::pair<std::string, CGNS_ENUMT(ElementType_t)>> expected_sections = {
      {"cells_HEXA_8", CGNS_ENUMV(HEXA_8)}, {"cells_PENTA_6", CGNS_ENUMV(PENTA_6)},
      {"nose", CGNS_ENUMV(QUAD_4)},         {"body", CGNS_ENUMV(QUAD_4)},
      {"fin1", CGNS_ENUMV(QUAD_4)},         {"farfield", CGNS_ENUMV(QUAD_4)},
      {"farfield_TRI_3", CGNS_ENUMV(TRI_3)}, {"outlet", CGNS_ENUMV(QUAD_4)},
      {"outlet_TRI_3", CGNS_ENUMV(TRI_3)}};
  ASSERT_EQ(rows.size(), expected_sections.size());
  cgsize_t next = 1;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].name, expected_sections[k].first);
    EXPECT_EQ(rows[k].type, expected_sections[k].second) << rows[k].name;
    EXPECT_EQ(rows[k].start, next) << rows[k].name;
    next = rows[k].end + 1;
  }
  EXPECT_EQ(rows[0].end, n_hexa);
  EXPECT_EQ(rows[1].end, n_hexa + n_penta);
  EXPECT_EQ(rows[6].end - rows[6].start + 1, 12);  // one axis triangle per sector
  // The patches' element ranges, in order.
  std::map<std::string, std::pair<cgsize_t, cgsize_t>> patch_range;
  next = n_hexa + n_penta + 1;
  for (const Patch& p : m.patches) {
    patch_range[p.family] = {next, next + p.n_faces() - 1};
    next += p.n_faces();
  }

  int n_bocos = 0;
  cg_nbocos(fn, 1, 1, &n_bocos);
  ASSERT_EQ(n_bocos, 5);
  const std::map<std::string, CGNS_ENUMT(BCType_t)> expected_type = {
      {"nose", CGNS_ENUMV(BCWall)},         {"body", CGNS_ENUMV(BCWall)},
      {"fin1", CGNS_ENUMV(BCWall)},         {"farfield", CGNS_ENUMV(BCFarfield)},
      {"outlet", CGNS_ENUMV(BCOutflow)}};
  for (int b = 1; b <= n_bocos; ++b) {
    CGNS_ENUMT(BCType_t) type;
    CGNS_ENUMT(PointSetType_t) ptset;
    cgsize_t npnts, nl;
    int ni[3], nds;
    CGNS_ENUMT(DataType_t) dt;
    ASSERT_EQ(cg_boco_info(fn, 1, 1, b, name, &type, &ptset, &npnts, ni, &nl, &dt, &nds), CG_OK);
    EXPECT_EQ(type, CGNS_ENUMV(FamilySpecified)) << name;
    EXPECT_EQ(ptset, CGNS_ENUMV(PointRange));
    ASSERT_EQ(npnts, 2);
    cgsize_t range[2];
    cg_boco_read(fn, 1, 1, b, range, nullptr);
    ASSERT_TRUE(patch_range.count(name)) << name;
    EXPECT_EQ(range[0], patch_range[name].first) << name;
    EXPECT_EQ(range[1], patch_range[name].second) << name;
    CGNS_ENUMT(GridLocation_t) loc;
    cg_boco_gridlocation_read(fn, 1, 1, b, &loc);
    EXPECT_EQ(loc, CGNS_ENUMV(FaceCenter)) << name;
    cg_goto(fn, 1, "Zone_t", 1, "ZoneBC_t", 1, "BC_t", b, "end");
    char fam[33] = "";
    ASSERT_EQ(cg_famname_read(fam), CG_OK);
    EXPECT_STREQ(fam, name);
  }
  int n_families = 0;
  cg_nfamilies(fn, 1, &n_families);
  ASSERT_EQ(n_families, 5);
  for (int f = 1; f <= n_families; ++f) {
    int nfbc, ngeo;
    cg_family_read(fn, 1, f, name, &nfbc, &ngeo);
    ASSERT_EQ(nfbc, 1) << name;
    char bcname[33];
    CGNS_ENUMT(BCType_t) type;
    cg_fambc_read(fn, 1, f, 1, bcname, &type);
    EXPECT_EQ(type, expected_type.at(name)) << name;
  }
  cg_close(fn);
}

TEST(CgnsIo, ReadingAMissingFileNamesIt) {
  const auto path = test::scratch_dir() / "nothing_here.cgns";
  try {
    read_cgns(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing_here.cgns: no such file"), std::string::npos)
        << e.what();
  }
}

TEST(CgnsIo, ReadingAFileWithoutTheBaseOrZoneNamesWhatIsMissing) {
  const auto dir = test::scratch_dir();
  const auto path = dir / "foreign.cgns";
  int fn = 0, base = 0, zone = 0;
  ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK);
  cg_base_write(fn, "other", 3, 3, &base);
  cg_close(fn);
  try {
    read_cgns(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.cgns: no base 'dynstab'"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK);
  cg_base_write(fn, cgns_base_name, 3, 3, &base);
  cgsize_t size[3] = {8, 1, 0};
  cg_zone_write(fn, base, "other_zone", size, CGNS_ENUMV(Unstructured), &zone);
  cg_close(fn);
  try {
    read_cgns(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no zone 'fluid'"), std::string::npos) << e.what();
  }
}

TEST(CgnsIo, ReadingAPatchSectionWithoutItsBcNamesTheSection) {
  const auto dir = test::scratch_dir();
  const auto path = dir / mesh_file;
  write_cgns(path, test::box_mesh(2, 2, 2));
  int fn = 0;
  ASSERT_EQ(cg_open(path.c_str(), CG_MODE_MODIFY, &fn), CG_OK);
  ASSERT_EQ(cg_goto(fn, 1, "Zone_t", 1, "ZoneBC_t", 1, "end"), CG_OK);
  ASSERT_EQ(cg_delete_node("ymax"), CG_OK);
  cg_close(fn);
  try {
    read_cgns(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("patch section ymax (elements 21..24) has no BC_t"),
              std::string::npos)
        << e.what();
  }
}

TEST(CgnsIo, AFailedWriteLeavesThePreviousFileIntact) {
  const auto dir = test::scratch_dir();
  const auto path = dir / mesh_file;
  const auto good = test::box_mesh(2, 2, 2);
  write_cgns(path, good);
  auto bad = good;
  bad.cell_nodes[3] = 1000;  // no such node
  EXPECT_THROW(write_cgns(path, bad), IoError);
  expect_same_mesh(good, read_cgns(path));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename(), mesh_file) << "left behind: " << entry.path();
}

TEST(CgnsIo, CgnscheckReportsNoErrorsOrWarnings) {
  if (!test::have_program("cgnscheck")) GTEST_SKIP() << "cgnscheck (cgns-convert) not installed";
  const auto dir = test::scratch_dir();
  for (bool interleave : {false, true}) {
    const auto path = dir / (interleave ? "mixed_cells.cgns" : "typed_cells.cgns");
    write_cgns(path, named_ring(interleave));
    const auto r = test::run_command("cgnscheck -w3 " + path.string());
    // cgnscheck prints "ERROR:" / "WARNING:" lines and exits 0 either way.
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("ERROR"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("checking zone \"fluid\""), std::string::npos) << r.output;
  }
}

TEST(CgnsIo, VtkCgnsReaderSeesEveryCellAndEveryPatch) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 not installed";
  const auto dir = test::scratch_dir();
  for (bool interleave : {false, true}) {
    const auto m = named_ring(interleave);
    const auto path = dir / (interleave ? "mixed_cells.cgns" : "typed_cells.cgns");
    write_cgns(path, m);
    const auto r =
        test::run_command(std::string("/usr/bin/python3 ") + MESH_IO_VTK_PROBE + " " + path.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    ASSERT_EQ(j.at("zones").size(), 1u) << r.output;
    EXPECT_EQ(j["zones"][0].at("cells").get<int>(), m.n_cells());
    EXPECT_EQ(j["zones"][0].at("points").get<int>(), m.n_nodes());
    std::map<std::string, int> seen;
    for (const auto& p : j.at("patches")) seen[p.at("name").get<std::string>()] = p.at("cells");
    ASSERT_EQ(seen.size(), m.patches.size()) << r.output;
    for (const Patch& p : m.patches) {
      ASSERT_TRUE(seen.count(p.family)) << p.family << " missing in\n" << r.output;
      EXPECT_EQ(seen[p.family], p.n_faces()) << p.family;
    }
  }
}

}  // namespace
}  // namespace dynstab::mesh
