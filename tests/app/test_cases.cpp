// Every case shipped in cases/ loads, validates and plans; sweeps expand to the paper's
// table sizes and share what they can (one mesh per geometry and level).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "case.hpp"
#include "plan.hpp"
#include "stages.hpp"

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
  // Paper Table 4.8 in two case files, so that each half's finished members are kept in the
  // store apart: the harmonic pitch, and the CPRM at two rates.
  const Case harmonic = load_case(cases_dir() / "table_4_8_pitch_damping_cg55.toml", "");
  const Case cprm = load_case(cases_dir() / "table_4_8_pitch_damping_cg55_cprm.toml", "");
  EXPECT_EQ(expand_sweep(harmonic).size(), 16u);
  EXPECT_EQ(expand_sweep(cprm).size(), 16u);
  const Pipeline ph = plan_case(harmonic, StageName::derive), pc = plan_case(cprm, StageName::derive);
  EXPECT_EQ(count_stage(ph, "mesh"), 1u);
  EXPECT_EQ(count_stage(ph, "motion"), 16u);
  EXPECT_EQ(count_stage(pc, "motion"), 16u * 2u);
  EXPECT_EQ(count_stage(ph, "derive"), 16u);
  EXPECT_EQ(count_stage(pc, "derive"), 16u);
  // Table 4.9 (CG 6.0 D) the same way, its CPRM at three rates.
  const Case harmonic_cg60 = load_case(cases_dir() / "table_4_9_pitch_damping_cg60.toml", "");
  const Case cprm_cg60 = load_case(cases_dir() / "table_4_9_pitch_damping_cg60_cprm.toml", "");
  EXPECT_DOUBLE_EQ(harmonic_cg60.geometry.cg_x, 6.0);
  EXPECT_DOUBLE_EQ(cprm_cg60.geometry.cg_x, 6.0);
  EXPECT_EQ(count_stage(plan_case(harmonic_cg60, StageName::derive), "motion"), 16u);
  EXPECT_EQ(count_stage(plan_case(cprm_cg60, StageName::derive), "motion"), 16u * 3u);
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

namespace {
/// The inputs hash of each task of a case's plan, by stage and label prefix.
std::map<std::string, std::string> hashes(const std::string& text, const fs::path& out) {
  const Case c = load_case(CaseFile::parse(text, "dims.toml"), "dims", out);
  const Pipeline p = plan_case(c, StageName::derive);
  const auto plan = p.plan({});
  std::map<std::string, std::string> out_hashes;
  for (std::size_t i = 0; i < plan.size(); ++i) out_hashes[p.tasks()[i].label] = plan[i].inputs_hash;
  return out_hashes;
}

constexpr const char* dims_case = R"([geometry]
diameter_m = %D%
cg_x = %CG%
[mesh]
level = 0
[flow]
mach = 1.89
pressure_pa = %P%
temperature_k = %T%
[motion.harmonic_pitch]
type = "harmonic_pitch"
[motion.crrm]
type = "constant_roll_rate"
rate = 0.01
)";

std::string dims(const std::string& d, const std::string& cg, const std::string& p, const std::string& t) {
  std::string s = dims_case;
  for (const auto& [k, v] : {std::pair{std::string("%D%"), d}, {"%CG%", cg}, {"%P%", p}, {"%T%", t}})
    s.replace(s.find(k), k.size(), v);
  return s;
}
}  // namespace

TEST(TaskHashes, DimensionalInputsChangeNoSolveAndTheCgNoMesh) {
  // D, p∞ and T∞ scale dimensional outputs only (README, Conventions): two cases that
  // differ only in them have the same geometry, mesh, steady and motion inputs, so they
  // share those tasks (the task index links one's into the other's folder).
  const auto a = hashes(dims("0.030", "5.5", "101325", "288.15"), fs::temp_directory_path() / "dims_a");
  const auto b = hashes(dims("0.0381", "5.5", "50000", "250"), fs::temp_directory_path() / "dims_b");
  ASSERT_EQ(a.size(), b.size());
  int solves = 0;
  for (const auto& [label, hash] : a) {
    ASSERT_TRUE(b.count(label)) << label;
    if (label.rfind("derive", 0) == 0) continue;  // the table's case column differs
    EXPECT_EQ(hash, b.at(label)) << label;
    solves += label.rfind("steady", 0) == 0 || label.rfind("motion", 0) == 0;
  }
  EXPECT_EQ(solves, 3);  // steady, harmonic pitch, roll
  // The CG is the moment reference and the pivot: the loads change, the shape does not.
  const auto c = hashes(dims("0.030", "6.0", "101325", "288.15"), fs::temp_directory_path() / "dims_c");
  for (const auto& [label, hash] : a) {
    const bool shape = label.rfind("geometry", 0) == 0 || label.rfind("mesh", 0) == 0;
    if (shape) EXPECT_EQ(hash, c.at(label)) << label;
    else EXPECT_NE(hash, c.at(label)) << label;
  }
}

