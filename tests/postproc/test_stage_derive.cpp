// The derive task of the dynstab executable: [derive] read with the case, histories read
// from the files the plan names, wall times from their manifests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "case.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/manifest.hpp"
#include "stage_derive.hpp"
#include "synthetic.hpp"

namespace fs = std::filesystem;
namespace pp = dynstab::postproc;
using namespace dynstab;

TEST(StageDerive, CaseReadsTheDeriveTableAndRejectsItsUnknownKeys) {
  const auto c = app::load_case(CaseFile::parse("[derive]\ncg_stations = [6.0]\n[derive.harmonic]\nskip_periods = 2\n", "x.toml"), "x", "");
  EXPECT_EQ(c.derive.harmonic.skip_periods, 2);
  EXPECT_EQ(c.derive.cg_stations, std::vector<double>{6.0});
  EXPECT_THROW(app::load_case(CaseFile::parse("[derive]\nskip = 2\n", "x.toml"), "x", ""), InputError);
}

TEST(StageDerive, TaskReadsTheHistoriesAndWritesTheTable) {
  const fs::path root = fs::temp_directory_path() / ("dynstab_stage_derive_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const auto c = app::load_case(CaseFile::parse("[case]\nname = \"t\"\n[derive]\nplots = false\n", "t.toml"), "t", root);

  synth::LinearModel m;
  m.Cm_q = -378.0;
  pp::HarmonicMotion h;
  h.mach = 1.89;
  dynstab::io::write_load_history(root / "motion_harmonic" / "forces.csv",
                         synth::pitch_history(m, synth::harmonic_pitch(5.5, 1.89, 0.0, 1.0, 0.1), h.period() / 400.0, 1201));
  Manifest man;
  man.stage = "motion";
  man.wall_s = 321.0;
  write_manifest(root / "motion_harmonic", man);

  app::DeriveSources src;
  src.mach = 1.89;
  src.mesh_level = 0;
  src.cells = 25000;
  src.harmonic.push_back({"harmonic", root / "motion_harmonic" / "forces.csv", h});
  const auto folders = app::StageFolders::single(root);
  const app::Task t = app::derive_task(c, folders, src);
  EXPECT_EQ(t.stage, "derive");
  EXPECT_NE(t.parameters, app::derive_task(c, folders, [&] {
                            auto s = src;
                            s.harmonic[0].motion.reduced_frequency = 0.05;
                            return s;
                          }())
                              .parameters);  // a motion parameter changes the task's hash
  t.action(app::TaskContext{t, 1, "", {}, nullptr, {}, {}});
  const auto rows = pp::parse_derivatives_csv(read_file(t.dir / "derivatives.csv"), "derivatives.csv");
  ASSERT_EQ(rows.size(), 8u);  // Cmα, CNα, Cmq + Cmα̇, CNq + CNα̇ by LSQ and Fourier
  for (const auto& r : rows) {
    EXPECT_EQ(r.case_name, "t");
    EXPECT_EQ(r.cg_xD, c.geometry.cg_x);
    EXPECT_EQ(r.wall_s, 321.0);
    EXPECT_EQ(r.cells, 25000);
    if (r.quantity == pp::Quantity::Cmq_plus_Cmalphadot) {
      EXPECT_NEAR(r.value, -378.0, 1e-3);
    }
  }
  for (const auto& f : t.outputs) EXPECT_TRUE(fs::exists(t.dir / f)) << f;

  // Without a count from the plan, the cells column comes from the mesh task's report.
  write_file_atomic(root / "mesh_quality.json", "{\n  \"level\": 0,\n  \"n_cells\": 42732,\n  \"n_faces\": 9\n}\n");
  src.cells = -1;
  src.mesh_quality = root / "mesh_quality.json";
  const app::Task t2 = app::derive_task(c, folders, src);
  t2.action(app::TaskContext{t2, 1, "", {}, nullptr, {}, {}});
  for (const auto& r : pp::parse_derivatives_csv(read_file(t2.dir / "derivatives.csv"), "derivatives.csv"))
    EXPECT_EQ(r.cells, 42732);
  fs::remove_all(root);
}
