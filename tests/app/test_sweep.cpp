// Sweeps: lists in [sweep] expand into member cases; malformed sweeps are clear errors.
#include <gtest/gtest.h>

#include "dynstab/case_file.hpp"

using namespace dynstab;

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

TEST(Sweep, ListsBecomeAxesAndMembersCarryTheirValues) {
  auto c = CaseFile::parse("[case]\nname=\"s\"\n[geometry]\ncg_x = 5.5\n[sweep.geometry]\ncg_x = [5.5, 6.0]\n", "s.toml");
  bool zip = true;
  auto axes = c.sweep_axes(zip);
  EXPECT_FALSE(zip);
  ASSERT_EQ(axes.size(), 1u);
  EXPECT_EQ(axes[0].dotted(), "geometry.cg_x");
  ASSERT_EQ(axes[0].values.size(), 2u);
  auto m = c.with_values({{axes[0].path, axes[0].values[1]}}, "s-cg6");
  auto g = m.section("geometry");
  EXPECT_DOUBLE_EQ(g.number("cg_x", 0.0), 6.0);
  EXPECT_EQ(m.section("case").string("name", ""), "s-cg6");
  EXPECT_FALSE(m.section("sweep").present());
}

TEST(Sweep, ScalarInsteadOfListIsRejected) {
  auto c = CaseFile::parse("[sweep.flow]\nmach = 1.5\n", "s.toml");
  bool zip;
  const auto msg = error_of([&] { c.sweep_axes(zip); });
  EXPECT_NE(msg.find("sweep.flow.mach = 1.5: expected a list"), std::string::npos) << msg;
}

TEST(Sweep, EmptyListIsRejected) {
  auto c = CaseFile::parse("[sweep.flow]\nmach = []\n", "s.toml");
  bool zip;
  EXPECT_NE(error_of([&] { c.sweep_axes(zip); }).find("non-empty list"), std::string::npos);
}

TEST(Sweep, ZipNeedsEqualLengths) {
  auto c = CaseFile::parse("[sweep]\nmode = \"zip\"\n[sweep.flow]\nmach = [1.5, 2.0]\nalpha_deg = [0.0]\n", "s.toml");
  bool zip;
  EXPECT_NE(error_of([&] { c.sweep_axes(zip); }).find("zip mode needs equal lengths"), std::string::npos);
}

TEST(Sweep, TopLevelKeyWithoutSectionIsRejected) {
  auto c = CaseFile::parse("[sweep]\nmach = [1.5, 2.0]\n", "s.toml");
  bool zip;
  EXPECT_NE(error_of([&] { c.sweep_axes(zip); }).find("expected a key inside a section"), std::string::npos);
}
