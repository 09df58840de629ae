// Load history (forces.csv) reading, writing and component sums.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"

namespace pp = dynstab::postproc;

namespace {

const std::string header =
    "step,time,alpha_deg,phi_deg,p_star,q_star,r_star,CA,CY,CN,Cl,Cm,Cn,"
    "nose.CA,nose.CY,nose.CN,nose.Cl,nose.Cm,nose.Cn\n";

std::string message_of(const std::string& text, const std::string& source) {
  try {
    dynstab::io::parse_load_history(text, source);
  } catch (const dynstab::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LoadHistory, ParsesContractColumnsAndPatchFamilies) {
  const std::string text = header +
                           "0,0,0,0,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n"
                           "1,0.01,0.1,0,0,0.002,0,0.5,0,0.11,0,-0.21,0,0.5,0,0.11,0,-0.21,0\n";
  const auto h = dynstab::io::parse_load_history(text, "forces.csv");
  EXPECT_EQ(h.n_rows(), 2u);
  ASSERT_EQ(h.families(), std::vector<std::string>{"nose"});
  EXPECT_DOUBLE_EQ(h.column("nose.Cm")[1], -0.21);
  EXPECT_DOUBLE_EQ(h.column("q_star")[1], 0.002);
  EXPECT_EQ(h.source, "forces.csv");
}

TEST(LoadHistory, RoundTripsThroughCsvToTwelveDigitsAndThenExactly) {
  auto h = dynstab::io::make_load_history({"nose", "fin1"}, 50);
  for (std::size_t c = 0; c < h.names.size(); ++c) {
    for (std::size_t r = 0; r < h.n_rows(); ++r)
      h.values[c][r] = c == 0 ? double(r) : std::sin(0.37 * r + c) / 3.0 + (c == 1 ? r : 0);
  }
  const std::string text = dynstab::io::format_load_history(h);
  const auto back = dynstab::io::parse_load_history(text, "x.csv");
  ASSERT_EQ(back.names, h.names);
  EXPECT_EQ(back.column("step"), h.column("step"));
  for (std::size_t c = 0; c < h.names.size(); ++c) {
    for (std::size_t r = 0; r < h.n_rows(); ++r)
      EXPECT_NEAR(back.values[c][r], h.values[c][r], 5e-12 * std::abs(h.values[c][r])) << h.names[c] << " " << r;
  }
  // The solver's %.12g: once read, a history is written again as the same text.
  EXPECT_EQ(dynstab::io::format_load_history(back), text);
}

TEST(LoadHistory, RejectsANonNumberNamingFileLineAndColumn) {
  const std::string text = header + "0,0,0,0,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n" +
                           "1,0.01,0.1,abc,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n";
  const std::string msg = message_of(text, "runs/a/forces.csv");
  EXPECT_NE(msg.find("runs/a/forces.csv:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("column 4 (phi_deg)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc'"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsNonFiniteValues) {
  const std::string text = header + "0,0,0,0,0,0,0,nan,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n";
  const std::string msg = message_of(text, "f.csv");
  EXPECT_NE(msg.find("f.csv:2: column 8 (CA)"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsARowWithMissingFieldsNamingTheLine) {
  const std::string text = header + "0,0,0,0,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n" +
                           "1,0.01,0.1,0,0,0,0,0.5,0,0.1\n";
  const std::string msg = message_of(text, "f.csv");
  EXPECT_NE(msg.find("f.csv:3: has 10 fields, the header 19"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsAWrongHeaderNamingTheColumn) {
  const std::string text = "step,time,alpha,phi_deg,p_star,q_star,r_star,CA,CY,CN,Cl,Cm,Cn\n0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  const std::string msg = message_of(text, "f.csv");
  EXPECT_NE(msg.find("f.csv:1: column 3 is 'alpha', expected 'alpha_deg'"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsAnIncompletePatchGroup) {
  const std::string text =
      "step,time,alpha_deg,phi_deg,p_star,q_star,r_star,CA,CY,CN,Cl,Cm,Cn,fin1.CA,fin1.CY,fin1.CN,fin1.Cl,fin1.Cn,"
      "fin1.Cm\n";
  const std::string msg = message_of(text, "f.csv");
  EXPECT_NE(msg.find("column 18 is 'fin1.Cn', expected 'fin1.Cm'"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsTimeThatDecreases) {
  // Equal times are allowed (a steady history has time 0 on every row); a step back is not.
  const std::string text = header + "0,0.5,0,0,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n" +
                           "1,0.4,0,0,0,0,0,0.5,0,0.1,0,-0.2,0,0.5,0,0.1,0,-0.2,0\n";
  const std::string msg = message_of(text, "f.csv");
  EXPECT_NE(msg.find("f.csv:3: column 2 (time)"), std::string::npos) << msg;
}

TEST(LoadHistory, RejectsAHeaderOnlyFile) {
  EXPECT_NE(message_of(header, "f.csv").find("no data rows"), std::string::npos);
  EXPECT_NE(message_of("", "f.csv").find("f.csv:1: empty file"), std::string::npos);
}

TEST(LoadHistory, ReadsFromDiskAndNamesTheFileInColumnErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "dynstab_postproc_lh";
  std::filesystem::create_directories(dir);
  auto h = dynstab::io::make_load_history({}, 3);
  h.column("time") = {0.0, 0.1, 0.2};
  dynstab::io::write_load_history(dir / "forces.csv", h);
  const auto back = dynstab::io::read_load_history(dir / "forces.csv");
  EXPECT_EQ(back.column("time"), h.column("time"));
  try {
    (void)back.column("fin9.Cm");
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "forces.csv").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fin9.Cm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(dynstab::io::read_load_history(dir / "missing.csv"), dynstab::IoError);
  std::filesystem::remove_all(dir);
}

TEST(LoadHistory, UsesTheSolverContractColumnNames) {
  const auto h = dynstab::io::make_load_history({"base"}, 1);
  for (auto c : dynstab::loads::kinematic_columns) EXPECT_TRUE(h.has(c)) << c;
  for (auto c : dynstab::loads::coefficient_names) EXPECT_TRUE(h.has(dynstab::loads::patch_column("base", c))) << c;
}

TEST(Components, DefaultSplitGroupsFinsNoseBodyAndBase) {
  const auto g = pp::default_components({"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].name, "fins");
  EXPECT_EQ(g[0].families, (std::vector<std::string>{"fin1", "fin2", "fin3", "fin4"}));
  EXPECT_EQ(g[1].name, "nose_body");
  EXPECT_EQ(g[1].families, (std::vector<std::string>{"nose", "body"}));
  EXPECT_EQ(g[2].name, "base");
}

TEST(Components, SplitSumsToTheTotalForEveryCoefficient) {
  const std::vector<std::string> fam = {"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"};
  auto h = dynstab::io::make_load_history(fam, 40);
  for (std::size_t r = 0; r < h.n_rows(); ++r) {
    for (auto c : dynstab::loads::coefficient_names) {
      double total = 0.0;
      for (std::size_t f = 0; f < fam.size(); ++f) {
        const double v = std::cos(0.1 * r * (f + 1)) * (f + 1) + c.size();
        h.column(dynstab::loads::patch_column(fam[f], c))[r] = v;
        total += v;
      }
      h.column(c)[r] = total;
    }
  }
  EXPECT_LT(pp::patch_sum_mismatch(h), 1e-12);
  const auto with = pp::with_components(h, pp::default_components(fam));
  EXPECT_EQ(with.families(), fam);  // components are not patches
  for (auto c : dynstab::loads::coefficient_names) {
    for (std::size_t r = 0; r < h.n_rows(); ++r) {
      const double sum = with.column("fins." + std::string(c))[r] + with.column("nose_body." + std::string(c))[r] +
                         with.column("base." + std::string(c))[r];
      EXPECT_NEAR(sum, h.column(c)[r], 1e-12);
    }
    EXPECT_NEAR(with.column("nose_body." + std::string(c))[5],
                h.column("nose." + std::string(c))[5] + h.column("body." + std::string(c))[5], 1e-14);
  }
  EXPECT_THROW(pp::with_components(h, {{"wings", {"wing1"}}}), dynstab::InputError);
}

TEST(Components, PatchSumMismatchDetectsAMissingPatch) {
  auto h = dynstab::io::make_load_history({"nose", "fin1"}, 3);
  h.column("Cm") = {1.0, 1.0, 1.0};
  h.column("nose.Cm") = {0.25, 0.25, 0.25};
  h.column("fin1.Cm") = {0.5, 0.5, 0.5};
  EXPECT_NEAR(pp::patch_sum_mismatch(h), 0.25, 1e-15);
}
