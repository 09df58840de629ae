// `dynstab solve` with motions, end to end on the level-0 Basic Finner (a few steps each):
// every motion run gets the steady solution at its own initial attitude (shared where the
// attitude is the same), writes forces.csv and a solution.cgns time series into
// motion_<run>/, a bad [motion] key is rejected before anything runs, and an up-to-date
// rerun skips everything. The fast methods chosen by name write the same files.
#include <gtest/gtest.h>

#include <tuple>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dynstab/load_history.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/output.hpp"
#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;

using dynstab::test::run;

using dynstab::io::read_load_history;

// Total coefficient k (CA … Cn) of row `row`.
double total(const dynstab::io::LoadHistory& h, std::size_t row, int k) {
  return h.column(dynstab::loads::coefficient_names[static_cast<std::size_t>(k)])[row];
}

TEST(MotionCommand, RunsEachMotionFromTheSteadySolutionAtItsInitialAttitude) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "motion" / "MotionCommand";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  int status = 0;

  std::ofstream(dir / "bad.toml") << "[flow]\nmach = 2\n[motion]\ntype = \"harmonic_pitch\"\nperiod = 3\n";
  const std::string bad = run(exe + " solve " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string(), status);
  EXPECT_EQ(status, 2) << bad;
  EXPECT_NE(bad.find("motion.period"), std::string::npos) << bad;
  EXPECT_FALSE(fs::exists(dir / "bad"));

  // Fast motions, so that each run is a handful of explicit steps.
  const fs::path case_file = dir / "finner.toml";
  std::ofstream(case_file) << R"([case]
name = "finner_motions"
[mesh]
level = 0
[flow]
mach = 1.89
[solver]
max_iterations = 20
print_interval = 10
threads = 1
[motion.pitch]
type = "harmonic_pitch"
method = "explicit"
amplitude_deg = 1.0
reduced_frequency = 2.0
periods = 0.05
frames = 3
[motion.cprm]
type = "constant_pitch_rate"
method = "explicit"
alpha_start_deg = 1.0
alpha_end_deg = 0.0
rate = [-0.5, -1.0]
frames = 2
[motion.crrm]
type = "constant_roll_rate"
method = "explicit"
alpha_deg = 2.0
rate = 0.5
roll_angle_deg = 1.0
frames = 2
)";
  const fs::path out = dir / "run";
  const std::string log = run(exe + " solve " + case_file.string() + " --out " + out.string(), status);
  ASSERT_EQ(status, 0) << log;
  // Steady starts: alpha 0 ([flow], harmonic pitch), alpha 1 (both CPRM rates), alpha 2 (CRRM).
  EXPECT_TRUE(fs::exists(out / "steady" / dynstab::solver::solution_file)) << log;
  EXPECT_TRUE(fs::exists(out / "steady_alpha1_phi0" / dynstab::solver::solution_file)) << log;
  EXPECT_TRUE(fs::exists(out / "steady_alpha2_phi0" / dynstab::solver::solution_file)) << log;
  EXPECT_NE(log.find("9 ran, 0 up to date"), std::string::npos) << log;  // geometry, mesh, 3 steady, 4 motions
  for (const char* run_name : {"pitch", "cprm_1", "cprm_2", "crrm"}) {
    const fs::path folder = out / (std::string("motion_") + run_name);
    EXPECT_TRUE(fs::exists(folder / dynstab::solver::solution_file)) << run_name;
    EXPECT_TRUE(fs::exists(folder / "motion.manifest.json")) << run_name;
    ASSERT_TRUE(fs::exists(folder / dynstab::loads::history_file)) << run_name;
  }
  // CPRM: from alpha 1 to alpha 0 exactly, q* in every row; the steady start's loads as step 0.
  const auto h = read_load_history(out / "motion_cprm_1" / dynstab::loads::history_file);
  ASSERT_GT(h.n_rows(), 2u);
  EXPECT_EQ(h.families(), (std::vector<std::string>{"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"}));
  EXPECT_NEAR(h.column("alpha_deg").front(), 1.0, 1e-12);
  EXPECT_NEAR(h.column("alpha_deg").back(), 0.0, 1e-9);
  for (double q_star : h.column("q_star")) EXPECT_NEAR(q_star, -0.5, 1e-12);
  const auto steady = read_load_history(out / "steady_alpha1_phi0" / dynstab::loads::history_file);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(total(h, 0, k), total(steady, steady.n_rows() - 1, k), 1e-9) << k;
  // CRRM at incidence: rolls through 1 degree at p* = 0.5, alpha stays 2.
  const auto r = read_load_history(out / "motion_crrm" / dynstab::loads::history_file);
  EXPECT_NEAR(r.column("phi_deg").back(), 1.0, 1e-9);
  EXPECT_NEAR(r.column("alpha_deg").back(), 2.0, 1e-12);
  EXPECT_NEAR(r.column("p_star").back(), 0.5, 1e-12);

  const std::string again = run(exe + " solve " + case_file.string() + " --out " + out.string(), status);
  EXPECT_EQ(status, 0) << again;
  EXPECT_NE(again.find("0 ran, 9 up to date"), std::string::npos) << again;
}

