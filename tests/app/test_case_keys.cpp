// The case-key declarations (dynstab/case_schema.hpp): the README's key tables are the
// ones they generate, every key is documented, and the hash texts they make are those the
// result store keys its results by.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "case.hpp"

namespace {

using namespace dynstab;

std::string readme() {
  std::ifstream in(std::string(DYNSTAB_SOURCE_DIR) + "/README.md", std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CaseKeys, ReadmeTablesAreTheDeclarations) {
  const std::string text = readme();
  ASSERT_FALSE(text.empty());
  // Every table has its block, once.
  for (const app::KeyTableDoc& t : app::case_key_tables()) {
    const std::string open = "<!-- keys: " + t.section + " -->";
    const std::size_t at = text.find(open);
    EXPECT_NE(at, std::string::npos) << "README.md has no block " << open;
    if (at != std::string::npos) {
      EXPECT_EQ(text.find(open, at + 1), std::string::npos) << open << " twice";
    }
  }
  EXPECT_TRUE(app::with_key_tables(text) == text)
      << "README.md's key tables differ from the declarations: run `dynstab keys --update README.md`";
}

TEST(CaseKeys, EveryKeyIsDocumentedWithADefault) {
  for (const app::KeyTableDoc& t : app::case_key_tables())
    for (const KeyDoc& k : t.keys) {
      EXPECT_FALSE(k.doc.empty()) << t.section << "." << k.name;
      EXPECT_FALSE(k.default_text.empty()) << t.section << "." << k.name;
      if (k.type == KeyType::choice) {
        EXPECT_FALSE(k.choices.empty()) << t.section << "." << k.name;
      }
    }
}

TEST(CaseKeys, AnUnterminatedOrUnknownBlockIsRefused) {
  EXPECT_THROW(app::with_key_tables("x\n<!-- keys: solver -->\n| a |\n"), InputError);
  EXPECT_THROW(app::with_key_tables("<!-- keys: nothing -->\n<!-- end keys -->\n"), InputError);
  EXPECT_EQ(app::with_key_tables("no blocks\n"), "no blocks\n");
}

// The hash texts below are those the hand-written canonical() of the previous
// implementation wrote for the same parameters in the earlier key layout (flat [solver]
// and [motion] tables, loads_tolerance, max_steps, flat [derive]): the result store and
// the task folders are keyed by them, so moving a key must leave them as they were.
TEST(CaseKeys, HashTextsAreThoseOfTheStoredResults) {
  const CaseFile f = CaseFile::parse(R"(
[flow]
mach = 1.89
[solver]
steady_method = "implicit"
freeze_limiter_drop = 3e-5
residual_drop = 1e-8
load_tolerance = 1e-6
max_iterations = 300
[solver.implicit]
newton_krylov = 30
lusgs_block_cells = 0
[motion.harmonic_pitch]
type = "harmonic_pitch"
method = "time_spectral"
periods = 2
[motion.harmonic_pitch.time_spectral]
instances = 5
[motion.cprm]
type = "constant_pitch_rate"
method = "dual_time"
rate = [-0.002, -0.003]
frames = 4
[motion.cprm.dual_time]
steps_per_degree = 40
[motion.crrm]
type = "constant_roll_rate"
method = "rotating_frame"
roll_angle_deg = 90.0
rate = 0.01
frames = 4
)",
                                     "keys.toml");
  const app::Case c = app::load_case(f, "keys", "");
  EXPECT_EQ(c.flow->nondimensional_canonical(),
            "flow mach=1.8899999999999999 alpha_deg=0 phi_deg=0 gamma=1.3999999999999999");
  EXPECT_EQ(c.solver.canonical(),
            "solver flux=knp limiter=minmod steady_method=implicit time_integrator=ssp_rk2 cfl=0.80000000000000004 "
            "local_time_stepping=true max_steps=300 residual_drop=1e-08 load_tolerance=9.9999999999999995e-07 "
            "load_window=20 freeze_limiter_drop=3.0000000000000001e-05 newton_krylov=30 newton_krylov_drop=0.001 "
            "newton_krylov_after=100 lusgs_block_cells=0 restart=false");
  ASSERT_EQ(c.motions.size(), 3u);
  auto motion = [&](const std::string& name) {
    for (const auto& m : c.motions)
      if (m.name == name) return m.canonical();
    return std::string("no motion ") + name;
  };
  EXPECT_EQ(motion("harmonic_pitch"),
            "name=harmonic_pitch;type=harmonic_pitch;frames=8;time_integrator=solver;cfl=0;time_step=0;"
            "method=time_spectral;instances=5;max_iterations=1000;residual_drop=0.01;"
            "loads_tolerance=1.0000000000000001e-05;alpha0_deg=0;amplitude_deg=1;"
            "reduced_frequency=0.10000000000000001;periods=2;phi_deg=0;roll_rate=0");
  EXPECT_EQ(motion("cprm"),
            "name=cprm;type=constant_pitch_rate;frames=4;time_integrator=solver;cfl=0;time_step=0;method=dual_time;"
            "steps_per_period=100;steps_per_degree=40;alpha_start_deg=2;alpha_end_deg=0;phi_deg=0;"
            "rate=-0.002,-0.0030000000000000001,");
  EXPECT_EQ(motion("crrm"),
            "name=crrm;type=constant_roll_rate;frames=4;time_integrator=solver;cfl=0;time_step=0;"
            "method=rotating_frame;max_iterations=1000;residual_drop=0.01;loads_tolerance=1.0000000000000001e-05;"
            "alpha_deg=0;roll_angle_deg=90;phi_start_deg=0;rate=0.01,");
  EXPECT_EQ(c.derive.canonical(),
            "skip_periods=1;max_periods=0;cprm_alpha_deg=end;tangent_half_width_deg=0.10000000000000001;"
            "cprm_smooth=0;roll_window=auto;roll_skip_periods=1;roll_skip_deg=10;static_last_rows=1;cg_stations=;"
            "components=1;plots=1");
  EXPECT_EQ(c.geometry.shape_canonical(),
            "length=10\nnose_half_angle_deg=10\nnose_tip_radius=0.0040000000000000001\nfin_count=4\nfin_set=+\n"
            "fin_chord=1\nfin_span=1\nfin_le_radius=0.0040000000000000001\nfin_te_thickness=0.080000000000000002\n"
            "fin_te_station=10\n");
  EXPECT_EQ(c.mesh.canonical(),
            "level=1\nfarfield_radius=45\ndownstream_length=90\nmax_growth=1.2\nwall_spacing=0.035000000000000003\n"
            "nose_tip_spacing=0.001\njunction_spacing=0.059999999999999998\nfin_le_spacing=0.012\n"
            "fin_te_spacing=0.02\nfin_tip_spacing=0.050000000000000003\nfin_surface_spacing=0.02\n"
            "base_spacing=0.02\nbody_max_spacing=0.34999999999999998\nazimuthal_cells=144\n"
            "fin_thickness_cells=3\npolymesh=false\n");
}

}  // namespace
