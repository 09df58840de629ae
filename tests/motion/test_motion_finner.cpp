// The motion tests on the mesher's level-0 Basic Finner (CH-topology hexes with
// prisms on the axis), short runs: GCL under pitch + roll, no rolling moment on the body of
// revolution without fins, the CG transfer of the finned body's loads, and the wall base of
// the solution series (Cp per frame, moving with the body).
#include <gtest/gtest.h>

#include <cgnslib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/motion_run.hpp"
#include "run_command.hpp"

namespace dynstab::motion {
namespace {

using solver::FreeStream;
using solver::State;
constexpr double deg = std::numbers::pi / 180.0;

mesh::UnstructuredMesh level0(int fin_count) {
  geometry::GeometryConfig g;
  g.fin_count = fin_count;
  mesher::MeshConfig mc;
  mc.level = 0;
  return mesher::build_mesh(g, mc).mesh;
}

double max_deviation(const State& u, const State& ref) {
  double d = 0;
  for (int v = 0; v < State::n_vars; ++v)
    for (std::size_t i = 0; i < u.rho.size(); ++i) d = std::max(d, std::abs((*u.vars()[v])[i] - (*ref.vars()[v])[i]));
  return d;
}

MotionConfig harmonic_with_roll() {
  MotionConfig cfg;
  HarmonicPitchConfig h;
  h.alpha0_deg = 3;
  h.amplitude_deg = 10;
  h.reduced_frequency = 2.0;  // fast, so that 200 small steps see a sizeable rotation
  h.roll_rate = 0.5;
  cfg.params = h;
  return cfg;
}

TEST(MotionBasicFinner, FreeStreamStaysUniformOnTheLevel0MeshPitchingAndRolling) {
  const auto um = level0(4);
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const Motion motion = harmonic_with_roll().motion(fs.mach);
  // The walls become far-field faces (a uniform flow through the body is then exact); every
  // face of the mesh moves with the body.
  std::vector<solver::BoundaryCondition> bc(mesh.patches.size(), solver::BoundaryCondition::farfield);
  solver::Residual residual(mesh, fs, solver::Scheme{}, bc);
  const State u_ref = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  State u = u_ref;
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(5.5, 0, 0);
  RunSettings s;
  s.max_steps = 200;
  double max_angle = 0;
  run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) {
    max_angle = std::max({max_angle, std::abs(r.attitude->alpha - 3 * deg), std::abs(r.attitude->phi)});
  });
  std::printf("  level 0, %d cells: max |U - U_inf| after 200 steps %.3g (turned %.1f deg)\n", mesh.n_cells,
              max_deviation(u, u_ref), max_angle / deg);
  EXPECT_GT(max_angle, 1 * deg);  // Δt is bounded by the far-field grid speed (ω × 90 D)
  EXPECT_LT(max_deviation(u, u_ref), 1e-12);
}

TEST(MotionBasicFinner, BodyOfRevolutionWithoutFinsRollingAtZeroIncidenceFeelsNoRollingMoment) {
  const auto um = level0(0);
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  MotionConfig cfg;
  cfg.params = ConstantRollRateConfig{0.0, 360.0, 0.0, {0.05}};
  const Motion motion = cfg.motion(fs.mach);
  solver::Residual residual(mesh, fs, solver::Scheme{});
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(5.5, 0, 0);
  RunSettings s;
  s.time_scheme = solver::TimeScheme::ssp_rk2;
  s.max_steps = 50;
  double max_cl = 0, ca = 0;
  run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) {
    max_cl = std::max(max_cl, std::abs(r.loads->total.coefficients[3]));
    ca = r.loads->total.coefficients[0];
  });
  std::printf("  level 0 without fins: max |Cl| %.3g over 50 steps, CA %.3f\n", max_cl, ca);
  EXPECT_GT(ca, 0.1);  // the nose shock is there
  EXPECT_LT(max_cl, 1e-10);
}

