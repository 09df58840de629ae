// OpenFOAM polyMesh export (polymesh.hpp): ASCII points, faces, owner, neighbour, boundary.
#include "dynstab/polymesh.hpp"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <fstream>
#include <string>
#include <system_error>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"

namespace dynstab::mesh {

namespace {

namespace fs = std::filesystem;

std::string foam_header(const char* cls, const char* object, const std::string& note = {}) {
  std::string s =
      "/*--------------------------------*- C++ -*----------------------------------*\\\n"
      "  Written by dynstab (OpenFOAM polyMesh, ASCII)\n"
      "\\*---------------------------------------------------------------------------*/\n"
      "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       ";
  s += cls;
  s += ";\n";
  if (!note.empty()) s += "    note        \"" + note + "\";\n";
  s += "    location    \"constant/polyMesh\";\n    object      ";
  s += object;
  s += ";\n}\n"
       "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n";
  return s;
}

void append_number(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  s.append(buf, r.ptr);
}
void append_number(std::string& s, index_t v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) throw IoError(path.string() + ": cannot open for writing");
  os.write(text.data(), static_cast<std::streamsize>(text.size()));
  os.flush();
  if (!os) throw IoError(path.string() + ": write failed");
}

std::string label_list(const char* object, const std::vector<index_t>& v,
                       const std::string& note) {
  std::string s = foam_header("labelList", object, note);
  s.reserve(s.size() + v.size() * 9 + 32);
  append_number(s, static_cast<index_t>(v.size()));
  s += "\n(\n";
  for (index_t x : v) {
    append_number(s, x);
    s += '\n';
  }
  s += ")\n";
  return s;
}

fs::path sibling(const fs::path& folder, const char* tag) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += folder.filename().string();
  name += tag;
  name += std::to_string(::getpid());
  name += '_';
  name += std::to_string(counter++);
  return folder.parent_path() / name;
}

// Removes a temporary folder unless released.
struct TempFolder {
  fs::path path;
  bool keep = false;
  ~TempFolder() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
  }
};

}  // namespace

void write_polymesh(const fs::path& folder, const UnstructuredMesh& mesh) {
  const MeshFaces faces = build_faces(mesh);
  const fs::path target = folder.filename().empty() ? folder.parent_path() : folder;
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw IoError(target.parent_path().string() + ": cannot create folder: " + ec.message());
  TempFolder tmp{sibling(target, ".tmp")};
  fs::create_directory(tmp.path, ec);
  if (ec) throw IoError(tmp.path.string() + ": cannot create folder: " + ec.message());

  const index_t n_faces = faces.n_faces();
  const std::string note = "nPoints:" + std::to_string(mesh.n_nodes()) +
                           "  nCells:" + std::to_string(mesh.n_cells()) +
                           "  nFaces:" + std::to_string(n_faces) +
                           "  nInternalFaces:" + std::to_string(faces.n_internal());
  {
    std::string s = foam_header("vectorField", "points");
    s.reserve(s.size() + static_cast<std::size_t>(mesh.n_nodes()) * 60);
    append_number(s, mesh.n_nodes());
    s += "\n(\n";
    for (index_t n = 0; n < mesh.n_nodes(); ++n) {
      s += '(';
      append_number(s, mesh.x[n]);
      s += ' ';
      append_number(s, mesh.y[n]);
      s += ' ';
      append_number(s, mesh.z[n]);
      s += ")\n";
    }
    s += ")\n";
    write_text(tmp.path / "points", s);
  }
  {
    std::string s = foam_header("faceList", "faces");
    s.reserve(s.size() + static_cast<std::size_t>(n_faces) * 40);
    append_number(s, n_faces);
    s += "\n(\n";
    for (index_t f = 0; f < n_faces; ++f) {
      const auto nodes = faces.nodes(f);
      append_number(s, static_cast<index_t>(nodes.size()));
      s += '(';
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (i > 0) s += ' ';
        append_number(s, nodes[i]);
      }
      s += ")\n";
    }
    s += ")\n";
    write_text(tmp.path / "faces", s);
  }
  write_text(tmp.path / "owner", label_list("owner", faces.owner, note));
  write_text(tmp.path / "neighbour", label_list("neighbour", faces.neighbour, note));
  {
    std::string s = foam_header("polyBoundaryMesh", "boundary");
    s += std::to_string(mesh.patches.size()) + "\n(\n";
    for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
      const Patch& patch = mesh.patches[p];
      const bool wall = patch.kind == PatchKind::wall;
      s += "    " + patch.family + "\n    {\n";
      s += std::string("        type            ") + (wall ? "wall" : "patch") + ";\n";
      s += std::string("        inGroups        List<word> 1(") + (wall ? "wall" : "patch") +
           ");\n";
      s += "        nFaces          " + std::to_string(patch.n_faces()) + ";\n";
      s += "        startFace       " +
           std::to_string(faces.n_internal() + faces.patch_start[p]) + ";\n    }\n";
    }
    s += ")\n";
    write_text(tmp.path / "boundary", s);
  }

  // Swap the finished folder in: move an old one aside, rename, then delete the old one.
  fs::path old;
  if (fs::exists(target, ec)) {
    old = sibling(target, ".old");
    fs::rename(target, old, ec);
    if (ec) throw IoError(target.string() + ": cannot move the old folder aside: " + ec.message());
  }
  fs::rename(tmp.path, target, ec);
  if (ec) {
    std::error_code ec2;
    if (!old.empty()) fs::rename(old, target, ec2);
    throw IoError(target.string() + ": cannot rename from temporary folder: " + ec.message());
  }
  tmp.keep = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace dynstab::mesh
