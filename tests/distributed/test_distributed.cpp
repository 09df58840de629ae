// One solve over several MPI processes (dynstab/distributed/distributed.hpp), run by ctest
// under `mpirun -n 1, 2, 3`. First: on the level-0 Basic Finner at M 1.89, α 5°, 50 explicit SSP-RK2
// steps from the free stream (a developing flow, shocks and limiter active) give every
// process's own cells the state of the serial run and the loads summed over the processes
// those of the serial run, both to 1e-12 relative (the order of each cell's face sums and
// of the load sums differs: round-off, not bit for bit).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <filesystem>
#include <unistd.h>

#include "dynstab/distributed/distributed.hpp"
#include "dynstab/implicit/rotating_frame.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/implicit/time_spectral.hpp"
#include "dynstab/kinematics.hpp"
#include "dynstab/motion.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/mesher.hpp"
#include "implicit/pitch_case.hpp"
#include "implicit/test_meshes.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/steady.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::distributed {
namespace {

using solver::State;

constexpr int steps = 50;

struct Case {
  solver::FreeStream fs{1.89, solver::Gas{1.4}};
  solver::LoadReference ref;
  solver::RigidFrame frame;
  Case() {
    ref.cg_body = Eigen::Vector3d(5.5, 0, 0);  // the Basic Finner's; the finned test body's is set below
    frame = solver::RigidFrame::attitude(5.0 * std::numbers::pi / 180.0, 0.0, ref.cg_body);
  }
};

mesh::UnstructuredMesh level0() {
  mesher::MeshConfig mc;
  mc.level = 0;
  return mesher::build_mesh(geometry::GeometryConfig{}, mc).mesh;
}

TEST(Distributed, ExplicitStepsGiveTheSerialStateAndLoads) {
  const Communicator comm;
  const Case c;
  const mesh::UnstructuredMesh whole = level0();

  // The serial run (on every process: the reference and the time step).
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  solver::Residual residual(fv, c.fs, solver::Scheme{});
  State u = solver::uniform_state(fv.n_cells, c.fs.inertial(), c.fs.gas), dudt(fv.n_cells);
  const solver::RhsFunction rhs = [&](const State& s, double, State& d) { residual.evaluate(s, c.frame, d); };
  residual.evaluate(u, c.frame, dudt);
  const double dt = residual.time_step(0.5);
  solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk2);
  for (int k = 0; k < steps; ++k) {
    if (k > 0) residual.evaluate(u, c.frame, dudt);
    integrator.step(u, k * dt, solver::StepSize{dt, {}}, dudt, rhs);
  }
  const solver::Loads serial = solver::integrate_loads(fv, u, c.fs, c.ref);

  // The same steps on this process's part.
  const DistributedMesh dm(whole, comm);
  EXPECT_EQ(dm.neighbours() > 0, comm.size() > 1);
  solver::Residual part_residual(dm.fv(), c.fs, solver::Scheme{});
  State up = solver::uniform_state(dm.fv().n_cells, c.fs.inertial(), c.fs.gas), dup(dm.fv().n_cells), scratch;
  const solver::RhsFunction part_rhs = [&](const State& s, double, State& d) {
    scratch = s;
    dm.exchange(scratch);
    part_residual.evaluate(scratch, c.frame, d);
    dm.zero_halo(d);
  };
  // The global step the processes agree on equals the serial one.
  part_residual.evaluate(up, c.frame, dup);
  EXPECT_NEAR(comm.min(part_residual.time_step(0.5)), dt, 1e-14 * dt);
  solver::TimeIntegrator part_integrator(solver::TimeScheme::ssp_rk2);
  for (int k = 0; k < steps; ++k) {
    dm.exchange(up);
    part_rhs(up, k * dt, dup);
    part_integrator.step(up, k * dt, solver::StepSize{dt, {}}, dup, part_rhs);
  }
  dm.exchange(up);

