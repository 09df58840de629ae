// OpenFOAM export (polymesh.hpp): points, faces, owner, neighbour, boundary in ASCII or
// binary, and the system/ dictionaries of the case.
#include "dynstab/polymesh.hpp"

#include <unistd.h>

#include <atomic>
#include <bit>
#include <charconv>
#include <fstream>
#include <span>
#include <string>
#include <system_error>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"

namespace dynstab::mesh {

namespace {

namespace fs = std::filesystem;

// The FoamFile header; `note` (owner, neighbour) carries the counts OpenFOAM reads first.
std::string foam_header(FoamFormat format, const char* cls, const char* object,
                        const std::string& note = {}) {
  std::string s =
      "/*--------------------------------*- C++ -*----------------------------------*\\\n"
      "  Written by dynstab (OpenFOAM polyMesh, ";
  s += format == FoamFormat::ascii ? "ASCII" : "binary";
  s += ")\n"
       "\\*---------------------------------------------------------------------------*/\n"
       "FoamFile\n{\n    version     2.0;\n    format      ";
  s += foam_format_name(format);
  s += ";\n    class       ";
  s += cls;
  s += ";\n";
  if (format == FoamFormat::binary) {
    s += "    arch        \"";
    s += std::endian::native == std::endian::little ? "LSB" : "MSB";
    s += ";label=" + std::to_string(8 * sizeof(index_t)) + ";scalar=" +
         std::to_string(8 * sizeof(double)) + "\";\n";
  }
  if (!note.empty()) s += "    note        \"" + note + "\";\n";
  s += "    location    \"constant/polyMesh\";\n    object      ";
  s += object;
  s += ";\n}\n"
       "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n";
  return s;
}

// A file written through a buffer flushed every few MiB (the faces file of a 2.5 M cell
// mesh is ~250 MB: never held whole in memory).
class FoamFileWriter {
 public:
  explicit FoamFileWriter(fs::path path) : path_(std::move(path)), os_(path_, std::ios::binary) {
    if (!os_) throw IoError(path_.string() + ": cannot open for writing");
    buf_.reserve(chunk + 64);
  }
  FoamFileWriter& operator<<(std::string_view s) {
    buf_ += s;
    return maybe_flush();
  }
  FoamFileWriter& operator<<(char c) {
    buf_ += c;
    return maybe_flush();
  }
  FoamFileWriter& operator<<(double v) { return put(v); }
  FoamFileWriter& operator<<(index_t v) { return put(v); }
  /// The bytes of `v` as they are in memory (binary lists).
  template <class T>
  FoamFileWriter& raw(const T& v) {
    const auto* bytes = reinterpret_cast<const char*>(&v);
    buf_.append(bytes, sizeof(T));
    return maybe_flush();
  }
  void close() {
    flush();
    os_.close();
    if (!os_) throw IoError(path_.string() + ": write failed");
  }