TEST(MotionBasicFinner, RollingAtIncidenceAboutTwoCgStationsGivesLoadsRelatedByTheMomentTransfer) {
  const auto um = level0(4);
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  MotionConfig cfg;
  cfg.params = ConstantRollRateConfig{5.0, 30.0, 0.0, {0.05}};
  const Motion motion = cfg.motion(fs.mach);
  const double xa = 5.5, xb = 6.1;
  std::vector<solver::Loads> la, lb;
  for (double x : {xa, xb}) {
    solver::Residual residual(mesh, fs, solver::Scheme{});
    State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    solver::LoadReference ref;
    ref.cg_body = Eigen::Vector3d(x, 0, 0);
    RunSettings s;
    s.max_steps = 30;
    run_motion(motion, residual, u, ref, s, {}, [&](const StepRecord& r) { (x == xa ? la : lb).push_back(*r.loads); });
  }
  ASSERT_EQ(la.size(), lb.size());
  double worst = 0, max_cn = 0;
  for (std::size_t k = 0; k < la.size(); ++k) {
    for (std::size_t p = 0; p <= la[k].patches.size(); ++p) {  // every patch and the total
      const auto& a = p < la[k].patches.size() ? la[k].patches[p] : la[k].total;
      const auto& b = p < lb[k].patches.size() ? lb[k].patches[p] : lb[k].total;
      const Eigen::Vector3d m = a.moment + Eigen::Vector3d(xa - xb, 0, 0).cross(a.force);
      worst = std::max(worst, (b.moment - m).norm() + (b.force - a.force).norm());
      EXPECT_NEAR(b.coefficients[4], a.coefficients[4] + (xb - xa) * a.coefficients[2], 1e-11) << a.family;
      EXPECT_NEAR(b.coefficients[5], a.coefficients[5] + (xb - xa) * a.coefficients[1], 1e-11) << a.family;
      EXPECT_NEAR(b.coefficients[3], a.coefficients[3], 1e-11) << a.family;
    }
    max_cn = std::max(max_cn, std::abs(la[k].total.coefficients[2]));
  }
  std::printf("  largest transfer residual |M_b - M_a - (r_a - r_b) x F| %.3g, max |CN| %.3g\n", worst, max_cn);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(max_cn, 1e-2);
}

// The series' wall base, read with the CGNS API: each element's nodes (as mesh nodes, found
// by their coordinates), the element types, and the frames' CoefPressure.
struct WallBase {
  std::vector<std::set<mesh::index_t>> element_nodes;
  int tri_elements = 0;
  std::vector<std::vector<double>> cp;  // per frame, per element
};

