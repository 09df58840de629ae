// An open CGNS file (libcgns 3.4 mid-level API) for io's CGNS readers and writers: the
// mesh (mesh_cgns.cpp), solution.cgns (solution_cgns.cpp) and the motion time series
// (series_cgns.cpp). It holds the process-wide libcgns lock while open (libcgns is not
// thread-safe), closes itself when it goes out of scope, and turns every libcgns error
// passed through check() into an IoError naming the file and the step. Internal to
// dynstab::io, the one library that links libcgns.
#pragma once

#include <cgnslib.h>

#include <filesystem>
#include <mutex>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"

namespace dynstab::mesh {

class CgnsFile {
 public:
  /// Opens `path` in `mode` (CG_MODE_READ, CG_MODE_WRITE: HDF5, CG_MODE_MODIFY); `shown`
  /// names the file in errors (the target of a temporary file, say).
  CgnsFile(const std::filesystem::path& path, int mode, std::string shown) : shown_(std::move(shown)) {
    if (mode == CG_MODE_WRITE) check(cg_set_file_type(CG_FILE_HDF5), "select HDF5");
    check(cg_open(path.c_str(), mode, &fn_), mode == CG_MODE_WRITE ? "create" : "open");
  }
  CgnsFile(const CgnsFile&) = delete;
  CgnsFile& operator=(const CgnsFile&) = delete;
  ~CgnsFile() {
    if (fn_ >= 0) cg_close(fn_);
  }
  /// Closes now, reporting a failure (the destructor cannot).
  void close() {
    const int fn = fn_;
    fn_ = -1;
    check(cg_close(fn), "close");
  }
  int fn() const { return fn_; }
  void check(int status, const std::string& what) const {
    if (status != CG_OK) throw IoError(shown_ + ": CGNS: cannot " + what + ": " + cg_get_error());
  }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(shown_ + ": " + what); }

  /// Index of the base called `name` (IoError if there is none).
  int base(const char* name) const {
    int n = 0;
    check(cg_nbases(fn_, &n), "count bases");
    for (int b = 1; b <= n; ++b) {
      char nm[33];
      int cd = 0, pd = 0;
      check(cg_base_read(fn_, b, nm, &cd, &pd), "read base");
      if (std::string(nm) == name) return b;
    }
    fail(std::string("no base '") + name + "'");
  }
  /// Index of zone `name` of base b, its sizes into `size` (IoError if there is none).
  int zone(int b, const char* name, cgsize_t* size) const {
    int n = 0;
    check(cg_nzones(fn_, b, &n), "count zones");
    for (int z = 1; z <= n; ++z) {
      char nm[33];
      check(cg_zone_read(fn_, b, z, nm, size), "read zone");
      if (std::string(nm) == name) return z;
    }
    fail(std::string("no zone '") + name + "'");
  }

 private:
  std::unique_lock<std::recursive_mutex> lock_{cgns_library_mutex()};  // libcgns is not thread-safe
  std::string shown_;
  int fn_ = -1;
};

}  // namespace dynstab::mesh
