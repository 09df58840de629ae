// Atomic output files (see atomic_file.hpp).
#include "dynstab/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <system_error>

#include "dynstab/errors.hpp"

namespace dynstab {
namespace fs = std::filesystem;

namespace {
fs::path make_temp_name(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Keep the extension last: some writers (Gmsh) choose the format from it.
  std::string name = ".";
  name += target.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '_';
  name += std::to_string(counter++);
  name += target.extension().string();
  return target.parent_path() / name;
}

void ensure_parent(const fs::path& target) {
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw IoError(target.parent_path().string() + ": cannot create folder: " + ec.message());
}
}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  AtomicOutput out(path);
  {
    std::ofstream os(out.temp_path(), std::ios::binary | std::ios::trunc);
    if (!os) throw IoError(out.temp_path().string() + ": cannot open for writing");
    os.write(content.data(), static_cast<std::streamsize>(content.size()));
    os.flush();
    if (!os) throw IoError(out.temp_path().string() + ": write failed");
  }
  out.commit();
}

AtomicOutput::AtomicOutput(fs::path target, Temporary kind)
    : target_(std::move(target)), keep_temp_(kind == Temporary::resumable) {
  ensure_parent(target_);
  temp_ = keep_temp_ ? resumable_temp_path(target_) : make_temp_name(target_);
}

fs::path AtomicOutput::resumable_temp_path(const fs::path& target) {
  std::string name = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
  name += target.stem().string();
  name += ".partial";
  name += target.extension().string();
  return target.parent_path() / name;
}

AtomicOutput::~AtomicOutput() {
  if (!committed_ && !keep_temp_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  if (!fs::exists(temp_, ec))
    throw IoError(target_.string() + ": nothing was written to " + temp_.string());
  fs::rename(temp_, target_, ec);
  if (ec) throw IoError(target_.string() + ": cannot rename from temporary file: " + ec.message());
  committed_ = true;
}

std::string read_file(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw IoError(path.string() + ": cannot open for reading");
  std::ostringstream os;
  os << is.rdbuf();
  return os.str();
}

}  // namespace dynstab
