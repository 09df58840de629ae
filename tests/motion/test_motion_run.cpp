// Verification of the moving-mesh motion runs: free-stream preservation under the
// prescribed motions (GCL, Eq. 2.19), a rolling body of revolution feels no rolling moment,
// the rigid-body moment transfer between CG stations, time-step independence, and a closed
// box of slip walls moving with its gas.
#include <gtest/gtest.h>

#include <cgnslib.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstdio>
#include <tuple>
#include <numbers>

#include "dynstab/case_file.hpp"
#include "dynstab/motion_run.hpp"
#include "test_meshes.hpp"

namespace dynstab::motion {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::State;
constexpr double deg = std::numbers::pi / 180.0;

MotionConfig parse(const std::string& toml) {
  auto f = CaseFile::parse(toml, "test.toml");
  return motions_from_section(f.section("motion")).at(0);
}

double max_deviation(const State& u, const State& ref) {
  double d = 0;
  for (int v = 0; v < State::n_vars; ++v)
    for (std::size_t i = 0; i < u.rho.size(); ++i)
      d = std::max(d, std::abs((*u.vars()[v])[i] - (*ref.vars()[v])[i]));
  return d;
}

double total_mass(const State& u, const FvMesh& m) {
  double s = 0;
  for (std::size_t i = 0; i < u.rho.size(); ++i) s += u.rho[i] * m.volume[i];
  return s;
}

TEST(MotionRun, FreeStreamStaysUniformOnAMeshPitchingHarmonicallyWhileRolling) {
  // A warped box of far-field faces; the motion pitches ±15° at k = 0.5 about an off-centre
  // CG while rolling at p* = 0.05: every face moves, the GCL must hold to round-off.
  const auto um = test::warped_box(8, 1.0, 0.25, mesh::PatchKind::farfield, "farfield");
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const MotionConfig cfg = parse(R"(
    [motion]
    type = "harmonic_pitch"
    alpha0_deg = 5
    amplitude_deg = 15
    reduced_frequency = 0.5
    roll_rate = 0.05
    phi_deg = 20
  )");
  const Motion motion = cfg.motion(fs.mach);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(0.3, -0.2, 0.1);
  for (auto scheme : {solver::TimeScheme::euler, solver::TimeScheme::ssp_rk3}) {
    Residual residual(mesh, fs, solver::Scheme{});
    const State u_ref = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    State u = u_ref;
    RunSettings s;
    s.time_scheme = scheme;
    s.cfl = 0.8;
    s.max_steps = 200;
    double max_rate = 0;
    const RunStats stats = run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) {
      max_rate = std::max(max_rate, r.attitude->omega_body.norm());
    });
    ASSERT_EQ(stats.steps, 200);
    EXPECT_GT(stats.dt * 200, 0.25 * motion.duration() / 3);  // a quarter period or more
    EXPECT_GT(max_rate, 0.1);
    std::printf("  [%s] max |U - U_inf| after 200 steps: %.3g\n",
                std::string(solver::time_scheme_name(scheme)).c_str(), max_deviation(u, u_ref));
    EXPECT_LT(max_deviation(u, u_ref), 1e-12) << solver::time_scheme_name(scheme);
  }
}