  std::vector<solver::index_t> fv_of_whole(static_cast<std::size_t>(fv.n_cells));
  for (solver::index_t i = 0; i < fv.n_cells; ++i)
    fv_of_whole[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(i)])] = i;
  double worst = 0.0, scale = 0.0;
  for (solver::index_t i = 0; i < dm.fv().n_cells; ++i) {  // own and halo cells alike, after the exchange
    const std::size_t g = static_cast<std::size_t>(fv_of_whole[static_cast<std::size_t>(dm.whole_cell(i))]);
    for (int v = 0; v < State::n_vars; ++v) {
      const double a = (*up.vars()[v])[static_cast<std::size_t>(i)], b = (*u.vars()[v])[g];
      worst = std::max(worst, std::abs(a - b));
      scale = std::max(scale, std::abs(b));
    }
  }
  EXPECT_LT(worst, 1e-12 * scale) << "rank " << comm.rank() << " of " << comm.size();
  const double worst_all = -comm.min(-worst);
  if (comm.rank() == 0)
    std::printf("%d processes, %zu cells: largest state difference from serial %.2e (of %.3g) after %d steps\n",
                comm.size(), static_cast<std::size_t>(fv.n_cells), worst_all, scale, steps);

  const solver::Loads parallel = dm.integrate_loads(up, c.fs, c.ref);
  ASSERT_EQ(parallel.patches.size(), serial.patches.size());
  // Relative to the largest coefficient: the side loads (CY, Cn) are zero by symmetry, to
  // the round-off of their sums.
  double largest = 0.0;
  for (double x : serial.total.coefficients) largest = std::max(largest, std::abs(x));
  for (std::size_t q = 0; q < 6; ++q) {
    const double s = serial.total.coefficients[q], p = parallel.total.coefficients[q];
    EXPECT_LT(std::abs(p - s), 1e-12 * largest) << "coefficient " << q << ": " << p << " against " << s;
  }
  EXPECT_GT(std::abs(serial.total.coefficients[2]), 0.1);  // CN at 5°: a load that is there
  if (comm.rank() == 0)
    std::printf("  CA %.15f against %.15f, CN %.15f against %.15f, Cm %.15f against %.15f\n",
                parallel.total.coefficients[0], serial.total.coefficients[0], parallel.total.coefficients[2],
                serial.total.coefficients[2], parallel.total.coefficients[4], serial.total.coefficients[4]);
  // Every process has the same loads (summed in rank order).
  double cn = parallel.total.coefficients[2], cn_min = cn, cn_max = cn;
  MPI_Allreduce(&cn, &cn_min, 1, MPI_DOUBLE, MPI_MIN, comm.comm());
  MPI_Allreduce(&cn, &cn_max, 1, MPI_DOUBLE, MPI_MAX, comm.comm());
  EXPECT_EQ(cn_min, cn_max);
}

// The geometric conservation law on every process's cells: a uniform flow through a warped
// box (far field all round) that pitches, rolls and translates, 40 explicit SSP-RK2 steps
// with the rigid motion applied on each process's part, stays uniform to round-off on the
// own cells of every process (the face sums of φ_s close on each cell, Eq. 2.19).
TEST(Distributed, AUniformFlowStaysUniformOnEveryProcessOfAMovingMesh) {
  const Communicator comm;
  const solver::FreeStream fs{1.89, solver::Gas{1.4}};
  const mesh::UnstructuredMesh whole = implicit::testing::warped_box(10, 1.0, 0.25, mesh::PatchKind::farfield, "farfield");
  const DistributedMesh dm(whole, comm);
  EXPECT_EQ(dm.neighbours() > 0, comm.size() > 1);
  // α = αA sin ωt, φ = p t about an off-centre point (the dual-time tests' motion)
  const implicit::testing::PitchRoll frame_at{0.0, 5.0 * implicit::testing::deg, 2 * 0.5 * fs.mach, 2 * 0.05 * fs.mach,
                                              Eigen::Vector3d(0.3, -0.2, 0.1)};
  solver::Residual residual(dm.fv(), fs, solver::Scheme{});
  const State u_ref = solver::uniform_state(dm.fv().n_cells, fs.inertial(), fs.gas);
  State u = u_ref, dudt(dm.fv().n_cells), scratch;
  const solver::RhsFunction rhs = [&](const State& s, double t, State& d) {
    scratch = s;
    dm.exchange(scratch);
    residual.evaluate(scratch, frame_at(t), d);
    dm.zero_halo(d);
  };
  residual.evaluate(u, frame_at(0.0), dudt);
  const double dt = comm.min(residual.time_step(0.5));
  solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk2);
  double largest_rate = 0.0;
  for (int k = 0; k < 40; ++k) {
    rhs(u, k * dt, dudt);
    integrator.step(u, k * dt, solver::StepSize{dt, {}}, dudt, rhs);
    largest_rate = std::max(largest_rate, frame_at(k * dt).omega_body.norm());
  }
  double worst = 0.0;
  for (solver::index_t i = 0; i < dm.fv().n_cells; ++i) {
    if (!dm.own(i)) continue;
    for (int v = 0; v < State::n_vars; ++v)
      worst = std::max(worst, std::abs((*u.vars()[v])[static_cast<std::size_t>(i)] - (*u_ref.vars()[v])[static_cast<std::size_t>(i)]));
  }
  const double worst_all = -comm.min(-worst);
  if (comm.rank() == 0)
    std::printf("%d processes: largest departure from the uniform flow %.2e after 40 steps (rates up to %.2f)\n",
                comm.size(), worst_all, largest_rate);
  EXPECT_GT(largest_rate, 0.2);  // |ω| D/c∞: pitch 0.17 and roll 0.19 at the start
  EXPECT_LT(worst, 1e-12) << "rank " << comm.rank() << " of " << comm.size();
}