// time-spectral, dual time and rotating frame from the case file, a few
// iterations each: the same outputs as an explicit run, with what each method implies.
TEST(MotionCommand, RunsTheFastMethodsChosenByNameIntoTheSameOutputs) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "motion" / "MotionCommandFast";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  const fs::path case_file = dir / "fast.toml";
  std::ofstream(case_file) << R"([case]
name = "finner_fast"
[mesh]
level = 0
[flow]
mach = 1.89
[solver]
max_iterations = 20
threads = 1
[motion.pitch]
type = "harmonic_pitch"
method = "time_spectral"
amplitude_deg = 1.0
reduced_frequency = 0.1
periods = 2
frames = 2
[motion.pitch.time_spectral]
instances = 3
max_iterations = 3
[motion.cprm]
type = "constant_pitch_rate"
method = "dual_time"
alpha_start_deg = 1.0
alpha_end_deg = 0.0
rate = -0.5
frames = 2
[motion.cprm.dual_time]
steps_per_degree = 2
[motion.crrm]
type = "constant_roll_rate"
method = "rotating_frame"
rate = 0.5
roll_angle_deg = 2.0
frames = 2
[motion.crrm.rotating_frame]
max_iterations = 3
)";
  int status = 0;
  const fs::path out = dir / "run";
  const std::string log = run(exe + " solve " + case_file.string() + " --out " + out.string(), status);
  ASSERT_EQ(status, 0) << log;
  EXPECT_NE(log.find("time-spectral, 3 instances"), std::string::npos) << log;
  EXPECT_NE(log.find("2 dual-time (BDF2) steps"), std::string::npos) << log;
  EXPECT_NE(log.find("steady rotating frame"), std::string::npos) << log;
  for (const char* run_name : {"pitch", "cprm", "crrm"}) {
    const fs::path folder = out / (std::string("motion_") + run_name);
    EXPECT_TRUE(fs::exists(folder / dynstab::solver::solution_file)) << run_name;
    ASSERT_TRUE(fs::exists(folder / dynstab::loads::history_file)) << run_name;
  }
  constexpr double pi = 3.14159265358979323846;
  // Time-spectral: 64 rows per period over 2 periods, α(t) of the motion, and the
  // trigonometric interpolant through the instances: row 0 and row 64 (t = T) are instance 0.
  const auto h = read_load_history(out / "motion_pitch" / dynstab::loads::history_file);
  const auto inst = read_load_history(out / "motion_pitch" / "instances.csv");
  ASSERT_EQ(h.n_rows(), 129u);
  ASSERT_EQ(inst.n_rows(), 3u);
  const double period = 2.0 * pi / (2.0 * 0.1 * 1.89);  // ω = 2kM (t in D/c∞)
  EXPECT_NEAR(h.column("time")[64], period, 1e-9);
  EXPECT_NEAR(inst.column("time")[1], period / 3.0, 1e-9);
  for (std::size_t k : {std::size_t{16}, std::size_t{40}})
    EXPECT_NEAR(h.column("alpha_deg")[k], std::sin(2.0 * pi * double(k) / 64.0), 1e-9) << k;
  for (int c = 0; c < 6; ++c) {
    EXPECT_NEAR(total(h, 0, c), total(inst, 0, c), 1e-9) << c;
    EXPECT_NEAR(total(h, 64, c), total(inst, 0, c), 1e-9) << c;
  }
  // Dual time: two steps of 0.5 degree from alpha 1 to alpha 0 at q* = -0.5.
  const auto d = read_load_history(out / "motion_cprm" / dynstab::loads::history_file);
  ASSERT_EQ(d.n_rows(), 3u);
  EXPECT_NEAR(d.column("alpha_deg")[1], 0.5, 1e-9);
  EXPECT_NEAR(d.column("alpha_deg")[2], 0.0, 1e-9);
  // Rotating frame: steady in the body frame, so one row per degree with the same loads.
  const auto r = read_load_history(out / "motion_crrm" / dynstab::loads::history_file);
  ASSERT_EQ(r.n_rows(), 3u);
  EXPECT_NEAR(r.column("phi_deg")[2], 2.0, 1e-9);
  EXPECT_NEAR(r.column("p_star")[2], 0.5, 1e-12);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(total(r, 0, c), total(r, 2, c)) << c;
  EXPECT_LT(total(r, 0, 3), 0.0);  // a roll at p* > 0 is damped: Cl < 0
}

