// The tidy derivative table, the reference data, and the plots.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;
namespace fs = std::filesystem;

namespace {

const fs::path refdata = fs::path(DYNSTAB_SOURCE_DIR) / "data" / "reference";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dynstab_postproc_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<pp::DerivativeRow> sample_rows() {
  pp::DerivativeRow a;
  a.case_name = "quickstart, level 1";
  a.mach = 1.89;
  a.alpha_deg = 0.0;
  a.cg_xD = 5.5;
  a.quantity = pp::Quantity::Cmq_plus_Cmalphadot;
  a.method = pp::Method::harmonic_lsq;
  a.value = -377.7123456789012;
  a.mesh_level = 1;
  a.cells = 312345;
  a.wall_s = 1234.5;
  pp::DerivativeRow b = a;
  b.quantity = pp::Quantity::Clp;
  b.method = pp::Method::crrm;
  b.value = -22.4;
  b.mesh_level = -1;  // unknown
  b.cells = -1;
  b.wall_s = std::numeric_limits<double>::quiet_NaN();
  b.converged = false;  // a roll solve that stopped at its iteration limit
  a.reference_value = -377.7;
  a.reference_source = "Dupuis&Hathaway 1997, Table IX (experiment_free_flight, CG 5.5), M 1.832";
  return {a, b};
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic + 1, 3) == "PNG";
}

}  // namespace

TEST(DerivativeTable, WritesCsvAndJsonWithTheTidyColumns) {
  const auto dir = scratch("table");
  const auto rows = sample_rows();
  pp::write_derivatives(dir, rows);
  const std::string csv = dynstab::read_file(dir / "derivatives.csv");
  // The columns of earlier tables first, in their order, then unit, reference and DATCOM name.
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case,mach,alpha_deg,cg_xD,quantity,method,value,mesh_level,cells,wall_s,converged,unit,reference_value,"
            "reference_source,datcom_name");
  EXPECT_NE(csv.find("\"quickstart, level 1\",1.89,0,5.5,Cmq_plus_Cmalphadot,harmonic_lsq,-377.7123456789012,1,312345,1234.5,true,"
                     "1/rad,-377.7,\"Dupuis&Hathaway 1997, Table IX (experiment_free_flight, CG 5.5), M 1.832\",CMQ+CMAD\n"),
            std::string::npos)
      << csv;
  // No reference: both reference columns empty, not 0.
  EXPECT_NE(csv.find(",Clp,crrm,-22.4,,,,false,1/rad,,,CLLP\n"), std::string::npos) << csv;

  const auto back = pp::parse_derivatives_csv(csv, "derivatives.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].case_name, rows[0].case_name);
  EXPECT_EQ(back[0].value, rows[0].value);
  EXPECT_EQ(back[0].cells, rows[0].cells);
  EXPECT_EQ(back[1].mesh_level, -1);
  EXPECT_TRUE(std::isnan(back[1].wall_s));
  EXPECT_TRUE(back[0].converged);
  EXPECT_FALSE(back[1].converged);  // marked, kept: the summary shows it as not converged
  EXPECT_EQ(back[0].reference_value, -377.7);
  EXPECT_EQ(back[0].reference_source, rows[0].reference_source);
  EXPECT_TRUE(std::isnan(back[1].reference_value));
  EXPECT_TRUE(back[1].reference_source.empty());

  const auto json = nlohmann::json::parse(dynstab::read_file(dir / "derivatives.json"));
  ASSERT_EQ(json.size(), 2u);
  EXPECT_EQ(json[0]["quantity"], "Cmq_plus_Cmalphadot");
  EXPECT_EQ(json[0]["method"], "harmonic_lsq");
  EXPECT_DOUBLE_EQ(json[0]["value"].get<double>(), rows[0].value);
  EXPECT_EQ(json[0]["cells"], 312345);
  EXPECT_TRUE(json[1]["wall_s"].is_null());
  EXPECT_TRUE(json[1]["mesh_level"].is_null());
  EXPECT_EQ(json[1]["converged"], false);
  EXPECT_EQ(json[0]["unit"], "1/rad");
  EXPECT_EQ(json[0]["reference_value"], -377.7);
  EXPECT_EQ(json[0]["datcom_name"], "CMQ+CMAD");
  EXPECT_TRUE(json[1]["reference_value"].is_null());
  EXPECT_TRUE(json[1]["reference_source"].is_null());
  EXPECT_EQ(json[0]["reference_source"], rows[0].reference_source);
  fs::remove_all(dir);
}

