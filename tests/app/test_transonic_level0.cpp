// One transonic point end to end with the default methods: the level-0 Basic Finner at
// M 0.95 (cases/transonic_level0.toml's member, computed afresh, not taken from the store),
// harmonic pitch by time-spectral and roll by the rotating frame. Every solve must meet its
// convergence criteria, and the derivatives must land on the committed level-0 results of
// data/results (the same inputs: what may differ is the summation order of another thread
// count, far below the tolerance of 0.5 %).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dynstab/atomic_file.hpp"
#include "dynstab/postproc.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
namespace pp = dynstab::postproc;
using dynstab::read_file;

namespace {

/// The shipped transonic case at M 0.95 alone, without its store and its sweep.
std::string transonic_point() {
  std::string text = read_file(fs::path(DYNSTAB_SOURCE_DIR) / "cases" / "transonic_level0.toml");
  const auto cut_line = [&](const std::string& start) {
    const auto at = text.find(start);
    if (at == std::string::npos) throw std::runtime_error("no '" + start + "' in the shipped case");
    text.erase(at, text.find('\n', at) + 1 - at);
  };
  cut_line("store = ");
  cut_line("[sweep.flow]");
  cut_line("mach = [");
  return text + "\n[solver]\nthreads = 1\n";
}

double value_of(const std::vector<pp::DerivativeRow>& rows, pp::Quantity q, pp::Method m) {
  for (const auto& r : rows)
    if (r.quantity == q && r.method == m) return r.value;
  throw std::runtime_error("no " + std::string(pp::to_string(q)) + " " + std::string(pp::to_string(m)) + " row");
}

}  // namespace

TEST(TransonicPoint, PitchAndRollConvergeAtMach095OnTheCommittedLevel0Values) {
  const fs::path committed = fs::path(DYNSTAB_SOURCE_DIR) / "data" / "results" / "transonic_level0-mach0.95" /
                             "derivatives.csv";
  ASSERT_TRUE(fs::exists(committed)) << committed;
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "TransonicPoint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "m095.toml") << transonic_point();
  int status = 0;
  const std::string log = dynstab::test::run(std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab run " +
                                                 (dir / "m095.toml").string() + " --out " + (dir / "run").string(),
                                             status);
  ASSERT_EQ(status, 0) << log;
  for (const char* solve : {"steady", "motion_harmonic_pitch", "motion_crrm"})
    EXPECT_NE(read_file(dir / "run" / solve / "convergence.json").find("\"converged\": true"), std::string::npos)
        << solve << ": " << read_file(dir / "run" / solve / "convergence.json");
  const auto ours = pp::parse_derivatives_csv(read_file(dir / "run" / "derivatives.csv"), "fresh");
  const auto theirs = pp::parse_derivatives_csv(read_file(committed), committed.string());
  for (const auto& [q, m] : {std::pair{pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq},
                             std::pair{pp::Quantity::Cm_alpha, pp::Method::harmonic_lsq},
                             std::pair{pp::Quantity::Clp, pp::Method::crrm}, std::pair{pp::Quantity::CA, pp::Method::static_run}}) {
    const double a = value_of(ours, q, m), b = value_of(theirs, q, m);
    EXPECT_TRUE(std::isfinite(a));
    EXPECT_NEAR(a, b, 5e-3 * std::abs(b)) << pp::to_string(q) << " " << pp::to_string(m);
  }
  for (const auto& r : ours) EXPECT_TRUE(r.converged) << pp::to_string(r.quantity);
}