namespace resume_test {

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A quarter period of a fast explicit pitch on the level-0 Basic Finner (182 steps), with
// `motion_keys` added after its [motion.pitch] table (keys of it, or a sub-table such as
// [motion.pitch.explicit]).
std::string explicit_pitch_case(const std::string& name, const std::string& motion_keys = "") {
  return "[case]\nname = \"" + name + "\"\n" + R"([mesh]
level = 0
[flow]
mach = 1.89
[solver]
max_iterations = 20
threads = 1
[motion.pitch]
type = "harmonic_pitch"
method = "explicit"
amplitude_deg = 1.0
reduced_frequency = 2.0
periods = 0.25
frames = 3
)" + motion_keys;
}

// An empty folder of the build tree for test `name`.
fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "motion" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace resume_test

// Restart after an interruption: an explicit motion run killed (SIGKILL: nothing of the
// process runs after it) once it has saved a checkpoint, or asked to stop by SIGTERM (a
// batch scheduler's notice: it saves a checkpoint at once and exits with 128 + 15),
// continues from that checkpoint when the same command runs again, and writes the
// forces.csv of the run that was never stopped.
TEST(MotionCommand, AKilledOrTerminatedMotionRunContinuesFromItsCheckpointWhenRunAgain) {
  const fs::path dir = resume_test::fresh_folder("MotionCommandResume");
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  const fs::path case_file = dir / "finner.toml";
  const std::string case_text = resume_test::explicit_pitch_case("finner_resume");
  std::ofstream(case_file) << case_text;
  int status = 0;
  const fs::path whole = dir / "whole";
  const std::string log = run(exe + " solve " + case_file.string() + " --out " + whole.string(), status);
  ASSERT_EQ(status, 0) << log;
  const std::string expected = resume_test::file_text(whole / "motion_pitch" / dynstab::loads::history_file);

  // SIGKILL once the history has 40 rows past a checkpoint (one after every step); SIGTERM
  // after 40 rows with checkpoints 10 minutes apart (none but the stop's own).
  for (const auto& [signal, minutes] : {std::pair{"KILL", "1e-9"}, std::pair{"TERM", "10"}}) {
    const fs::path out = dir / signal, folder = out / "motion_pitch";
    const fs::path signal_case = dir / (std::string(signal) + ".toml");
    std::ofstream(signal_case) << case_text << "checkpoint_minutes = " << minutes << "\n";
    const std::string partial = (folder / (std::string(dynstab::loads::history_file) + ".partial")).string();
    const std::string wait_for = std::string(signal) == "KILL" ? "[ -f " + (folder / "checkpoint.bin").string() + " ] && "
                                                               : std::string();
    const std::string stop_it = "(" + exe + " solve " + signal_case.string() + " --out " + out.string() + " > " +
                                (dir / (std::string(signal) + ".log")).string() + " 2>&1 & pid=$!; for i in $(seq 600); do " +
                                wait_for + "[ -f " + partial + " ] && [ $(wc -l < " + partial +
                                ") -gt 40 ] && break; sleep 0.05; done; kill -" + signal + " $pid; wait $pid; echo \"exit $?\")";
    const std::string stopped = run(stop_it, status);
    const std::string stop_log = resume_test::file_text(dir / (std::string(signal) + ".log"));
    ASSERT_TRUE(fs::exists(folder / "checkpoint.bin")) << signal << ": no checkpoint\n" << stopped << stop_log;
    ASSERT_FALSE(fs::exists(folder / dynstab::loads::history_file)) << signal;
    if (std::string(signal) == "TERM") {
      EXPECT_NE(stopped.find("exit 143"), std::string::npos) << stopped << stop_log;
      EXPECT_NE(stop_log.find("motion pitch: stopped on request after step "), std::string::npos) << stop_log;
    }
    const std::string again = run(exe + " solve " + signal_case.string() + " --out " + out.string(), status);
    ASSERT_EQ(status, 0) << again;
    EXPECT_NE(again.find("motion pitch: resumed from its checkpoint at step "), std::string::npos) << again;
    EXPECT_EQ(resume_test::file_text(folder / dynstab::loads::history_file), expected) << signal;
    EXPECT_FALSE(fs::exists(folder / "checkpoint.bin")) << signal;
    EXPECT_TRUE(fs::exists(folder / dynstab::solver::solution_file)) << signal;
  }
}