// The whole mesh's state from the parts and back: part_of gives every process its cells,
// halo included, and gather puts the own cells back on rank 0, bit for bit.
TEST(Distributed, GatherAndPartOfMoveStatesBetweenTheWholeMeshAndItsParts) {
  const Communicator comm;
  const mesh::UnstructuredMesh whole = level0();
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const DistributedMesh dm(whole, comm);
  State u(fv.n_cells);
  for (int v = 0; v < State::n_vars; ++v)
    for (solver::index_t i = 0; i < fv.n_cells; ++i)
      (*u.vars()[v])[static_cast<std::size_t>(i)] = 1.0 + v + 1e-6 * fv.cell_from_mesh[static_cast<std::size_t>(i)];
  const State part = dm.part_of(u, fv);
  ASSERT_EQ(part.size(), dm.fv().n_cells);
  const State back = dm.gather(part, fv);
  if (comm.rank() != 0) {
    EXPECT_EQ(back.size(), 0);
    return;
  }
  ASSERT_EQ(back.size(), fv.n_cells);
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*back.vars()[v], *u.vars()[v]) << v;
}

/// The small finned body of the implicit tests (CG 1.5).
mesh::UnstructuredMesh finned_body() {
  implicit::testing::BodySpec spec;
  spec.fins = true;
  return implicit::testing::body_mesh(spec);
}

/// Removes a shared_folder once every process is done with it.
void remove_shared_folder(const Communicator& comm, const std::filesystem::path& dir) {
  MPI_Barrier(comm.comm());
  if (comm.rank() == 0) std::filesystem::remove_all(dir);
}