WallBase read_wall_base(const std::filesystem::path& file, const mesh::UnstructuredMesh& um) {
  std::map<std::array<double, 3>, mesh::index_t> node_at;
  for (mesh::index_t n = 0; n < um.n_nodes(); ++n) node_at[{um.x[n], um.y[n], um.z[n]}] = n;
  WallBase w;
  int fn = 0, n_bases = 0;
  EXPECT_EQ(cg_open(file.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  cg_nbases(fn, &n_bases);
  EXPECT_EQ(n_bases, 2);
  char name[33];
  int cell_dim = 0, phys_dim = 0;
  cg_base_read(fn, 2, name, &cell_dim, &phys_dim);
  EXPECT_STREQ(name, solver::wall_base_name);
  EXPECT_EQ(cell_dim, 2);
  cgsize_t size[3];
  cg_zone_read(fn, 2, 1, name, size);
  std::array<std::vector<double>, 3> xyz;
  const char* axes[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int d = 0; d < 3; ++d) {
    xyz[d].resize(static_cast<std::size_t>(size[0]));
    cgsize_t one = 1;
    EXPECT_EQ(cg_coord_read(fn, 2, 1, axes[d], CGNS_ENUMV(RealDouble), &one, &size[0], xyz[d].data()), CG_OK);
  }
  int n_sections = 0;
  cg_nsections(fn, 2, 1, &n_sections);
  for (int s = 1; s <= n_sections; ++s) {
    CGNS_ENUMT(ElementType_t) type;
    cgsize_t first = 0, last = 0;
    int n_boundary = 0, parents = 0;
    cg_section_read(fn, 2, 1, s, name, &type, &first, &last, &n_boundary, &parents);
    const int per = type == CGNS_ENUMV(QUAD_4) ? 4 : 3;
    std::vector<cgsize_t> conn(static_cast<std::size_t>((last - first + 1) * per));
    cg_elements_read(fn, 2, 1, s, conn.data(), nullptr);
    for (std::size_t e = 0; e < conn.size(); e += per) {
      std::set<mesh::index_t> nodes;
      for (int j = 0; j < per; ++j) {
        const auto i = static_cast<std::size_t>(conn[e + static_cast<std::size_t>(j)] - 1);
        nodes.insert(node_at.at({xyz[0][i], xyz[1][i], xyz[2][i]}));
      }
      w.element_nodes.push_back(nodes);
      w.tri_elements += per == 3;
    }
  }
  int n_sols = 0;
  cg_nsols(fn, 2, 1, &n_sols);
  for (int k = 1; k <= n_sols; ++k) {
    std::vector<double> v(static_cast<std::size_t>(size[1]));
    cgsize_t one = 1;
    EXPECT_EQ(cg_field_read(fn, 2, 1, k, solver::pressure_coefficient_name, CGNS_ENUMV(RealDouble), &one, &size[1],
                            v.data()),
              CG_OK);
    w.cp.push_back(v);
  }
  cg_close(fn);
  return w;
}

// The series of a motion run has a wall base that VTK's reader plays back with the body:
// per frame the wall nodes where the body is and their Cp; at frame 0 the Cp of each wall
// face is wall_pressure_coefficient of the start state (as a float: frames are single
// precision), the faces matched by their nodes (quads and the nose and base triangles).
// The series passes `cgnscheck -w3` and its ReferenceState is the SI free stream in
// inertial axes.
TEST(MotionBasicFinner, TheSeriesWallBaseHoldsCpOfEachFrameAndMovesWithTheBody) {
  const auto um = level0(4);
  const solver::FvMesh fv = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  MotionConfig cfg;
  cfg.params = ConstantRollRateConfig{2.0, 1.0, 0.0, {0.5}};
  const Motion motion = cfg.motion(fs.mach);
  solver::Residual residual(fv, fs, solver::Scheme{});
  // A start state whose wall pressure differs from face to face.
  State u(fv.n_cells);
  for (solver::index_t c = 0; c < fv.n_cells; ++c) {
    const auto i = static_cast<std::size_t>(c);
    const double p = (1.0 + 0.2 * std::sin(0.7 * fv.cx[i]) + 0.1 * std::tanh(fv.cz[i] - 0.3 * fv.cy[i])) / 1.4;
    u.set(c, solver::Primitive{1.0, fs.mach, 0.0, 0.0, p}, fs.gas);
  }
  const std::vector<double> cp0 = solver::wall_pressure_coefficient(fv, u, fs);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(5.5, 0, 0);
  const std::filesystem::path dir = std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_finner_wall";
  std::filesystem::remove_all(dir);
  RunOutputs out;
  out.solution_cgns = dir / "solution.cgns";
  out.mesh = &um;
  const solver::Dimensional dim{101325.0, 288.15, 1.4, 287.05, 0.03};
  out.dimensional = dim;
  RunSettings s;
  s.frames = 2;
  std::map<long, Eigen::Matrix3d> attitude;  // R at each step
  std::map<long, double> time;
  const RunStats stats = run_motion(motion, residual, u, ref, s, out, [&](const StepRecord& r) {
    attitude[r.step] = r.attitude->R;
    time[r.step] = r.time;
  });
  ASSERT_GT(stats.steps, 4);

  // Frame 0: Cp of the start state, face by face.
  const WallBase w = read_wall_base(out.solution_cgns, um);
  ASSERT_EQ(w.element_nodes.size(), cp0.size());
  EXPECT_GT(w.tri_elements, 0);  // the nose and base triangles come after each patch's quads
  std::map<std::set<mesh::index_t>, std::size_t> wall_face;  // nodes → index in cp0's order
  for (const mesh::Patch& p : um.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (mesh::index_t k = 0; k < p.n_faces(); ++k) {
      const std::set<mesh::index_t> nodes(p.face_nodes.begin() + p.face_offsets[k],
                                          p.face_nodes.begin() + p.face_offsets[k + 1]);
      wall_face.emplace(nodes, wall_face.size());
    }
  }
  ASSERT_EQ(wall_face.size(), cp0.size());
  const long stride = std::max(1L, stats.steps_planned / s.frames);  // frames at step 0, every stride, the last
  const std::size_t n_frames = static_cast<std::size_t>(stats.steps / stride + 1 + (stats.steps % stride ? 1 : 0));
  ASSERT_EQ(w.cp.size(), n_frames);
  std::size_t off = 0;
  double cp_min = 1e300, cp_max = -1e300;
  for (std::size_t e = 0; e < w.element_nodes.size(); ++e) {
    const double expected = cp0[wall_face.at(w.element_nodes[e])];
    off += w.cp[0][e] != static_cast<double>(static_cast<float>(expected));
    cp_min = std::min(cp_min, expected), cp_max = std::max(cp_max, expected);
  }
  EXPECT_EQ(off, 0u);
  EXPECT_GT(cp_max - cp_min, 0.1);  // the test state's Cp varies over the wall
  EXPECT_NE(w.cp.back(), w.cp[0]);  // and the flow has moved by the last frame

  // VTK's reader plays the wall back where the body was at each frame.
  int status = 0;
  const std::string vtk = dynstab::test::run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) +
                                        "/tests/motion/read_series.py " + out.solution_cgns.string() + " " +
                                        solver::wall_base_name,
                                    status);
  ASSERT_EQ(status, 0) << vtk;
  std::istringstream in(vtk);
  std::string word;
  int steps = 0;
  in >> word >> steps;
  ASSERT_EQ(steps, static_cast<int>(n_frames)) << vtk;
  for (int k = 0; k < steps; ++k) {
    double t = 0, mean = 0;
    long cells = 0;
    std::array<double, 6> bounds{};
    in >> word >> t >> word >> cells >> word;
    for (double& b : bounds) in >> b;
    in >> word >> word >> mean;  // field CoefPressure <mean>
    EXPECT_EQ(cells, static_cast<long>(cp0.size()));
    long step = -1;
    for (const auto& [n, tn] : time)
      if (std::abs(tn - t) <= 1e-12) step = n;
    ASSERT_GE(step, 0) << "no step at t = " << t;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& [nodes, face] : wall_face)
      for (const mesh::index_t n : nodes) {
        const Eigen::Vector3d r(um.x[n], um.y[n], um.z[n]);
        const Eigen::Vector3d m = ref.cg_body + attitude.at(step) * (r - ref.cg_body);
        lo = lo.cwiseMin(m), hi = hi.cwiseMax(m);
      }
    for (int d = 0; d < 3; ++d) {  // single precision: |x| < 11, half a float ulp < 1e-6
      EXPECT_NEAR(bounds[2 * d], lo[d], 2e-6) << "frame " << k;
      EXPECT_NEAR(bounds[2 * d + 1], hi[d], 2e-6) << "frame " << k;
    }
    double file_mean = 0;
    for (double v : w.cp[static_cast<std::size_t>(k)]) file_mean += v;
    EXPECT_NEAR(mean, file_mean / static_cast<double>(cp0.size()), 1e-9) << "frame " << k;
  }

  const auto check = dynstab::test::cgnscheck_strict(out.solution_cgns.string());
  EXPECT_TRUE(check.clean) << check.output;
  EXPECT_NE(check.output.find("checking reference state"), std::string::npos) << check.output;

  int fn = 0;
  ASSERT_EQ(cg_open(out.solution_cgns.c_str(), CG_MODE_READ, &fn), CG_OK);
  ASSERT_EQ(cg_gopath(fn, "/dynstab/ReferenceState"), CG_OK);
  int n_arrays = 0;
  cg_narrays(&n_arrays);
  std::map<std::string, double> state;
  for (int a = 1; a <= n_arrays; ++a) {
    char name[33];
    CGNS_ENUMT(DataType_t) type;
    int dimension = 0;
    cgsize_t len = 0;
    cg_array_info(a, name, &type, &dimension, &len);
    cg_array_read_as(a, CGNS_ENUMV(RealDouble), &state[name]);
  }
  cg_close(fn);
  const double c = std::sqrt(1.4 * 287.05 * 288.15);  // c∞, m/s
  EXPECT_EQ(state.at("Mach"), fs.mach);
  EXPECT_NEAR(state.at("VelocityX"), fs.mach * c, 1e-9);  // inertial axes, as the frames' velocity
  EXPECT_EQ(state.at("VelocityZ"), 0.0);
  EXPECT_NEAR(state.at("Pressure"), 101325.0, 1e-8);
  EXPECT_NEAR(state.at("LengthReference"), 0.03, 1e-15);
}

