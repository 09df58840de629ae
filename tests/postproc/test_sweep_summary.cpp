// The sweep summary: gaps for members without results, the nearest published reference,
// the mesh study's error bars (GCI of Celik et al. 2008, recomputed here), the CG transfer
// check, and the files it writes. Reference values are those of data/reference/*.csv.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynstab/atomic_file.hpp"
#include "dynstab/postproc.hpp"
#include "dynstab/sweep_summary.hpp"

namespace pp = dynstab::postproc;
namespace fs = std::filesystem;
using pp::Method;
using pp::Quantity;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dynstab_sweep_summary_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char magic[8] = {};
  in.read(reinterpret_cast<char*>(magic), 8);
  const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return in.gcount() == 8 && std::equal(magic, magic + 8, png);
}

/// RFC 4180 records: quoted fields may hold commas, quotes ("") and newlines.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      record.push_back(field);
      field.clear();
    } else if (ch == '\n') {
      record.push_back(field);
      field.clear();
      records.push_back(record);
      record.clear();
    } else {
      field += ch;
    }
  }
  if (!field.empty() || !record.empty()) {
    record.push_back(field);
    records.push_back(record);
  }
  return records;
}

/// Index of `name` in a CSV header (fails the test if absent).
std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << "no column " << name;
  return static_cast<std::size_t>(it - header.begin());
}

pp::SweptValue swept(const std::string& key, double number, const std::string& text) { return {key, text, number}; }

pp::DerivativeRow row(double mach, double cg, Quantity q, Method m, double value, int level = -1,
                      std::int64_t cells = -1) {
  pp::DerivativeRow r;
  r.case_name = "finner";
  r.mach = mach;
  r.alpha_deg = 0.0;
  r.cg_xD = cg;
  r.quantity = q;
  r.method = m;
  r.value = value;
  r.mesh_level = level;
  r.cells = cells;
  return r;
}

pp::SummaryMember member(std::string name, std::vector<pp::SweptValue> values, std::vector<pp::DerivativeRow> rows) {
  pp::SummaryMember m;
  m.name = std::move(name);
  m.values = std::move(values);
  m.rows = std::move(rows);
  return m;
}

/// The summary row of member `member` for (q, m); fails the test if there is not exactly one.
const pp::SummaryRow* find_row(const std::vector<pp::SummaryRow>& rows, std::size_t member, Quantity q, Method m) {
  const pp::SummaryRow* found = nullptr;
  int n = 0;
  for (const auto& r : rows)
    if (r.member == member && r.row.quantity == q && r.row.method == m) found = &r, ++n;
  EXPECT_EQ(n, 1) << "member " << member << " " << pp::to_string(q) << " " << pp::to_string(m);
  return found;
}

/// A Mach sweep of three members; the middle one failed.
pp::SweepSummary mach_sweep_with_a_failure() {
  pp::SweepSummary s;
  s.case_name = "finner_mach";
  s.keys = {"flow.mach"};
  pp::SummaryMember a;
  a.name = "mach_1.85";
  a.values = {swept("flow.mach", 1.85, "1.85")};
  a.rows = {row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -377.7123456789012),
            row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_fourier, 0.1 + 0.2 - 391.0),
            row(1.85, 5.5, Quantity::Clp, Method::crrm, -22.123456789012345)};
  a.wall_s = 3600.25;
  a.core_s = 57608.0;
  a.made_by = "dynstab 0.1.0 (abc123def456)";
  pp::SummaryMember b;
  b.name = "mach_2";
  b.values = {swept("flow.mach", 2.0, "2")};
  b.status = "failed or not run";
  pp::SummaryMember c;
  c.name = "mach_2.5";
  c.values = {swept("flow.mach", 2.5, "2.5")};
  c.rows = {row(2.5, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -1.0 / 3.0 * 1000.0),
            row(2.5, 5.5, Quantity::Cm_alpha, Method::harmonic_lsq, -17.25)};
  c.wall_s = 1800.0;
  c.core_s = 28800.0;
  c.made_by = a.made_by;
  s.members = {a, b, c};
  return s;
}

}  // namespace