 private:
  static constexpr std::size_t chunk = std::size_t{1} << 22;
  template <class T>
  FoamFileWriter& put(T v) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);  // doubles: shortest round trip
    buf_.append(tmp, r.ptr);
    return maybe_flush();
  }
  FoamFileWriter& maybe_flush() {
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

// A list of n entries as OpenFOAM writes it: ASCII "n\n(\n" then one entry per line (each
// put by `entry_text`) and ")\n"; binary "n\n(" then the raw entries (`entry_bytes`) and
// ")\n", or only "n\n" when n = 0.
template <class EntryText, class EntryBytes>
void write_list(FoamFileWriter& out, FoamFormat format, index_t n, EntryText&& entry_text,
                EntryBytes&& entry_bytes) {
  out << n << '\n';
  if (format == FoamFormat::ascii) {
    out << "(\n";
    for (index_t i = 0; i < n; ++i) {
      entry_text(i);
      out << '\n';
    }
    out << ")\n";
  } else if (n > 0) {
    out << '(';
    for (index_t i = 0; i < n; ++i) entry_bytes(i);
    out << ")\n";
  }
}

void write_label_list(FoamFileWriter& out, FoamFormat format, std::span<const index_t> v) {
  write_list(out, format, static_cast<index_t>(v.size()), [&](index_t i) { out << v[i]; },
             [&](index_t i) { out.raw(v[i]); });
}

void write_label_list_file(const fs::path& path, FoamFormat format, const char* object,
                           const std::vector<index_t>& v, const std::string& note) {
  FoamFileWriter out(path);
  out << foam_header(format, "labelList", object, note);
  write_label_list(out, format, v);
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

// The header of a system/ dictionary (always text).
std::string dictionary_header(const char* object) {
  return std::string(
             "/*--------------------------------*- C++ -*----------------------------------*\\\n"
             "  Written by dynstab (OpenFOAM case dictionaries)\n"
             "\\*---------------------------------------------------------------------------*/\n"
             "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
             "    location    \"system\";\n    object      ") +
         object +
         ";\n}\n"
         "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n";
}

}  // namespace

std::string_view foam_format_name(FoamFormat format) {
  return format == FoamFormat::ascii ? "ascii" : "binary";
}

void write_polymesh(const fs::path& folder, const UnstructuredMesh& mesh, FoamFormat format) {
  write_polymesh(folder, mesh, build_faces(mesh), format);
}

void write_polymesh(const fs::path& folder, const UnstructuredMesh& mesh,
                    const MeshFaces& faces, FoamFormat format) {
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
    FoamFileWriter out(tmp.path / "points");
    out << foam_header(format, "vectorField", "points");
    write_list(
        out, format, mesh.n_nodes(),
        [&](index_t n) { out << '(' << mesh.x[n] << ' ' << mesh.y[n] << ' ' << mesh.z[n] << ')'; },
        [&](index_t n) { out.raw(mesh.x[n]).raw(mesh.y[n]).raw(mesh.z[n]); });
    out.close();
  }
  {
    FoamFileWriter out(tmp.path / "faces");
    if (format == FoamFormat::ascii) {
      out << foam_header(format, "faceList", "faces");
      write_list(
          out, format, n_faces,
          [&](index_t f) {
            const auto nodes = faces.nodes(f);
            out << static_cast<index_t>(nodes.size()) << '(';
            for (std::size_t i = 0; i < nodes.size(); ++i) {
              if (i > 0) out << ' ';
              out << nodes[i];
            }
            out << ')';
          },
          [](index_t) {});
    } else {
      // faceCompactList: where each face starts in the node list, then the node list.
      out << foam_header(format, "faceCompactList", "faces");
      write_label_list(out, format, faces.face_offsets);
      write_label_list(out, format, faces.face_nodes);
    }
    out.close();
  }
  write_label_list_file(tmp.path / "owner", format, "owner", faces.owner, note);
  write_label_list_file(tmp.path / "neighbour", format, "neighbour", faces.neighbour, note);
  {
    FoamFileWriter out(tmp.path / "boundary");
    out << foam_header(FoamFormat::ascii, "polyBoundaryMesh", "boundary")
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

void write_foam_system(const fs::path& case_dir, FoamFormat format) {
  const fs::path dir = case_dir / foam_system_dir;
  // One time step of one unit: utilities need a time range; a solver run sets its own.
  write_file_atomic(dir / "controlDict",
                    dictionary_header("controlDict") +
                        "application     rhoCentralFoam;\n"
                        "startFrom       startTime;\n"
                        "startTime       0;\n"
                        "stopAt          endTime;\n"
                        "endTime         1;\n"
                        "deltaT          1;\n"
                        "writeControl    timeStep;\n"
                        "writeInterval   1;\n"
                        "purgeWrite      0;\n"
                        "writeFormat     " + std::string(foam_format_name(format)) + ";\n"
                        "writePrecision  12;\n"
                        "writeCompression off;\n"
                        "timeFormat      general;\n"
                        "timePrecision   6;\n"
                        "runTimeModifiable false;\n");
  write_file_atomic(dir / "fvSchemes",
                    dictionary_header("fvSchemes") +
                        "fluxScheme      Kurganov;\n"
                        "ddtSchemes      { default Euler; }\n"
                        "gradSchemes     { default Gauss linear; }\n"
                        "divSchemes      { default none; div(tauMC) Gauss linear; }\n"
                        "laplacianSchemes { default Gauss linear corrected; }\n"
                        "interpolationSchemes\n{\n"
                        "    default         linear;\n"
                        "    reconstruct(rho) Minmod;\n"
                        "    reconstruct(U)  MinmodV;\n"
                        "    reconstruct(T)  Minmod;\n}\n"
                        "snGradSchemes   { default corrected; }\n");
  write_file_atomic(dir / "fvSolution",
                    dictionary_header("fvSolution") +
                        "solvers\n{\n"
                        "    \"(rho|rhoU|rhoE)\" { solver diagonal; }\n"
                        "    \"(U|e)\"\n    {\n"
                        "        solver          smoothSolver;\n"
                        "        smoother        GaussSeidel;\n"
                        "        nSweeps         2;\n"
                        "        tolerance       1e-09;\n"
                        "        relTol          0.01;\n    }\n}\n");
}

void write_foam_case(const fs::path& case_dir, const UnstructuredMesh& mesh, FoamFormat format) {
  write_polymesh(case_dir / foam_polymesh_dir, mesh, format);
  write_foam_system(case_dir, format);
}

}  // namespace dynstab::mesh
