// CGNS/HDF5 reading and writing of the UnstructuredMesh (layout in mesh.hpp), with libcgns
// 3.4's mid-level API (32-bit cgsize_t).
#include <cgnslib.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cgns_file.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"

static_assert(sizeof(cgsize_t) == sizeof(dynstab::mesh::index_t),
              "dynstab::mesh::index_t must match libcgns's cgsize_t");

namespace dynstab::mesh {

std::recursive_mutex& cgns_library_mutex() {
  static std::recursive_mutex m;
  return m;
}

namespace {

namespace fs = std::filesystem;

constexpr const char* cells_hexa_name = "cells_HEXA_8";
constexpr const char* cells_penta_name = "cells_PENTA_6";
constexpr const char* cells_mixed_name = "cells_MIXED";


CGNS_ENUMT(BCType_t) bc_type_of(PatchKind kind) {
  switch (kind) {
    case PatchKind::wall: return CGNS_ENUMV(BCWall);
    case PatchKind::farfield: return CGNS_ENUMV(BCFarfield);
    case PatchKind::outlet: return CGNS_ENUMV(BCOutflow);
  }
  return CGNS_ENUMV(BCTypeNull);
}

bool kind_of_bc_type(CGNS_ENUMT(BCType_t) type, PatchKind& kind) {
  switch (type) {
    case CGNS_ENUMV(BCWall):
    case CGNS_ENUMV(BCWallInviscid):
    case CGNS_ENUMV(BCWallViscous):
    case CGNS_ENUMV(BCWallViscousHeatFlux):
    case CGNS_ENUMV(BCWallViscousIsothermal):
    case CGNS_ENUMV(BCSymmetryPlane): kind = PatchKind::wall; return true;
    case CGNS_ENUMV(BCFarfield):
    case CGNS_ENUMV(BCInflow):
    case CGNS_ENUMV(BCInflowSupersonic):
    case CGNS_ENUMV(BCInflowSubsonic): kind = PatchKind::farfield; return true;
    case CGNS_ENUMV(BCOutflow):
    case CGNS_ENUMV(BCOutflowSubsonic):
    case CGNS_ENUMV(BCOutflowSupersonic):
    case CGNS_ENUMV(BCExtrapolate): kind = PatchKind::outlet; return true;
    default: return false;
  }
}

// 1-based connectivity of elements [first, last) of a CSR list, as one typed section
// (all elements of `npe` nodes) or MIXED (each element prefixed by its type).
// CGNS 3.4 stores MIXED with an ElementStartOffset array too: `start` receives it.
std::vector<cgsize_t> connectivity(const std::vector<index_t>& offsets,
                                   const std::vector<index_t>& nodes, index_t first, index_t last,
                                   bool mixed, std::vector<cgsize_t>* start = nullptr) {
  std::vector<cgsize_t> conn;
  if (start) start->assign(1, 0);
  conn.reserve(static_cast<std::size_t>(offsets[last] - offsets[first]) +
               (mixed ? static_cast<std::size_t>(last - first) : 0));
  for (index_t e = first; e < last; ++e) {
    const index_t n = offsets[e + 1] - offsets[e];
    if (mixed) {
      CGNS_ENUMT(ElementType_t) t = CGNS_ENUMV(ElementTypeNull);
      switch (n) {
        case 3: t = CGNS_ENUMV(TRI_3); break;
        case 4: t = CGNS_ENUMV(QUAD_4); break;
        case 6: t = CGNS_ENUMV(PENTA_6); break;
        case 8: t = CGNS_ENUMV(HEXA_8); break;
        default: break;
      }
      conn.push_back(static_cast<cgsize_t>(t));
    }
    for (index_t k = offsets[e]; k < offsets[e + 1]; ++k) conn.push_back(nodes[k] + 1);
    if (start) start->push_back(static_cast<cgsize_t>(conn.size()));
  }
  return conn;
}

void check_mesh_for_writing(const UnstructuredMesh& mesh, const std::string& shown) {
  const auto n_nodes = static_cast<std::size_t>(mesh.n_nodes());
  if (mesh.y.size() != n_nodes || mesh.z.size() != n_nodes)
    throw IoError(shown + ": mesh x, y, z have different lengths");
  if (mesh.n_nodes() == 0 || mesh.n_cells() <= 0)
    throw IoError(shown + ": mesh has no nodes or no cells");
  auto check_csr = [&](const std::vector<index_t>& off, const std::vector<index_t>& nodes,
                       std::initializer_list<index_t> sizes, const std::string& what) {
    if (off.empty() || off.front() != 0 ||
        static_cast<std::size_t>(off.back()) != nodes.size())
      throw IoError(shown + ": " + what + " offsets do not span the node list");
    for (std::size_t e = 0; e + 1 < off.size(); ++e) {
      const index_t n = off[e + 1] - off[e];
      if (std::find(sizes.begin(), sizes.end(), n) == sizes.end())
        throw IoError(shown + ": " + what + " element " + std::to_string(e) + " has " +
                      std::to_string(n) + " nodes");
    }
    for (index_t v : nodes)
      if (v < 0 || v >= mesh.n_nodes())
        throw IoError(shown + ": " + what + " refers to node " + std::to_string(v) +
                      ", outside 0.." + std::to_string(mesh.n_nodes() - 1));
  };
  check_csr(mesh.cell_offsets, mesh.cell_nodes, {6, 8}, "cell");
  std::vector<std::string> names;
  for (const Patch& p : mesh.patches) {
    if (p.family.empty() || p.family.size() > 26)  // room for the "_TRI_3" section suffix
      throw IoError(shown + ": patch family '" + p.family + "' must have 1 to 26 characters");
    if (p.family.size() >= 6 && p.family.ends_with("_TRI_3"))
      throw IoError(shown + ": patch family '" + p.family + "' may not end in _TRI_3");
    if (p.family.rfind("cells_", 0) == 0 || p.family == "GridCoordinates" ||
        p.family == "ZoneBC" || p.family == "ZoneType")
      throw IoError(shown + ": patch family '" + p.family + "' is a reserved name");
    names.push_back(p.family);
    check_csr(p.face_offsets, p.face_nodes, {3, 4}, "patch '" + p.family + "'");
  }
  std::sort(names.begin(), names.end());
  if (auto it = std::adjacent_find(names.begin(), names.end()); it != names.end())
    throw IoError(shown + ": two patches have the family '" + *it + "'");
}

}  // namespace

void write_cgns(const fs::path& path, const UnstructuredMesh& mesh) {
  const std::string shown = path.string();
  check_mesh_for_writing(mesh, shown);
  AtomicOutput out(path);
  {
    CgnsFile file(out.temp_path(), CG_MODE_WRITE, shown);
    const int fn = file.fn();
    int base = 0, zone = 0;
    file.check(cg_base_write(fn, cgns_base_name, 3, 3, &base), "write base");
    // Lengths are in units of D: non-dimensional, reference length not stored.
    file.check(cg_goto(fn, base, "end"), "go to base");
    file.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)),
               "write DataClass");
    for (const Patch& p : mesh.patches) {
      int fam = 0, fambc = 0;
      file.check(cg_family_write(fn, base, p.family.c_str(), &fam), "write family " + p.family);
      file.check(cg_fambc_write(fn, base, fam, "FamBC", bc_type_of(p.kind), &fambc),
                 "write FamilyBC of " + p.family);
    }
    cgsize_t size[3] = {mesh.n_nodes(), mesh.n_cells(), 0};
    file.check(cg_zone_write(fn, base, cgns_zone_name, size, CGNS_ENUMV(Unstructured), &zone),
               "write zone");

    // 1. Coordinates.
    int coord = 0;
    const std::pair<const char*, const std::vector<double>*> coords[] = {
        {"CoordinateX", &mesh.x}, {"CoordinateY", &mesh.y}, {"CoordinateZ", &mesh.z}};
    const float length_exponents[5] = {0.0f, 1.0f, 0.0f, 0.0f, 0.0f};  // M L T Θ angle
    for (const auto& [name, values] : coords) {
      file.check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), name, values->data(),
                                &coord),
                 std::string("write ") + name);
      file.check(cg_goto(fn, base, "Zone_t", zone, "GridCoordinates", 0, name, 0, "end"),
                 std::string("go to ") + name);
      file.check(cg_exponents_write(CGNS_ENUMV(RealSingle), length_exponents),
                 std::string("write DimensionalExponents of ") + name);
    }

    // 2. Cells: one section per type if the cells come grouped by type, else MIXED.
    const index_t n_cells = mesh.n_cells();
    index_t n_runs = 1;
    for (index_t c = 1; c < n_cells; ++c)
      if (mesh.cell_size(c) != mesh.cell_size(c - 1)) ++n_runs;
    int section = 0;
    if (n_runs <= 2) {
      for (index_t first = 0; first < n_cells;) {
        index_t last = first + 1;
        while (last < n_cells && mesh.cell_size(last) == mesh.cell_size(first)) ++last;
        const bool hexa = mesh.cell_size(first) == 8;
        const auto conn = connectivity(mesh.cell_offsets, mesh.cell_nodes, first, last, false);
        file.check(cg_section_write(fn, base, zone, hexa ? cells_hexa_name : cells_penta_name,
                                    hexa ? CGNS_ENUMV(HEXA_8) : CGNS_ENUMV(PENTA_6), first + 1,
                                    last, 0, conn.data(), &section),
                   "write cell section");
        first = last;
      }
    } else {
      std::vector<cgsize_t> start;
      const auto conn = connectivity(mesh.cell_offsets, mesh.cell_nodes, 0, n_cells, true, &start);
      file.check(cg_poly_section_write(fn, base, zone, cells_mixed_name, CGNS_ENUMV(MIXED), 1,
                                       n_cells, 0, conn.data(), start.data(), &section),
                 "write cell section");
    }

    // 3. Patches: the quads as a QUAD_4 section named by the family, the triangles as a
    // TRI_3 section (named <family>_TRI_3 after quads), one BC_t over both. Not MIXED:
    // cgnscheck 3.4.0 misreads MIXED boundary sections. The BC is FamilySpecified with the
    // FamilyName; the family's FamilyBC_t holds the physical type (VTK 9.1's reader only
    // shows FamilySpecified BCs as patches).
    cgsize_t next = n_cells + 1;
    for (const Patch& p : mesh.patches) {
      const index_t nf = p.n_faces();
      if (nf == 0) continue;  // an empty patch keeps its Family_t only
      const cgsize_t first = next;
      for (const index_t npe : {4, 3}) {
        std::vector<cgsize_t> conn;
        index_t n_elem = 0;
        for (index_t f = 0; f < nf; ++f) {
          if (p.face_offsets[f + 1] - p.face_offsets[f] != npe) continue;
          ++n_elem;
          for (index_t k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
            conn.push_back(p.face_nodes[k] + 1);
        }
        if (n_elem == 0) continue;
        const std::string name = next == first ? p.family : p.family + "_TRI_3";
        file.check(cg_section_write(fn, base, zone, name.c_str(),
                                    npe == 4 ? CGNS_ENUMV(QUAD_4) : CGNS_ENUMV(TRI_3), next,
                                    next + n_elem - 1, 0, conn.data(), &section),
                   "write section " + name);
        next += n_elem;
      }
      int bc = 0;
      const cgsize_t range[2] = {first, next - 1};
      file.check(cg_boco_write(fn, base, zone, p.family.c_str(), CGNS_ENUMV(FamilySpecified),
                               CGNS_ENUMV(PointRange), 2, range, &bc),
                 "write BC " + p.family);
      file.check(cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(FaceCenter)),
                 "write GridLocation of BC " + p.family);
      file.check(cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end"),
                 "go to BC " + p.family);
      file.check(cg_famname_write(p.family.c_str()), "write FamilyName of BC " + p.family);
    }
    file.close();
  }
  out.commit();
}

