// The CGNS time series opens in VTK's CGNS reader (ParaView's) with one time step per frame,
// moved coordinates and the fields of each frame; cgnscheck accepts it.
#include <gtest/gtest.h>

#include <cgnslib.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/solution_series.hpp"
#include "run_command.hpp"
#include "test_meshes.hpp"

namespace {

namespace fs = std::filesystem;
using dynstab::motion::CellField;
using dynstab::motion::FieldPrecision;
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

// What a series file holds, read with the CGNS API (not the writer's code).
struct SeriesContents {
  int frames = 0;                          // BaseIterativeData's NumberOfSteps
  int grids = 0;                           // GridCoordinates_t nodes of the zone
  std::vector<std::string> grid_pointers;  // ZoneIterativeData GridCoordinatesPointers
  std::vector<CGNS_ENUMT(DataType_t)> field_types;  // of the last frame's fields
  std::vector<std::vector<double>> fields;          // the last frame's fields, as read
  CGNS_ENUMT(DataType_t) coordinate_type = CGNS_ENUMV(DataTypeNull);  // of the last frame's grid
};

SeriesContents read_contents(const fs::path& file) {
  SeriesContents c;
  int fn = 0;
  EXPECT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  char name[33];
  EXPECT_EQ(cg_biter_read(fn, 1, name, &c.frames), CG_OK) << cg_get_error();
  EXPECT_EQ(cg_ngrids(fn, 1, 1, &c.grids), CG_OK);
  EXPECT_EQ(cg_goto(fn, 1, "Zone_t", 1, "ZoneIterativeData_t", 1, "end"), CG_OK);
  int n_arrays = 0;
  cg_narrays(&n_arrays);
  for (int a = 1; a <= n_arrays; ++a) {
    CGNS_ENUMT(DataType_t) type;
    int dim = 0;
    cgsize_t dims[2] = {0, 0};
    cg_array_info(a, name, &type, &dim, dims);
    if (std::string(name) != "GridCoordinatesPointers") continue;
    std::vector<char> chars(static_cast<std::size_t>(dims[0] * dims[1]));
    cg_array_read(a, chars.data());
    for (cgsize_t k = 0; k < dims[1]; ++k) {
      std::string g(chars.data() + k * dims[0], static_cast<std::size_t>(dims[0]));
      c.grid_pointers.push_back(g.substr(0, g.find_last_not_of(' ') + 1));
    }
  }
  int n_sols = 0;
  cg_nsols(fn, 1, 1, &n_sols);
  cgsize_t size[3];
  cg_zone_read(fn, 1, 1, name, size);
  int n_fields = 0;
  cg_nfields(fn, 1, 1, n_sols, &n_fields);
  for (int f = 1; f <= n_fields; ++f) {
    CGNS_ENUMT(DataType_t) type;
    cg_field_info(fn, 1, 1, n_sols, f, &type, name);
    c.field_types.push_back(type);
    std::vector<double> v(static_cast<std::size_t>(size[1]));
    const cgsize_t one = 1;
    EXPECT_EQ(cg_field_read(fn, 1, 1, n_sols, name, CGNS_ENUMV(RealDouble), &one, &size[1], v.data()), CG_OK);
    c.fields.push_back(std::move(v));
  }
  EXPECT_EQ(cg_goto(fn, 1, "Zone_t", 1, "GridCoordinates_t", c.grids, "end"), CG_OK);
  CGNS_ENUMT(DataType_t) type;
  int dim = 0;
  cgsize_t len = 0;
  if (cg_array_info(1, name, &type, &dim, &len) == CG_OK) c.coordinate_type = type;
  cg_close(fn);
  return c;
}

// Frames are for viewing: in single precision each field value and moved coordinate is the
// double rounded to the nearest float (what static_cast<float> gives; VTK renders in float
// anyway), the file still plays back in VTK with every frame where it moved and passes
// cgnscheck; and each frame adds its arrays' bytes, as SolutionSeries::frame_bytes counts.
TEST(SolutionSeries, StoresSinglePrecisionFramesThatVtkPlaysBackWhereTheyMoved) {
  const auto mesh = dynstab::motion::test::warped_box(16, 1.0, 0.2, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const auto n_cells = static_cast<std::size_t>(mesh.n_cells());
  std::vector<double> rho(n_cells), p(n_cells);
  for (std::size_t c = 0; c < n_cells; ++c) {
    rho[c] = 1.0 + 1.0 / 3.0 + 1e-3 * std::sqrt(static_cast<double>(c));  // not representable as a float
    p[c] = std::exp(-1e-4 * static_cast<double>(c));
  }
  const CellField fields[] = {{"Density", rho, std::array<float, 5>{1, -3, 0, 0, 0}},
                              {"Pressure", p, std::array<float, 5>{1, -1, -2, 0, 0}}};
  std::map<int, std::uintmax_t> size_after;  // file size after each frame
  for (const FieldPrecision precision : {FieldPrecision::real_single, FieldPrecision::real_double}) {
    const bool single = precision == FieldPrecision::real_single;
    const fs::path file = dir / (single ? "single.cgns" : "double.cgns");
    fs::remove(file);
    SolutionSeries series(file, mesh, false, precision);
    const int n_frames = 3;
    for (int k = 0; k < n_frames; ++k) series.add_frame(k, 0.5 * k, placement_of_frame(k + 1), fields);
    series.close();

    const SeriesContents c = read_contents(file);
    EXPECT_EQ(c.frames, n_frames);
    EXPECT_EQ(c.grids, 1 + n_frames);  // the mesh's and one per moved frame
    EXPECT_EQ(c.coordinate_type, single ? CGNS_ENUMV(RealSingle) : CGNS_ENUMV(RealDouble));
    ASSERT_EQ(c.fields.size(), 2u);
    for (std::size_t f = 0; f < 2; ++f) {
      EXPECT_EQ(c.field_types[f], single ? CGNS_ENUMV(RealSingle) : CGNS_ENUMV(RealDouble));
      const std::vector<double>& written = f == 0 ? rho : p;
      std::size_t off = 0;
      for (std::size_t i = 0; i < n_cells; ++i) {
        const double expected = single ? static_cast<double>(static_cast<float>(written[i])) : written[i];
        off += c.fields[f][i] != expected;
      }
      EXPECT_EQ(off, 0u) << "field " << f;
    }
    if (single) {  // rounded, not truncated: within half a float ulp (2^-24 relative)
      EXPECT_NE(c.fields[0][7], rho[7]);
      EXPECT_LE(std::abs(c.fields[0][7] - rho[7]), std::ldexp(rho[7], -24));
    }

    int status = 0;
    const std::string out = run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) +
                                    "/tests/motion/read_series.py " + file.string() + " 2>&1",
                                status);
    ASSERT_EQ(status, 0) << out;
    std::istringstream in(out);
    std::string word;
    int steps = 0;
    in >> word >> steps;
    ASSERT_EQ(steps, n_frames) << out;
    for (int k = 0; k < n_frames; ++k) {  // VTK places each frame where it moved
      double t = 0;
      long cells = 0;
      std::array<double, 6> bounds{};
      in >> word >> t >> word >> cells >> word;
      for (double& b : bounds) in >> b;
      const Placement pl = placement_of_frame(k + 1);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (int n = 0; n < mesh.n_nodes(); ++n) {
        const Eigen::Vector3d m = pl.cg_body + pl.cg_displacement +
                                  pl.R * (Eigen::Vector3d(mesh.x[n], mesh.y[n], mesh.z[n]) - pl.cg_body);
        lo = lo.cwiseMin(m);
        hi = hi.cwiseMax(m);
      }
      const double tol = single ? 1e-6 : 1e-12;  // |x| < 3: half a float ulp is < 2e-7
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(bounds[2 * d], lo[d], tol) << "frame " << k;
        EXPECT_NEAR(bounds[2 * d + 1], hi[d], tol) << "frame " << k;
      }
      for (int f = 0; f < 2; ++f) in >> word >> word >> t;  // field <name> <mean>
    }
    const std::string check = run("cgnscheck " + file.string() + " 2>&1", status);
    EXPECT_EQ(status, 0) << check;
    EXPECT_EQ(check.find("ERROR"), std::string::npos) << check;
    EXPECT_EQ(check.find("WARNING"), std::string::npos) << check;
    size_after[single ? 0 : 1] = fs::file_size(file);
  }
  // Same frames, same nodes: the files differ by 4 bytes per value of the frames' fields and
  // moved coordinates (HDF5 stores each array contiguously; its node overhead is the same
  // in both), which is what frame_bytes counts.
  const auto n_nodes = static_cast<std::size_t>(mesh.n_nodes());
  const std::uintmax_t difference = 3 * (2 * n_cells + 3 * n_nodes) * (sizeof(double) - sizeof(float));
  EXPECT_NEAR(static_cast<double>(size_after[1] - size_after[0]), static_cast<double>(difference),
              0.02 * static_cast<double>(difference));
  EXPECT_EQ(SolutionSeries::frame_bytes(mesh.n_nodes(), mesh.n_cells(), 2, FieldPrecision::real_double) -
                SolutionSeries::frame_bytes(mesh.n_nodes(), mesh.n_cells(), 2, FieldPrecision::real_single),
            difference / 3);
  EXPECT_EQ(SolutionSeries::frame_bytes(mesh.n_nodes(), mesh.n_cells(), 2, FieldPrecision::real_single, true),
            2 * n_cells * sizeof(float));  // at the reference placement: the fields alone
}

