// Case-file checking: every bad key or value is an InputError naming the file, the dotted
// key and what was expected.
#include <gtest/gtest.h>

#include "dynstab/case_file.hpp"

using dynstab::Bounds;
using dynstab::CaseFile;
using dynstab::InputError;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}
}  // namespace

TEST(CaseFile, ReadsTypedValuesAndDefaults) {
  auto c = CaseFile::parse("[geometry]\ndiameter_m = 0.03\nfin_count = 4\nname = \"bf\"\nflag = true\n", "t.toml");
  auto s = c.section("geometry");
  EXPECT_DOUBLE_EQ(s.number("diameter_m", 1.0, Bounds::positive()), 0.03);
  EXPECT_EQ(s.integer("fin_count", 0, Bounds::at_least(0)), 4);
  EXPECT_EQ(s.string("name", ""), "bf");
  EXPECT_TRUE(s.boolean("flag", false));
  EXPECT_DOUBLE_EQ(s.number("length", 10.0), 10.0);
  EXPECT_NO_THROW(s.finish());
}

TEST(CaseFile, IntegerIsAcceptedWhereANumberIsExpected) {
  auto s = CaseFile::parse("[g]\nlength = 10\n").section("g");
  EXPECT_DOUBLE_EQ(s.number("length", 1.0), 10.0);
}

TEST(CaseFile, UnknownKeyNamesFileKeyAndLine) {
  auto s = CaseFile::parse("[geometry]\ndiameter_m = 1.0\ndiamter = 2\n", "case.toml").section("geometry");
  s.number("diameter_m", 1.0);
  const std::string msg = error_of([&] { s.finish(); });
  EXPECT_NE(msg.find("case.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key geometry.diamter"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
}

TEST(CaseFile, WrongTypeSaysWhatWasExpected) {
  auto s = CaseFile::parse("[geometry]\ndiameter_m = \"big\"\n", "case.toml").section("geometry");
  const std::string msg = error_of([&] { s.number("diameter_m", 1.0, Bounds::positive()); });
  EXPECT_NE(msg.find("geometry.diameter_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number > 0, got a string"), std::string::npos) << msg;
}

TEST(CaseFile, OutOfRangeValueIsRejectedWithTheRange) {
  auto s = CaseFile::parse("[geometry]\nnose_half_angle_deg = 50\n", "case.toml").section("geometry");
  const std::string msg = error_of([&] { s.number("nose_half_angle_deg", 10.0, Bounds::open(0, 45)); });
  EXPECT_NE(msg.find("geometry.nose_half_angle_deg = 50: expected a number in (0, 45)"), std::string::npos) << msg;
}

TEST(CaseFile, ChoiceListsTheValidNames) {
  enum class F { plus, cross };
  auto s = CaseFile::parse("[geometry]\nfin_set = \"*\"\n", "c.toml").section("geometry");
  const std::string msg = error_of([&] { s.choice("fin_set", F::plus, {{"+", F::plus}, {"x", F::cross}}); });
  EXPECT_NE(msg.find("one of \"+\", \"x\", got \"*\""), std::string::npos) << msg;
}

TEST(CaseFile, NumbersAcceptsAScalarOrAListAndChecksEachEntry) {
  auto s = CaseFile::parse("[flow]\nmach = [1.5, 2.0]\nalpha = 3\nbad = [1.0, -2.0]\n").section("flow");
  EXPECT_EQ(s.numbers("mach", {}, Bounds::positive()), (std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(s.numbers("alpha", {}), (std::vector<double>{3.0}));
  const std::string msg = error_of([&] { s.numbers("bad", {}, Bounds::positive()); });
  EXPECT_NE(msg.find("entry 1 is -2"), std::string::npos) << msg;
}

TEST(CaseFile, UnknownSectionIsRejected) {
  auto c = CaseFile::parse("[geometri]\nx = 1\n", "c.toml");
  const std::string msg = error_of([&] { c.check_sections({"case", "geometry"}); });
  EXPECT_NE(msg.find("unknown section geometri"), std::string::npos) << msg;
}

TEST(CaseFile, SyntaxErrorGivesTheLine) {
  const std::string msg = error_of([] { CaseFile::parse("[a]\nx = = 1\n", "c.toml"); });
  EXPECT_NE(msg.find("c.toml:2"), std::string::npos) << msg;
}

TEST(CaseFile, MissingRequiredKeyIsAnError) {
  auto s = CaseFile::parse("[flow]\n", "c.toml").section("flow");
  const std::string msg = error_of([&] { s.number("mach", Bounds::positive()); });
  EXPECT_NE(msg.find("flow.mach: expected a number > 0 (this key is required)"), std::string::npos) << msg;
}

TEST(CaseFile, CanonicalTextIgnoresKeyOrderAndFormatting) {
  auto a = CaseFile::parse("[g]\nb = 2\na = 1.0\n").section("g");
  auto b = CaseFile::parse("[g]\na   =   1.0 # c\nb=2\n").section("g");
  EXPECT_EQ(a.canonical(), b.canonical());
}
