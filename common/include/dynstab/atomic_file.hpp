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
/// A `resumable` output has a fixed temporary name (resumable_temp_path) that survives
/// without commit(): a checkpointed run that stopped picks it up again.
class AtomicOutput {
 public:
  enum class Temporary { unique, resumable };
  explicit AtomicOutput(std::filesystem::path target, Temporary kind = Temporary::unique);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary file onto the target. Throws IoError if it does not exist.
  void commit();

  /// The fixed temporary of a resumable output: "." + stem + ".partial" + extension, beside it.
  static std::filesystem::path resumable_temp_path(const std::filesystem::path& target);

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  bool keep_temp_ = false;
};

/// Reads a whole file into a string. Throws IoError naming the file.
std::string read_file(const std::filesystem::path& path);

}  // namespace dynstab