TEST(MotionRun, ClosedBoxOfSlipWallsMovingWithItsGasKeepsItUniformAndItsMass) {
  const auto um = test::warped_box(6, 1.0, 0.25, mesh::PatchKind::wall, "walls");
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{0.5, solver::Gas{1.4}};
  const Eigen::Vector3d v_box(0.8, 0.3, -0.2);
  // 1. Translating at the gas velocity: the uniform state is exact, nothing crosses a wall.
  {
    Residual residual(mesh, fs, solver::Scheme{});
    solver::RigidFrame frame = solver::RigidFrame::attitude(0.3, -0.4, Eigen::Vector3d(0.1, 0.2, 0.0));
    frame.cg_velocity_inertial = v_box;
    const State u_ref = solver::uniform_state(mesh.n_cells, {1.0, v_box.x(), v_box.y(), v_box.z(), 1.0 / 1.4}, fs.gas);
    State u = u_ref, dudt(mesh.n_cells);
    solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk2);
    const solver::RhsFunction rhs = [&](const State& a, double, State& d) { residual.evaluate(a, frame, d); };
    double t = 0;
    for (int k = 0; k < 200; ++k) {
      rhs(u, t, dudt);
      const double dt = residual.time_step(0.8);
      integrator.step(u, t, solver::StepSize{dt, {}}, dudt, rhs);
      t += dt;
    }
    std::printf("  translating box: max |U - U0| after 200 steps: %.3g\n", max_deviation(u, u_ref));
    EXPECT_LT(max_deviation(u, u_ref), 1e-12);
  }
  // 2. Translating and rotating with a pressure pulse inside: the flow is not uniform, but
  //    the slip walls move with the box, so the mass inside is constant to round-off.
  {
    Residual residual(mesh, fs, solver::Scheme{});
    const Eigen::Vector3d omega(0.2, -0.3, 0.4);
    auto frame = [&](double t) {
      solver::RigidFrame f;
      f.R = Eigen::AngleAxisd(omega.norm() * t, omega.normalized()).toRotationMatrix();
      f.omega_body = omega;
      f.cg_velocity_inertial = v_box;
      f.cg_body = Eigen::Vector3d(0.2, 0.0, -0.1);
      return f;
    };
    State u(mesh.n_cells);
    for (solver::index_t c = 0; c < mesh.n_cells; ++c) {
      const double r2 = mesh.cx[c] * mesh.cx[c] + mesh.cy[c] * mesh.cy[c] + mesh.cz[c] * mesh.cz[c];
      const double bump = 0.3 * std::exp(-4.0 * r2);
      u.set(c, {1.0 + bump, v_box.x(), v_box.y(), v_box.z(), (1.0 + bump) / 1.4}, fs.gas);
    }
    const double m0 = total_mass(u, mesh);
    State dudt(mesh.n_cells);
    solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk2);
    const solver::RhsFunction rhs = [&](const State& a, double tau, State& d) { residual.evaluate(a, frame(tau), d); };
    double t = 0;
    for (int k = 0; k < 100; ++k) {
      rhs(u, t, dudt);
      const double dt = residual.time_step(0.8);
      integrator.step(u, t, solver::StepSize{dt, {}}, dudt, rhs);
      t += dt;
    }
    EXPECT_GT(max_deviation(u, solver::uniform_state(mesh.n_cells, {1.0, 0, 0, 0, 1.0 / 1.4}, fs.gas)), 1e-3);
    std::printf("  rotating box with a pulse: relative mass change %.3g\n", total_mass(u, mesh) / m0 - 1);
    EXPECT_NEAR(total_mass(u, mesh), m0, 1e-13 * m0);
  }
}

TEST(MotionRun, BodyOfRevolutionRollingAtZeroIncidenceFeelsNoRollingMoment) {
  // Inviscid slip flow cannot be dragged round by a rolling body of revolution: |Cl| < 1e-10.
  const auto um = test::cylinder_annulus(16, 8, 16, 3.0, 2.5, 1.2, 0.08);
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const MotionConfig cfg = parse("[motion]\ntype = \"constant_roll_rate\"\nrate = 0.05\nroll_angle_deg = 360\n");
  const Motion motion = cfg.motion(fs.mach);
  Residual residual(mesh, fs, solver::Scheme{});
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(1.5, 0, 0);
  RunSettings s;
  s.time_scheme = solver::TimeScheme::ssp_rk2;
  s.max_steps = 150;
  double max_cl = 0, max_cn = 0, last_ca = 0, max_phi = 0;
  run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) {
    max_cl = std::max(max_cl, std::abs(r.loads->total.coefficients[3]));
    max_cn = std::max(max_cn, std::abs(r.loads->total.coefficients[2]));
    last_ca = r.loads->total.coefficients[0];
    max_phi = std::max(max_phi, r.attitude->phi);
  });
  EXPECT_GT(max_phi, 10 * deg);    // it did roll
  EXPECT_GT(std::abs(last_ca), 1e-3);  // and the bump carries a real pressure load
  std::printf("  max |Cl| %.3g, max |CN| %.3g, CA %.4g\n", max_cl, max_cn, last_ca);
  EXPECT_LT(max_cl, 1e-10);
  EXPECT_LT(max_cn, 1e-8);  // axisymmetric at α = 0 (round-off, amplified by the limiter switches)
}

