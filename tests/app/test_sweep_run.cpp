// A sweep end to end through the real solver: the shipped cases/sweep_level0_mach.toml
// (the level-0 Basic Finner at M 1.5 and 2.5, harmonic pitch and roll by the default
// methods) with a few pseudo-time iterations each, enough for finite loads and so marked
// not converged, into summary.csv and its figures; then the result
// store's round trip: with runs/ deleted, a rerun takes every member from the store,
// computes nothing and writes the same summary byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "dynstab/atomic_file.hpp"
#include "dynstab/postproc.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
namespace pp = dynstab::postproc;
using dynstab::read_file;
using dynstab::test::run;

namespace {

const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";

/// The shipped small sweep (cases/sweep_level0_mach.toml) with a few iterations per solve.
std::string small_sweep() {
  std::string text = read_file(fs::path(DYNSTAB_SOURCE_DIR) / "cases" / "sweep_level0_mach.toml");
  auto after = [&](const std::string& header, const std::string& keys) {
    const auto at = text.find(header);
    if (at == std::string::npos) throw std::runtime_error("no " + header + " in the shipped sweep");
    text.insert(at + header.size(), "\n" + keys);
  };
  after("[case]", "name = \"small_sweep\"");
  text.replace(text.find("name = \"sweep_level0_mach\""), std::string("name = \"sweep_level0_mach\"").size(), "");
  return text + "\n[motion.harmonic_pitch.time_spectral]\nmax_iterations = 12\n"
                "\n[motion.crrm.rotating_frame]\nmax_iterations = 12\n"
                "\n[solver]\nmax_iterations = 30\nthreads = 1\n";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) out.push_back(line);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.push_back(std::exchange(f, {}));
    else f += ch;
  }
  out.push_back(f);
  return out;
}

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  return f && std::string(magic + 1, 3) == "PNG";
}

}  // namespace

