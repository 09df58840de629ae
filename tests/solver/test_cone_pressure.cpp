// The wall pressure on the Basic Finner's 10° conical nose at α 0 against the exact
// inviscid conical flow: the Taylor–Maccoll equation (Taylor & Maccoll 1933) integrated
// here by RK4 from an attached shock to the cone, its shock angle found so that the
// velocity normal to the cone vanishes at 10°; checked first against NACA Report 1135
// (Ames Research Staff 1953, Charts 5–6). The solver's steady wall Cp on the level-0 mesh
// over x = 0.8–2.6 D (behind the 0.004 D bluntness, ahead of the cone–cylinder junction's
// expansion) is then held to a stated band about the exact value at M 1.89 (the paper's
// Mach number) and M 3.0 (thin shock layer). docs/verification.md, "Conical nose".
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/solver/output.hpp"

namespace dynstab::solver {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

struct ConeFlow {
  double shock_deg = 0.0;  // shock half-angle β
  double cp = 0.0;         // cone-surface (p − p∞)/q∞
  double mach = 0.0;       // cone-surface Mach number
};

// Taylor–Maccoll in V' = V/V_max (Anderson, Modern Compressible Flow, Eq. 10.15), y =
// (V'_r, V'_θ = dV'_r/dθ):  A (2V'_r + V'_θ cot θ + V'_r'') = V'_θ (V'_r V'_θ + V'_θ V'_r''),
// A = (γ − 1)/2 (1 − V'_r² − V'_θ²).
std::array<double, 2> taylor_maccoll(double theta, const std::array<double, 2>& y, double g) {
  const double vr = y[0], vt = y[1];
  const double a = 0.5 * (g - 1.0) * (1.0 - vr * vr - vt * vt);
  return {vt, (vt * vt * vr - a * (2.0 * vr + vt / std::tan(theta))) / (a - vt * vt)};
}

// RK4 from the shock at β down to θ_c in `steps` equal steps, starting from the state
// behind the oblique shock; returns V'_r and V'_θ at θ_c.
std::array<double, 2> integrate_to_cone(double mach, double beta, double theta_c, double g, int steps) {
  const double mn1 = mach * std::sin(beta);
  const double mn2 = std::sqrt((1.0 + 0.5 * (g - 1.0) * mn1 * mn1) / (g * mn1 * mn1 - 0.5 * (g - 1.0)));
  const double delta = std::atan(2.0 / std::tan(beta) * (mn1 * mn1 - 1.0) / (mach * mach * (g + std::cos(2.0 * beta)) + 2.0));
  const double m2 = mn2 / std::sin(beta - delta);
  const double v = 1.0 / std::sqrt(2.0 / ((g - 1.0) * m2 * m2) + 1.0);  // V/V_max behind the shock
  std::array<double, 2> y{v * std::cos(beta - delta), -v * std::sin(beta - delta)};
  const double h = (theta_c - beta) / steps;
  double t = beta;
  auto axpy = [](const std::array<double, 2>& a, double s, const std::array<double, 2>& b) {
    return std::array<double, 2>{a[0] + s * b[0], a[1] + s * b[1]};
  };
  for (int k = 0; k < steps; ++k, t += h) {
    const auto k1 = taylor_maccoll(t, y, g);
    const auto k2 = taylor_maccoll(t + 0.5 * h, axpy(y, 0.5 * h, k1), g);
    const auto k3 = taylor_maccoll(t + 0.5 * h, axpy(y, 0.5 * h, k2), g);
    const auto k4 = taylor_maccoll(t + h, axpy(y, h, k3), g);
    for (int i = 0; i < 2; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return y;
}

// The attached (weak) conical shock: bisection on β for V'_θ(θ_c) = 0 (negative for a
// shock too weak, whose flow is still turning towards the axis at θ_c; positive for one
// too strong, whose flow became parallel to a ray outside θ_c),
// then the surface pressure by the isentropic compression behind the shock.
ConeFlow taylor_maccoll_cone(double mach, double theta_c, double g = 1.4, int steps = 4000) {
  const double mu = std::asin(1.0 / mach);
  double lo = mu + 1e-6, hi = lo;
  while (integrate_to_cone(mach, hi, theta_c, g, steps)[1] < 0.0) {
    lo = hi;
    hi += 0.25 * deg;
    if (hi > 80.0 * deg) throw std::runtime_error("no attached conical shock");
  }
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (integrate_to_cone(mach, mid, theta_c, g, steps)[1] < 0.0 ? lo : hi) = mid;
  }
  const double beta = 0.5 * (lo + hi);
  const double vc = integrate_to_cone(mach, beta, theta_c, g, steps)[0];
  const double e = g / (g - 1.0);
  const double mn2 = std::pow(mach * std::sin(beta), 2);
  const double p0_ratio = std::pow((g + 1.0) * mn2 / ((g - 1.0) * mn2 + 2.0), e) *
                          std::pow((g + 1.0) / (2.0 * g * mn2 - (g - 1.0)), 1.0 / (g - 1.0));
  const double p0_inf = std::pow(1.0 + 0.5 * (g - 1.0) * mach * mach, e);  // over p∞
  const double pc = p0_inf * p0_ratio * std::pow(1.0 - vc * vc, e);      // T/T0 = 1 − V'²
  return {beta / deg, (pc - 1.0) / (0.5 * g * mach * mach), std::sqrt(2.0 / (g - 1.0) * vc * vc / (1.0 - vc * vc))};
}

TEST(ConePressure, TaylorMaccollMatchesTheNaca1135ChartsAndConvergesInItsStep) {
  // NACA Report 1135, Charts 5 and 6, 10° cone at M 2: surface Cp ≈ 0.10–0.11 (read off
  // the chart), shock angle ≈ 31.2°.
  const ConeFlow m2 = taylor_maccoll_cone(2.0, 10.0 * deg);
  std::printf("M 2.00: beta %.4f deg  Cp %.6f  Mc %.4f\n", m2.shock_deg, m2.cp, m2.mach);
  EXPECT_GT(m2.cp, 0.10);
  EXPECT_LT(m2.cp, 0.11);
  EXPECT_NEAR(m2.shock_deg, 31.2, 0.3);
  for (const double mach : {1.89, 3.0}) {
    const ConeFlow a = taylor_maccoll_cone(mach, 10.0 * deg, 1.4, 4000);
    const ConeFlow b = taylor_maccoll_cone(mach, 10.0 * deg, 1.4, 500);
    std::printf("M %.2f: beta %.4f deg  Cp %.6f  Mc %.4f  (500 steps: Cp %.9f)\n", mach, a.shock_deg, a.cp, a.mach,
                b.cp);
    EXPECT_NEAR(a.cp, b.cp, 1e-9);  // RK4 converged in its step
    // The cone's shock lies between the Mach angle and the 10° wedge's (39.3° at M 2), and
    // the surface is compressed.
    EXPECT_GT(a.shock_deg, std::asin(1.0 / mach) / deg);
    EXPECT_LT(a.shock_deg, 39.4);
    EXPECT_GT(a.cp, 0.0);
  }
}

struct Station {
  double x = 0.0, cp = 0.0;  // wall face centroid x (D), azimuthal mean of Cp
  int layer_cells = 0;       // cells of the wall-normal grid line inside the exact shock layer
  double cp_linear = 0.0;    // Cp extrapolated linearly to the wall from the first two cells
};

// Azimuthal means of the `nose` wall Cp per axial station (wall face centroids, rounded to
// 1e-6 D), after a steady solve at M `mach`, α 0 on the Basic Finner mesh `mc`, and how many
// cells of the station's j-line lie between the wall and the exact conical shock (distance
// from the cone generator below (s)·tan(β − θ_c), s along the generator).
std::vector<Station> nose_cp(const mesher::MeshConfig& mc, double mach, const ConeFlow& exact,
                             Scheme scheme = Scheme{}, bool must_converge = true) {
  // A scheme other than minmod starts from the minmod solution (from the free stream the
  // blunt tip's start-up shock takes a pressure negative with van Leer at M 3).
  const mesher::MeshBuild build = mesher::build_mesh(geometry::GeometryConfig{}, mc);
  const FvMesh mesh = build_fv_mesh(build.mesh);
  const FreeStream fs{mach, Gas{1.4}};
  Residual residual(mesh, fs, scheme);
  LoadReference ref;
  ref.cg_body = Eigen::Vector3d(5.5, 0, 0);
  const RigidFrame frame = RigidFrame::attitude(0.0, 0.0, ref.cg_body);
  State u = uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  implicit::SteadySettings s;  // Newton–Krylov from 1e-3, limiter frozen at 1e-5
  s.residual_drop = 1e-7;
  s.loads_tolerance = 1e-8;
  s.max_iterations = 400;
  s.freeze_limiter_drop = 1e-5;
  s.newton_krylov.vectors = 20;
  s.newton_krylov_drop = 1e-3;
  if (scheme.limiter != Limiter::minmod) {
    Residual start(mesh, fs, Scheme{});
    implicit::solve_steady(start, u, frame, ref, s);
  }
  const implicit::SteadyResult r = implicit::solve_steady(residual, u, frame, ref, s);
  std::printf("level %d, M %.2f: %d cells, %d iterations, density residual %.2e, CA %.6f\n", mc.level, mach,
              static_cast<int>(mesh.n_cells), r.iterations, r.residual_drop, r.loads.total.coefficients[0]);
  if (must_converge) {
    EXPECT_TRUE(r.converged);
  }

  // Cells of the nose block by (i, k), for the j-lines.
  const double tc = 10.0 * deg, tan_layer = std::tan(exact.shock_deg * deg - tc);
  std::map<std::pair<int, int>, int> in_layer;
  std::map<std::pair<int, int>, std::pair<double, double>> second;  // j = 1 cell: normal distance, Cp
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const auto m = static_cast<std::size_t>(mesh.cell_from_mesh[static_cast<std::size_t>(c)]);
    if (build.cell_block[m] != mesher::Block::nose) continue;
    const double x = mesh.cx[static_cast<std::size_t>(c)];
    const double rr = std::hypot(mesh.cy[static_cast<std::size_t>(c)], mesh.cz[static_cast<std::size_t>(c)]);
    const double along = x * std::cos(tc) + rr * std::sin(tc), normal = rr * std::cos(tc) - x * std::sin(tc);
    if (normal < along * tan_layer) ++in_layer[{build.cell_i[m], build.cell_k[m]}];
    if (build.cell_j[m] == 1)
      second[{build.cell_i[m], build.cell_k[m]}] = {normal, (u.primitive(c, fs.gas).p - fs.pressure()) / fs.dynamic_pressure()};
  }

  const std::vector<double> cp = wall_pressure_coefficient(mesh, u, fs);
  struct Sum {
    double cp = 0.0, cp_linear = 0.0;
    int n = 0, layer = 0;
  };
  std::map<double, Sum> sum;
  std::size_t k = 0;
  for (const FvPatch& p : mesh.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (index_t f = p.begin; f < p.end; ++f, ++k) {
      if (p.family != "nose") continue;
      const double x = std::round(mesh.bcx[static_cast<std::size_t>(f - mesh.n_interior_faces)] * 1e6) * 1e-6;
      const auto m = static_cast<std::size_t>(mesh.cell_from_mesh[static_cast<std::size_t>(mesh.owner[static_cast<std::size_t>(f)])]);
      Sum& a = sum[x];
      a.cp += cp[k];
      ++a.n;
      a.layer = in_layer[{build.cell_i[m], build.cell_k[m]}];
      // Linear extrapolation along the j-line to the wall face (distances normal to the cone).
      const auto o = static_cast<std::size_t>(mesh.owner[static_cast<std::size_t>(f)]);
      const double tcn = 10.0 * deg;
      const double d0 = std::hypot(mesh.cy[o], mesh.cz[o]) * std::cos(tcn) - mesh.cx[o] * std::sin(tcn);
      const std::size_t b = static_cast<std::size_t>(f - mesh.n_interior_faces);
      const double dw = std::hypot(mesh.bcy[b], mesh.bcz[b]) * std::cos(tcn) - mesh.bcx[b] * std::sin(tcn);
      const auto [d1, cp1] = second[{build.cell_i[m], build.cell_k[m]}];
      a.cp_linear += cp[k] + (cp[k] - cp1) * (d0 - dw) / (d1 - d0);
    }
  }
  std::vector<Station> out;
  for (const auto& [x, a] : sum) out.push_back({x, a.cp / a.n, a.layer, a.cp_linear / a.n});
  return out;
}

struct Deviation {
  int stations = 0;
  double mean = 0.0, max_abs = 0.0;  // of Cp/Cp_exact − 1 over x = 0.8–2.6 D
};

Deviation deviation_on_the_cone(const std::vector<Station>& cp, double exact, const char* what) {
  Deviation d;
  for (const Station& st : cp) {
    if (st.x < 0.8 || st.x > 2.6) continue;
    const double e = st.cp / exact - 1.0;
    std::printf("  %s  x %.4f  Cp %.5f  %+6.2f %%  cells across the shock layer %d  (linear to the wall: %+6.2f %%)\n",
                what, st.x, st.cp, 100.0 * e, st.layer_cells, 100.0 * (st.cp_linear / exact - 1.0));
    d.mean += e;
    d.max_abs = std::max(d.max_abs, std::abs(e));
    ++d.stations;
  }
  d.mean /= std::max(d.stations, 1);
  std::printf("%s: exact Cp %.5f; %d stations over x 0.8-2.6: mean %+.2f %%, max |dev| %.2f %%\n", what, exact,
              d.stations, 100.0 * d.mean, 100.0 * d.max_abs);
  return d;
}

mesher::MeshConfig level(int l) {
  mesher::MeshConfig mc;
  mc.level = l;
  return mc;
}

// Level 0 at M 1.89 and 3.0 against Taylor–Maccoll over x = 0.8–2.6 D. Bound: the mean
// deviation within 8 % at both; the largest station within 15 % at M 1.89 and 30 % at
// M 3.0, where the shock layer is 1–3 cells thick on this mesh (measured: mean +6.2 %,
// +2.9 %; max 11.6 %, 23.9 %; level 1: +1.7 %, +2.9 %; 3.0 %, 13.7 %).
TEST(ConePressure, NoseWallPressureOnTheLevel0MeshIsTheTaylorMaccollValueWithinTheStatedBand) {
  for (const double mach : {1.89, 3.0}) {
    const ConeFlow exact = taylor_maccoll_cone(mach, 10.0 * deg);
    char what[64];
    std::snprintf(what, sizeof what, "level 0, M %.2f", mach);
    const Deviation d = deviation_on_the_cone(nose_cp(level(0), mach, exact), exact.cp, what);
    EXPECT_GE(d.stations, 5);
    EXPECT_LT(std::abs(d.mean), 0.08);
    EXPECT_LT(d.max_abs, mach < 2.5 ? 0.15 : 0.30);
  }
}

// The same on the level-1 mesh (about 3 min per Mach number on one thread; not in CI):
// test_cone_pressure --gtest_also_run_disabled_tests --gtest_filter='*Level1*'.
TEST(ConePressure, DISABLED_NoseWallPressureOnTheLevel1Mesh) {
  for (const double mach : {1.89, 3.0}) {
    const ConeFlow exact = taylor_maccoll_cone(mach, 10.0 * deg);
    char what[64];
    std::snprintf(what, sizeof what, "level 1, M %.2f", mach);
    const Deviation d = deviation_on_the_cone(nose_cp(level(1), mach, exact), exact.cp, what);
    EXPECT_GE(d.stations, 10);
  }
}

// What sets the error (not in CI, about 2 min): the level-0 mesh with the wall-normal
// spacing halved (more cells across the shock layer), with the nose's axial spacing halved,
// and with a less clipping limiter, at both Mach numbers:
// test_cone_pressure --gtest_also_run_disabled_tests --gtest_filter='*Study*Level0*'.
TEST(ConePressure, DISABLED_StudyOfTheNoseErrorOnTheLevel0Mesh) {
  for (const double mach : {3.0, 1.89}) {
    const ConeFlow exact = taylor_maccoll_cone(mach, 10.0 * deg);
    mesher::MeshConfig wall = level(0), axial = level(0);
    wall.wall_spacing *= 0.5;
    axial.junction_spacing *= 0.5;
    axial.nose_tip_spacing *= 0.5;
    const struct {
      const char* name;
      mesher::MeshConfig mc;
      Scheme scheme;
    } variants[] = {{"wall_spacing/2", wall, Scheme{}},
                    {"nose axial spacing/2", axial, Scheme{}},
                    {"van_albada", level(0), Scheme{FluxScheme::knp, Limiter::van_albada}}};
    for (const auto& v : variants) {
      char what[96];
      std::snprintf(what, sizeof what, "level 0 %s, M %.2f", v.name, mach);
      try {
        // With van Albada the density residual stalls near 1e-3 (the solve stage's default
        // criterion) before the limiter is frozen; its Cp is taken there.
        deviation_on_the_cone(nose_cp(v.mc, mach, exact, v.scheme, v.scheme.limiter == Limiter::minmod), exact.cp, what);
      } catch (const std::exception& e) {
        std::printf("%s: no steady state: %s\n", what, e.what());
      }
    }
  }
}

// The level-1 mesh with the wall-normal spacing halved (about 5 min per Mach number; not
// in CI): test_cone_pressure --gtest_also_run_disabled_tests --gtest_filter='*Study*Level1*'.
TEST(ConePressure, DISABLED_StudyOfTheNoseErrorOnTheLevel1Mesh) {
  for (const double mach : {3.0, 1.89}) {
    const ConeFlow exact = taylor_maccoll_cone(mach, 10.0 * deg);
    mesher::MeshConfig wall = level(1);
    wall.wall_spacing *= 0.5;
    char what[96];
    std::snprintf(what, sizeof what, "level 1 wall_spacing/2, M %.2f", mach);
    const Deviation d = deviation_on_the_cone(nose_cp(wall, mach, exact), exact.cp, what);
    EXPECT_GE(d.stations, 10);
  }
}

}  // namespace
}  // namespace dynstab::solver