TEST(MotionRun, SameMotionAboutTwoCgStationsGivesLoadsRelatedByTheMomentTransfer) {
  // Rolling at incidence about CG stations on the axis: the mesh moves the same way
  // (v_o = −ω × r_cg = 0 for ω along the axis), so M_b = M_a + (r_a − r_b) × F, i.e.
  // Cm_b = Cm_a + (x_b − x_a) CN, Cn_b = Cn_a + (x_b − x_a) CY, CA, CY, CN, Cl equal.
  const auto um = test::cylinder_annulus(16, 8, 16, 3.0, 2.5, 1.2, 0.08);
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const MotionConfig cfg = parse("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 8\nrate = 0.03\nroll_angle_deg = 90\n");
  const Motion motion = cfg.motion(fs.mach);
  const double xa = 0.8, xb = 2.3;
  std::vector<solver::Loads> la, lb;
  for (double x : {xa, xb}) {
    Residual residual(mesh, fs, solver::Scheme{});
    State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    solver::LoadReference ref;
    ref.cg_body = Eigen::Vector3d(x, 0, 0);
    RunSettings s;
    s.time_scheme = solver::TimeScheme::ssp_rk2;
    s.max_steps = 60;
    run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) { (x == xa ? la : lb).push_back(*r.loads); });
  }
  ASSERT_EQ(la.size(), lb.size());
  double max_cn = 0;
  for (std::size_t k = 0; k < la.size(); ++k) {
    const auto& a = la[k].total;
    const auto& b = lb[k].total;
    const Eigen::Vector3d transfer = a.moment + (Eigen::Vector3d(xa, 0, 0) - Eigen::Vector3d(xb, 0, 0)).cross(a.force);
    EXPECT_LT((b.force - a.force).norm(), 1e-12 * (1 + a.force.norm()));
    EXPECT_LT((b.moment - transfer).norm(), 1e-12 * (1 + a.moment.norm() + a.force.norm()));
    const auto& ca = a.coefficients;
    const auto& cb = b.coefficients;
    EXPECT_NEAR(cb[4], ca[4] + (xb - xa) * ca[2], 1e-11);  // Cm
    EXPECT_NEAR(cb[5], ca[5] + (xb - xa) * ca[1], 1e-11);  // Cn
    EXPECT_NEAR(cb[3], ca[3], 1e-11);                      // Cl
    max_cn = std::max(max_cn, std::abs(ca[2]));
  }
  EXPECT_GT(max_cn, 1e-2);  // a real normal force, so the transfer is not trivially 0 = 0
}