/// A folder every process of the test sees (rank 0's name).
std::filesystem::path shared_folder(const Communicator& comm, const std::string& what) {
  long id = static_cast<long>(::getpid());
  MPI_Bcast(&id, 1, MPI_LONG, 0, comm.comm());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("dynstab_distributed_" + what + "_" + std::to_string(comm.size()) + "_" + std::to_string(id));
  if (comm.rank() == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(comm.comm());
  return dir;
}

// The solver's steady loop (solver::solve_steady, what `dynstab run` runs) with the implicit
// update, split over the processes: each sweeps its part, halo included, and takes its halo
// from the others before every evaluation (block Jacobi across processes); residual norms,
// loads and the Courant number are the processes' together. Converged tightly (loads steady
// to 1e-9 over 20 iterations), the loads are the serial loop's to 1e-6 relative, and rank 0's
// solution.cgns holds the whole mesh's state, the serial one to 1e-5 of the free stream.
// A stop request on rank 0 alone stops every process after the same iteration; the same call
// then continues from the checkpoint (the whole mesh's state, for this process count) to the
// states and loads of the split run that never stopped, bit for bit.
TEST(Distributed, TheSolverLoopSplitGivesTheSerialSolutionAndResumesBitForBit) {
  const Communicator comm;
  const Case c;
  const mesh::UnstructuredMesh whole = level0();
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const std::filesystem::path dir = shared_folder(comm, "steady");
  solver::SteadyInputs in;
  in.mesh = &whole;
  in.flow.mach = c.fs.mach;
  in.flow.alpha_deg = 5.0;
  in.solver.steady_method = solver::SteadyMethod::implicit;
  in.solver.residual_drop = 1e-8;
  in.solver.load_tolerance = 1e-9;
  in.solver.load_window = 20;
  in.solver.max_steps = 1500;
  in.solver.print_interval = 1000;
  in.cg_body = c.ref.cg_body;
  in.threads = 1;
  auto with_update = [&](solver::SteadyInputs x, const solver::FvMesh& on, const solver::Processes& processes) {
    implicit::PseudoTimeSettings pseudo;
    pseudo.processes = processes;
    x.fv = &on;
    x.processes = processes;
    x.update = implicit::steady_update(on, c.fs.gas, pseudo, {});
    x.update_name = "LU-SGS";
    return x;
  };

  // The serial loop, on every process (the reference), into a folder of its own.
  solver::SteadyInputs serial_in = with_update(in, fv, {});
  serial_in.out_dir = dir / ("serial_rank" + std::to_string(comm.rank()));
  const solver::SteadyReport serial = solver::solve_steady(serial_in, nullptr);
  ASSERT_TRUE(serial.converged);
  const State u_serial = solver::read_solution(serial_in.out_dir / solver::solution_file, fv);

  const DistributedMesh dm(whole, comm);
  const solver::Processes processes = dm.process_sums(c.fs, c.ref, &fv);
  solver::SteadyInputs split_in = with_update(in, dm.fv(), processes);
  split_in.out_dir = dir / "split";
  split_in.checkpoint_tag = "split test";
  split_in.checkpoint_interval_s = 0.0;  // only on a stop request
  if (comm.rank() == 0) std::filesystem::create_directories(split_in.out_dir);
  MPI_Barrier(comm.comm());
  const solver::SteadyReport split = solver::solve_steady(split_in, nullptr);
  EXPECT_TRUE(split.converged);
  double largest = 0.0;
  for (double x : serial.total) largest = std::max(largest, std::abs(x));
  for (std::size_t q = 0; q < 6; ++q)
    EXPECT_LT(std::abs(split.total[q] - serial.total[q]), 1e-6 * largest) << "coefficient " << q;
  MPI_Barrier(comm.comm());  // rank 0 has written the files
  const State u_split = solver::read_solution(split_in.out_dir / solver::solution_file, fv);
  const double rho_inf = c.fs.inertial().rho;
  double worst = 0.0;
  for (solver::index_t i = 0; i < fv.n_cells; ++i)
    worst = std::max(worst, std::abs(u_split.rho[static_cast<std::size_t>(i)] - u_serial.rho[static_cast<std::size_t>(i)]));
  EXPECT_LT(worst, 1e-5 * rho_inf);
  if (comm.rank() == 0)
    std::printf("solver loop: serial %ld iterations, %d processes %ld; CN %.10f against %.10f, largest density "
                "difference %.2e of the free stream's\n",
                serial.steps, comm.size(), split.steps, split.total[2], serial.total[2], worst / rho_inf);
  const std::string loads_split = comm.rank() == 0 ? read_file(split_in.out_dir / "forces.csv") : std::string();

  // Stopped on rank 0 only, after its 40th iteration: every process stops there. Each run
  // gets a fresh update (its CFL ramp starts again; a resumed one takes the checkpoint's).
  long calls = 0;
  split_in = with_update(split_in, dm.fv(), processes);
  split_in.stop_requested = [&] { return comm.rank() == 0 && ++calls == 40; };
  EXPECT_THROW(solver::solve_steady(split_in, nullptr), StoppedError);
  MPI_Barrier(comm.comm());
  ASSERT_TRUE(std::filesystem::exists(split_in.out_dir / solver::steady_checkpoint_file));
  split_in = with_update(split_in, dm.fv(), processes);
  split_in.stop_requested = {};
  const solver::SteadyReport rest = solver::solve_steady(split_in, nullptr);
  EXPECT_EQ(rest.resumed_from_step, 40);
  EXPECT_EQ(rest.steps, split.steps);
  for (std::size_t q = 0; q < 6; ++q) EXPECT_EQ(rest.total[q], split.total[q]) << "coefficient " << q;  // bitwise
  MPI_Barrier(comm.comm());
  const State u_rest = solver::read_solution(split_in.out_dir / solver::solution_file, fv);
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*u_rest.vars()[v], *u_split.vars()[v]) << v;  // bitwise
  if (comm.rank() == 0) {
    EXPECT_EQ(read_file(split_in.out_dir / "forces.csv"), loads_split);
  }
  remove_shared_folder(comm, dir);
}

