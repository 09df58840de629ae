// Task::output_bytes_estimate (what --dry-run says each task will write) against the files
// the tasks do write: a short level-0 chain run here, and the level-1 quickstart's files as
// measured from `dynstab run cases/quickstart.toml`.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "case.hpp"
#include "plan.hpp"

namespace fs = std::filesystem;
using namespace dynstab;
using namespace dynstab::app;

namespace {

/// Bytes of a task's outputs as written (with a time-spectral run's instances.csv).
std::uintmax_t written_bytes(const Task& t) {
  std::uintmax_t n = 0;
  for (const auto& o : t.outputs) n += fs::file_size(t.dir / o);
  if (fs::exists(t.dir / "instances.csv")) n += fs::file_size(t.dir / "instances.csv");
  return n;
}

}  // namespace

// The whole chain on the level-0 Basic Finner, every motion method, a few iterations each.
// Tolerances: geometry 1 % (the Basic Finner's files, measured once), the rest 2.5 %: the
// estimates count the arrays, and the CGNS/HDF5 nodes around them (≈ 1.3 % of a level-0
// file, 0.2 % at level 1) only as measured at level 1.
TEST(OutputEstimate, EachTaskOfALevel0ChainWritesWhatItsEstimateSays) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "OutputEstimate";
  fs::remove_all(dir);
  const Case c = load_case(CaseFile::parse(R"([mesh]
level = 0
[flow]
mach = 1.89
[solver]
max_iterations = 20
threads = 1
[motion.pitch]
type = "harmonic_pitch"
periods = 2
[motion.pitch.time_spectral]
instances = 3
max_iterations = 3
[motion.cprm]
type = "constant_pitch_rate"
method = "dual_time"
alpha_start_deg = 1.0
alpha_end_deg = 0.0
rate = -0.5
frames = 2
[motion.cprm.dual_time]
steps_per_degree = 2
[motion.crrm]
type = "constant_roll_rate"
rate = 0.5
roll_angle_deg = 2.0
[motion.crrm.rotating_frame]
max_iterations = 3
)", "estimate.toml"),
                           "estimate", dir);
  const Pipeline p = plan_case(c, StageName::motion);
  std::ostringstream log;
  const PipelineResult r = p.execute(1, 2, {}, log);
  ASSERT_TRUE(r.ok()) << log.str();
  const std::map<std::string, double> tolerance{{"geometry", 0.01}, {"mesh", 0.025}, {"steady", 0.025}, {"motion", 0.025}};
  for (const Task& t : p.tasks()) {
    const double written = static_cast<double>(written_bytes(t));
    std::printf("  %-36s estimate %10llu B, wrote %10.0f B (%+.2f %%)\n", t.label.c_str(),
                static_cast<unsigned long long>(t.output_bytes_estimate), written,
                100.0 * (static_cast<double>(t.output_bytes_estimate) / written - 1.0));
    EXPECT_GT(t.output_bytes_estimate, 0u) << t.label;
    EXPECT_NEAR(static_cast<double>(t.output_bytes_estimate), written, tolerance.at(t.stage) * written)
        << t.label << ": estimate " << t.output_bytes_estimate << ", wrote " << written;
  }
}

// The default case stays well inside a disk's budget, and its estimates say so before it
// runs. References: the files of `dynstab run cases/quickstart.toml -j 2` (level 1, 341 856
// cells), in bytes; the motions' files and the steady solution.cgns (58 342 bytes more since
// its reference state) measured with this version, on the same case with fewer iterations:
// their sizes do not depend on the iteration count.
TEST(OutputEstimate, TheQuickstartCaseEstimatesItsLevel1FilesAndStaysUnder200MB) {
  const Case c = load_case(fs::path(DYNSTAB_SOURCE_DIR) / "cases" / "quickstart.toml",
                           fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "OutputEstimateQuickstart");
  const Pipeline p = plan_case(c, StageName::derive);
  const std::map<std::string, std::pair<double, double>> measured{
      // label: bytes written, tolerance
      {"geometry", {14702421, 0.01}},
      {"mesh (level 1)", {19825600, 0.01}},
      {"steady (M 1.89, alpha 0, phi 0)", {43959006, 0.03}},  // forces.csv counted at max_steps rows
      {"motion harmonic_pitch", {86064988, 0.01}},
      {"motion crrm", {30048184, 0.01}},
  };
  std::uint64_t total = 0;
  for (const Task& t : p.tasks()) {
    total += t.output_bytes_estimate;
    const auto it = measured.find(t.label);
    if (it == measured.end()) continue;  // derive: kB of tables and plots
    const auto [bytes, tol] = it->second;
    std::printf("  %-36s estimate %10llu B, wrote %10.0f B (%+.2f %%)\n", t.label.c_str(),
                static_cast<unsigned long long>(t.output_bytes_estimate), bytes,
                100.0 * (static_cast<double>(t.output_bytes_estimate) / bytes - 1.0));
    EXPECT_NEAR(static_cast<double>(t.output_bytes_estimate), bytes, tol * bytes) << t.label;
  }
  EXPECT_LT(total, 200'000'000u);
}