namespace {

struct SectionInfo {
  std::string name;
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start, end;
  std::string family;
  int index;
};

struct BcInfo {
  std::string name;
  CGNS_ENUMT(BCType_t) type;
  cgsize_t start = 0, end = -1;  // element range, from PointRange or a contiguous PointList
  std::string family;
};

// Reads a section's connectivity as a CSR list (0-based nodes), appended to off/nodes.
void read_elements(const CgnsFile& file, int base, int zone, const SectionInfo& s,
                   std::vector<index_t>& off, std::vector<index_t>& nodes, bool volume) {
  cgsize_t data_size = 0;
  file.check(cg_ElementDataSize(file.fn(), base, zone, s.index, &data_size),
             "read size of section " + s.name);
  const cgsize_t n_elem = s.end - s.start + 1;
  std::vector<cgsize_t> conn(static_cast<std::size_t>(data_size));
  if (s.type == CGNS_ENUMV(MIXED)) {
    std::vector<cgsize_t> start(static_cast<std::size_t>(n_elem) + 1);
    file.check(cg_poly_elements_read(file.fn(), base, zone, s.index, conn.data(), start.data(),
                                     nullptr),
               "read section " + s.name);
  } else {
    file.check(cg_elements_read(file.fn(), base, zone, s.index, conn.data(), nullptr),
               "read section " + s.name);
  }
  std::size_t k = 0;
  for (cgsize_t e = 0; e < n_elem; ++e) {
    auto type = s.type;
    if (type == CGNS_ENUMV(MIXED)) {
      if (k >= conn.size()) file.fail("section " + s.name + " is truncated");
      type = static_cast<CGNS_ENUMT(ElementType_t)>(conn[k++]);
    }
    const bool ok = volume ? (type == CGNS_ENUMV(HEXA_8) || type == CGNS_ENUMV(PENTA_6))
                           : (type == CGNS_ENUMV(QUAD_4) || type == CGNS_ENUMV(TRI_3));
    if (!ok)
      file.fail("section " + s.name + " element " + std::to_string(s.start + e) + " has type " +
                cg_ElementTypeName(type) + (volume ? "; cells must be HEXA_8 or PENTA_6"
                                                   : "; patch faces must be QUAD_4 or TRI_3"));
    int npe = 0;
    file.check(cg_npe(type, &npe), "size element type");
    if (k + static_cast<std::size_t>(npe) > conn.size())
      file.fail("section " + s.name + " is truncated");
    for (int i = 0; i < npe; ++i) nodes.push_back(conn[k++] - 1);
    off.push_back(static_cast<index_t>(nodes.size()));
  }
}

}  // namespace