TEST(MotionRun, HalvingTheTimeStepChangesCmOfAHarmonicRunByLessThanTheStatedBound) {
  // Harmonic pitch (αA = 2°, k = 0.2) of a bumped body of revolution about x = 1, from the
  // converged state at α0 = 0, over a quarter period, at Δt (CFL 0.5), Δt/2 and Δt/4.
  // The motion starts impulsively at its largest rate from the steady state at rest.
  // Bounds: halving Δt changes Cm(t) by less than 3 % of its swing with forward Euler and
  // 0.2 % with SSP-RK2, and the changes shrink at the schemes' orders (ratio 2 and 4).
  const auto um = test::cylinder_annulus(16, 8, 16, 3.0, 2.5, 1.2, 0.08);
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const MotionConfig cfg = parse(R"(
    [motion]
    type = "harmonic_pitch"
    amplitude_deg = 2
    reduced_frequency = 0.2
    periods = 1
  )");
  const Motion motion = cfg.motion(fs.mach);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(1.0, 0, 0);
  Residual residual(mesh, fs, solver::Scheme{});
  // Steady start at the initial attitude (local time stepping).
  State u0 = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  {
    const solver::RigidFrame frame = static_frame(motion.initial(), ref.cg_body);
    solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk2);
    const solver::RhsFunction rhs = [&](const State& a, double, State& d) { residual.evaluate(a, frame, d); };
    State dudt(mesh.n_cells);
    std::vector<double> dt_local;
    for (int k = 0; k < 400; ++k) {
      rhs(u0, 0.0, dudt);
      residual.local_time_steps(0.8, dt_local);
      integrator.step(u0, 0.0, solver::StepSize{0.0, dt_local}, dudt, rhs);
    }
    rhs(u0, 0.0, dudt);
    ASSERT_LT(solver::residual_norms(dudt)[0], 1e-6);
  }
  for (auto [scheme, bound, order] : {std::tuple{solver::TimeScheme::euler, 0.03, 1},
                                      std::tuple{solver::TimeScheme::ssp_rk2, 2e-3, 2}}) {
    RunSettings s;
    s.time_scheme = scheme;
    long n_steps = 0;
    const double dt0 = motion_time_step(motion, residual, u0, ref.cg_body, s, &n_steps);
    std::vector<double> cm[3];
    for (int h = 0; h < 3; ++h) {
      State u = u0;
      s.time_step = dt0 / (1 << h);
      s.max_steps = (n_steps / 4) << h;
      run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) {
        if (r.step % (1 << h) == 0) cm[h].push_back(r.loads->total.coefficients[4]);
      });
    }
    ASSERT_EQ(cm[0].size(), cm[2].size());
    double d01 = 0, d12 = 0, lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < cm[0].size(); ++k) {
      d01 = std::max(d01, std::abs(cm[0][k] - cm[1][k]));
      d12 = std::max(d12, std::abs(cm[1][k] - cm[2][k]));
      lo = std::min(lo, cm[2][k]);
      hi = std::max(hi, cm[2][k]);
    }
    const double swing = hi - lo;
    std::printf("  [%s] swing of Cm %.4g, change on halving Δt: %.3g then %.3g (ratio %.3f)\n",
                std::string(solver::time_scheme_name(scheme)).c_str(), swing, d01, d12, d01 / d12);
    EXPECT_GT(swing, 0.03);  // Cm really responds to the motion
    EXPECT_LT(d01, bound * swing);
    EXPECT_NEAR(d01 / d12, std::pow(2.0, order), 0.25 * std::pow(2.0, order));
  }
}


