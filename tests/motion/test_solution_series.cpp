// The CGNS time series opens in VTK's CGNS reader (ParaView's) with one time step per frame,
// moved coordinates and the fields of each frame; cgnscheck accepts it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

#include "dynstab/errors.hpp"
#include "dynstab/solution_series.hpp"
#include "test_meshes.hpp"

namespace {

namespace fs = std::filesystem;
using dynstab::motion::CellField;
using dynstab::motion::Placement;
using dynstab::motion::SolutionSeries;

std::string run(const std::string& cmd, int& status) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  char buf[4096];
  while (pipe && fgets(buf, sizeof buf, pipe.get())) out += buf;
  status = pclose(pipe.release());
  return out;
}

Placement placement_of_frame(int k) {
  Placement p;
  p.R = Eigen::AngleAxisd(0.2 * k, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  p.cg_body = Eigen::Vector3d(0.3, 0.0, 0.1);
  p.cg_displacement = Eigen::Vector3d(0.5 * k, 0.0, -0.1 * k);
  return p;
}

TEST(SolutionSeries, OpensInVtkWithOneTimeStepPerFrameAndTheMovedCoordinates) {
  const auto mesh = dynstab::motion::test::warped_box(4, 1.0, 0.2, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const fs::path file = dir / "series.cgns";
  fs::remove(file);
  const int n_frames = 5;
  const auto n_cells = static_cast<std::size_t>(mesh.n_cells());
  std::vector<double> expected_mean(n_frames);
  {
    SolutionSeries series(file, mesh);
    for (int k = 0; k < n_frames; ++k) {
      std::vector<double> rho(n_cells), p(n_cells);
      double sum = 0;
      for (std::size_t c = 0; c < n_cells; ++c) {
        rho[c] = 1.0 + k + 1e-3 * static_cast<double>(c);
        p[c] = 0.7 - 0.01 * k;
        sum += rho[c];
      }
      expected_mean[k] = sum / static_cast<double>(n_cells);
      const CellField fields[] = {{"Density", rho, std::array<float, 5>{1, -3, 0, 0, 0}},
                                  {"Pressure", p, std::array<float, 5>{1, -1, -2, 0, 0}}};
      series.add_frame(10 * k, 0.25 * k, placement_of_frame(k), fields);
    }
    EXPECT_FALSE(fs::exists(file));  // not before close()
    series.close();
  }
  ASSERT_TRUE(fs::exists(file));

  int status = 0;
  const std::string out = run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) +
                                  "/tests/motion/read_series.py " + file.string() + " 2>&1",
                              status);
  ASSERT_EQ(status, 0) << out;
  std::istringstream in(out);
  std::string word;
  int steps = -1;
  in >> word >> steps;
  ASSERT_EQ(word, "steps") << out;
  ASSERT_EQ(steps, n_frames) << out;
  for (int k = 0; k < n_frames; ++k) {
    double t = 0;
    long cells = 0;
    std::array<double, 6> bounds{};
    in >> word >> t >> word >> cells >> word;
    for (double& b : bounds) in >> b;
    EXPECT_NEAR(t, 0.25 * k, 1e-15) << out;
    EXPECT_EQ(cells, mesh.n_cells());
    // Bounds of the moved nodes, computed here.
    const Placement pl = placement_of_frame(k);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int n = 0; n < mesh.n_nodes(); ++n) {
      const Eigen::Vector3d r(mesh.x[n], mesh.y[n], mesh.z[n]);
      const Eigen::Vector3d m = pl.cg_body + pl.cg_displacement + pl.R * (r - pl.cg_body);
      lo = lo.cwiseMin(m);
      hi = hi.cwiseMax(m);
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(bounds[2 * d], lo[d], 1e-12) << "frame " << k;
      EXPECT_NEAR(bounds[2 * d + 1], hi[d], 1e-12) << "frame " << k;
    }
    for (int f = 0; f < 2; ++f) {
      std::string name;
      double mean = 0;
      in >> word >> name >> mean;
      ASSERT_EQ(word, "field") << out;
      if (name == "Density") EXPECT_NEAR(mean, expected_mean[k], 1e-12);
      else if (name == "Pressure") EXPECT_NEAR(mean, 0.7 - 0.01 * k, 1e-12);
      else ADD_FAILURE() << "unexpected field " << name;
    }
  }

  const std::string check = run("cgnscheck " + file.string() + " 2>&1", status);
  EXPECT_EQ(status, 0) << check;
  EXPECT_EQ(check.find("ERROR"), std::string::npos) << check;
  EXPECT_EQ(check.find("WARNING"), std::string::npos) << check;
}

TEST(SolutionSeries, RejectsAFieldOfTheWrongSize) {
  const auto mesh = dynstab::motion::test::warped_box(2, 1.0, 0.0, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const fs::path file = dir / "bad.cgns";
  SolutionSeries series(file, mesh);
  std::vector<double> short_field(3, 1.0);
  const CellField fields[] = {{"Density", short_field}};
  EXPECT_THROW(series.add_frame(0, 0.0, Placement{}, fields), dynstab::InputError);
}

}  // namespace
