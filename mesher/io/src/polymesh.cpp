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

// A text file written through a buffer flushed every few MiB (the faces file of a 2.5 M
// cell mesh is ~250 MB: never held whole in memory).
class TextFile {
 public:
  explicit TextFile(fs::path path) : path_(std::move(path)), os_(path_, std::ios::binary) {
    if (!os_) throw IoError(path_.string() + ": cannot open for writing");
    buf_.reserve(chunk + 64);
  }
  TextFile& operator<<(std::string_view s) {
    buf_ += s;
    return maybe_flush();
  }
  TextFile& operator<<(char c) {
    buf_ += c;
    return maybe_flush();
  }
  TextFile& operator<<(double v) { return put(v); }
  TextFile& operator<<(index_t v) { return put(v); }
  void close() {
    flush();
    os_.close();
    if (!os_) throw IoError(path_.string() + ": write failed");
  }

 private:
  static constexpr std::size_t chunk = std::size_t{1} << 22;
  template <class T>
  TextFile& put(T v) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);  // doubles: shortest round trip
    buf_.append(tmp, r.ptr);
    return maybe_flush();
  }
  TextFile& maybe_flush() {
    if (buf_.size() >= chunk) flush();
    return *this;
  }
  void flush() {
    os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    if (!os_) throw IoError(path_.string() + ": write failed");
    buf_.clear();
  }
  fs::path path_;
  std::ofstream os_;
  std::string buf_;
};

void write_label_list(const fs::path& path, const char* object,
                      const std::vector<index_t>& v, const std::string& note) {
  TextFile out(path);
  out << foam_header("labelList", object, note) << static_cast<index_t>(v.size()) << "\n(\n";
  for (index_t x : v) out << x << '\n';
  out << ")\n";
  out.close();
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
  write_polymesh(folder, mesh, build_faces(mesh));
}

void write_polymesh(const fs::path& folder, const UnstructuredMesh& mesh,
                    const MeshFaces& faces) {
  if (faces.patch_start.size() != mesh.patches.size() + 1 ||
      static_cast<std::size_t>(faces.n_faces()) != faces.owner.size())
    throw CheckError(folder.string() + ": the face list does not belong to this mesh");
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
    TextFile out(tmp.path / "points");
    out << foam_header("vectorField", "points") << mesh.n_nodes() << "\n(\n";
    for (index_t n = 0; n < mesh.n_nodes(); ++n)
      out << '(' << mesh.x[n] << ' ' << mesh.y[n] << ' ' << mesh.z[n] << ")\n";
    out << ")\n";
    out.close();
  }
  {
    TextFile out(tmp.path / "faces");
    out << foam_header("faceList", "faces") << n_faces << "\n(\n";
    for (index_t f = 0; f < n_faces; ++f) {
      const auto nodes = faces.nodes(f);
      out << static_cast<index_t>(nodes.size()) << '(';
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (i > 0) out << ' ';
        out << nodes[i];
      }
      out << ")\n";
    }
    out << ")\n";
    out.close();
  }
  write_label_list(tmp.path / "owner", "owner", faces.owner, note);
  write_label_list(tmp.path / "neighbour", "neighbour", faces.neighbour, note);
  {
    TextFile out(tmp.path / "boundary");
    out << foam_header("polyBoundaryMesh", "boundary")
        << static_cast<index_t>(mesh.patches.size()) << "\n(\n";
    for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
      const Patch& patch = mesh.patches[p];
      const std::string_view type = patch.kind == PatchKind::wall ? "wall" : "patch";
      out << "    " << patch.family << "\n    {\n"
          << "        type            " << type << ";\n"
          << "        inGroups        List<word> 1(" << type << ");\n"
          << "        nFaces          " << patch.n_faces() << ";\n"
          << "        startFace       " << faces.n_internal() + faces.patch_start[p]
          << ";\n    }\n";
    }
    out << ")\n";
    out.close();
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
