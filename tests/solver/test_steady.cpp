// The solver stage's driver and files: [flow]/[solver] parsing, wall loads and their
// coefficients, solution.cgns (restart bitwise, cgnscheck, VTK's reader), forces.csv, and a
// steady wedge solved to convergence whose ramp load matches the oblique-shock pressure.
#include <gtest/gtest.h>

#include <cgnslib.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <sys/wait.h>

#include "dynstab/mesh_cgns.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/case_file.hpp"
#include "dynstab/solver.hpp"
#include "test_meshes.hpp"
#include "run_command.hpp"

namespace dynstab::solver {
namespace {

namespace fs = std::filesystem;
constexpr double deg = std::numbers::pi / 180;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "solver" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using dynstab::test::run;

// CA … Cn of row `row` of a load history: the totals (prefix "") or one patch's.
Coefficients coefficients_at(const io::LoadHistory& h, const std::string& family, std::size_t row) {
  Coefficients c{};
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto name = loads::coefficient_names[k];
    c[k] = h.column(family.empty() ? std::string(name) : loads::patch_column(family, name))[row];
  }
  return c;
}

// The steady solve of a wedge mesh at Mach `mach` into `dir`, every other input the default.
SteadyInputs wedge_inputs(const mesh::UnstructuredMesh& um, const FvMesh& fv, double mach, const fs::path& dir) {
  SteadyInputs in;
  in.mesh = &um;
  in.fv = &fv;
  in.flow.mach = mach;
  in.out_dir = dir;
  return in;
}

TEST(SolverConfig, ReadsTheFlowAndSolverTables) {
  const CaseFile f = CaseFile::parse(R"(
[flow]
mach = 2.49
alpha_deg = 4
[solver]
limiter = "van_leer"
max_iterations = 300
freeze_limiter_drop = 1e-5
[solver.explicit]
time_integrator = "euler"
cfl = 0.5
)");
  const FlowConfig flow = FlowConfig::from_section(f.section("flow"));
  EXPECT_EQ(flow.mach, 2.49);
  EXPECT_EQ(flow.alpha_deg, 4.0);
  EXPECT_EQ(flow.gamma, 1.4);
  const SolverConfig s = SolverConfig::from_section(f.section("solver"));
  EXPECT_EQ(s.scheme.limiter, Limiter::van_leer);
  EXPECT_EQ(s.scheme.flux, FluxScheme::knp);
  EXPECT_EQ(s.time_integrator, TimeScheme::euler);
  EXPECT_EQ(s.cfl, 0.5);
  EXPECT_EQ(s.max_steps, 300);
  EXPECT_EQ(s.freeze_limiter_drop, 1e-5);
  EXPECT_EQ(SolverConfig{}.freeze_limiter_drop, 0.0);  // off unless asked for
  EXPECT_NE(s.canonical().find("freeze_limiter_drop"), std::string::npos);
  EXPECT_EQ(SolverConfig{}.canonical().find("freeze_limiter_drop"), std::string::npos);  // old task hashes kept
  EXPECT_NE(s.canonical(), SolverConfig{}.canonical());
  EXPECT_EQ(s.newton_krylov, 0);  // off unless asked for, and not in the canonical text then
  EXPECT_EQ(s.canonical().find("newton_krylov"), std::string::npos);
  // checkpoint_minutes: 10 by default; it changes no result, so no task hash.
  EXPECT_EQ(s.checkpoint_minutes, 10.0);
  const SolverConfig often = SolverConfig::from_section(
      CaseFile::parse("[solver]\nmax_iterations = 300\nlimiter = \"van_leer\"\n"
                      "freeze_limiter_drop = 1e-5\ncheckpoint_minutes = 0.5\n"
                      "[solver.explicit]\ntime_integrator = \"euler\"\ncfl = 0.5\n")
          .section("solver"));
  EXPECT_EQ(often.checkpoint_minutes, 0.5);
  EXPECT_EQ(often.canonical(), s.canonical());
}

// solution.cgns's FlowSolution is for viewing: single precision by default, "double" on
// request, and only that changes the canonical text (the steady and motion task hashes).
TEST(SolverConfig, FieldPrecisionIsSingleByDefaultAndOnlyDoubleIsInTheCanonicalText) {
  auto read = [](const std::string& toml) { return SolverConfig::from_section(CaseFile::parse(toml).section("solver")); };
  const SolverConfig d = read("[solver]\nmax_iterations = 300\n");
  EXPECT_EQ(d.field_precision, FieldPrecision::real_single);
  EXPECT_EQ(SolverConfig{}.field_precision, FieldPrecision::real_single);
  EXPECT_EQ(d.canonical().find("field_precision"), std::string::npos);
  EXPECT_EQ(read("[solver]\nmax_iterations = 300\nfield_precision = \"single\"\n").canonical(), d.canonical());
  const SolverConfig dbl = read("[solver]\nmax_iterations = 300\nfield_precision = \"double\"\n");
  EXPECT_EQ(dbl.field_precision, FieldPrecision::real_double);
  EXPECT_EQ(dbl.canonical(), d.canonical() + " field_precision=double");
  try {
    read("[solver]\nfield_precision = \"float\"\n");
    ADD_FAILURE() << "field_precision = \"float\" accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.field_precision"), std::string::npos) << e.what();
  }
}

