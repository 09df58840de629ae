// `dynstab solve` end to end on the level-0 Basic Finner (a few steps): the pipeline runs
// geometry → mesh → steady, writes solution.cgns and forces.csv with the Basic Finner's wall
// patches, holds the sign conventions (α > 0: CN > 0, and Cm < 0 for the stable finner),
// rejects a bad [solver] key before anything runs, and skips an up-to-date rerun.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "dynstab/solver/output.hpp"
#include "run_command.hpp"

namespace dynstab::solver {
namespace {

namespace fs = std::filesystem;

using dynstab::test::run;

TEST(SolveCommand, RunsTheBasicFinnerAtIncidenceWithTheSignConventions) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "solver" / "SolveCommand";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path case_file = dir / "finner.toml";
  std::ofstream(case_file) << R"([case]
name = "finner_l0"
[mesh]
level = 0
[flow]
mach = 2.49
alpha_deg = 6.0
[solver]
max_iterations = 40
print_interval = 20
threads = 1
)";
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  int status = 0;

  std::ofstream(dir / "bad.toml") << "[flow]\nmach = 2\n[solver]\nlimiter = \"vanleer\"\n";
  const std::string bad = run(exe + " solve " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string(), status);
  EXPECT_EQ(status, 2) << bad;
  EXPECT_NE(bad.find("solver.limiter"), std::string::npos) << bad;
  EXPECT_FALSE(fs::exists(dir / "bad"));

  const fs::path out = dir / "run";
  const std::string log = run(exe + " solve " + case_file.string() + " --out " + out.string(), status);
  ASSERT_EQ(status, 0) << log;
  ASSERT_TRUE(fs::exists(out / "steady" / solution_file)) << log;
  const io::LoadHistory h = io::read_load_history(out / "steady" / loads::history_file);
  EXPECT_EQ(h.families(), (std::vector<std::string>{"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"}));
  ASSERT_EQ(h.column("step").back(), 40.0);
  Coefficients c{};
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = h.column(loads::coefficient_names[k]).back();
  EXPECT_GT(c[2], 0.2) << "CN at alpha 6 deg";   // normal force up
  EXPECT_LT(c[4], -0.2) << "Cm at alpha 6 deg";  // nose-down moment about the CG (stable)
  EXPECT_GT(c[0], 0.0) << "CA";                  // drag
  EXPECT_NEAR(c[1], 0.0, 1e-6) << "CY";          // symmetric in y
  EXPECT_NEAR(c[3], 0.0, 1e-6) << "Cl";
  EXPECT_NEAR(c[5], 0.0, 1e-6) << "Cn";
  EXPECT_NEAR(h.column("alpha_deg").back(), 6.0, 0.0);

  const std::string again = run(exe + " solve " + case_file.string() + " --out " + out.string(), status);
  EXPECT_EQ(status, 0) << again;
  EXPECT_NE(again.find("0 ran, 3 up to date"), std::string::npos) << again;
}

}  // namespace
}  // namespace dynstab::solver