TEST(DerivativeTable, ReadsTablesWrittenBeforeTheUnitAndReferenceColumns) {
  // A result store keeps tables of earlier versions: their rows read with no reference.
  const std::string old_table = "case,mach,alpha_deg,cg_xD,quantity,method,value,mesh_level,cells,wall_s,converged\n"
                                "a,1.89,0,5.5,Cmq_plus_Cmalphadot,harmonic_lsq,-377.7123456789012,1,312345,1234.5,true\n";
  const auto rows = pp::parse_derivatives_csv(old_table, "store/a/derivatives.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].value, -377.7123456789012);
  EXPECT_TRUE(std::isnan(rows[0].reference_value));
  // Rewritten, the old columns are the same text, the new ones follow.
  const std::string old_row = "a,1.89,0,5.5,Cmq_plus_Cmalphadot,harmonic_lsq,-377.7123456789012,1,312345,1234.5,true";
  const std::string again = pp::format_derivatives_csv(rows);
  EXPECT_EQ(again.substr(again.find('\n') + 1), old_row + ",1/rad,,,CMQ+CMAD\n");
  // A header that is neither is refused, naming the expected columns.
  try {
    pp::parse_derivatives_csv("case,mach,alpha_deg,cg_xD,quantity,method,value,mesh_level,cells,wall_s,converged,unit\n",
                              "t.csv");
    FAIL();
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:1: header must be case,"), std::string::npos) << e.what();
  }
}

TEST(DerivativeTable, UnitsAndMissileDatcomNamesOfEveryQuantity) {
  // README, "Missile DATCOM names": DATCOM prints CMQ and CMAD (CNQ and CNAD) apart, so
  // the forced-pitch sums are named as sums; per radian with DERIV RAD.
  const std::pair<pp::Quantity, std::pair<const char*, const char*>> expected[] = {
      {pp::Quantity::CA, {"1", "CA"}},
      {pp::Quantity::CN, {"1", "CN"}},
      {pp::Quantity::Cm, {"1", "CM"}},
      {pp::Quantity::Cm_alpha, {"1/rad", "CMA"}},
      {pp::Quantity::CN_alpha, {"1/rad", "CNA"}},
      {pp::Quantity::Cmq_plus_Cmalphadot, {"1/rad", "CMQ+CMAD"}},
      {pp::Quantity::CNq_plus_CNalphadot, {"1/rad", "CNQ+CNAD"}},
      {pp::Quantity::Clp, {"1/rad", "CLLP"}},
  };
  for (const auto& [q, names] : expected) {
    EXPECT_EQ(pp::unit_of(q), names.first) << pp::to_string(q);
    EXPECT_EQ(pp::datcom_name(q), names.second) << pp::to_string(q);
  }
  // The moment reference matters for the moments and for the normal-force damping.
  EXPECT_TRUE(pp::depends_on_cg(pp::Quantity::CNq_plus_CNalphadot));
  EXPECT_TRUE(pp::depends_on_cg(pp::Quantity::Cm_alpha));
  EXPECT_FALSE(pp::depends_on_cg(pp::Quantity::CN_alpha));
  EXPECT_FALSE(pp::depends_on_cg(pp::Quantity::Clp));
}

TEST(DerivativeTable, NamesEveryQuantityAndMethodAndRejectsOthers) {
  for (auto q : {pp::Quantity::CA, pp::Quantity::CN, pp::Quantity::Cm, pp::Quantity::Cm_alpha, pp::Quantity::CN_alpha,
                 pp::Quantity::Cmq_plus_Cmalphadot, pp::Quantity::CNq_plus_CNalphadot, pp::Quantity::Clp}) {
    EXPECT_EQ(pp::parse_quantity(pp::to_string(q)), q);
  }
  for (auto m : {pp::Method::static_run, pp::Method::harmonic_lsq, pp::Method::harmonic_fourier, pp::Method::cprm,
                 pp::Method::crrm, pp::Method::cg_transfer}) {
    EXPECT_EQ(pp::parse_method(pp::to_string(m)), m);
  }
  EXPECT_EQ(pp::to_string(pp::Method::static_run), "static");
  try {
    pp::parse_quantity("Cmq");
    FAIL();
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Cmq_plus_Cmalphadot"), std::string::npos) << e.what();
  }
  const std::string bad = "case,mach,alpha_deg,cg_xD,quantity,method,value,mesh_level,cells,wall_s,converged\n"
                          "a,1.89,0,5.5,Cm_alpha,static,-28,,,,true\n"
                          "a,1.89,0,5.5,Cm_alpha,guess,-28,,,,true\n";
  try {
    pp::parse_derivatives_csv(bad, "t.csv");
    FAIL();
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3: method 'guess'"), std::string::npos) << e.what();
  }
}

TEST(ReferenceData, ReadsTheCopiedTablesWithTheirPublishedValues) {
  const auto refs = pp::read_references(refdata);
  // Dupuis & Hathaway Table IX at M 1.832 (data/reference README): Cmq+Cmα̇ −378 (−377.7), Clp −22.4.
  bool damping = false, roll = false;
  for (const auto& r : refs) {
    if (r.mach == 1.832 && r.quantity == pp::Quantity::Cmq_plus_Cmalphadot && r.kind == "experiment_free_flight" &&
        r.value == -377.7) {
      damping = true;
      EXPECT_EQ(r.cg, "5.5");
    }
    if (r.mach == 1.832 && r.quantity == pp::Quantity::Clp && std::abs(r.value + 22.4) < 0.05) roll = true;
  }
  EXPECT_TRUE(damping);
  EXPECT_TRUE(roll);
  // Rows without a dynstab quantity (Cmq alone) are skipped, not misfiled.
  for (const auto& r : pp::read_reference_csv(refdata / "pitch_damping_components.csv")) {
    ADD_FAILURE() << "unexpected row " << r.quantity_label;
  }
}

TEST(ReferenceData, TheCompiledTablesAreTheRepositoryFolder) {
  // The executable compares with the tables compiled in; they must be the folder's rows.
  const auto built = pp::builtin_references();
  const auto read = pp::read_references(refdata);
  ASSERT_EQ(built.size(), read.size());
  ASSERT_GT(built.size(), 100u);
  for (std::size_t i = 0; i < built.size(); ++i) {
    EXPECT_EQ(built[i].value, read[i].value) << i;
    EXPECT_EQ(built[i].source, read[i].source) << i;
    EXPECT_EQ(built[i].mach, read[i].mach) << i;
  }
}

TEST(Plots, WriteHysteresisLoopsOnePerPeriodAsCsvAndPng) {
  const auto dir = scratch("hyst");
  synth::LinearModel m;
  m.Cm_q = -378.0;
  pp::HarmonicMotion h;
  h.amplitude_deg = 1.0;
  h.reduced_frequency = 0.1;
  h.mach = 1.89;
  const auto hist =
      synth::pitch_history(m, synth::harmonic_pitch(m.x_ref, h.mach, 0.0, 1.0, 0.1), h.period() / 200.0, 600);
  const bool png = pp::gnuplot_available();
  const auto files = pp::plot_hysteresis(dir / "hysteresis_Cm", hist, "Cm", h, {}, png);
  ASSERT_EQ(files.size(), png ? 3u : 2u);
  const std::string csv = dynstab::read_file(dir / "hysteresis_Cm.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "period,used,time,alpha_deg,Cm");
  EXPECT_NE(csv.find("\n1,0,"), std::string::npos);  // period 1: the transient, not used
  EXPECT_NE(csv.find("\n3,1,"), std::string::npos);
  EXPECT_EQ(csv.find("\n4,"), std::string::npos);    // only whole periods
  if (png) {
    EXPECT_TRUE(is_png(dir / "hysteresis_Cm.png"));
  }
  fs::remove_all(dir);
}

TEST(Plots, WriteCprmCurvesWithTangentsAndDerivativesAgainstMach) {
  if (!pp::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = scratch("cprm");
  synth::LinearModel m;
  m.Cm_q = -378.0;
  std::vector<pp::LoadHistory> runs;
  for (double q : {0.002, 0.003}) {
    const double duration = 4.0 * synth::deg / (2.0 * 1.89 * q);
    runs.push_back(synth::pitch_history(m, synth::constant_pitch(5.5, 1.89, -4.0, q), duration / 400, 400));
  }
  const auto files = pp::plot_cprm(dir / "cprm_Cm", runs, "Cm", -1.0);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_TRUE(is_png(files[2]));

  auto rows = sample_rows();
  rows[1].quantity = pp::Quantity::Cmq_plus_Cmalphadot;
  rows[1].mach = 2.5;
  rows[1].method = pp::Method::harmonic_lsq;
  const auto refs = pp::read_references(refdata);
  const auto mach = pp::plot_vs_mach(dir / "damping_vs_mach", rows, pp::Quantity::Cmq_plus_Cmalphadot, refs);
  EXPECT_TRUE(is_png(mach[2]));
  const std::string csv = dynstab::read_file(mach[0]);
  EXPECT_NE(csv.find("1,1.89,-377.7123456789012,dynstab harmonic_lsq (CG 5.5 D)"), std::string::npos) << csv;
  EXPECT_NE(csv.find("experiment_free_flight"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Plots, SayClearlyWhenGnuplotIsMissing) {
  const auto dir = scratch("nognuplot");
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);
  EXPECT_FALSE(pp::gnuplot_available());
  try {
    pp::plot_vs_mach(dir / "x", sample_rows(), pp::Quantity::Clp, {});
    ADD_FAILURE() << "expected an IoError";
  } catch (const dynstab::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot is not installed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "x.csv"));  // the data and the script are still there
  EXPECT_TRUE(fs::exists(dir / "x.gp"));
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  ::setenv("PATH", old_path.c_str(), 1);
  fs::remove_all(dir);
}