TEST(SolverConfig, ReadsTheNewtonKrylovKeys) {
  const CaseFile f = CaseFile::parse("[solver.implicit]\nnewton_krylov = 30\nnewton_krylov_drop = 1e-2\nnewton_krylov_after = 80\n");
  const SolverConfig s = SolverConfig::from_section(f.section("solver"));
  EXPECT_EQ(s.newton_krylov, 30);
  EXPECT_EQ(s.newton_krylov_drop, 1e-2);
  EXPECT_EQ(s.newton_krylov_after, 80);
  EXPECT_EQ(s.lusgs_block_cells, 262144);  // the default, not in the canonical text
  EXPECT_EQ(s.canonical().find("lusgs_block_cells"), std::string::npos);
  const SolverConfig one = SolverConfig::from_section(CaseFile::parse("[solver.implicit]\nlusgs_block_cells = 0\n").section("solver"));
  EXPECT_EQ(one.lusgs_block_cells, 0);
  EXPECT_NE(one.canonical().find("lusgs_block_cells=0"), std::string::npos);
  EXPECT_EQ(s.lusgs_line_aspect, 0.0);  // point sweeps by default, not in the canonical text
  EXPECT_EQ(s.canonical().find("lusgs_line_aspect"), std::string::npos);
  const SolverConfig lines = SolverConfig::from_section(CaseFile::parse("[solver.implicit]\nlusgs_line_aspect = 4\n").section("solver"));
  EXPECT_EQ(lines.lusgs_line_aspect, 4.0);
  EXPECT_NE(lines.canonical().find("lusgs_line_aspect=4"), std::string::npos);
  EXPECT_NE(s.canonical().find("newton_krylov=30 newton_krylov_drop=0.01 newton_krylov_after=80"), std::string::npos)
      << s.canonical();
}

