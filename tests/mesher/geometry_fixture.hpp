// The geometry stage's outputs for the default Basic Finner, built once per test process.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dynstab/geometry.hpp"

namespace dynstab::mesher::test {

/// Folder holding geometry.json (and the STEP/STL) of the default Basic Finner. One per
/// test (ctest runs each test in its own process, several at once), named after the test
/// that first asks, so that parallel processes never share or delete each other's files.
inline const std::filesystem::path& geometry_dir() {
  static const std::filesystem::path dir = [] {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name()
                                  : std::string("no_test");
    return std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_out" / "mesher" / name /
           "geometry";
  }();
  return dir;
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