// Below Mach 1.2 the LU-SGS iterations leave CA and, at α = 0, the side loads moving by
// ~1e-5 long after Cl has settled (docs/performance.md "Subsonic convergence"); the rotating
// frame's criterion watches Cl, what Clp is made of (Eq. 3.17). At M 0.95 from the solver
// stage's steady criteria it converges in 208 iterations (348 watching all six), Cl within
// 2e-5 of the all-six run's −0.594708.
TEST(MotionBasicFinner, ASubsonicRotatingFrameRollConvergesOnItsRollingMoment) {
  const auto um = level0(4);
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{0.95, solver::Gas{1.4}};
  solver::Residual residual(mesh, fs, solver::Scheme{});
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(5.5, 0, 0);
  implicit::SteadySettings steady;  // the solver stage's implicit defaults
  steady.residual_drop = 1e-3;
  steady.loads_tolerance = 1e-4;
  steady.loads_window = 20;
  ASSERT_TRUE(implicit::solve_steady(residual, u, solver::RigidFrame::attitude(0, 0, ref.cg_body), ref, steady).converged);
  MotionConfig cfg;
  cfg.params = ConstantRollRateConfig{0.0, 90.0, 0.0, {0.02}};
  RunSettings s;
  s.method = implicit::Method::rotating_frame;
  double cl = 0;
  const RunStats stats = run_motion(cfg.motion(fs.mach), residual, u, ref, s, {}, {},
                                    [&](const IterationRecord& r) { cl = r.coefficients[3]; });
  std::printf("  level 0, M 0.95, p* 0.02: rotating frame %s after %ld iterations, Cl %.7f\n",
              stats.converged ? "converged" : "NOT converged", stats.steps, cl);
  EXPECT_TRUE(stats.converged);
  EXPECT_LE(stats.steps, 260);
  EXPECT_NEAR(cl, -0.594708, 2e-5);
}

}  // namespace
}  // namespace dynstab::motion