TEST(MotionRun, WritesTheLoadHistoryEveryStepAndASolutionSeriesParaViewPlaysBack) {
  const auto um = test::cylinder_annulus(12, 6, 12, 3.0, 2.5, 1.2, 0.08);
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const MotionConfig cfg = parse("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 4\nrate = 0.2\nroll_angle_deg = 30\nframes = 4\n");
  const Motion motion = cfg.motion(fs.mach);
  Residual residual(mesh, fs, solver::Scheme{});
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(1.5, 0, 0);
  const std::filesystem::path dir = std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_run";
  std::filesystem::remove_all(dir);
  RunOutputs out;
  out.forces_csv = dir / "forces.csv";
  out.solution_cgns = dir / "solution.cgns";
  out.mesh = &um;
  out.dimensional = solver::Dimensional{};  // the steady solution's SI fields
  RunSettings s;
  s.frames = cfg.frames;
  const RunStats stats = run_motion(motion, residual, u, ref, s, out);
  ASSERT_EQ(stats.steps, stats.steps_planned);
  ASSERT_GT(stats.steps, 8);

  // forces.csv: the contract's columns, one row per step from step 0, α, φ of the motion.
  std::ifstream in(out.forces_csv);
  std::string line;
  std::getline(in, line);
  std::string expected = "step,time,alpha_deg,phi_deg,p_star,q_star,r_star,CA,CY,CN,Cl,Cm,Cn";
  for (const char* c : {"CA", "CY", "CN", "Cl", "Cm", "Cn"}) expected += ",body." + std::string(c);
  EXPECT_EQ(line, expected);
  long rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 19u);
    EXPECT_EQ(v[0], rows);
    EXPECT_NEAR(v[1], rows * stats.dt, 1e-9);
    EXPECT_NEAR(v[2], 4.0, 1e-9);
    EXPECT_NEAR(v[3], 2 * 0.2 * fs.mach * v[1] / deg, 1e-7);  // φ = p t, p = 2 p* M
    EXPECT_NEAR(v[4], 0.2, 1e-12);
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(v[7 + c], v[13 + c], 1e-11);  // one wall patch
    ++rows;
  }
  EXPECT_EQ(rows, stats.steps + 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "forces.csv.partial"));

  // The series: frames + 1 time steps (step 0, every steps/frames, the last).
  FILE* p = popen(("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) + "/tests/motion/read_series.py " +
                   out.solution_cgns.string() + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  std::string text;
  while (fgets(buf, sizeof buf, p)) text += buf;
  ASSERT_EQ(pclose(p), 0) << text;
  const long stride = std::max(1L, stats.steps_planned / cfg.frames);
  const long expected_frames = stats.steps / stride + 1 + (stats.steps % stride ? 1 : 0);
  EXPECT_EQ(text.substr(0, text.find('\n')), "steps " + std::to_string(expected_frames)) << text;
  EXPECT_NE(text.find("field Mach"), std::string::npos);
  EXPECT_NE(text.find("field Temperature"), std::string::npos);
  FILE* c = popen(("cgnscheck " + out.solution_cgns.string() + " 2>&1").c_str(), "r");
  ASSERT_NE(c, nullptr);
  std::string check;
  while (fgets(buf, sizeof buf, c)) check += buf;
  EXPECT_EQ(pclose(c), 0) << check;
  EXPECT_EQ(check.find("WARNING"), std::string::npos) << check;
  EXPECT_EQ(check.find("ERROR"), std::string::npos) << check;
}

// What a solution series holds, read with the CGNS API: its frames' steps, the grids of the
// zone, and the fields of frame `frame` (their types and values).
struct SeriesFile {
  std::vector<int> steps;
  int grids = 0;
  std::vector<std::string> field_names;
  std::vector<CGNS_ENUMT(DataType_t)> field_types;
  std::vector<std::vector<double>> fields;
};

SeriesFile read_series_file(const std::filesystem::path& path, int frame) {
  SeriesFile f;
  int fn = 0;
  EXPECT_EQ(cg_open(path.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  char name[33];
  int n = 0;
  EXPECT_EQ(cg_biter_read(fn, 1, name, &n), CG_OK);
  f.steps.resize(static_cast<std::size_t>(n));
  EXPECT_EQ(cg_goto(fn, 1, "BaseIterativeData_t", 1, "end"), CG_OK);
  int n_arrays = 0;
  cg_narrays(&n_arrays);
  for (int a = 1; a <= n_arrays; ++a) {
    CGNS_ENUMT(DataType_t) type;
    int dim = 0;
    cgsize_t len = 0;
    cg_array_info(a, name, &type, &dim, &len);
    if (std::string(name) == "IterationValues") cg_array_read_as(a, CGNS_ENUMV(Integer), f.steps.data());
  }
  cg_ngrids(fn, 1, 1, &f.grids);
  cgsize_t size[3];
  cg_zone_read(fn, 1, 1, name, size);
  int n_sols = 0, sol = 0;
  cg_nsols(fn, 1, 1, &n_sols);
  char wanted[33];
  std::snprintf(wanted, sizeof wanted, "FlowSolution_%06d", frame);
  for (int i = 1; i <= n_sols; ++i) {
    CGNS_ENUMT(GridLocation_t) loc;
    cg_sol_info(fn, 1, 1, i, name, &loc);
    if (std::string(name) == wanted) sol = i;
  }
  EXPECT_GT(sol, 0) << wanted;
  int n_fields = 0;
  if (sol > 0) cg_nfields(fn, 1, 1, sol, &n_fields);
  for (int k = 1; k <= n_fields; ++k) {
    CGNS_ENUMT(DataType_t) type;
    cg_field_info(fn, 1, 1, sol, k, &type, name);
    std::vector<double> v(static_cast<std::size_t>(size[1]));
    const cgsize_t one = 1;
    cg_field_read(fn, 1, 1, sol, name, CGNS_ENUMV(RealDouble), &one, &size[1], v.data());
    f.field_names.emplace_back(name);
    f.field_types.push_back(type);
    f.fields.push_back(std::move(v));
  }
  cg_close(fn);
  return f;
}

// A rotating-frame solution is one field (steady in the body frame): its series is one
// frame, at step 0 on the mesh's own coordinates (the roll starts at φ = 0), in single
// precision by default: each value the float nearest the state's. A time-spectral series
// holds the instances, in the precision the case asks for.
TEST(MotionRun, ARotatingFrameWritesOneFrameAndATimeSpectralRunItsInstances) {
  const auto um = test::cylinder_annulus(12, 6, 12, 3.0, 2.5, 1.2, 0.08);
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(1.5, 0, 0);
  const std::filesystem::path dir = std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_run_fast_frames";
  std::filesystem::remove_all(dir);
  {
    const MotionConfig cfg = parse("[motion]\ntype = \"constant_roll_rate\"\nrate = 0.2\nroll_angle_deg = 30\n");
    ASSERT_EQ(cfg.method, implicit::Method::rotating_frame);
    Residual residual(mesh, fs, solver::Scheme{});
    State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    RunOutputs out;
    out.forces_csv = dir / "rf" / "forces.csv";
    out.solution_cgns = dir / "rf" / "solution.cgns";
    out.mesh = &um;
    out.field_precision = cfg.field_precision;
    RunSettings s;
    s.method = cfg.method;
    s.frames = cfg.frames;
    s.max_iterations = 5;
    run_motion(cfg.motion(fs.mach), residual, u, ref, s, out);
    const SeriesFile f = read_series_file(out.solution_cgns, 0);
    EXPECT_EQ(f.steps, std::vector<int>{0});
    EXPECT_EQ(f.grids, 1);  // the mesh's own coordinates only
    ASSERT_EQ(f.field_names.size(), 6u);  // Density, VelocityX/Y/Z, Pressure, Mach
    for (auto type : f.field_types) EXPECT_EQ(type, CGNS_ENUMV(RealSingle));
    ASSERT_EQ(f.field_names[0], "Density");
    // The density does not change when the field is turned to another attitude: u (at the
    // last attitude) holds the frame's densities, in the solver's cell order.
    std::size_t off = 0;
    for (solver::index_t c = 0; c < mesh.n_cells; ++c)
      off += f.fields[0][static_cast<std::size_t>(mesh.cell_from_mesh[static_cast<std::size_t>(c)])] !=
             static_cast<double>(static_cast<float>(u.rho[static_cast<std::size_t>(c)]));
    EXPECT_EQ(off, 0u);
    // forces.csv still has a row per degree of the roll.
    std::ifstream in(out.forces_csv);
    long lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    EXPECT_EQ(lines, 1 + 31);
  }
  {
    const MotionConfig cfg = parse("[motion]\ntype = \"harmonic_pitch\"\nfield_precision = \"double\"\n"
                                   "[motion.time_spectral]\ninstances = 3\nmax_iterations = 3\n");
    ASSERT_EQ(cfg.method, implicit::Method::time_spectral);
    Residual residual(mesh, fs, solver::Scheme{});
    State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    RunOutputs out;
    out.solution_cgns = dir / "ts" / "solution.cgns";
    out.mesh = &um;
    out.field_precision = cfg.field_precision;
    RunSettings s;
    s.method = cfg.method;
    s.frames = cfg.frames;
    s.instances = cfg.instances;
    s.max_iterations = cfg.max_iterations;
    run_motion(cfg.motion(fs.mach), residual, u, ref, s, out);
    const SeriesFile f = read_series_file(out.solution_cgns, 2);
    EXPECT_EQ(f.steps, (std::vector<int>{0, 1, 2}));  // the instances
    EXPECT_EQ(f.grids, 3);  // instance 0 at α = 0 on the mesh's coordinates, 1 and 2 moved
    ASSERT_FALSE(f.field_types.empty());
    for (auto type : f.field_types) EXPECT_EQ(type, CGNS_ENUMV(RealDouble));
  }
}

}  // namespace
}  // namespace dynstab::motion
