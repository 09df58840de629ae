// A whole case file, read and validated up front: every section of every stage is parsed
// before anything is written, so a bad key never leaves a half-updated output folder.
#pragma once

#include <filesystem>
#include <string>

#include "dynstab/case_file.hpp"
#include "dynstab/geometry.hpp"

namespace dynstab::app {

struct Case {
  CaseFile file;
  std::string name;                 // [case] name, default: the file's stem
  std::string description;          // [case] description
  std::filesystem::path out_dir;    // runs/<name>/ or --out
  geometry::GeometryConfig geometry;
};

/// Loads and validates `path`; `out_override` (if non-empty) replaces runs/<name>/.
Case load_case(const std::filesystem::path& path, const std::filesystem::path& out_override);

}  // namespace dynstab::app