// The same for the steady solve that starts every motion: killed (SIGKILL, checkpoints every
// step) after the Newton–Krylov switch has frozen the limiter, or stopped by SIGTERM before
// it, the same command continues from the checkpoint and writes the forces.csv of the solve
// that never stopped, byte for byte (the states bitwise: tests/implicit/test_steady.cpp).
TEST(SteadyCommand, AKilledOrTerminatedSteadySolveContinuesFromItsCheckpointWhenRunAgain) {
  const fs::path dir = resume_test::fresh_folder("SteadyCommandResume");
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  const std::string case_text = R"([case]
name = "steady_resume"
[mesh]
level = 0
[flow]
mach = 1.89
alpha_deg = 2.0
[solver.implicit]
newton_krylov = 10
newton_krylov_after = 30
# [solver] last: the signal cases append checkpoint_minutes to it
[solver]
max_iterations = 60
residual_drop = 1e-12
print_interval = 1
threads = 1
)";
  std::ofstream(dir / "whole.toml") << case_text;
  int status = 0;
  const fs::path whole = dir / "whole";
  const std::string log = run(exe + " solve " + (dir / "whole.toml").string() + " --out " + whole.string(), status);
  ASSERT_EQ(status, 0) << log;
  const std::string expected = resume_test::file_text(whole / "steady" / dynstab::loads::history_file);

  for (const auto& [signal, minutes, after] : {std::tuple{"KILL", "1e-9", 40}, std::tuple{"TERM", "10", 15}}) {
    const fs::path out = dir / signal, folder = out / "steady";
    const fs::path signal_case = dir / (std::string(signal) + ".toml");
    std::ofstream(signal_case) << case_text << "checkpoint_minutes = " << minutes << "\n";
    const fs::path signal_log = dir / (std::string(signal) + ".log");
    const std::string stop_it = "(" + exe + " solve " + signal_case.string() + " --out " + out.string() + " > " +
                                signal_log.string() + " 2>&1 & pid=$!; for i in $(seq 1200); do grep -q '  step *" +
                                std::to_string(after) + " ' " + signal_log.string() +
                                " 2>/dev/null && break; sleep 0.02; done; kill -" + signal +
                                " $pid; wait $pid; echo \"exit $?\")";
    const std::string stopped = run(stop_it, status);
    const std::string stop_log = resume_test::file_text(signal_log);
    ASSERT_TRUE(fs::exists(folder / "steady_checkpoint.bin"))
        << signal << ": no checkpoint\n" << stopped << stop_log;
    if (std::string(signal) == "TERM") {
      EXPECT_NE(stopped.find("exit 143"), std::string::npos) << stopped << stop_log;
      EXPECT_NE(stop_log.find("solve: stopped on request after step "), std::string::npos) << stop_log;
    }
    const std::string again = run(exe + " solve " + signal_case.string() + " --out " + out.string(), status);
    ASSERT_EQ(status, 0) << again;
    EXPECT_NE(again.find("solve: resumed from its checkpoint "), std::string::npos) << again;
    EXPECT_EQ(resume_test::file_text(folder / dynstab::loads::history_file), expected) << signal;
    EXPECT_TRUE(fs::exists(folder / dynstab::solver::solution_file)) << signal;
    EXPECT_FALSE(fs::exists(folder / "steady_checkpoint.bin")) << signal;
  }
}