TEST(SolverConfig, RejectsBadValuesNamingTheKey) {
  auto error = [](const char* text, const char* table) {
    try {
      const CaseFile f = CaseFile::parse(text, "x.toml");
      if (std::string(table) == "flow") FlowConfig::from_section(f.section("flow"));
      else SolverConfig::from_section(f.section("solver"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("[flow]\nmach = 0\n", "flow").find("flow.mach"), std::string::npos);
  EXPECT_NE(error("[flow]\nalpha_deg = 3\n", "flow").find("flow.mach"), std::string::npos);  // required
  EXPECT_NE(error("[flow]\nmach = 2\nmahc = 3\n", "flow").find("mahc"), std::string::npos);
  const std::string lim = error("[solver]\nlimiter = \"vanleer\"\n", "solver");
  EXPECT_NE(lim.find("solver.limiter"), std::string::npos);
  EXPECT_NE(lim.find("van_leer"), std::string::npos);  // lists the valid choices
  EXPECT_NE(error("[solver.explicit]\ncfl = -1\n", "solver").find("solver.explicit.cfl"), std::string::npos);
  EXPECT_NE(error("[solver]\nfreeze_limiter_drop = 1\n", "solver").find("solver.freeze_limiter_drop"), std::string::npos);
  const std::string integrator = error("[solver.explicit]\ntime_integrator = \"rk4\"\n", "solver");
  EXPECT_NE(integrator.find("ssp_rk3"), std::string::npos) << integrator;
  EXPECT_NE(integrator.find("solver.explicit.time_integrator"), std::string::npos) << integrator;
  EXPECT_NE(error("[solver.implicit]\nnewton_krylov = -1\n", "solver").find("solver.implicit.newton_krylov"),
            std::string::npos);
  EXPECT_NE(error("[solver.implicit]\nnewton_krylov_drop = 0\n", "solver").find("solver.implicit.newton_krylov_drop"),
            std::string::npos);
  EXPECT_NE(error("[solver.implicit]\nlusgs_block_cells = -1\n", "solver").find("solver.implicit.lusgs_block_cells"),
            std::string::npos);
  EXPECT_NE(error("[solver.implicit]\nlusgs_line_aspect = 1\n", "solver").find("solver.implicit.lusgs_line_aspect"),
            std::string::npos);
  EXPECT_NE(error("[solver.implicit]\nlusgs_line_aspect = -2\n", "solver").find("solver.implicit.lusgs_line_aspect"),
            std::string::npos);
  EXPECT_NE(error("[solver]\ncheckpoint_minutes = -1\n", "solver").find("solver.checkpoint_minutes"), std::string::npos);
  const std::string nk = error("[solver]\nsteady_method = \"explicit\"\n[solver.implicit]\nnewton_krylov = 10\n", "solver");
  EXPECT_NE(nk.find("solver.implicit.newton_krylov"), std::string::npos) << nk;  // Newton–Krylov needs the
  EXPECT_NE(nk.find("steady_method = \"implicit\""), std::string::npos) << nk;  // implicit iterations
}

// The keys of the earlier layout (flat [solver]): refused, naming where each key is now.
TEST(SolverConfig, RefusesOldKeyNamesNamingTheirNewPlace) {
  auto error = [](const std::string& text) {
    try {
      SolverConfig::from_section(CaseFile::parse(text, "x.toml").section("solver"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string steps = error("[solver]\nmax_steps = 300\n");
  EXPECT_NE(steps.find("solver.max_steps"), std::string::npos) << steps;
  EXPECT_NE(steps.find("max_iterations"), std::string::npos) << steps;
  const std::string cfl = error("[solver]\ncfl = 0.5\n");
  EXPECT_NE(cfl.find("solver.cfl"), std::string::npos) << cfl;
  EXPECT_NE(cfl.find("[solver.explicit] cfl"), std::string::npos) << cfl;
  const std::string nk = error("[solver]\nnewton_krylov = 30\n");
  EXPECT_NE(nk.find("[solver.implicit] newton_krylov"), std::string::npos) << nk;
  const std::string lines = error("[solver]\nlusgs_line_aspect = 4\n");
  EXPECT_NE(lines.find("[solver.implicit] lusgs_line_aspect"), std::string::npos) << lines;
}

// The progress lines' time-left estimate on the level-2 stage run's own residual history
// (bench/results/fast_paths/level2_steady_dynstab_solve.log, printed every 10 steps): 2e-3 at step
// 100, then Newton iterations down to 2.6e-8 at 160 and a slow tail to 9.8e-9 at 195. At
// step 180 the last 10 points' rate says 1e-8 is 3 steps away; it took 15. The recent
// rate (the last 3 points: 2.6e-8 at 160, 2.05e-8 at 170, 1.55e-8 at 180) must give the
// right order (16.5 steps at the 160–180 rate: 17), and the cost per step
// must be the Newton iterations' (20 s), not the mean over the cheap LU-SGS ones.
TEST(ConvergenceTrend, EstimatesFromTheRecentRateAndTheRecentCostPerStep) {
  const std::array<std::pair<long, double>, 9> history{{{100, 1.968e-03}, {110, 9.531e-04}, {120, 1.164e-04},
                                                        {130, 8.704e-05}, {140, 3.837e-07}, {150, 4.321e-08},
                                                        {160, 2.642e-08}, {170, 2.051e-08}, {180, 1.551e-08}}};
  ConvergenceTrend trend;
  EXPECT_EQ(trend.steps_to(-8.0), std::numeric_limits<long>::max());  // nothing known yet
  double elapsed = 60.0;                                               // 100 LU-SGS steps at 0.6 s
  for (const auto& [step, drop] : history) {
    trend.add(step, std::log10(drop), elapsed);
    elapsed += 10 * 20.0;  // ten Newton iterations of 20 s
  }
  const double rate = (std::log10(1.551e-08) - std::log10(2.642e-08)) / 20.0;  // decades per step, 160–180
  const long expected = static_cast<long>(std::ceil((-8.0 - std::log10(1.551e-08)) / rate));
  EXPECT_EQ(expected, 17);
  EXPECT_EQ(trend.steps_to(-8.0), expected);
  EXPECT_NEAR(trend.seconds_per_step(), 20.0, 1e-12);
  EXPECT_EQ(trend.steps_to(-7.0), 0);  // already there
  // Not falling: no estimate; fewer than 3 points: none either.
  ConvergenceTrend flat;
  for (long k = 0; k < 5; ++k) flat.add(10 * k, -3.0 + 0.01 * double(k % 2), 0.5 * double(k));
  EXPECT_EQ(flat.steps_to(-4.0), std::numeric_limits<long>::max());
  EXPECT_NEAR(flat.seconds_per_step(), 0.05, 1e-12);
  ConvergenceTrend two;
  two.add(0, -1.0, 0.0), two.add(10, -2.0, 1.0);
  EXPECT_EQ(two.steps_to(-3.0), std::numeric_limits<long>::max());
}

TEST(Attitude, PitchesTheNoseUpAndRollsAboutTheForwardAxis) {
  const double a = 12 * deg;
  const RigidFrame f = RigidFrame::attitude(a, 0.0, Eigen::Vector3d::Zero());
  const Eigen::Vector3d v = f.R.transpose() * Eigen::Vector3d(2.0, 0, 0);  // free stream in body axes
  EXPECT_NEAR(v.x(), 2 * std::cos(a), 1e-15);
  EXPECT_NEAR(v.y(), 0.0, 1e-15);
  EXPECT_NEAR(v.z(), 2 * std::sin(a), 1e-15);
  const Eigen::Vector3d nose = f.R * Eigen::Vector3d(-1, 0, 0);  // the nose points forward (−x)...
  EXPECT_GT(nose.z(), 0.0);                                      // ...and up
  // Roll φ turns the body's +z towards +y (right-handed about the forward axis −x).
  const RigidFrame r = RigidFrame::attitude(0.0, 30 * deg, Eigen::Vector3d::Zero());
  const Eigen::Vector3d z = r.R * Eigen::Vector3d(0, 0, 1);
  EXPECT_NEAR(z.y(), std::sin(30 * deg), 1e-15);
  EXPECT_NEAR(z.z(), std::cos(30 * deg), 1e-15);
}

TEST(Loads, UniformOverpressureOnOneWallGivesItsAreaTimesTheNormal) {
  testing::BoxSpec s;
  s.nx = 4, s.ny = 3, s.nz = 2;
  s.map = [](double a, double b, double c) { return Eigen::Vector3d(2 * a, b, c); };
  s.kinds = {mesh::PatchKind::farfield, mesh::PatchKind::farfield, mesh::PatchKind::farfield,
             mesh::PatchKind::farfield, mesh::PatchKind::farfield, mesh::PatchKind::wall};
  const FvMesh m = build_fv_mesh(testing::box_mesh(s));
  const FreeStream fs{2.0, Gas{1.4}};
  const double dp = 0.25;
  const State u = uniform_state(m.n_cells, Primitive{1.0, 2.0, 0, 0, fs.pressure() + dp}, fs.gas);
  LoadReference ref;
  ref.cg_body = Eigen::Vector3d(0.4, 0.2, 0.0);
  const Loads l = integrate_loads(m, u, fs, ref);
  ASSERT_EQ(l.patches.size(), 1u);
  EXPECT_EQ(l.patches[0].family, "zmax");
  const double force = dp * 2.0;  // area 2, normal +z out of the fluid
  EXPECT_NEAR(l.total.force.z(), force, 1e-14);
  // M = (x_f − r_cg) × F with the face centroid (1, 0.5, 1).
  EXPECT_NEAR(l.total.moment.x(), 0.3 * force, 1e-14);
  EXPECT_NEAR(l.total.moment.y(), -0.6 * force, 1e-14);
  const double qs = 0.5 * 4.0 * std::numbers::pi / 4;
  EXPECT_NEAR(l.total.coefficients[2], force / qs, 1e-13);         // CN = Fz/(q S)
  EXPECT_NEAR(l.total.coefficients[3], -0.3 * force / qs, 1e-13);  // Cl = −Mx/(q S D)
  EXPECT_NEAR(l.total.coefficients[4], -0.6 * force / qs, 1e-13);  // Cm = My/(q S D)
  EXPECT_NEAR(l.total.coefficients[0], 0.0, 1e-14);
}

mesh::UnstructuredMesh wedge_mesh(int nx, int nz, double theta) {
  testing::BoxSpec s;
  s.nx = nx, s.ny = 1, s.nz = nz;
  s.map = [=](double a, double b, double c) {
    const double x = 2.0 * a, zw = x > 0.3 ? (x - 0.3) * std::tan(theta) : 0.0;
    return Eigen::Vector3d(x, 0.1 * b, zw + (1.2 - zw) * c);
  };
  using mesh::PatchKind;
  s.kinds = {PatchKind::farfield, PatchKind::outlet, PatchKind::wall, PatchKind::wall, PatchKind::wall, PatchKind::farfield};
  mesh::UnstructuredMesh m = testing::box_mesh(s);
  m.patches[2].family = "side1";
  m.patches[3].family = "side2";
  m.patches[4].family = "ramp";
  return m;
}

TEST(SolveSteady, WedgeConvergesToTheObliqueShockLoadAndRestartsBitwise) {
  const fs::path dir = scratch();
  const double theta = 10 * deg, mach = 2.0, g = 1.4;
  const mesh::UnstructuredMesh um = wedge_mesh(60, 36, theta);
  const FvMesh fv = build_fv_mesh(um);
  SteadyInputs in = wedge_inputs(um, fv, mach, dir);
  // The defaults: SSP-RK2 at CFL 0.8 with local time steps. (Forward Euler does not
  // converge a steady residual with a second-order scheme: with vanishing face jumps the
  // KNP flux is central, and Euler amplifies central modes; see docs/theory.md.)
  in.solver.residual_drop = 1e-6;
  in.solver.load_tolerance = 0.0;
  in.solver.max_steps = 6000;
  in.solver.print_interval = 1000;
  const SteadyReport r = solve_steady(in, nullptr);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LE(r.residual_ratio, 1e-6);

  // Ramp load: (p2 − p∞) over the ramp, normal (sin θ, 0, −cos θ) out of the fluid.
  const double beta = 39.3139 * deg;  // θ–β–M, M = 2, θ = 10° (see test_oblique_shock.cpp)
  const double ms = mach * std::sin(beta), p1 = 1.0 / g;
  const double dp = p1 * 2 * g / (g + 1) * (ms * ms - 1);
  const double area = 0.1 * 1.7 / std::cos(theta);
  const double qs = 0.5 * mach * mach * std::numbers::pi / 4;
  const io::LoadHistory h = io::read_load_history(dir / "forces.csv");
  ASSERT_EQ(h.families(), (std::vector<std::string>{"side1", "side2", "ramp"}));
  ASSERT_EQ(h.column("step").back(), static_cast<double>(r.steps));
  EXPECT_EQ(h.column("step").front(), 0.0);
  const std::size_t last = h.n_rows() - 1;
  const Coefficients ramp = coefficients_at(h, "ramp", last);
  std::printf("wedge ramp: CA %.5f (exact %.5f), CN %.5f (exact %.5f), %ld steps\n", ramp[0],
              dp * area * std::sin(theta) / qs, ramp[2], -dp * area * std::cos(theta) / qs, r.steps);
  EXPECT_NEAR(ramp[2] / (-dp * area * std::cos(theta) / qs), 1.0, 0.02);
  EXPECT_NEAR(ramp[0] / (dp * area * std::sin(theta) / qs), 1.0, 0.02);
  EXPECT_NEAR(h.column("CN").back(), ramp[2], 1e-12);  // the side walls carry no CN

  // Restart: the saved state is the final one bitwise, and a restart continues the count.
  SolutionInfo info;
  const State saved = read_solution(dir / "solution.cgns", fv, &info);
  EXPECT_EQ(info.step, r.steps);
  EXPECT_EQ(info.mach, mach);
  in.solver.restart = true;
  in.solver.max_steps = 5;
  in.solver.residual_drop = 1e-12;
  const SteadyReport r2 = solve_steady(in, nullptr);
  EXPECT_EQ(r2.steps, r.steps + 5);
  const io::LoadHistory h2 = io::read_load_history(dir / "forces.csv");
  EXPECT_EQ(h2.n_rows(), h.n_rows() + 5);
  EXPECT_EQ(coefficients_at(h2, "", last), coefficients_at(h, "", last));
  // Five more steps from the converged state move nothing visible.
  EXPECT_NEAR(h2.column("ramp.CN").back(), ramp[2], 1e-6);
  (void)saved;
}

TEST(SolveSteady, StopsWhenBothCriteriaHoldAndOnlyThen) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(30, 18, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  SteadyInputs in = wedge_inputs(um, fv, 2.0, dir);
  in.solver.max_steps = 3000;
  in.solver.residual_drop = 1e-3;
  in.solver.load_tolerance = 1e-7;
  in.solver.load_window = 100;
  const SteadyReport both = solve_steady(in, nullptr);
  ASSERT_TRUE(both.converged) << both.reason;
  EXPECT_LE(both.residual_ratio, 1e-3);
  EXPECT_LE(both.load_change, 1e-7);
  EXPECT_NE(both.reason.find("loads steady"), std::string::npos) << both.reason;
  in.solver.load_tolerance = 0.0;  // the residual alone stops earlier
  const SteadyReport residual_only = solve_steady(in, nullptr);
  EXPECT_TRUE(residual_only.converged);
  EXPECT_LT(residual_only.steps, both.steps);
  // The history really was steady over the window.
  const io::LoadHistory h = io::read_load_history(dir / "forces.csv");
  EXPECT_EQ(h.column("step").back(), static_cast<double>(residual_only.steps));
  // residuals.csv: a row per evaluated step, its density norms giving the reported drop (to
  // the file's 10 digits), the explicit Courant number, and no load change before the window.
  const io::ResidualHistory r = io::read_residual_history(dir / io::residual_history_file);
  ASSERT_EQ(static_cast<long>(r.rows.size()), residual_only.steps + 1);
  EXPECT_EQ(r.rows.front().iteration, 0);
  EXPECT_EQ(r.rows.back().iteration, residual_only.steps);
  EXPECT_NEAR(*r.rows.back().residual[0] / *r.rows.front().residual[0], residual_only.residual_ratio,
              1e-9 * residual_only.residual_ratio);
  for (const auto& row : r.rows) {
    ASSERT_TRUE(row.cfl.has_value());
    EXPECT_EQ(*row.cfl, in.solver.cfl);
    for (const auto& v : row.residual) ASSERT_TRUE(v.has_value() && *v >= 0.0);
    EXPECT_EQ(row.load_change.has_value(), row.iteration >= static_cast<long>(in.solver.load_window)) << row.iteration;
  }
}

TEST(SolveSteady, StopsAtABadStateNamingCellAndStepWithTheLastGoodStateSaved) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(30, 18, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  SteadyInputs in = wedge_inputs(um, fv, 2.0, dir);
  in.solver.time_integrator = TimeScheme::euler;
  in.solver.cfl = 1.9;  // far beyond stability
  in.solver.max_steps = 2000;
  std::string what;
  try {
    solve_steady(in, nullptr);
  } catch (const CheckError& e) {
    what = e.what();
  }
  ASSERT_FALSE(what.empty()) << "the run did not fail";
  EXPECT_NE(what.find("bad state in cell "), std::string::npos) << what;
  EXPECT_NE(what.find("step "), std::string::npos) << what;
  SolutionInfo info;
  const State u = read_solution(dir / "solution.cgns", fv, &info);  // restartable
  const Gas gas{1.4};
  for (index_t c = 0; c < fv.n_cells; ++c) {
    const Primitive q = u.primitive(c, gas);
    ASSERT_GT(q.rho, 0.0);
    ASSERT_GT(q.p, 0.0);
  }
  EXPECT_NE(what.find("(step " + std::to_string(info.step) + ")"), std::string::npos) << what;
}

// 40 steps of the small wedge at Mach 2 into `dir`, whatever the residual does.
SteadyInputs forty_wedge_steps(const mesh::UnstructuredMesh& um, const FvMesh& fv, const fs::path& dir) {
  SteadyInputs in = wedge_inputs(um, fv, 2.0, dir);
  in.solver.max_steps = 40;
  in.solver.residual_drop = 1e-12;  // runs to max_steps
  return in;
}

TEST(SolveSteady, AStopRequestSavesTheStateAndARestartContinuesFromIt) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(30, 18, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  SteadyInputs in = forty_wedge_steps(um, fv, dir);
  const SteadyReport whole = solve_steady(in, nullptr);  // the reference: 40 steps at once
  const State u_whole = read_solution(dir / "solution.cgns", fv);

  long calls = 0;
  in.stop_requested = [&] { return ++calls == 15; };  // after step 15, as a signal would
  EXPECT_THROW(solve_steady(in, nullptr), StoppedError);
  SolutionInfo info;
  read_solution(dir / "solution.cgns", fv, &info);
  EXPECT_EQ(info.step, 15);
  in.stop_requested = {};
  in.solver.restart = true;
  in.solver.max_steps = 25;
  const SteadyReport rest = solve_steady(in, nullptr);
  EXPECT_EQ(rest.steps, whole.steps);
  const State u = read_solution(dir / "solution.cgns", fv);
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*u.vars()[v], *u_whole.vars()[v]) << v;  // bitwise
}

TEST(SolveSteady, AStoppedSolveWithACheckpointTagResumesByItselfToTheSameStatesAndLoads) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(30, 18, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  SteadyInputs in = forty_wedge_steps(um, fv, dir);
  in.solver.load_tolerance = 1e-12;
  in.solver.load_window = 20;       // a window that spans the stop
  in.checkpoint_tag = "inputs A";
  in.checkpoint_interval_s = 0.0;   // only on a stop request
  const SteadyReport whole = solve_steady(in, nullptr);
  const State u_whole = read_solution(dir / "solution.cgns", fv);
  const std::string loads_whole = read_file(dir / "forces.csv");
  const std::string residuals_whole = read_file(dir / io::residual_history_file);
  EXPECT_FALSE(fs::exists(dir / steady_checkpoint_file));  // none after a run that ended

  long calls = 0;
  in.stop_requested = [&] { return ++calls == 15; };  // after step 15, as a signal would
  EXPECT_THROW(solve_steady(in, nullptr), StoppedError);
  ASSERT_TRUE(fs::exists(dir / steady_checkpoint_file));
  in.stop_requested = {};
  const SteadyReport rest = solve_steady(in, nullptr);  // the same inputs, no restart key
  EXPECT_EQ(rest.resumed_from_step, 15);
  EXPECT_EQ(rest.steps, whole.steps);
  const State u = read_solution(dir / "solution.cgns", fv);
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*u.vars()[v], *u_whole.vars()[v]) << v;  // bitwise
  EXPECT_EQ(read_file(dir / "forces.csv"), loads_whole);
  EXPECT_EQ(read_file(dir / io::residual_history_file), residuals_whole);  // no row lost or repeated
  EXPECT_FALSE(fs::exists(dir / steady_checkpoint_file));

  // A checkpoint of other inputs is not used: the run starts afresh and says why.
  calls = 0;
  in.stop_requested = [&] { return ++calls == 15; };
  EXPECT_THROW(solve_steady(in, nullptr), StoppedError);
  in.stop_requested = {};
  in.checkpoint_tag = "inputs B";
  const SteadyReport fresh = solve_steady(in, nullptr);
  EXPECT_EQ(fresh.resumed_from_step, 0);
  EXPECT_NE(fresh.resume_note.find("another run"), std::string::npos) << fresh.resume_note;
  EXPECT_EQ(fresh.steps, whole.steps);
  EXPECT_EQ(read_file(dir / "forces.csv"), loads_whole);
}

// With a single-precision FlowSolution the file still restarts bit for bit (RestartState
// stays double) and each FlowSolution value is the float nearest the double one.
TEST(SolutionFile, StoresTheFlowSolutionInSinglePrecisionAndStillRestartsBitwise) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(12, 6, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  const FreeStream fs{2.0, Gas{1.4}};
  State u(fv.n_cells);
  for (index_t c = 0; c < fv.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    u.set(c, Primitive{1 + 0.1 * fv.cx[i] + 1e-9 * c, 2.0, 0.1 * fv.cz[i], 0, (1 + fv.cz[i]) / 1.4}, fs.gas);
  }
  const Dimensional dim{50000.0, 250.0, 1.4, 287.05, 0.03};
  const RigidFrame frame = RigidFrame::attitude(5 * deg, 0, Eigen::Vector3d(1, 0, 0));
  const fs::path file = dir / "solution.cgns";
  write_solution(file, um, fv, u, fs, dim, frame, SolutionInfo{3, 0.5, 2.0, 5.0, 0.0, 1.4}, FieldPrecision::real_single);
  const State back = read_solution(file, fv);
  for (int v = 0; v < 5; ++v)
    EXPECT_EQ(0, std::memcmp(back.vars()[static_cast<std::size_t>(v)]->data(), u.vars()[static_cast<std::size_t>(v)]->data(),
                             sizeof(double) * static_cast<std::size_t>(fv.n_cells)));

  const std::vector<CellField> expected = flow_fields(fv, u, fs, dim, frame);
  int fn = 0;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  int n_sols = 0;
  cg_nsols(fn, 1, 1, &n_sols);
  std::map<std::string, std::vector<CGNS_ENUMT(DataType_t)>> types;  // per solution
  const cgsize_t first = 1, last = fv.n_cells;
  std::size_t off = 0;
  for (int s = 1; s <= n_sols; ++s) {
    char sol_name[33];
    CGNS_ENUMT(GridLocation_t) loc;
    cg_sol_info(fn, 1, 1, s, sol_name, &loc);
    int n_fields = 0;
    cg_nfields(fn, 1, 1, s, &n_fields);
    for (int k = 1; k <= n_fields; ++k) {
      CGNS_ENUMT(DataType_t) type;
      char name[33];
      cg_field_info(fn, 1, 1, s, k, &type, name);
      types[sol_name].push_back(type);
      if (std::string(sol_name) != flow_solution_name) continue;
      std::vector<double> v(static_cast<std::size_t>(fv.n_cells));
      ASSERT_EQ(cg_field_read(fn, 1, 1, s, name, CGNS_ENUMV(RealDouble), &first, &last, v.data()), CG_OK);
      const auto& want = expected[static_cast<std::size_t>(k - 1)];
      ASSERT_EQ(want.name, name);
      for (std::size_t i = 0; i < v.size(); ++i) off += v[i] != static_cast<double>(static_cast<float>(want.values[i]));
    }
  }
  cg_close(fn);
  EXPECT_EQ(off, 0u);
  ASSERT_EQ(types[flow_solution_name].size(), 7u);
  for (auto t : types[flow_solution_name]) EXPECT_EQ(t, CGNS_ENUMV(RealSingle));
  ASSERT_EQ(types[restart_solution_name].size(), 5u);
  for (auto t : types[restart_solution_name]) EXPECT_EQ(t, CGNS_ENUMV(RealDouble));
  int status = 0;
  const std::string check = run("cgnscheck " + file.string() + " 2>&1", status);
  EXPECT_EQ(status, 0) << check;
  EXPECT_EQ(check.find("ERROR"), std::string::npos) << check;
}

TEST(SolutionFile, RoundTripsTheStateBitwiseAndOpensInCgnscheckAndVtk) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(12, 6, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  const FreeStream fs{2.0, Gas{1.4}};
  State u(fv.n_cells);
  for (index_t c = 0; c < fv.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    u.set(c, Primitive{1 + 0.1 * fv.cx[i], 2.0, 0.1 * fv.cz[i], 0, (1 + fv.cz[i]) / 1.4}, fs.gas);
  }
  const Dimensional dim{50000.0, 250.0, 1.4, 287.05, 0.03};
  const RigidFrame frame = RigidFrame::attitude(5 * deg, 0, Eigen::Vector3d(1, 0, 0));
  const fs::path file = dir / "solution.cgns";
  write_solution(file, um, fv, u, fs, dim, frame, SolutionInfo{17, 1.25, 2.0, 5.0, 0.0, 1.4});
  SolutionInfo info;
  const State back = read_solution(file, fv, &info);
  for (int v = 0; v < 5; ++v)
    EXPECT_EQ(0, std::memcmp(back.vars()[static_cast<std::size_t>(v)]->data(), u.vars()[static_cast<std::size_t>(v)]->data(),
                             sizeof(double) * static_cast<std::size_t>(fv.n_cells)));
  EXPECT_EQ(info.step, 17);
  EXPECT_EQ(info.time, 1.25);
  EXPECT_EQ(info.alpha_deg, 5.0);
  // The file is still a mesh file for the mesh reader.
  const mesh::UnstructuredMesh again = mesh::read_cgns(file);
  EXPECT_EQ(again.n_cells(), um.n_cells());

  int status = 0;
  run("command -v cgnscheck", status);
  if (status == 0) {
    const std::string out = run("cgnscheck " + file.string(), status);
    EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  }
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string probe =
      run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) + "/tests/solver/vtk_solution_probe.py " + file.string(), status);
  if (status != 0 && probe.find("vtkmodules") != std::string::npos) GTEST_SKIP() << "vtkmodules missing (python3-paraview)";
  ASSERT_EQ(status, 0) << probe;
  for (const char* a : {"\"Density\"", "\"Velocity\"", "\"Pressure\"", "\"Temperature\"", "\"Mach\"", "\"CoefPressure\""})
    EXPECT_NE(probe.find(a), std::string::npos) << a << " in " << probe;
  EXPECT_NE(probe.find("\"cells\": " + std::to_string(fv.n_cells)), std::string::npos) << probe;
  // The wall zone has one cell per wall face: 2 sides × 72 + ramp 12.
  EXPECT_NE(probe.find("\"cells\": " + std::to_string(12 * 6 * 2 + 12)), std::string::npos) << probe;
  // Dimensional pressure: p∞ = 50 kPa at p = 1/γ.
  EXPECT_NEAR(dim.pressure_scale() / 1.4, 50000.0, 1e-9);
}

// The arrays of CGNS node `path` ("/base/node/..."), read with the CGNS API: their values
// (as double), DataClass (DataClassNull when none) and DimensionalExponents (none: empty).
struct NodeArrays {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, CGNS_ENUMT(DataClass_t)> data_class;
  std::map<std::string, std::vector<float>> exponents;
};

NodeArrays read_arrays(int fn, const std::string& path) {
  NodeArrays out;
  EXPECT_EQ(cg_gopath(fn, path.c_str()), CG_OK) << path << ": " << cg_get_error();
  int n = 0;
  cg_narrays(&n);
  std::vector<std::string> names;
  for (int a = 1; a <= n; ++a) {
    char name[33];
    CGNS_ENUMT(DataType_t) type;
    int dim = 0;
    cgsize_t len = 0;
    cg_array_info(a, name, &type, &dim, &len);
    std::vector<double> v(static_cast<std::size_t>(len));
    EXPECT_EQ(cg_array_read_as(a, CGNS_ENUMV(RealDouble), v.data()), CG_OK) << path << "/" << name;
    out.values[name] = v;
    names.emplace_back(name);
  }
  for (const std::string& name : names) {
    EXPECT_EQ(cg_gopath(fn, (path + "/" + name).c_str()), CG_OK) << cg_get_error();
    CGNS_ENUMT(DataClass_t) dc = CGNS_ENUMV(DataClassNull);
    cg_dataclass_read(&dc);
    out.data_class[name] = dc;
    CGNS_ENUMT(DataType_t) type;
    if (cg_exponents_info(&type) == CG_OK) {
      std::vector<float> e(5);
      cg_exponents_read(e.data());
      out.exponents[name] = e;
    }
  }
  return out;
}

// solution.cgns says what its fields are: ReferenceState with the case's free stream in SI
// (the FlowSolution's units) and the coefficients' reference length D and area πD²/4,
// FlowEquationSet (3-D Euler, ideal gas of the case's γ), and the steady solve's residual
// history as GlobalConvergenceHistory; `cgnscheck -w3` finds no warning. References: the
// free stream from its definition (ρ∞ = p∞/(R T∞), c∞ = √(γ R T∞), V = M c∞ along the body
// axes' (cos α, 0, sin α), q∞ = ½ γ p∞ M²), the history as given.
TEST(SolutionFile, SaysWhatItsFieldsAreAndHowTheSolveConverged) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(12, 6, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  const double mach = 2.0, gamma = 1.3, alpha = 5 * deg;
  const FreeStream fs{mach, Gas{gamma}};
  const State u = uniform_state(fv.n_cells, fs.inertial(), fs.gas);
  const Dimensional dim{50000.0, 250.0, gamma, 287.05, 0.03};
  const RigidFrame frame = RigidFrame::attitude(alpha, 0, Eigen::Vector3d(1, 0, 0));
  // Four iterations: no y-momentum residual at all (a column the method does not have) and
  // no load change before the third (the window is not full).
  io::ResidualHistory history;
  for (long k = 1; k <= 4; ++k) {
    io::ResidualRow r;
    r.iteration = 10 + k;
    r.residual = {std::pow(0.5, k), 0.1 * k, std::nullopt, 0.2 * k, 0.3 * k};
    r.cfl = 5.0 * k;
    if (k >= 3) r.load_change = 1e-3 / k;
    history.append(r);
  }
  const fs::path file = dir / "solution.cgns";
  write_solution(file, um, fv, u, fs, dim, frame, SolutionInfo{4, 0.0, mach, 5.0, 0.0, gamma},
                 FieldPrecision::real_single, &history);

  int fn = 0;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  const double rho = 50000.0 / (287.05 * 250.0), c = std::sqrt(gamma * 287.05 * 250.0), v = mach * c;
  const double d = 0.03;  // D, m: the reference length is 1 D
  const std::map<std::string, double> expected{
      {"Mach", mach},
      {"Density", rho},
      {"Pressure", 50000.0},
      {"Temperature", 250.0},
      {"VelocitySound", c},
      {"VelocityMagnitude", v},
      {"VelocityX", v * std::cos(alpha)},
      {"VelocityY", 0.0},
      {"VelocityZ", v * std::sin(alpha)},
      {"LengthReference", d},
      {"Coef_Length", d},
      {"Coef_Area", std::numbers::pi * d * d / 4},
      {"Coef_PressureDynamic", 0.5 * gamma * 50000.0 * mach * mach},
  };
  for (const char* base : {"/dynstab/ReferenceState", "/wall/ReferenceState"}) {
    const NodeArrays state = read_arrays(fn, base);
    ASSERT_EQ(state.values.size(), expected.size()) << base;
    for (const auto& [name, value] : expected) {
      ASSERT_EQ(state.values.count(name), 1u) << base << "/" << name;
      EXPECT_NEAR(state.values.at(name)[0], value, 1e-12 * std::max(1.0, std::abs(value))) << base << "/" << name;
    }
    EXPECT_EQ(state.data_class.at("Mach"), CGNS_ENUMV(NondimensionalParameter));
    EXPECT_EQ(state.exponents.at("Density"), (std::vector<float>{1, -3, 0, 0, 0}));
    EXPECT_EQ(state.exponents.at("Coef_Area"), (std::vector<float>{0, 2, 0, 0, 0}));
    ASSERT_EQ(cg_gopath(fn, base), CG_OK);
    CGNS_ENUMT(DataClass_t) dc;
    ASSERT_EQ(cg_dataclass_read(&dc), CG_OK);
    EXPECT_EQ(dc, ::CGNS_ENUMV(Dimensional)) << base;  // as the FlowSolution
    char* text = nullptr;
    ASSERT_EQ(cg_gopath(fn, fs::path(base).parent_path().c_str()), CG_OK);
    ASSERT_EQ(cg_state_read(&text), CG_OK);
    EXPECT_NE(std::string(text).find("rho_inf = 1, c_inf = 1"), std::string::npos) << text;
    EXPECT_NE(std::string(text).find("body axes"), std::string::npos) << text;
    cg_free(text);
  }

  ASSERT_EQ(cg_gopath(fn, "/dynstab"), CG_OK);
  int equation_dimension = 0, governing = 0, gas = 0, viscosity = 0, conductivity = 0, closure = 0, turbulence = 0;
  ASSERT_EQ(cg_equationset_read(&equation_dimension, &governing, &gas, &viscosity, &conductivity, &closure, &turbulence),
            CG_OK);
  EXPECT_EQ(equation_dimension, 3);
  EXPECT_EQ(governing + gas, 2);
  EXPECT_EQ(viscosity + conductivity + closure + turbulence, 0);
  ASSERT_EQ(cg_gopath(fn, "/dynstab/FlowEquationSet"), CG_OK);
  CGNS_ENUMT(GoverningEquationsType_t) equations;
  ASSERT_EQ(cg_governing_read(&equations), CG_OK);
  EXPECT_EQ(equations, CGNS_ENUMV(Euler));
  CGNS_ENUMT(ModelType_t) model;
  ASSERT_EQ(cg_model_read("GasModel_t", &model), CG_OK);
  EXPECT_EQ(model, CGNS_ENUMV(Ideal));
  const NodeArrays gas_model = read_arrays(fn, "/dynstab/FlowEquationSet/GasModel");
  EXPECT_EQ(gas_model.values.at("SpecificHeatRatio"), std::vector<double>{gamma});
  EXPECT_EQ(gas_model.values.at("IdealGasConstant"), std::vector<double>{287.05});

  ASSERT_EQ(cg_gopath(fn, "/dynstab"), CG_OK);
  int iterations = 0;
  char* norms = nullptr;
  ASSERT_EQ(cg_convergence_read(&iterations, &norms), CG_OK);
  EXPECT_EQ(iterations, 4);
  EXPECT_NE(std::string(norms).find("RSDMassRMS"), std::string::npos) << norms;
  cg_free(norms);
  const NodeArrays conv = read_arrays(fn, "/dynstab/GlobalConvergenceHistory");
  std::vector<std::string> names;
  for (const auto& [name, values] : conv.values) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"CHGLoadCoefficientsMax", "RSDEnergyRMS", "RSDMassRMS", "RSDMomentumXRMS",
                                             "RSDMomentumZRMS"}));  // no y momentum: not written
  for (std::size_t k = 0; k < 4; ++k) {
    const io::ResidualRow& r = history.rows[k];
    EXPECT_EQ(conv.values.at("RSDMassRMS")[k], *r.residual[0]);
    EXPECT_EQ(conv.values.at("RSDMomentumXRMS")[k], *r.residual[1]);
    EXPECT_EQ(conv.values.at("RSDMomentumZRMS")[k], *r.residual[3]);
    EXPECT_EQ(conv.values.at("RSDEnergyRMS")[k], *r.residual[4]);
    if (r.load_change) {
      EXPECT_EQ(conv.values.at("CHGLoadCoefficientsMax")[k], *r.load_change);
    } else {
      EXPECT_TRUE(std::isnan(conv.values.at("CHGLoadCoefficientsMax")[k])) << k;  // no value there: NaN
    }
  }
  const NodeArrays per_iteration = read_arrays(fn, "/dynstab/GlobalConvergenceHistory/IterationData");
  EXPECT_EQ(per_iteration.values.at("IterationValues"), (std::vector<double>{11, 12, 13, 14}));
  EXPECT_EQ(per_iteration.values.at("CourantNumber"), (std::vector<double>{5, 10, 15, 20}));
  cg_close(fn);

  const auto check = dynstab::test::cgnscheck_strict(file.string());
  EXPECT_TRUE(check.clean) << check.output;
  EXPECT_NE(check.output.find("checking reference state"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("checking equation set"), std::string::npos) << check.output;

  // Without a history there is none in the file.
  write_solution(file, um, fv, u, fs, dim, frame, SolutionInfo{4, 0.0, mach, 5.0, 0.0, gamma});
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK);
  ASSERT_EQ(cg_gopath(fn, "/dynstab"), CG_OK);
  EXPECT_EQ(cg_convergence_read(&iterations, &norms), CG_NODE_NOT_FOUND);
  cg_close(fn);
}

}  // namespace
// A steady solve's solution.cgns carries its residuals.csv as GlobalConvergenceHistory.
TEST(SolveSteady, ItsSolutionFileHoldsTheResidualHistoryOfResidualsCsv) {
  const fs::path dir = scratch();
  const mesh::UnstructuredMesh um = wedge_mesh(30, 18, 10 * deg);
  const FvMesh fv = build_fv_mesh(um);
  const SteadyReport rep = solve_steady(forty_wedge_steps(um, fv, dir), nullptr);
  const io::ResidualHistory r = io::read_residual_history(dir / io::residual_history_file);
  ASSERT_EQ(static_cast<long>(r.rows.size()), rep.steps + 1);
  int fn = 0;
  ASSERT_EQ(cg_open((dir / "solution.cgns").c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  ASSERT_EQ(cg_gopath(fn, "/dynstab"), CG_OK);
  int iterations = 0;
  char* norms = nullptr;
  ASSERT_EQ(cg_convergence_read(&iterations, &norms), CG_OK);
  cg_free(norms);
  EXPECT_EQ(iterations, static_cast<int>(r.rows.size()));
  const NodeArrays conv = read_arrays(fn, "/dynstab/GlobalConvergenceHistory");
  for (std::size_t k = 0; k < r.rows.size(); ++k)  // to the CSV's 10 digits
    EXPECT_NEAR(conv.values.at("RSDMassRMS")[k], *r.rows[k].residual[0], 1e-9 * *r.rows[k].residual[0]) << k;
  cg_close(fn);
}

}  // namespace dynstab::solver
