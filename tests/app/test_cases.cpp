// Every case shipped in cases/ loads, validates and plans; sweeps expand to the paper's
// table sizes and share what they can (one mesh per geometry and level).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "case.hpp"
#include "plan.hpp"

namespace fs = std::filesystem;
using namespace dynstab;
using namespace dynstab::app;

namespace {
fs::path cases_dir() { return fs::path(DYNSTAB_SOURCE_DIR) / "cases"; }

std::size_t count_stage(const Pipeline& p, const std::string& stage) {
  std::size_t n = 0;
  for (const auto& t : p.tasks()) n += t.stage == stage ? 1 : 0;
  return n;
}
}  // namespace

TEST(ShippedCases, EveryCaseLoadsAndPlans) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(cases_dir())) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    SCOPED_TRACE(e.path().string());
    const Case c = load_case(e.path(), fs::temp_directory_path() / "dynstab_cases" / e.path().stem());
    const Pipeline p = plan_case(c, c.flow ? StageName::derive : StageName::mesh);
    EXPECT_GE(p.tasks().size(), 2u);
    // Every task writes into its own folder or shares one only with other stages.
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& t : p.tasks()) EXPECT_TRUE(seen.insert({t.stage, t.dir.string()}).second) << t.label;
  }
  EXPECT_GE(n, 14u) << "cases/ must hold the quickstart and one case per paper table";
}

TEST(ShippedCases, TransonicSweepSharesOneMeshBetweenEightMachNumbers) {
  const Case c = load_case(cases_dir() / "table_4_1_transonic_axial_force.toml", "");
  EXPECT_EQ(expand_sweep(c).size(), 8u);  // paper Table 4.1
  const Pipeline p = plan_case(c, StageName::derive);
  EXPECT_EQ(count_stage(p, "geometry"), 1u);
  EXPECT_EQ(count_stage(p, "mesh"), 1u);
  EXPECT_EQ(count_stage(p, "steady"), 8u);
}

TEST(ShippedCases, PitchDampingSweepHasSixteenMachNumbersAndThreeRunsEach) {
  const Case c = load_case(cases_dir() / "table_4_8_pitch_damping_cg55.toml", "");
  EXPECT_EQ(expand_sweep(c).size(), 16u);  // paper Table 4.8
  const Pipeline p = plan_case(c, StageName::derive);
  EXPECT_EQ(count_stage(p, "mesh"), 1u);
  EXPECT_EQ(count_stage(p, "motion"), 16u * 3u);  // harmonic + two CPRM rates
  EXPECT_EQ(count_stage(p, "derive"), 16u);
}

TEST(ShippedCases, QuickstartRunsStaticHarmonicPitchAndRollAtMach189Level1ByTheFastMethods) {
  const Case c = load_case(cases_dir() / "quickstart.toml", "");
  ASSERT_TRUE(c.flow.has_value());
  EXPECT_DOUBLE_EQ(c.flow->mach, 1.89);
  EXPECT_DOUBLE_EQ(c.geometry.cg_x, 5.5);
  EXPECT_EQ(c.mesh.level, 1);
  EXPECT_EQ(c.solver.steady_method, dynstab::solver::SteadyMethod::implicit);
  ASSERT_EQ(c.motions.size(), 2u);
  for (const auto& m : c.motions)  // the defaults: time-spectral pitch, rotating-frame roll
    EXPECT_EQ(m.method, m.type() == dynstab::motion::MotionType::harmonic_pitch
                            ? dynstab::implicit::Method::time_spectral
                            : dynstab::implicit::Method::rotating_frame);
  const Pipeline p = plan_case(c, StageName::derive);
  EXPECT_EQ(count_stage(p, "steady"), 1u);
  EXPECT_EQ(count_stage(p, "motion"), 2u);
  EXPECT_EQ(count_stage(p, "derive"), 1u);
}