// Newton–Krylov in the solver's steady loop split over the processes: GMRES's inner products
// and norms over every process's own cells (summed in rank order), the perturbed state's halo
// from its owners, LU-SGS on each part as the block-Jacobi preconditioner. On the small
// finned body of the implicit tests at M 1.89, α 5°, switched on after a residual drop of
// 1e-6 by LU-SGS (limiter frozen) and converged tightly (loads steady to 1e-10 over 10 iterations), the
// loads are the serial loop's to 1e-6 relative.
TEST(Distributed, NewtonKrylovSplitGivesTheSerialLoads) {
  const Communicator comm;
  if (comm.size() == 1) GTEST_SKIP() << "one process: the serial solver itself";
  Case c;
  const mesh::UnstructuredMesh whole = finned_body();
  c.ref.cg_body = Eigen::Vector3d(1.5, 0, 0);  // the finned body's
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const DistributedMesh dm(whole, comm);
  const std::filesystem::path dir = shared_folder(comm, "newton_krylov");
  solver::SteadyInputs in;
  in.mesh = &whole;
  in.flow.mach = c.fs.mach;
  in.flow.alpha_deg = 5.0;
  in.solver.steady_method = solver::SteadyMethod::implicit;
  in.solver.residual_drop = 1e-10;
  in.solver.load_tolerance = 1e-10;
  in.solver.load_window = 10;
  in.solver.max_steps = 1000;
  in.solver.print_interval = 1000;
  in.cg_body = c.ref.cg_body;
  in.threads = 1;
  implicit::NewtonKrylovSwitch nk;
  nk.settings.vectors = 10;
  // Switched on once LU-SGS has brought the density residual down by 1e-6: the limiter is
  // frozen at that state, so the converged loads of the frozen problem differ by what the
  // serial and split states differ there (switched at iteration 30, by 1e-5).
  nk.drop = 1e-6;
  nk.after = 1000;
  auto run = [&](const solver::FvMesh& on, const solver::Processes& processes, const std::string& folder) {
    implicit::PseudoTimeSettings pseudo;
    pseudo.processes = processes;
    solver::SteadyInputs x = in;
    x.fv = &on;
    x.processes = processes;
    x.update = implicit::steady_update(on, c.fs.gas, pseudo, nk);
    x.update_name = "Newton-Krylov";
    x.out_dir = dir / folder;
    return solver::solve_steady(x, nullptr);
  };
  const solver::SteadyReport serial = run(fv, {}, "serial_rank" + std::to_string(comm.rank()));
  const solver::SteadyReport split = run(dm.fv(), dm.process_sums(c.fs, c.ref, &fv), "split");
  ASSERT_TRUE(serial.converged);
  EXPECT_TRUE(split.converged);
  double largest = 0.0;
  for (double x : serial.total) largest = std::max(largest, std::abs(x));
  for (std::size_t q = 0; q < 6; ++q)
    EXPECT_LT(std::abs(split.total[q] - serial.total[q]), 1e-6 * largest) << "coefficient " << q;
  if (comm.rank() == 0)
    std::printf("Newton-Krylov: serial %ld iterations, %d processes %ld; CN %.10f against %.10f\n", serial.steps,
                comm.size(), split.steps, split.total[2], serial.total[2]);
  remove_shared_folder(comm, dir);
}

