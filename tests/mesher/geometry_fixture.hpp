// The geometry stage's outputs for the default Basic Finner, built once per test process.
#pragma once

#include <filesystem>

#include "dynstab/geometry.hpp"

namespace dynstab::mesher::test {

/// Folder holding geometry.json (and the STEP/STL) of the default Basic Finner.
inline std::filesystem::path geometry_dir() {
  return std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_out" / "mesher" / "geometry";
}

/// The geometry stage's report (B-rep volume and component areas), built on first use.
inline const geometry::GeometryReport& basic_finner_report() {
  static const geometry::GeometryReport r = [] {
    std::filesystem::remove_all(geometry_dir());
    std::filesystem::create_directories(geometry_dir());
    return geometry::build_geometry(geometry::GeometryConfig{}, geometry_dir());
  }();
  return r;
}

}  // namespace dynstab::mesher::test