TEST(SweepSummary, UnitsArePerRadianForDerivativesAndOneForCoefficients) {
  EXPECT_EQ(pp::unit_of(Quantity::CA), "1");
  EXPECT_EQ(pp::unit_of(Quantity::CN), "1");
  EXPECT_EQ(pp::unit_of(Quantity::Cm), "1");
  EXPECT_EQ(pp::unit_of(Quantity::Cm_alpha), "1/rad");
  EXPECT_EQ(pp::unit_of(Quantity::CN_alpha), "1/rad");
  EXPECT_EQ(pp::unit_of(Quantity::Cmq_plus_Cmalphadot), "1/rad");
  EXPECT_EQ(pp::unit_of(Quantity::Clp), "1/rad");
  EXPECT_EQ(pp::unit_of(Quantity::CNq_plus_CNalphadot), "1/rad");
}

TEST(SweepSummary, AMemberWithoutResultsIsAGapNotAZero) {
  const auto s = mach_sweep_with_a_failure();
  const auto rows = pp::summary_rows(s, {});
  // 3 + 0 + 2 rows of results, and one gap per (quantity, method) the others have: 4.
  ASSERT_EQ(rows.size(), 3u + 4u + 2u);
  int gaps = 0;
  for (const auto& r : rows) {
    if (r.member != 1) continue;
    ++gaps;
    EXPECT_TRUE(std::isnan(r.row.value)) << pp::to_string(r.row.quantity);
    EXPECT_TRUE(std::isnan(r.reference_value));
    EXPECT_TRUE(r.reference_source.empty());
    EXPECT_TRUE(std::isnan(r.error_bar));
    EXPECT_EQ(r.unit, pp::unit_of(r.row.quantity));
  }
  EXPECT_EQ(gaps, 4);
  for (auto [q, m] : {std::pair{Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq},
                      std::pair{Quantity::Cmq_plus_Cmalphadot, Method::harmonic_fourier},
                      std::pair{Quantity::Clp, Method::crrm}, std::pair{Quantity::Cm_alpha, Method::harmonic_lsq}})
    EXPECT_NE(find_row(rows, 1, q, m), nullptr);

  const auto dir = scratch("gap");
  pp::write_sweep_summary(dir, s, {}, false);

  const auto csv = parse_csv(dynstab::read_file(dir / "summary.csv"));
  ASSERT_EQ(csv.size(), 1u + rows.size());
  const auto& header = csv[0];
  const std::size_t member = column(header, "member"), value = column(header, "value"),
                    status = column(header, "status"), mach = column(header, "mach"),
                    swept_mach = column(header, "flow.mach"), quantity = column(header, "quantity");
  int csv_gaps = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    ASSERT_EQ(csv[i].size(), header.size()) << "record " << i;
    if (csv[i][member] != "mach_2") {
      EXPECT_FALSE(csv[i][value].empty());
      continue;
    }
    ++csv_gaps;
    EXPECT_EQ(csv[i][value], "") << csv[i][quantity];  // a gap, never "0"
    EXPECT_EQ(csv[i][mach], "");
    EXPECT_EQ(csv[i][swept_mach], "2");  // the swept value is still known
    EXPECT_EQ(csv[i][status], "failed or not run");
  }
  EXPECT_EQ(csv_gaps, 4);

  const auto json = nlohmann::json::parse(dynstab::read_file(dir / "summary.json"));
  int json_gaps = 0;
  for (const auto& r : json.at("rows")) {
    if (r.at("member") != "mach_2") {
      EXPECT_TRUE(r.at("value").is_number());
      continue;
    }
    ++json_gaps;
    EXPECT_TRUE(r.at("value").is_null()) << r.dump();
    EXPECT_TRUE(r.at("reference_value").is_null());
  }
  EXPECT_EQ(json_gaps, 4);
  EXPECT_EQ(json.at("members").at(1).at("status"), "failed or not run");
  EXPECT_TRUE(json.at("members").at(1).at("wall_s").is_null());

  const std::string md = dynstab::read_file(dir / "summary.md");
  EXPECT_NE(md.find("| mach_2 | 2 | harmonic_lsq | – (failed or not run) |"), std::string::npos) << md;
  fs::remove_all(dir);
}

