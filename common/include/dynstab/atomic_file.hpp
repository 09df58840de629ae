// Atomic output: write to a temporary file beside the target, then rename over it, so a
// failed or interrupted stage never leaves a half-written result in the output folder.
#pragma once

#include <filesystem>
#include <string_view>

namespace dynstab {

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
/// Creates the parent folder if needed. Throws IoError.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// For writers that need a file name (CGNS, Gmsh, ...): hand them temp_path(), then
/// commit() renames it to the target. If commit() is never called the temporary file is
/// removed, and the target keeps its previous content.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary file onto the target. Throws IoError if it does not exist.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Reads a whole file into a string. Throws IoError naming the file.
std::string read_file(const std::filesystem::path& path);

}  // namespace dynstab