TEST(ShippedCases, RollDampingTableReusesThePitchDampingTablesSteadySolutions) {
  // Table 4.10 (D = 38.1 mm) and Table 4.8 (D = 30 mm), CG 5.5 D both: the same Mach
  // numbers' steady solutions have the same inputs.
  auto steady_hashes = [](const char* file) {
    const Case c = load_case(cases_dir() / file, fs::temp_directory_path() / "dynstab_cases" / file);
    const Pipeline p = plan_case(c, StageName::derive);
    const auto plan = p.plan({});
    std::set<std::string> out;
    for (std::size_t i = 0; i < plan.size(); ++i)
      if (p.tasks()[i].label.rfind("steady (M", 0) == 0 && p.tasks()[i].label.find("alpha 0,") != std::string::npos)
        out.insert(plan[i].inputs_hash);
    return out;
  };
  const auto roll = steady_hashes("table_4_10_roll_damping_mach.toml");
  const auto pitch = steady_hashes("table_4_8_pitch_damping_cg55.toml");
  EXPECT_EQ(roll.size(), 16u);
  for (const auto& h : roll) EXPECT_TRUE(pitch.count(h)) << "a Table 4.10 steady solution Table 4.8 does not share";
}

TEST(ShippedCases, CgSweepRunsItsPitchOnceAndOnceMoreAboutTheFarthestCgAsTheCheck) {
  // Table 4.13: CG 5.0–8.5 D about the case's 5.5 D: one harmonic pitch about 5.5 D, one
  // about 8.5 D (the check), eight derivations and the summary.
  const fs::path file = cases_dir() / "table_4_13_pitch_damping_cg.toml";
  const Case c = load_case(file, fs::temp_directory_path() / "dynstab_cases" / "cg");
  const Pipeline p = plan_case(c, StageName::derive);
  EXPECT_EQ(count_stage(p, "motion"), 2u);
  EXPECT_EQ(count_stage(p, "steady"), 2u);
  EXPECT_EQ(count_stage(p, "derive"), 8u);
  EXPECT_EQ(count_stage(p, "summary"), 1u);
  EXPECT_EQ(count_stage(p, "mesh"), 1u);
}

TEST(ShippedCases, AMeshStudySweepSharesTheGeometryAndHasOneMeshPerLevel) {
  const Case c = load_case(CaseFile::parse("[flow]\nmach = 1.5\n[motion]\ntype = \"harmonic_pitch\"\n"
                                           "[sweep.mesh]\nlevel = [0, 1, 2]\n",
                                           "mesh_study.toml"),
                           "mesh_study", fs::temp_directory_path() / "dynstab_cases" / "mesh_study");
  const Pipeline p = plan_case(c, StageName::derive);
  EXPECT_EQ(count_stage(p, "geometry"), 1u);
  EXPECT_EQ(count_stage(p, "mesh"), 3u);
  EXPECT_EQ(count_stage(p, "derive"), 3u);
  EXPECT_EQ(count_stage(p, "summary"), 1u);
}

TEST(WorkBounds, EachSolveSaysItsIterationLimitAndTheCpuItTakesAtTheMeasuredCost) {
  // The quickstart: the steady solve's max_iterations LU-SGS iterations, the roll's and the
  // pitch's (5 instances) pseudo-time limits, each at its cost per cell (stages.hpp).
  const Case c = load_case(cases_dir() / "quickstart.toml", fs::temp_directory_path() / "dynstab_cases" / "qs");
  const Pipeline p = plan_case(c, StageName::derive);
  const double cells = static_cast<double>(estimate_mesh_size(c).cells);
  EXPECT_NEAR(cells, 341856, 0.01 * 341856);  // the level-1 mesh (docs/mesh.md)
  std::map<std::string, double> bound;
  for (const auto& t : p.tasks()) bound[t.label] = t.cpu_s_bound;
  EXPECT_DOUBLE_EQ(bound.at("steady (M 1.89, alpha 0, phi 0)"), 1000 * cells * 1.55e-6);
  EXPECT_DOUBLE_EQ(bound.at("motion crrm"), 1000 * cells * 1.15e-6);
  EXPECT_DOUBLE_EQ(bound.at("motion harmonic_pitch"), 1000 * 5 * cells * 2.1e-6);
  EXPECT_EQ(bound.at("derive"), 0.0);
}