// data/reference/pitch_damping.csv, CG 5.5 D, α 0: Table IX multi-fit at M 1.832 is
// −377.7; Table VIII single shots at M 1.846 (−370.0) and 1.85 (−416.3) are nearer in Mach.
TEST(SweepSummary, NearestReferencePrefersTheTableIXMultiFitToANearerSingleShot) {
  const auto refs = pp::builtin_references();
  const auto r = row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0);
  const pp::ReferencePoint* ref = pp::nearest_reference(r, refs);
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(ref->value, -377.7);
  EXPECT_EQ(ref->mach, 1.832);
  EXPECT_EQ(ref->table_fig.rfind("Table IX", 0), 0u) << ref->table_fig;

  pp::SweepSummary s;
  s.case_name = "finner";
  s.keys = {"flow.mach"};
  s.members = {member("m", {swept("flow.mach", 1.85, "1.85")}, {r})};
  const auto rows = pp::summary_rows(s, refs);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].reference_value, -377.7);
  EXPECT_NE(rows[0].reference_source.find("Table IX"), std::string::npos) << rows[0].reference_source;
  EXPECT_NE(rows[0].reference_source.find("M 1.832"), std::string::npos) << rows[0].reference_source;
  // 100 (−400 + 377.7)/377.7 = −2230/377.7.
  EXPECT_NEAR(rows[0].difference_pct, -2230.0 / 377.7, 1e-12);
}

// Same file: the nearest CG 6.1 D values are Sznajder's CFD (−380 at M 1.85); there is
// nothing within 0.05 D of 6.0.
TEST(SweepSummary, NearestReferenceForAMomentNeedsTheSameCg) {
  const auto refs = pp::builtin_references();
  EXPECT_EQ(pp::nearest_reference(row(1.85, 6.0, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0), refs),
            nullptr);
  const pp::ReferencePoint* at_61 =
      pp::nearest_reference(row(1.85, 6.1, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0), refs);
  ASSERT_NE(at_61, nullptr);
  EXPECT_EQ(at_61->value, -380.0);
  EXPECT_EQ(at_61->mach, 1.85);
  EXPECT_EQ(at_61->kind, "cfd_rans_fluent");
}

// data/reference/roll_damping.csv: Table IX at M 1.832 is −22.4; the Table VIII shot at
// M 1.799 (−22.94) is nearer to M 1.80. Both are at CG 5.5 D, which Clp does not depend on.
TEST(SweepSummary, NearestReferenceForClpIgnoresTheCg) {
  const auto refs = pp::builtin_references();
  for (double cg : {5.5, 6.0, 7.3}) {
    const pp::ReferencePoint* ref = pp::nearest_reference(row(1.80, cg, Quantity::Clp, Method::crrm, -21.0), refs);
    ASSERT_NE(ref, nullptr) << "CG " << cg;
    EXPECT_EQ(ref->value, -22.4) << "CG " << cg;
    EXPECT_EQ(ref->mach, 1.832) << "CG " << cg;
  }
}