// A frame of the mesh as written (no rotation, no travel: a run's start at α = φ = 0, or
// a rotating-frame solution) points at the mesh's own coordinates instead of a copy; VTK
// places it there and shows the next frame moved.
TEST(SolutionSeries, AFrameAtTheReferencePlacementUsesTheMeshCoordinates) {
  const auto mesh = dynstab::motion::test::warped_box(6, 1.0, 0.2, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const fs::path file = dir / "reference.cgns";
  fs::remove(file);
  const auto n_cells = static_cast<std::size_t>(mesh.n_cells());
  std::vector<double> rho(n_cells, 1.0);
  const CellField fields[] = {{"Density", rho, std::array<float, 5>{1, -3, 0, 0, 0}}};
  {
    SolutionSeries series(file, mesh);
    series.add_frame(0, 0.0, Placement{}, fields);
    series.add_frame(4, 1.0, placement_of_frame(1), fields);
    series.close();
  }
  const SeriesContents c = read_contents(file);
  EXPECT_EQ(c.frames, 2);
  EXPECT_EQ(c.grids, 2);  // GridCoordinates and GridCoordinates_000001
  ASSERT_EQ(c.grid_pointers.size(), 2u);
  EXPECT_EQ(c.grid_pointers[0], "GridCoordinates");
  EXPECT_EQ(c.grid_pointers[1], SolutionSeries::grid_name(1));

  int status = 0;
  const std::string out = run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) +
                                  "/tests/motion/read_series.py " + file.string() + " 2>&1",
                              status);
  ASSERT_EQ(status, 0) << out;
  std::istringstream in(out);
  std::string word;
  int steps = 0;
  in >> word >> steps;
  ASSERT_EQ(steps, 2) << out;
  for (int k = 0; k < 2; ++k) {
    double t = 0;
    long cells = 0;
    std::array<double, 6> bounds{};
    in >> word >> t >> word >> cells >> word;
    for (double& b : bounds) in >> b;
    const Placement pl = k == 0 ? Placement{} : placement_of_frame(1);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int n = 0; n < mesh.n_nodes(); ++n) {
      const Eigen::Vector3d r(mesh.x[n], mesh.y[n], mesh.z[n]);
      const Eigen::Vector3d m = pl.cg_body + pl.cg_displacement + pl.R * (r - pl.cg_body);
      lo = lo.cwiseMin(m);
      hi = hi.cwiseMax(m);
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(bounds[2 * d], lo[d], 1e-12) << "frame " << k << "\n" << out;
      EXPECT_NEAR(bounds[2 * d + 1], hi[d], 1e-12) << "frame " << k << "\n" << out;
    }
    in >> word >> word >> t;  // field Density <mean>
  }
  const std::string check = run("cgnscheck " + file.string() + " 2>&1", status);
  EXPECT_EQ(status, 0) << check;
  EXPECT_EQ(check.find("ERROR"), std::string::npos) << check;
  EXPECT_EQ(check.find("WARNING"), std::string::npos) << check;
}