// The motion runs of the pipeline (motion::run_motion) split over the processes, on the
// level-0 Basic Finner at M 1.89 from α 5° in the free stream (a developing flow, shocks and
// limiter active): 50 explicit SSP-RK2 steps of a harmonic pitch with roll give the serial
// loads at every step to 1e-12 of the largest coefficient (the sums' order: round-off); 3
// dual-time steps of a roll (BDF2, inner iterations to their loads tolerance 1e-6 between
// iterations, block Jacobi across processes) give them to 1e-5. Rank 0 writes forces.csv.
TEST(Distributed, ExplicitAndDualTimeMotionRunsGiveTheSerialLoads) {
  const Communicator comm;
  const Case c;
  const mesh::UnstructuredMesh whole = level0();
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const DistributedMesh dm(whole, comm);
  const std::filesystem::path dir = shared_folder(comm, "motion");
  motion::MotionConfig pitch;
  motion::HarmonicPitchConfig h;
  h.alpha0_deg = 5.0;
  h.amplitude_deg = 2.0;
  h.reduced_frequency = 0.5;
  h.roll_rate = 0.05;
  pitch.params = h;
  motion::MotionConfig roll;
  roll.name = "roll";
  roll.params = motion::ConstantRollRateConfig{5.0, 3.0, 0.0, {0.02}};
  struct Run {
    const char* what;
    motion::MotionConfig config;
    implicit::Method method;
    double tolerance;
  };
  for (const Run& run : {Run{"explicit", pitch, implicit::Method::explicit_time, 1e-12},
                         Run{"dual time", roll, implicit::Method::dual_time, 1e-5}}) {
    const motion::Motion m = run.config.motion(c.fs.mach);
    motion::RunSettings s;
    s.method = run.method;
    s.time_scheme = solver::TimeScheme::ssp_rk2;
    s.cfl = 0.5;
    s.max_steps = 50;
    s.steps_per_degree = 1.0;
    auto loads_of = [&](const solver::FvMesh& on, const solver::Processes& processes, std::vector<solver::Coefficients>& rows) {
      solver::Residual residual(on, c.fs, solver::Scheme{});
      State u = solver::uniform_state(on.n_cells, c.fs.inertial(), c.fs.gas);
      motion::RunSettings sp = s;
      sp.processes = processes;
      motion::RunOutputs out;
      if (processes) out.forces_csv = dir / (std::string(run.what) + "_forces.csv");
      return motion::run_motion(m, residual, u, c.ref, sp, out,
                                [&](const motion::StepRecord& r) { rows.push_back(r.loads->total.coefficients); });
    };
    std::vector<solver::Coefficients> serial, split;
    const motion::RunStats serial_stats = loads_of(fv, {}, serial);
    const motion::RunStats split_stats = loads_of(dm.fv(), dm.process_sums(c.fs, c.ref, &fv), split);
    EXPECT_EQ(split_stats.dt, serial_stats.dt) << run.what;  // the same Δt for the whole mesh
    ASSERT_EQ(split.size(), serial.size()) << run.what;
    ASSERT_GT(serial.size(), 3u);
    double largest = 0.0, worst = 0.0;
    for (const auto& row : serial)
      for (double x : row) largest = std::max(largest, std::abs(x));
    // A dual-time roll's inner iterations converge Cl, its derivative's moment (to 1e-6 between
    // iterations); the other loads are compared to 10× its tolerance.
    double worst_other = 0.0;
    for (std::size_t k = 0; k < serial.size(); ++k)
      for (std::size_t q = 0; q < 6; ++q) {
        const bool converged_load = run.method != implicit::Method::dual_time || q == 3;
        double& w = converged_load ? worst : worst_other;
        w = std::max(w, std::abs(split[k][q] - serial[k][q]));
      }
    EXPECT_LT(worst, run.tolerance * largest) << run.what;
    EXPECT_LT(worst_other, 10 * run.tolerance * largest) << run.what;
    MPI_Barrier(comm.comm());
    if (comm.rank() == 0) {
      EXPECT_TRUE(std::filesystem::exists(dir / (std::string(run.what) + "_forces.csv"))) << run.what;
      std::printf("%s motion run: %zu rows, largest load difference from serial %.2e of %.3g (other loads %.2e)\n",
                  run.what, serial.size(), worst, largest, worst_other);
    }
  }
  remove_shared_folder(comm, dir);
}