// No Clp reference below M 1.05; the only Cmq+Cmα̇ near M 0.5 (Bunescu, M 0.4) has no
// recorded centre of rotation, so it matches no CG.
TEST(SweepSummary, NearestReferenceIsNoneFarFromEveryPublishedMach) {
  const auto refs = pp::builtin_references();
  EXPECT_EQ(pp::nearest_reference(row(0.5, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0), refs),
            nullptr);
  EXPECT_EQ(pp::nearest_reference(row(0.5, 5.5, Quantity::Clp, Method::crrm, -20.0), refs), nullptr);
  // And none at an angle of attack the published small-yaw values do not cover.
  auto at_alpha = row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0);
  at_alpha.alpha_deg = 2.0;
  EXPECT_EQ(pp::nearest_reference(at_alpha, refs), nullptr);
}

// At M 4.471 no Table IX fit is within 0.1; Table VII (linear theory) has a shot at exactly
// M 4.471 (−214.1), Table VIII one at M 4.473 (−247.2): only the latter is a reference.
TEST(SweepSummary, NearestReferenceSkipsLinearTheoryValues) {
  const auto refs = pp::builtin_references();
  const pp::ReferencePoint* ref =
      pp::nearest_reference(row(4.471, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -230.0), refs);
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(ref->value, -247.2);
  EXPECT_EQ(ref->mach, 4.473);
}

// φ(h) = φ0 + C h², h = N^(−1/3), on N = 40 000, 120 000, 342 000 (levels 0, 1, 2): the
// GCI of the finest level, Celik et al. (2008) with p = 2: Fs |φ1 − φ2|/(r21^p − 1).
TEST(SweepSummary, MeshStudyPutsTheGciBandOnTheFinestLevelOnly) {
  const double cells[3] = {40000, 120000, 342000};
  const double phi0 = -380.0, C = 1.0e5;
  auto phi = [&](double n) { return phi0 + C * std::pow(n, -2.0 / 3.0); };

  pp::SweepSummary s;
  s.case_name = "mesh_study";
  s.keys = {"flow.mach", "mesh.level"};
  auto add = [&](double mach, const std::string& mach_text, int level, std::vector<pp::DerivativeRow> rows,
                 std::string status = "ok") {
    pp::SummaryMember m;
    m.name = "mach_" + mach_text + "_level_" + std::to_string(level);
    m.values = {swept("flow.mach", mach, mach_text), swept("mesh.level", level, std::to_string(level))};
    m.rows = std::move(rows);
    m.status = std::move(status);
    s.members.push_back(std::move(m));
    return s.members.size() - 1;
  };
  // Point 1: three levels of the exact second-order law.
  std::size_t at_185[3];
  for (int l = 0; l < 3; ++l)
    at_185[l] = add(1.85, "1.85", l,
                    {row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, phi(cells[l]), l,
                         static_cast<std::int64_t>(cells[l]))});
  // Point 2: two levels.
  std::size_t at_2[2];
  const double two[2] = {-350.0, -356.5};
  for (int l = 0; l < 2; ++l)
    at_2[l] = add(2.0, "2", l,
                  {row(2.0, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, two[l], l,
                       static_cast<std::int64_t>(cells[l]))});
  // Point 3: oscillating values, ε21 = 0.1, ε32 = −0.15.
  std::size_t at_25[3];
  const double osc[3] = {0.95, 1.1, 1.0};
  for (int l = 0; l < 3; ++l)
    at_25[l] = add(2.5, "2.5", l,
                   {row(2.5, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, osc[l], l,
                        static_cast<std::int64_t>(cells[l]))});
  // Point 4: the finest level failed; the two below it give the change.
  std::size_t at_3[3];
  const double three[2] = {-250.0, -252.0};
  for (int l = 0; l < 2; ++l)
    at_3[l] = add(3.0, "3", l,
                  {row(3.0, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, three[l], l,
                       static_cast<std::int64_t>(cells[l]))});
  at_3[2] = add(3.0, "3", 2, {}, "failed or not run");

  const auto rows = pp::summary_rows(s, {});
  const auto q = Quantity::Cmq_plus_Cmalphadot;
  const auto m = Method::harmonic_lsq;

  // Independent GCI: h_i = N_i^(−1/3), grid 1 the finest.
  const double h1 = std::cbrt(1.0 / cells[2]), h2 = std::cbrt(1.0 / cells[1]);
  const double r21 = h2 / h1;
  const double gci_band = 1.25 * std::abs(phi(cells[2]) - phi(cells[1])) / (r21 * r21 - 1.0);
  const auto* fine = find_row(rows, at_185[2], q, m);
  ASSERT_NE(fine, nullptr);
  EXPECT_NEAR(fine->error_bar, gci_band, 1e-9 * gci_band);
  EXPECT_EQ(fine->error_kind.rfind("GCI levels 0-1-2", 0), 0u) << fine->error_kind;
  EXPECT_NE(fine->error_kind.find("(p 2.00)"), std::string::npos) << fine->error_kind;
  for (int l = 0; l < 2; ++l) {
    const auto* coarse = find_row(rows, at_185[l], q, m);
    ASSERT_NE(coarse, nullptr);
    EXPECT_TRUE(std::isnan(coarse->error_bar)) << "level " << l;
    EXPECT_TRUE(coarse->error_kind.empty()) << coarse->error_kind;
  }

  const auto* fine2 = find_row(rows, at_2[1], q, m);
  ASSERT_NE(fine2, nullptr);
  EXPECT_DOUBLE_EQ(fine2->error_bar, 6.5);  // |−356.5 − (−350)|
  EXPECT_EQ(fine2->error_kind, "change from level 0");
  EXPECT_TRUE(std::isnan(find_row(rows, at_2[0], q, m)->error_bar));

  const auto* fine25 = find_row(rows, at_25[2], q, m);
  ASSERT_NE(fine25, nullptr);
  EXPECT_TRUE(std::isnan(fine25->error_bar));
  EXPECT_NE(fine25->error_kind.find("not asymptotic (oscillatory)"), std::string::npos) << fine25->error_kind;
  EXPECT_TRUE(std::isnan(find_row(rows, at_25[0], q, m)->error_bar));
  EXPECT_TRUE(std::isnan(find_row(rows, at_25[1], q, m)->error_bar));

  const auto* fine3 = find_row(rows, at_3[1], q, m);
  ASSERT_NE(fine3, nullptr);
  EXPECT_DOUBLE_EQ(fine3->error_bar, 2.0);
  EXPECT_EQ(fine3->error_kind, "change from level 0");
  const auto* failed = find_row(rows, at_3[2], q, m);
  ASSERT_NE(failed, nullptr);
  EXPECT_TRUE(std::isnan(failed->row.value));
  EXPECT_TRUE(std::isnan(failed->error_bar));
}

