// 1-D grid-point distributions of the mesher: exact geometric growth, Vinokur end slopes,
// growth-bounded edge design, nesting of levels.
#include <gtest/gtest.h>

#include <cmath>

#include "distribution.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::mesher::detail {
namespace {

TEST(Distribution, GeometricHasItsFirstSpacingAConstantRatioAndItsLength) {
  const Distribution d = make_geometric(10.0, 20, 0.1, false);
  const std::vector<double> p = d.sample(20);
  EXPECT_NEAR(p[1] - p[0], 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(p.back(), 10.0);
  // Σ_{i<20} a g^i = 10 fixes g; each interval is g times the last.
  double sum = 0.0;
  for (int i = 0; i < 20; ++i) sum += 0.1 * std::pow(d.g, i);
  EXPECT_NEAR(sum, 10.0, 1e-10);
  for (std::size_t i = 2; i < p.size(); ++i) EXPECT_NEAR((p[i] - p[i - 1]) / (p[i - 1] - p[i - 2]), d.g, 1e-9);
}

TEST(Distribution, GeometricFromTheEndMirrorsTheOneFromTheStart) {
  const Distribution a = make_geometric(3.0, 12, 0.05, false), b = make_geometric(3.0, 12, 0.05, true);
  for (int i = 0; i <= 12; ++i) EXPECT_NEAR(b(i / 12.0), 3.0 - a(1.0 - i / 12.0), 1e-12);
}

TEST(Distribution, GeometricShrinksWhenTheSpacingExceedsTheMeanCell) {
  const Distribution d = make_geometric(1.0, 10, 0.2, false);  // mean cell 0.1 < 0.2
  EXPECT_LT(d.g, 1.0);
  const std::vector<double> p = d.sample(10);
  EXPECT_NEAR(p[1], 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(p.back(), 1.0);
}

TEST(Distribution, VinokurEndSlopesMatchTheRequestedSpacings) {
  // s'(0)/N = Δ0 and s'(1)/N = Δ1 (Vinokur 1983), both tanh (B > 1) and tan (B < 1) branches.
  for (auto [d0, d1, n] : {std::tuple{0.001, 0.02, 60}, std::tuple{0.05, 0.03, 10}}) {
    const Distribution d = make_vinokur(1.0, n, d0, d1);
    const double h = 1e-7;
    EXPECT_NEAR((d(h) - d(0.0)) / h / n, d0, 1e-5 * d0 + 1e-9) << "branch " << d.branch;
    EXPECT_NEAR((d(1.0) - d(1.0 - h)) / h / n, d1, 1e-5 * d1 + 1e-9) << "branch " << d.branch;
    EXPECT_DOUBLE_EQ(d(1.0), 1.0);
  }
}

TEST(Distribution, FinerSamplingsContainTheCoarserPoints) {
  const Distribution d = make_vinokur(2.5, 30, 0.002, 0.04);
  const std::vector<double> p1 = d.sample(15), p2 = d.sample(30), p4 = d.sample(60);
  for (std::size_t i = 0; i < p1.size(); ++i) {
    EXPECT_EQ(p1[i], p2[2 * i]);
    EXPECT_EQ(p1[i], p4[4 * i]);
  }
}

TEST(Distribution, DesignedEdgeMeetsTheGrowthBoundWithTheFewestCells) {
  EdgeSpec s;
  s.name = "test";
  s.length = 6.0;
  s.first = 0.01;
  s.last = 0.05;
  s.max_spacing = 0.4;
  int u = 0;
  const Distribution d = design_edge(s, 1.2, 3, u);
  const std::vector<double> p = d.sample(3 * u);
  EXPECT_LE(max_ratio(p), 1.2 * (1 + 1e-9));
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_LE(p[i] - p[i - 1], 0.4 * (1 + 1e-9));
  EXPECT_LE(p[1] - p[0], 0.01 * 1.2);
  // One level-0 cell fewer would break a bound.
  const Distribution fewer = make_vinokur(6.0, 3 * (u - 1), 0.01, 0.05);
  const std::vector<double> q = fewer.sample(3 * (u - 1));
  double big = 0.0;
  for (std::size_t i = 1; i < q.size(); ++i) big = std::max(big, q[i] - q[i - 1]);
  const bool fails = max_ratio(q) > 1.2 * (1 + 1e-9) || big > 0.4 * (1 + 1e-9) || q[1] - q[0] > 0.012 ||
                     q[1] - q[0] < 0.01 / 1.2 || q.back() - q[q.size() - 2] > 0.06 ||
                     q.back() - q[q.size() - 2] < 0.05 / 1.2;
  EXPECT_TRUE(fails);
}

TEST(Distribution, DesignedEdgeRejectsASpacingLargerThanItsEdge) {
  EdgeSpec s;
  s.name = "fin span";
  s.length = 1.0;
  s.first = 1.5;
  s.first_key = "wall_spacing";
  int u = 0;
  try {
    design_edge(s, 1.2, 3, u);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.wall_spacing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dynstab::mesher::detail
