// OpenFOAM's checkMesh (Debian package openfoam, installed by scripts/setup) run on a case
// folder, and the figures it prints read back, for comparison with the quality report.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "dynstab/mesh_quality.hpp"
#include "run_command.hpp"

namespace dynstab::mesh::test {

/// What checkMesh printed; -1 where a line was missing.
struct CheckMeshRun {
  int status = -1;
  std::string output;
  long points = -1, faces = -1, internal_faces = -1, cells = -1, hexahedra = -1, prisms = -1;
  double max_aspect_ratio = -1, max_non_orthogonality = -1, average_non_orthogonality = -1;
  double max_skewness = -1, min_volume = -1, max_volume = -1, total_volume = -1;
  bool high_aspect_ratio = false;  // its "***High aspect ratio cells found" line
  bool mesh_ok = false;            // "Mesh OK."
  int failed_checks = 0;           // "Failed N mesh checks."
};

/// The number after `label` in `line` ("Max skewness = 0.59 OK." with "Max skewness =").
inline bool number_after(const std::string& line, const std::string& label, double& value) {
  const auto at = line.find(label);
  if (at == std::string::npos) return false;
  value = std::strtod(line.c_str() + at + label.size(), nullptr);
  return true;
}

/// Runs `checkMesh -case case_dir` (OpenFOAM v1912 needs only WM_PROJECT_DIR to find its
/// etc/ files) and reads its report. Fails the test when checkMesh is not installed.
inline CheckMeshRun run_checkmesh(const std::filesystem::path& case_dir) {
  CheckMeshRun r;
  if (!dynstab::test::have_program("checkMesh")) {
    ADD_FAILURE() << "checkMesh not found: install Debian's openfoam package (scripts/setup does)";
    return r;
  }
  const auto run = dynstab::test::run_command("env WM_PROJECT_DIR=/usr/share/openfoam checkMesh -case '" +
                                              case_dir.string() + "'");
  r.status = run.status;
  r.output = run.output;
  std::istringstream is(run.output);
  for (std::string line; std::getline(is, line);) {
    const auto first = line.find_first_not_of(' ');
    const std::string t = first == std::string::npos ? "" : line.substr(first);
    double v = 0;
    auto count = [&](const char* label, long& out) {
      if (t.rfind(label, 0) == 0) out = std::strtol(t.c_str() + std::string(label).size(), nullptr, 10);
    };
    count("points:", r.points);
    count("faces:", r.faces);
    count("internal faces:", r.internal_faces);
    count("cells:", r.cells);
    count("hexahedra:", r.hexahedra);
    count("prisms:", r.prisms);
    if (number_after(t, "Max aspect ratio = ", v) || number_after(t, "Max aspect ratio: ", v))
      r.max_aspect_ratio = v;
    if (t.find("High aspect ratio cells found") != std::string::npos) r.high_aspect_ratio = true;
    if (number_after(t, "Min volume = ", v)) {
      r.min_volume = v;
      number_after(t, "Max volume = ", r.max_volume);
      number_after(t, "Total volume = ", r.total_volume);
    }
    if (number_after(t, "Mesh non-orthogonality Max: ", v)) {
      r.max_non_orthogonality = v;
      number_after(t, "average: ", r.average_non_orthogonality);
    }
    if (number_after(t, "Max skewness = ", v)) r.max_skewness = v;
    if (t == "Mesh OK.") r.mesh_ok = true;
    if (t.rfind("Failed ", 0) == 0) r.failed_checks = std::atoi(t.c_str() + 7);
  }
  return r;
}

/// checkMesh prints writePrecision (12, write_foam_system) significant digits: its figures
/// agree with the report's to that (rounding: 5e-12) and to the round-off of summing in
/// another order.
inline constexpr double checkmesh_relative_tolerance = 1e-10;

/// The report's counts, volumes, non-orthogonality, skewness and aspect ratio against a
/// checkMesh run on the exported case.
inline void expect_report_matches_checkmesh(const MeshQuality& q, const CheckMeshRun& r) {
  EXPECT_EQ(r.points, q.n_nodes);
  EXPECT_EQ(r.faces, q.n_faces);
  EXPECT_EQ(r.internal_faces, q.n_internal_faces);
  EXPECT_EQ(r.cells, q.n_cells);
  EXPECT_EQ(r.hexahedra, q.n_hexa);
  EXPECT_EQ(r.prisms, q.n_penta);
  auto expect_close = [](double printed, double reported, const char* what) {
    EXPECT_NEAR(printed, reported, checkmesh_relative_tolerance * std::abs(reported) + 1e-300) << what;
  };
  expect_close(r.max_non_orthogonality, q.max_non_orthogonality, "max non-orthogonality");
  expect_close(r.average_non_orthogonality, q.mean_non_orthogonality, "average non-orthogonality");
  expect_close(r.max_skewness, q.max_skewness, "max skewness");
  expect_close(r.max_aspect_ratio, q.max_aspect_ratio, "max aspect ratio");
  EXPECT_EQ(r.high_aspect_ratio, q.max_aspect_ratio > 1000.0);
  expect_close(r.min_volume, q.min_volume, "min volume");
  expect_close(r.max_volume, q.max_volume, "max volume");
  expect_close(r.total_volume, q.total_volume, "total volume");
}

}  // namespace dynstab::mesh::test