TEST(SweepSummary, NoErrorBarsWithoutAMeshLevelKey) {
  // The same three cell counts, but swept as a Mach sweep: no mesh study.
  pp::SweepSummary s;
  s.case_name = "mach";
  s.keys = {"flow.mach"};
  const double cells[3] = {40000, 120000, 342000};
  for (int l = 0; l < 3; ++l) {
    const double mach = 1.5 + l;
    s.members.push_back(member("m" + std::to_string(l), {swept("flow.mach", mach, std::to_string(mach))},
                               {row(mach, 5.5, Quantity::Cm_alpha, Method::harmonic_lsq, -20.0 - l, l,
                                    static_cast<std::int64_t>(cells[l]))}));
  }
  for (const auto& r : pp::summary_rows(s, {})) {
    EXPECT_TRUE(std::isnan(r.error_bar));
    EXPECT_TRUE(r.error_kind.empty()) << r.error_kind;
  }
}

TEST(SweepSummary, CgTransferRowsCarryTheDirectValueOfTheSameMember) {
  pp::SweepSummary s;
  s.case_name = "cg";
  s.keys = {"geometry.cg_x"};
  pp::SummaryMember a;  // ran about its own CG and also got the transfer from the other
  a.name = "cg_5.5";
  a.values = {swept("geometry.cg_x", 5.5, "5.5")};
  a.rows = {row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq, -400.0),
            row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_fourier, -410.0),
            row(1.85, 5.5, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer, -396.0),
            row(1.85, 5.5, Quantity::Cm_alpha, Method::harmonic_lsq, -20.0),
            row(1.85, 5.5, Quantity::Cm_alpha, Method::cg_transfer, -21.0)};
  pp::SummaryMember b;  // transfer only
  b.name = "cg_6";
  b.values = {swept("geometry.cg_x", 6.0, "6")};
  b.rows = {row(1.85, 6.0, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer, -300.0)};
  s.members = {a, b};

  const auto rows = pp::summary_rows(s, {});
  const auto* damping = find_row(rows, 0, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer);
  ASSERT_NE(damping, nullptr);
  EXPECT_EQ(damping->direct_value, -400.0);                 // the LSQ value, not the Fourier one
  EXPECT_DOUBLE_EQ(damping->transfer_difference_pct, 1.0);  // 100 (−396 + 400)/400
  const auto* slope = find_row(rows, 0, Quantity::Cm_alpha, Method::cg_transfer);
  ASSERT_NE(slope, nullptr);
  EXPECT_EQ(slope->direct_value, -20.0);
  EXPECT_DOUBLE_EQ(slope->transfer_difference_pct, -5.0);  // 100 (−21 + 20)/20

  // The direct row itself, and a transfer without a direct run of its own, get nothing.
  EXPECT_TRUE(std::isnan(find_row(rows, 0, Quantity::Cmq_plus_Cmalphadot, Method::harmonic_lsq)->direct_value));
  const auto* alone = find_row(rows, 1, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer);
  ASSERT_NE(alone, nullptr);
  EXPECT_TRUE(std::isnan(alone->direct_value));
  EXPECT_TRUE(std::isnan(alone->transfer_difference_pct));

  const auto dir = scratch("cg_transfer");
  pp::write_sweep_summary(dir, s, {}, false);
  const std::string md = dynstab::read_file(dir / "summary.md");
  EXPECT_NE(md.find("## CG transfer against a direct run"), std::string::npos);
  EXPECT_NE(md.find("| cg_5.5 | Cmq_plus_Cmalphadot | -396 | -400 | +1.00 % |"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(SweepSummary, WritesCsvJsonMarkdownAndAFigurePerQuantity) {
  const auto s = mach_sweep_with_a_failure();
  const auto refs = pp::builtin_references();
  const bool png = pp::gnuplot_available();
  const auto dir = scratch("write");
  const auto files = pp::write_sweep_summary(dir, s, refs, png);
  // summary.csv/.json/.md, then .csv, .gp (and .png) for each of the 3 quantities.
  ASSERT_EQ(files.size(), 3u + 3u * (png ? 3u : 2u));
  EXPECT_EQ(files[0], dir / "summary.csv");
  EXPECT_EQ(files[1], dir / "summary.json");
  EXPECT_EQ(files[2], dir / "summary.md");
  for (const auto& f : files) EXPECT_TRUE(fs::is_regular_file(f)) << f;

  // summary.csv: one column per swept key after the member, values to the last digit.
  const std::string text = dynstab::read_file(dir / "summary.csv");
  EXPECT_EQ(text.rfind("member,flow.mach,case,mach,", 0), 0u) << text.substr(0, text.find('\n'));
  const auto csv = parse_csv(text);
  const auto rows = pp::summary_rows(s, refs);
  ASSERT_EQ(csv.size(), 1u + rows.size());
  const auto& header = csv[0];
  const std::size_t member = column(header, "member"), quantity = column(header, "quantity"),
                    method = column(header, "method"), value = column(header, "value"), unit = column(header, "unit"),
                    ref = column(header, "reference_value"), source = column(header, "reference_source"),
                    wall = column(header, "member_wall_s"), made_by = column(header, "made_by");
  int checked = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const auto& f = csv[i];
    ASSERT_EQ(f.size(), header.size()) << "record " << i;
    for (std::size_t m = 0; m < s.members.size(); ++m) {
      if (s.members[m].name != f[member]) continue;
      for (const auto& d : s.members[m].rows) {
        if (pp::to_string(d.quantity) != f[quantity] || pp::to_string(d.method) != f[method]) continue;
        EXPECT_EQ(std::strtod(f[value].c_str(), nullptr), d.value) << f[value];
        EXPECT_EQ(f[unit], pp::unit_of(d.quantity));
        ++checked;
      }
    }
    if (f[member] == "mach_1.85" && f[quantity] == "Cmq_plus_Cmalphadot") {
      EXPECT_EQ(f[ref], "-377.7");
      EXPECT_NE(f[source].find("Table IX"), std::string::npos) << f[source];  // quoted: it holds commas
      EXPECT_EQ(f[wall], "3600.25");
      EXPECT_EQ(f[made_by], "dynstab 0.1.0 (abc123def456)");
    }
  }
  EXPECT_EQ(checked, 5);  // every row of a member with results

  // summary.json
  const auto json = nlohmann::json::parse(dynstab::read_file(dir / "summary.json"));
  EXPECT_EQ(json.at("case"), "finner_mach");
  EXPECT_EQ(json.at("keys"), nlohmann::json::array({"flow.mach"}));
  ASSERT_EQ(json.at("members").size(), 3u);
  EXPECT_EQ(json.at("members").at(0).at("name"), "mach_1.85");
  EXPECT_EQ(json.at("members").at(0).at("values").at("flow.mach").get<double>(), 1.85);
  EXPECT_EQ(json.at("members").at(0).at("core_s").get<double>(), 57608.0);
  ASSERT_EQ(json.at("rows").size(), rows.size());
  const auto& first = json.at("rows").at(0);
  EXPECT_EQ(first.at("member"), "mach_1.85");
  EXPECT_EQ(first.at("quantity"), "Cmq_plus_Cmalphadot");
  EXPECT_EQ(first.at("method"), "harmonic_lsq");
  EXPECT_EQ(first.at("value").get<double>(), -377.7123456789012);
  EXPECT_EQ(first.at("reference_value").get<double>(), -377.7);
  EXPECT_NEAR(first.at("difference_pct").get<double>(), 100.0 * (-377.7123456789012 + 377.7) / 377.7, 1e-12);
  EXPECT_TRUE(first.at("error_bar").is_null());

  // summary.md: a heading per quantity and the cost table.
  const std::string md = dynstab::read_file(dir / "summary.md");
  EXPECT_NE(md.find("# Sweep summary: finner_mach"), std::string::npos);
  EXPECT_NE(md.find("\n## Cmq + Cm_alphadot about the CG"), std::string::npos) << md;
  EXPECT_NE(md.find("\n## Clp"), std::string::npos);
  EXPECT_NE(md.find("\n## Cm_alpha about the CG"), std::string::npos);
  EXPECT_NE(md.find("\n## Cost of each member"), std::string::npos);
  EXPECT_NE(md.find("| mach_1.85 | ok | 3600 | 57608 | dynstab 0.1.0 (abc123def456) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mach_2 | failed or not run | – | – | – |"), std::string::npos) << md;

  for (const char* q : {"Cmq_plus_Cmalphadot", "Clp", "Cm_alpha"}) {
    const fs::path stem = dir / (std::string("summary_") + q);
    EXPECT_TRUE(fs::is_regular_file(stem.string() + ".csv")) << q;
    EXPECT_TRUE(fs::is_regular_file(stem.string() + ".gp")) << q;
    if (png) {
      EXPECT_TRUE(is_png(stem.string() + ".png")) << q;
    }
  }
  fs::remove_all(dir);
}