UnstructuredMesh read_cgns(const fs::path& path) {
  const std::string shown = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError(shown + ": no such file");
  CgnsFile file(path, CG_MODE_READ, shown);
  const int fn = file.fn();

  // 1. Base and zone, by name.
  int n_bases = 0, base = 0;
  file.check(cg_nbases(fn, &n_bases), "count bases");
  for (int b = 1; b <= n_bases; ++b) {
    char name[33];
    int cell_dim = 0, phys_dim = 0;
    file.check(cg_base_read(fn, b, name, &cell_dim, &phys_dim), "read base");
    if (std::string(name) == cgns_base_name) {
      if (cell_dim != 3 || phys_dim != 3)
        file.fail(std::string("base '") + name + "' is not 3-D (cell dim " +
                  std::to_string(cell_dim) + ", phys dim " + std::to_string(phys_dim) + ")");
      base = b;
    }
  }
  if (base == 0) file.fail(std::string("no base '") + cgns_base_name + "'");
  int n_zones = 0, zone = 0;
  file.check(cg_nzones(fn, base, &n_zones), "count zones");
  cgsize_t size[3] = {0, 0, 0};
  for (int z = 1; z <= n_zones; ++z) {
    char name[33];
    cgsize_t sz[3];
    file.check(cg_zone_read(fn, base, z, name, sz), "read zone");
    if (std::string(name) == cgns_zone_name) {
      zone = z;
      std::copy(sz, sz + 3, size);
    }
  }
  if (zone == 0) file.fail(std::string("no zone '") + cgns_zone_name + "' in base '" +
                           cgns_base_name + "'");
  CGNS_ENUMT(ZoneType_t) zone_type;
  file.check(cg_zone_type(fn, base, zone, &zone_type), "read zone type");
  if (zone_type != CGNS_ENUMV(Unstructured))
    file.fail(std::string("zone '") + cgns_zone_name + "' is not Unstructured");
  const cgsize_t n_nodes = size[0], n_cells = size[1];

  UnstructuredMesh mesh;
  // 2. Coordinates.
  const std::pair<const char*, std::vector<double>*> coords[] = {
      {"CoordinateX", &mesh.x}, {"CoordinateY", &mesh.y}, {"CoordinateZ", &mesh.z}};
  int n_coords = 0;
  file.check(cg_ncoords(fn, base, zone, &n_coords), "count coordinates");
  for (const auto& [name, values] : coords) {
    bool found = false;
    for (int c = 1; c <= n_coords; ++c) {
      char cname[33];
      CGNS_ENUMT(DataType_t) dtype;
      file.check(cg_coord_info(fn, base, zone, c, &dtype, cname), "read coordinate info");
      found = found || std::string(cname) == name;
    }
    if (!found) file.fail(std::string("zone '") + cgns_zone_name + "' has no " + name);
    values->resize(static_cast<std::size_t>(n_nodes));
    cgsize_t r0 = 1, r1 = n_nodes;
    file.check(cg_coord_read(fn, base, zone, name, CGNS_ENUMV(RealDouble), &r0, &r1,
                             values->data()),
               std::string("read ") + name);
  }

  // 3. Sections: volume ones are the cells (elements 1..n_cells), the rest patches.
  int n_sections = 0;
  file.check(cg_nsections(fn, base, zone, &n_sections), "count sections");
  std::vector<SectionInfo> cell_sections, face_sections;
  for (int s = 1; s <= n_sections; ++s) {
    SectionInfo info;
    char name[33];
    int n_bndry = 0, parent_flag = 0;
    file.check(cg_section_read(fn, base, zone, s, name, &info.type, &info.start, &info.end,
                               &n_bndry, &parent_flag),
               "read section " + std::to_string(s));
    info.name = name;
    info.index = s;
    file.check(cg_goto(fn, base, "Zone_t", zone, "Elements_t", s, "end"), "go to section");
    char fam[33] = "";
    if (cg_famname_read(fam) == CG_OK) info.family = fam;
    bool volume = false;
    if (info.type == CGNS_ENUMV(HEXA_8) || info.type == CGNS_ENUMV(PENTA_6)) {
      volume = true;
    } else if (info.type == CGNS_ENUMV(MIXED)) {
      volume = info.end <= n_cells;  // MIXED cells lie in 1..n_cells, MIXED patches after
    } else if (info.type != CGNS_ENUMV(QUAD_4) && info.type != CGNS_ENUMV(TRI_3)) {
      file.fail("section " + info.name + " has element type " + cg_ElementTypeName(info.type) +
                "; only HEXA_8, PENTA_6, QUAD_4, TRI_3 and MIXED are read");
    }
    (volume ? cell_sections : face_sections).push_back(info);
  }
  auto by_start = [](const SectionInfo& a, const SectionInfo& b) { return a.start < b.start; };
  std::sort(cell_sections.begin(), cell_sections.end(), by_start);
  std::sort(face_sections.begin(), face_sections.end(), by_start);
  cgsize_t expect = 1;
  for (const SectionInfo& s : cell_sections) {
    if (s.start != expect)
      file.fail("cell sections do not cover elements 1.." + std::to_string(n_cells) +
                " contiguously (section " + s.name + " starts at " + std::to_string(s.start) +
                ")");
    read_elements(file, base, zone, s, mesh.cell_offsets, mesh.cell_nodes, true);
    expect = s.end + 1;
  }
  if (expect != n_cells + 1)
    file.fail("cell sections hold " + std::to_string(expect - 1) + " cells, zone says " +
              std::to_string(n_cells));

  // 4. Boundary conditions, matched to the patch sections by element range.
  int n_bocos = 0;
  file.check(cg_nbocos(fn, base, zone, &n_bocos), "count BCs");
  std::vector<BcInfo> bcs;
  for (int b = 1; b <= n_bocos; ++b) {
    BcInfo bc;
    char name[33];
    CGNS_ENUMT(PointSetType_t) ptset;
    cgsize_t npnts = 0, normal_list_size = 0;
    int normal_index[3], n_dataset = 0;
    CGNS_ENUMT(DataType_t) normal_type;
    file.check(cg_boco_info(fn, base, zone, b, name, &bc.type, &ptset, &npnts, normal_index,
                            &normal_list_size, &normal_type, &n_dataset),
               "read BC " + std::to_string(b));
    bc.name = name;
    std::vector<cgsize_t> pnts(static_cast<std::size_t>(std::max<cgsize_t>(npnts, 1)));
    file.check(cg_boco_read(fn, base, zone, b, pnts.data(), nullptr), "read BC " + bc.name);
    if ((ptset == CGNS_ENUMV(PointRange) || ptset == CGNS_ENUMV(ElementRange)) && npnts == 2) {
      bc.start = pnts[0];
      bc.end = pnts[1];
    } else if ((ptset == CGNS_ENUMV(PointList) || ptset == CGNS_ENUMV(ElementList)) &&
               npnts > 0) {
      std::sort(pnts.begin(), pnts.end());
      if (pnts.back() - pnts.front() + 1 == npnts) {
        bc.start = pnts.front();
        bc.end = pnts.back();
      }
    }
    file.check(cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", b, "end"),
               "go to BC " + bc.name);
    char fam[33] = "";
    if (cg_famname_read(fam) == CG_OK) bc.family = fam;
    bcs.push_back(bc);
  }
  // Family_t BC types, for BCs that are FamilySpecified.
  std::map<std::string, CGNS_ENUMT(BCType_t)> family_bc;
  int n_families = 0;
  file.check(cg_nfamilies(fn, base, &n_families), "count families");
  for (int f = 1; f <= n_families; ++f) {
    char name[33];
    int n_fambc = 0, n_geo = 0;
    file.check(cg_family_read(fn, base, f, name, &n_fambc, &n_geo), "read family");
    if (n_fambc > 0) {
      char bcname[33];
      CGNS_ENUMT(BCType_t) type;
      file.check(cg_fambc_read(fn, base, f, 1, bcname, &type), std::string("read FamilyBC of ") + name);
      family_bc[name] = type;
    }
  }

  // Each BC covers one or more consecutive patch sections (quads, then triangles).
  cgsize_t next = n_cells + 1;
  for (std::size_t k = 0; k < face_sections.size();) {
    const SectionInfo& s = face_sections[k];
    if (s.start != next)
      file.fail("patch section " + s.name + " starts at element " + std::to_string(s.start) +
                ", expected " + std::to_string(next));
    auto bc = std::find_if(bcs.begin(), bcs.end(), [&](const BcInfo& b) {
      return b.start == s.start && b.end >= s.end;
    });
    if (bc == bcs.end())
      file.fail("patch section " + s.name + " (elements " + std::to_string(s.start) + ".." +
                std::to_string(s.end) + ") has no BC_t over its element range");
    Patch patch;
    patch.family = !bc->family.empty() ? bc->family : !s.family.empty() ? s.family : s.name;
    auto type = bc->type;
    if (type == CGNS_ENUMV(FamilySpecified)) {
      auto it = family_bc.find(patch.family);
      if (it == family_bc.end())
        file.fail("BC " + bc->name + " is FamilySpecified but family '" + patch.family +
                  "' has no FamilyBC");
      type = it->second;
    }
    if (!kind_of_bc_type(type, patch.kind))
      file.fail("BC " + bc->name + " has type " + cg_BCTypeName(type) +
                ", which is no wall, far field or outlet");
    for (; k < face_sections.size() && face_sections[k].end <= bc->end; ++k) {
      if (face_sections[k].start != next)
        file.fail("BC " + bc->name + " spans a gap before section " + face_sections[k].name);
      read_elements(file, base, zone, face_sections[k], patch.face_offsets, patch.face_nodes,
                    false);
      next = face_sections[k].end + 1;
    }
    if (next != bc->end + 1)
      file.fail("BC " + bc->name + " (elements " + std::to_string(bc->start) + ".." +
                std::to_string(bc->end) + ") does not end where a patch section ends");
    mesh.patches.push_back(std::move(patch));
  }
  for (index_t v : mesh.cell_nodes)
    if (v < 0 || v >= n_nodes) file.fail("a cell refers to node " + std::to_string(v + 1) +
                                          ", outside 1.." + std::to_string(n_nodes));
  for (const Patch& p : mesh.patches)
    for (index_t v : p.face_nodes)
      if (v < 0 || v >= n_nodes) file.fail("patch " + p.family + " refers to node " +
                                           std::to_string(v + 1) + ", outside 1.." +
                                           std::to_string(n_nodes));
  return mesh;
}

}  // namespace dynstab::mesh