// A diverging explicit run (forward Euler at Courant 2) fails with the cell, the step and
// what to change, and leaves no forces.csv under its final name.
TEST(MotionCommand, ADivergingExplicitRunNamesTheStepAndWhatToChange) {
  const fs::path dir = resume_test::fresh_folder("MotionCommandDiverges");
  const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";
  std::ofstream(dir / "bad.toml") << resume_test::explicit_pitch_case(
      "diverges", "[motion.pitch.explicit]\ntime_integrator = \"euler\"\ncfl = 2.0\n");
  int status = 0;
  const std::string log = run(exe + " solve " + (dir / "bad.toml").string() + " --out " + (dir / "out").string(), status);
  EXPECT_EQ(status, 1) << log;
  EXPECT_NE(log.find("motion pitch: bad state in cell "), std::string::npos) << log;
  EXPECT_NE(log.find("(motion pitch, after step "), std::string::npos) << log;
  EXPECT_NE(log.find("time_integrator = \"ssp_rk2\""), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out" / "motion_pitch" / dynstab::loads::history_file));
  // The last finite state is kept for inspection: a finite, positive state at the step named.
  const fs::path kept = dir / "out" / "motion_pitch" / "last_finite_state.cgns";
  ASSERT_TRUE(fs::exists(kept)) << log;
  EXPECT_NE(log.find("the last finite state (step "), std::string::npos) << log;
  const dynstab::mesh::UnstructuredMesh um = dynstab::mesh::read_cgns(dir / "out" / dynstab::mesh::mesh_file);
  const dynstab::solver::FvMesh fv = dynstab::solver::build_fv_mesh(um);
  dynstab::solver::SolutionInfo info;
  const dynstab::solver::State u = dynstab::solver::read_solution(kept, fv, &info);
  EXPECT_NE(log.find("(step " + std::to_string(info.step) + ")"), std::string::npos) << log;
  EXPECT_GT(info.step, 0);
  for (std::size_t i = 0; i < u.rho.size(); ++i) {
    ASSERT_TRUE(u.rho[i] > 0.0 && std::isfinite(u.energy[i])) << "cell " << i;
  }
}

}  // namespace