TEST(SweepRun, WritesTheSummaryOfItsMembersAndTakesThemFromTheStoreOnAFreshFolder) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "SweepRun";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "small_sweep.toml") << small_sweep();
  const std::string command = exe + " run " + (dir / "small_sweep.toml").string() + " --out " + (dir / "runs").string() +
                              " --store " + (dir / "store").string() + " -j 2 --threads 2";
  int status = 0;
  const std::string log = run(command, status);
  ASSERT_EQ(status, 0) << log;

  // summary.csv: one row per member, quantity and method, with the swept key's column,
  // each value the member's own table's to the digit.
  const fs::path runs = dir / "runs";
  const auto summary = lines_of(read_file(runs / "summary.csv"));
  ASSERT_GE(summary.size(), 2u);
  const auto header = fields(summary[0]);
  ASSERT_GE(header.size(), 10u);
  EXPECT_EQ(header[0], "member");
  EXPECT_EQ(header[1], "flow.mach");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* c : {"quantity", "method", "value", "unit", "reference_value", "converged", "made_by"})
    ASSERT_TRUE(col.count(c)) << c;
  std::size_t matched = 0;
  for (const std::string member : {"small_sweep-mach1.5", "small_sweep-mach2.5"}) {
    const auto table = pp::parse_derivatives_csv(read_file(runs / member / "derivatives.csv"), member);
    ASSERT_GE(table.size(), 7u) << member;  // CA, CN, Cm, Cmα, CNα, damping (two fits), Clp
    for (const auto& row : table) {
      bool found = false;
      for (std::size_t i = 1; i < summary.size(); ++i) {
        const auto f = fields(summary[i]);
        if (f[0] != member || f[col["quantity"]] != pp::to_string(row.quantity) ||
            f[col["method"]] != pp::to_string(row.method))
          continue;
        found = true;
        EXPECT_EQ(std::stod(f[col["value"]]), row.value) << member << " " << pp::to_string(row.quantity);
        // 30 steady steps and 12 pseudo-time iterations meet no convergence criterion:
        // every value is marked, in the member's table and in the summary.
        EXPECT_FALSE(row.converged) << member << " " << pp::to_string(row.quantity);
        EXPECT_EQ(f[col["converged"]], "false");
        EXPECT_EQ(f[1], member.substr(member.size() - 3));  // the swept Mach number
        EXPECT_EQ(f[col["unit"]], row.quantity == pp::Quantity::CA || row.quantity == pp::Quantity::CN ||
                                          row.quantity == pp::Quantity::Cm
                                      ? "1"
                                      : "1/rad");
      }
      EXPECT_TRUE(found) << member << " " << pp::to_string(row.quantity) << " " << pp::to_string(row.method);
      matched += found;
    }
  }
  EXPECT_EQ(matched + 1, summary.size()) << "every summary row is a member's row";
  EXPECT_NE(read_file(runs / "summary.md").find("not converged"), std::string::npos);
  if (pp::gnuplot_available()) {
    EXPECT_TRUE(is_png(runs / "summary_Cmq_plus_Cmalphadot.png"));
    EXPECT_TRUE(is_png(runs / "summary_Clp.png"));
  }
  // Every solve's residual history, its plot and its log; under -j 2 each progress line of
  // a solve names its task.
  for (const std::string member : {"small_sweep-mach1.5", "small_sweep-mach2.5"}) {
    for (const std::string solve : {"steady", "motion_harmonic_pitch", "motion_crrm"}) {
      const fs::path folder = runs / member / solve;
      const auto rows = lines_of(read_file(folder / "residuals.csv"));
      ASSERT_GE(rows.size(), 2u) << folder;
      EXPECT_EQ(rows[0], "iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change");
      if (pp::gnuplot_available()) {
        EXPECT_TRUE(is_png(folder / "residuals.png")) << folder;
      }
      const std::string stage = solve == "steady" ? "steady" : "motion";
      EXPECT_FALSE(read_file(folder / (stage + ".log")).empty()) << folder;
      const std::string tag = "[" + member.substr(std::string("small_sweep-").size()) + "/" + solve + "] ";
      EXPECT_NE(log.find(tag), std::string::npos) << tag;
    }
  }
  for (const auto& line : lines_of(log)) {
    if (line.find("  iteration ") != std::string::npos || line.find("  step ") != std::string::npos) {
      EXPECT_EQ(line.rfind("[mach", 0), 0u) << "a progress line without its task: " << line;
    }
  }
  // The store holds each member's small results and nothing large.
  for (const std::string member : {"small_sweep-mach1.5", "small_sweep-mach2.5"}) {
    EXPECT_TRUE(fs::exists(dir / "store" / member / "derivatives.csv"));
    EXPECT_TRUE(fs::exists(dir / "store" / member / "derive.manifest.json"));
    EXPECT_TRUE(fs::exists(dir / "store" / member / "loads" / "harmonic_pitch_forces.csv"));
    for (const auto& e : fs::recursive_directory_iterator(dir / "store" / member)) {
      if (e.is_regular_file()) {
        EXPECT_LE(e.file_size(), 512u << 10) << e.path();
      }
    }
  }

  // A fresh folder: every member comes from the store, nothing is computed, the summary
  // is the same bytes.
  std::map<std::string, std::string> before;
  for (const char* f : {"summary.csv", "summary.json", "summary.md", "summary_Clp.png"})
    if (fs::exists(runs / f)) before[f] = read_file(runs / f);
  fs::remove_all(runs);
  const std::string dry = run(command + " --dry-run", status);
  ASSERT_EQ(status, 0) << dry;
  EXPECT_NE(dry.find("store "), std::string::npos) << dry;
  const std::string again = run(command, status);
  ASSERT_EQ(status, 0) << again;
  EXPECT_NE(again.find("1 ran,"), std::string::npos) << again;  // the summary alone
  EXPECT_NE(again.find("2 from the store"), std::string::npos) << again;
  for (const auto& [f, text] : before) EXPECT_EQ(read_file(runs / f), text) << f;
}

TEST(SweepRun, ARunWhoseCpuBoundExceedsTheLimitDoesNotStart) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "CpuLimit";
  fs::remove_all(dir);
  int status = 0;
  // The level-1 quickstart may take 1.3 h of CPU at its iteration limits (--dry-run).
  const std::string out = run(exe + " run " + std::string(DYNSTAB_SOURCE_DIR) + "/cases/quickstart.toml --out " +
                                  (dir / "qs").string() + " --max-cpu-hours 0.5",
                              status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("may take up to 1.3 h CPU"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "qs"));
  const std::string dry = run(exe + " run " + std::string(DYNSTAB_SOURCE_DIR) + "/cases/quickstart.toml --out " +
                                  (dir / "qs").string() + " --dry-run",
                              status);
  EXPECT_EQ(status, 0) << dry;
  EXPECT_NE(dry.find("<= 1000 LU-SGS iterations of "), std::string::npos) << dry;
  EXPECT_NE(dry.find("runs at most 1.3 h CPU"), std::string::npos) << dry;
}
