// forces.csv as the solver records it: rows from the solver's loads through its adapter
// (solver/output.hpp), written and read back by dynstab/load_history.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/output.hpp"

namespace dynstab {
namespace {

namespace fs = std::filesystem;

// Two wall patches with a far field between them: only the walls get columns.
solver::FvMesh two_wall_mesh() {
  solver::FvMesh m;
  m.patches = {{"nose", mesh::PatchKind::wall}, {"farfield", mesh::PatchKind::farfield}, {"fin1", mesh::PatchKind::wall}};
  return m;
}

solver::Loads loads_of(const solver::Coefficients& total, const solver::Coefficients& nose,
                       const solver::Coefficients& fin1) {
  solver::Loads l;
  l.total.coefficients = total;
  l.patches.resize(2);
  l.patches[0].family = "nose";
  l.patches[0].coefficients = nose;
  l.patches[1].family = "fin1";
  l.patches[1].coefficients = fin1;
  return l;
}

// Three steps recorded as a run records them.
io::LoadHistory recorded() {
  io::LoadHistory h = io::make_load_history(solver::wall_families(two_wall_mesh()), 0);
  solver::append_loads(h, 0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0,
                       loads_of({0.5, 0, 0.125, 0, -0.25, 0}, {0.375, 0, 0.1, 0, -0.2, 0}, {0.125, 0, 0.025, 0, -0.05, 0}));
  solver::append_loads(h, 1, 0.01, 1.0 / 3.0, -0.0, 2.5e-5, -0.5, 1e-20,
                       loads_of({1234567890123.0, 1e15, 123456.789, 0.1, 2.0 / 3.0, 1.0 / 7.0}, {1, 2, 3, 4, 5, 6},
                                {-1, -2, -3, -4, -5, -6}));
  solver::append_loads(h, 100000, 0.02, 2.0 / 3.0, 90.0, 0.0, 0.0, 0.0,
                       loads_of({0.3, -0.3, 3e-7, -3e-7, 1e-300, 0}, {}, {}));
  return h;
}

// The step as an integer, every other number as %.12g.
const std::string recorded_text =
    "step,time,alpha_deg,phi_deg,p_star,q_star,r_star,CA,CY,CN,Cl,Cm,Cn,"
    "nose.CA,nose.CY,nose.CN,nose.Cl,nose.Cm,nose.Cn,fin1.CA,fin1.CY,fin1.CN,fin1.Cl,fin1.Cm,fin1.Cn\n"
    "0,0,1,0,0,0,0,0.5,0,0.125,0,-0.25,0,0.375,0,0.1,0,-0.2,0,0.125,0,0.025,0,-0.05,0\n"
    "1,0.01,0.333333333333,-0,2.5e-05,-0.5,1e-20,1.23456789012e+12,1e+15,123456.789,0.1,0.666666666667,"
    "0.142857142857,1,2,3,4,5,6,-1,-2,-3,-4,-5,-6\n"
    "100000,0.02,0.666666666667,90,0,0,0,0.3,-0.3,3e-07,-3e-07,1e-300,0,0,0,0,0,0,0,0,0,0,0,0,0\n";

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "io" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(LoadHistoryFile, RecordsTheSolversLoadsAsTheContractsText) {
  EXPECT_EQ(solver::wall_families(two_wall_mesh()), (std::vector<std::string>{"nose", "fin1"}));
  const io::LoadHistory h = recorded();
  ASSERT_EQ(h.n_rows(), 3u);
  EXPECT_EQ(io::format_load_history(h), recorded_text);
  const fs::path path = scratch() / loads::history_file;
  io::write_load_history(path, h);
  EXPECT_EQ(read_file(path), recorded_text);
}

TEST(LoadHistoryFile, ReadsBackTheWrittenValuesAndWritesTheSameText) {
  const fs::path path = scratch() / loads::history_file;
  io::write_load_history(path, recorded());
  const io::LoadHistory back = io::read_load_history(path);
  EXPECT_EQ(back.source, path.string());
  EXPECT_EQ(back.families(), (std::vector<std::string>{"nose", "fin1"}));
  EXPECT_EQ(back.column("step"), (std::vector<double>{0, 1, 100000}));
  EXPECT_EQ(back.column("time"), (std::vector<double>{0, 0.01, 0.02}));
  EXPECT_EQ(back.column("alpha_deg"), (std::vector<double>{1, 0.333333333333, 0.666666666667}));
  EXPECT_EQ(back.column("phi_deg"), (std::vector<double>{0, 0, 90}));
  EXPECT_TRUE(std::signbit(back.column("phi_deg")[1]));  // -0 stays -0
  EXPECT_EQ(back.column("p_star")[1], 2.5e-5);
  EXPECT_EQ(back.column("q_star")[1], -0.5);
  EXPECT_EQ(back.column("r_star")[1], 1e-20);
  EXPECT_EQ(back.column("CA"), (std::vector<double>{0.5, 1.23456789012e+12, 0.3}));
  EXPECT_EQ(back.column("CY")[1], 1e15);
  EXPECT_EQ(back.column("CN")[1], 123456.789);
  EXPECT_EQ(back.column("Cm"), (std::vector<double>{-0.25, 0.666666666667, 1e-300}));
  EXPECT_EQ(back.column("Cn")[1], 0.142857142857);
  EXPECT_EQ(back.column("nose.CN"), (std::vector<double>{0.1, 3, 0}));
  EXPECT_EQ(back.column("fin1.Cm"), (std::vector<double>{-0.05, -5, 0}));
  EXPECT_EQ(io::format_load_history(back), recorded_text);
}

TEST(LoadHistoryFile, KeepsTheRowsUpToARestartStepAndRecordsOnFromThere) {
  io::LoadHistory h = io::parse_load_history(recorded_text, "forces.csv");
  h.keep_steps_through(1);
  ASSERT_EQ(h.n_rows(), 2u);
  const std::string first_two = recorded_text.substr(0, recorded_text.rfind("100000,"));
  EXPECT_EQ(io::format_load_history(h), first_two);
  solver::append_loads(h, 100000, 0.02, 2.0 / 3.0, 90.0, 0.0, 0.0, 0.0,
                       loads_of({0.3, -0.3, 3e-7, -3e-7, 1e-300, 0}, {}, {}));
  EXPECT_EQ(io::format_load_history(h), recorded_text);
  EXPECT_EQ(io::format_load_history_header(h) + io::format_load_history_rows(h, 2),
            recorded_text.substr(0, recorded_text.find('\n') + 1) + recorded_text.substr(first_two.size()));
  h.clear_rows();
  EXPECT_EQ(h.n_rows(), 0u);
  EXPECT_EQ(h.families(), (std::vector<std::string>{"nose", "fin1"}));
}

TEST(LoadHistoryFile, RejectsTheLoadsOfAnotherMeshAndAStepThatIsNotAWholeNumber) {
  io::LoadHistory h = io::make_load_history({"nose"}, 0);
  try {
    solver::append_loads(h, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, loads_of({}, {}, {}));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "load history: 2 wall patches, expected 1");
  }
  EXPECT_EQ(h.n_rows(), 0u);
  h = io::make_load_history({}, 1);
  h.column("step")[0] = 0.5;
  EXPECT_THROW(io::format_load_history(h), InputError);
}

TEST(LoadHistoryFile, ReadsAndRewritesEveryCommittedHistoryByteForByte) {
  // The load histories of data/results, written by earlier versions of the solver.
  int n_files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(DYNSTAB_SOURCE_DIR) / "data" / "results")) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || !name.ends_with(loads::history_file)) continue;
    const std::string text = read_file(entry.path());
    const io::LoadHistory h = io::read_load_history(entry.path());
    EXPECT_GT(h.n_rows(), 0u) << entry.path();
    EXPECT_TRUE(io::format_load_history(h) == text) << entry.path();
    ++n_files;
  }
  EXPECT_GT(n_files, 0);
}

}  // namespace dynstab