// A time-spectral run split over the processes (motion::run_motion, as the pipeline runs it),
// stopped on rank 0 alone after its 20th pseudo-time iteration: every process stops there
// and rank 0 saves the checkpoint (the whole mesh's instances); the same run then continues
// from it to the forces.csv of the split run that never stopped, byte for byte.
TEST(Distributed, ASplitTimeSpectralRunResumesFromItsCheckpointBitForBit) {
  const Communicator comm;
  if (comm.size() == 1) GTEST_SKIP() << "one process: tested in tests/motion";
  Case c;
  const mesh::UnstructuredMesh whole = finned_body();
  c.ref.cg_body = Eigen::Vector3d(1.5, 0, 0);  // the finned body's
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const DistributedMesh dm(whole, comm);
  const std::filesystem::path dir = shared_folder(comm, "resume");
  motion::MotionConfig pitch;
  pitch.params = motion::HarmonicPitchConfig{};
  const motion::Motion m = pitch.motion(c.fs.mach);
  auto run = [&](const std::string& name, const std::function<bool()>& stop) {
    solver::Residual residual(dm.fv(), c.fs, solver::Scheme{});
    State u = solver::uniform_state(dm.fv().n_cells, c.fs.inertial(), c.fs.gas);
    motion::RunSettings s;
    s.method = implicit::Method::time_spectral;
    s.max_iterations = 60;
    s.checkpoint_interval_s = 1e9;  // only on a stop request
    s.stop_requested = stop;
    s.processes = dm.process_sums(c.fs, c.ref, &fv);
    motion::RunOutputs out;
    out.forces_csv = dir / name / "forces.csv";
    out.checkpoint = dir / name / "checkpoint.bin";
    out.checkpoint_tag = "split resume test";
    if (comm.rank() == 0) std::filesystem::create_directories(dir / name);
    MPI_Barrier(comm.comm());
    return motion::run_motion(m, residual, u, c.ref, s, out);
  };
  const motion::RunStats whole_run = run("whole", {});
  int calls = 0;
  EXPECT_THROW(run("stopped", [&] { return comm.rank() == 0 && ++calls == 20; }), StoppedError);
  MPI_Barrier(comm.comm());
  EXPECT_TRUE(std::filesystem::exists(dir / "stopped" / "checkpoint.bin"));
  const motion::RunStats rest = run("stopped", {});
  EXPECT_EQ(rest.resumed_from_step, 20);
  EXPECT_EQ(rest.steps, whole_run.steps);
  MPI_Barrier(comm.comm());
  if (comm.rank() == 0) {
    EXPECT_EQ(read_file(dir / "stopped" / "forces.csv"), read_file(dir / "whole" / "forces.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "stopped" / "checkpoint.bin"));  // removed at the end
  }
  remove_shared_folder(comm, dir);
}

// Time-spectral harmonic pitch (k = 0.1, 1°, 5 instances) and the rotating-frame roll
// (p* = 0.02) at α 0 from the free stream, converged tightly (loads to 1e-8 and 1e-9):
// Cmα, Cmq + Cmα̇ and Clp of the processes against the serial solver's, 1e-6 relative. On
// the small finned body of the implicit tests (the level-0 Basic Finner takes two minutes
// here; the steady test above runs on it).
TEST(Distributed, TimeSpectralAndRotatingFrameGiveTheSerialDerivatives) {
  const Communicator comm;
  if (comm.size() == 1) GTEST_SKIP() << "one process: the serial solver itself";
  Case c;
  const mesh::UnstructuredMesh whole = finned_body();
  c.ref.cg_body = Eigen::Vector3d(1.5, 0, 0);  // the finned body's
  const solver::FvMesh fv = solver::build_fv_mesh(whole);
  const DistributedMesh dm(whole, comm);
  solver::Residual residual(fv, c.fs, solver::Scheme{}), part_residual(dm.fv(), c.fs, solver::Scheme{});

  implicit::TimeSpectralSettings ts;
  ts.iterations.residual_drop = 1e-6;
  ts.iterations.loads_tolerance = 1e-8;
  ts.iterations.loads_window = 20;
  const double k = 0.1, amplitude = std::numbers::pi / 180.0;
  const double omega = 2.0 * k * c.fs.mach, period = 2.0 * std::numbers::pi / omega;
  const implicit::FrameAtTime frame_at = [&](double t) {
    const double alpha = amplitude * std::sin(omega * t), q = amplitude * omega * std::cos(omega * t);
    solver::RigidFrame f = solver::RigidFrame::attitude(alpha, 0.0, c.ref.cg_body);
    f.omega_body = Eigen::Vector3d(0.0, q, 0.0);
    return f;
  };
  auto derivatives = [&](const implicit::TimeSpectralResult& r) {
    std::vector<double> cm;
    for (const auto& x : r.coefficients) cm.push_back(x[4]);
    return implicit::pitch_derivatives(kinematics::first_harmonic(cm), amplitude, k);
  };
  std::vector<State> serial_instances, part_instances;
  const State start = solver::uniform_state(fv.n_cells, c.fs.inertial(), c.fs.gas);
  const auto serial = implicit::solve_time_spectral(residual, serial_instances, start, period, frame_at, c.ref, ts);
  implicit::TimeSpectralSettings tsp = ts;
  tsp.iterations.pseudo.processes = dm.process_sums(c.fs, c.ref);
  const State part_start = solver::uniform_state(dm.fv().n_cells, c.fs.inertial(), c.fs.gas);
  const auto parallel =
      implicit::solve_time_spectral(part_residual, part_instances, part_start, period, frame_at, c.ref, tsp);
  ASSERT_TRUE(serial.converged);
  EXPECT_TRUE(parallel.converged);
  const auto ds = derivatives(serial), dp = derivatives(parallel);
  EXPECT_NEAR(dp.cm_alpha, ds.cm_alpha, 1e-6 * std::abs(ds.cm_alpha));
  EXPECT_NEAR(dp.cm_q_plus_cm_alpha_dot, ds.cm_q_plus_cm_alpha_dot, 1e-6 * std::abs(ds.cm_q_plus_cm_alpha_dot));

  implicit::SteadySettings rf;
  rf.residual_drop = 1e-6;
  rf.loads_tolerance = 1e-9;
  rf.loads_window = 20;
  rf.loads_watched = {false, false, false, true, false, false};
  const double p_star = 0.02;
  State u = start, up = part_start;
  const auto serial_roll = implicit::solve_rotating_frame(residual, u, p_star, c.ref, rf);
  implicit::SteadySettings rfp = rf;
  rfp.pseudo.processes = dm.process_sums(c.fs, c.ref);
  const auto parallel_roll = implicit::solve_rotating_frame(part_residual, up, p_star, c.ref, rfp);
  ASSERT_TRUE(serial_roll.converged);
  EXPECT_TRUE(parallel_roll.converged);
  const double clp = serial_roll.loads.total.coefficients[3] / p_star;
  const double clp_parallel = parallel_roll.loads.total.coefficients[3] / p_star;
  EXPECT_NEAR(clp_parallel, clp, 1e-6 * std::abs(clp));
  if (comm.rank() == 0)
    std::printf("time-spectral: Cmq + Cmad %.9f against %.9f (%d, %d iterations); rotating frame: Clp %.9f against %.9f "
                "(%d, %d iterations)\n",
                dp.cm_q_plus_cm_alpha_dot, ds.cm_q_plus_cm_alpha_dot, parallel.iterations, serial.iterations,
                clp_parallel, clp, parallel_roll.iterations, serial_roll.iterations);
}

}  // namespace
}  // namespace dynstab::distributed

// Every process runs the tests; rank 0 prints; the exit status is the worst of all.
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  int rc = RUN_ALL_TESTS(), worst = rc;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