// A resumed series keeps one precision: the temporary of a run written in double is not
// continued in single (the run then starts afresh).
TEST(SolutionSeries, ResumesOnlyInThePrecisionItWasWrittenIn) {
  const auto mesh = dynstab::motion::test::warped_box(3, 1.0, 0.0, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const fs::path file = dir / "resumed.cgns";
  fs::remove(dynstab::AtomicOutput::resumable_temp_path(file));
  std::vector<double> rho(static_cast<std::size_t>(mesh.n_cells()), 1.0);
  const CellField fields[] = {{"Density", rho}};
  {
    SolutionSeries series(file, mesh, true, FieldPrecision::real_double);
    series.add_frame(0, 0.0, Placement{}, fields);
    series.add_frame(5, 1.0, placement_of_frame(1), fields);
  }  // not closed: the temporary stays for a resume
  EXPECT_THROW(SolutionSeries::resume(file, mesh, 5, FieldPrecision::real_single), dynstab::IoError);
  const auto resumed = SolutionSeries::resume(file, mesh, 0, FieldPrecision::real_double);
  EXPECT_EQ(resumed->frames(), 1);  // frame 0 (the mesh's own coordinates) kept, frame 1 dropped
  resumed->add_frame(5, 1.0, placement_of_frame(2), fields);
  resumed->close();
  const SeriesContents c = read_contents(file);
  EXPECT_EQ(c.frames, 2);
  EXPECT_EQ(c.grids, 2);
  ASSERT_EQ(c.grid_pointers.size(), 2u);
  EXPECT_EQ(c.grid_pointers[0], "GridCoordinates");
}

// Frames in the solver's units come with a ReferenceState in the solver's units: the free
// stream ρ∞ = 1, c∞ = 1, p∞ = 1/γ, T∞ = 1, V = M along x (inertial axes), D = 1, q∞ = M²/2,
// S = π/4 (docs/design.md §4), and R = 1/γ in the gas model; a frame in other units than
// the reference's, or wall fields of the wrong size, are refused. cgnscheck -w3 accepts it.
TEST(SolutionSeries, InTheSolversUnitsItsReferenceStateIsTheNondimensionalFreeStream) {
  const auto mesh = dynstab::motion::test::warped_box(4, 1.0, 0.2, dynstab::mesh::PatchKind::wall, "body");
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_series";
  fs::create_directories(dir);
  const fs::path file = dir / "nondimensional.cgns";
  fs::remove(file);
  const double mach = 2.5, gamma = 1.4;
  const auto reference = dynstab::solver::FlowReference::in_inertial_axes(
      dynstab::solver::FreeStream{mach, dynstab::solver::Gas{gamma}}, std::nullopt);
  std::vector<double> rho(static_cast<std::size_t>(mesh.n_cells()), 1.0);
  std::vector<double> cp(6 * 4 * 4, 0.25), short_cp(5, 0.0);  // six sides of 4 × 4 wall faces
  const CellField fields[] = {{"Density", rho, std::array<float, 5>{1, -3, 0, 0, 0}}};
  const CellField wall[] = {{"CoefPressure", cp}}, bad_wall[] = {{"CoefPressure", short_cp}};
  {
    SolutionSeries series(file, mesh, false, FieldPrecision::real_double, reference);
    EXPECT_THROW(series.add_frame(0, 0.0, Placement{}, fields, dynstab::motion::FieldUnits::si, wall),
                 dynstab::InputError);
    EXPECT_THROW(series.add_frame(0, 0.0, Placement{}, fields, dynstab::motion::FieldUnits::solver, bad_wall),
                 dynstab::InputError);
    series.add_frame(0, 0.0, Placement{}, fields, dynstab::motion::FieldUnits::solver, wall);
    series.add_frame(3, 0.5, placement_of_frame(1), fields, dynstab::motion::FieldUnits::solver, wall);
    series.close();
  }
  int fn = 0;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  const auto scalars = [&](const char* path) {
    std::map<std::string, double> v;
    EXPECT_EQ(cg_gopath(fn, path), CG_OK) << path;
    int n = 0;
    cg_narrays(&n);
    for (int a = 1; a <= n; ++a) {
      char name[33];
      CGNS_ENUMT(DataType_t) type;
      int dim = 0;
      cgsize_t len = 0;
      cg_array_info(a, name, &type, &dim, &len);
      cg_array_read_as(a, CGNS_ENUMV(RealDouble), &v[name]);
    }
    return v;
  };
  const std::map<std::string, double> expected{
      {"Mach", mach},          {"Density", 1.0},           {"Pressure", 1.0 / gamma},
      {"Temperature", 1.0},    {"VelocitySound", 1.0},     {"VelocityMagnitude", mach},
      {"VelocityX", mach},     {"VelocityY", 0.0},         {"VelocityZ", 0.0},
      {"LengthReference", 1.0}, {"Coef_Length", 1.0},      {"Coef_Area", std::numbers::pi / 4},
      {"Coef_PressureDynamic", 0.5 * mach * mach}};
  for (const char* path : {"/dynstab/ReferenceState", "/wall/ReferenceState"}) {
    const auto state = scalars(path);
    ASSERT_EQ(state.size(), expected.size()) << path;
    for (const auto& [name, value] : expected) EXPECT_NEAR(state.at(name), value, 1e-15) << path << "/" << name;
    ASSERT_EQ(cg_gopath(fn, path), CG_OK);
    CGNS_ENUMT(DataClass_t) dc;
    cg_dataclass_read(&dc);
    EXPECT_EQ(dc, CGNS_ENUMV(NormalizedByUnknownDimensional)) << path;
  }
  const auto gas = scalars("/dynstab/FlowEquationSet/GasModel");
  EXPECT_EQ(gas.at("SpecificHeatRatio"), gamma);
  EXPECT_NEAR(gas.at("IdealGasConstant"), 1.0 / gamma, 1e-15);  // p∞ = ρ∞ R T∞
  // The wall base has both frames (its own coordinates, then moved ones) with their Cp.
  int n_sols = 0, n_grids = 0;
  cg_nsols(fn, 2, 1, &n_sols);
  cg_ngrids(fn, 2, 1, &n_grids);
  EXPECT_EQ(n_sols, 2);
  EXPECT_EQ(n_grids, 2);
  std::vector<double> cp_read(cp.size());
  const cgsize_t one = 1, n_faces = static_cast<cgsize_t>(cp.size());
  EXPECT_EQ(cg_field_read(fn, 2, 1, 2, "CoefPressure", CGNS_ENUMV(RealDouble), &one, &n_faces, cp_read.data()), CG_OK);
  EXPECT_EQ(cp_read, cp);
  cg_close(fn);

  const auto check = dynstab::test::cgnscheck_strict(file.string());
  EXPECT_TRUE(check.clean) << check.output;
}

}  // namespace
