// Restart after an interruption (RunOutputs::checkpoint): a time-marching motion run that
// stops after a checkpoint and is run again continues from it, and its outputs are those of
// the run that was never stopped, byte for byte (forces.csv) and frame for frame (the CGNS
// series as ParaView's reader sees it). The reference is that uninterrupted run.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/case_file.hpp"
#include "dynstab/motion_run.hpp"
#include "test_meshes.hpp"

namespace dynstab::motion {
namespace {

namespace fs = std::filesystem;

struct Stop : std::runtime_error {
  Stop() : std::runtime_error("stopped by the test") {}
};

// What ParaView's reader sees of the series: the volume's frames, then the wall base's
// (the first line stays the volume's "steps N").
std::string series_as_read(const fs::path& file) {
  std::string text;
  for (const std::string& base : {std::string(), " " + std::string(solver::wall_base_name)}) {
    FILE* p = popen(("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) + "/tests/motion/read_series.py " +
                     file.string() + base + " 2>&1").c_str(), "r");
    if (!p) return "popen failed";
    char buf[512];
    std::string part;
    while (fgets(buf, sizeof buf, p)) part += buf;
    if (pclose(p) != 0) return "read_series failed: " + part;
    text += part;
  }
  return text;
}

class ResumedRun : public ::testing::TestWithParam<implicit::Method> {
 protected:
  void SetUp() override {
    um_ = test::cylinder_annulus(12, 6, 12, 3.0, 2.5, 1.2, 0.08);
    mesh_ = std::make_unique<solver::FvMesh>(solver::build_fv_mesh(um_));
    auto f = CaseFile::parse("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 4\nrate = 0.2\n"
                             "roll_angle_deg = 30\nframes = 4\n", "test.toml");
    cfg_ = motions_from_section(f.section("motion")).at(0);
    ref_.cg_body = Eigen::Vector3d(1.5, 0, 0);
    settings_.method = GetParam();
    settings_.frames = cfg_.frames;
    settings_.steps_per_degree = 1.0;
    // A folder per test and method: ctest runs the tests of this fixture side by side.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& ch : name)
      if (ch == '/') ch = '_';
    root_ = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / ("motion_resume_" + name);
    fs::remove_all(root_);
  }

  // One run into `dir`; a checkpoint after every step when `tag` is set (`interval_s` apart
  // when > 0); stops by throwing from the step callback after step `stop_at` (≥ 0), or asks
  // the run to stop after step `request_at` (≥ 0) through RunSettings::stop_requested.
  RunStats run(const fs::path& dir, const std::string& tag, long stop_at = -1, long request_at = -1,
               double interval_s = 1e-12) {
    const solver::FreeStream fs{1.89, solver::Gas{1.4}};
    solver::Residual residual(*mesh_, fs, solver::Scheme{});
    solver::State u = solver::uniform_state(mesh_->n_cells, fs.inertial(), fs.gas);
    RunOutputs out;
    out.forces_csv = dir / "forces.csv";
    out.solution_cgns = dir / "solution.cgns";
    out.mesh = &um_;
    RunSettings s = settings_;
    if (!tag.empty()) {
      out.checkpoint = dir / "checkpoint.bin";
      out.checkpoint_tag = tag;
      s.checkpoint_interval_s = interval_s;
    }
    long last = -1;
    s.stop_requested = [&] { return request_at >= 0 && last == request_at; };
    return run_motion(cfg_.motion(fs.mach), residual, u, ref_, s, out, [&](const StepRecord& r) {
      if (r.step == stop_at) throw Stop();
      last = r.step;
    });
  }

  mesh::UnstructuredMesh um_;
  std::unique_ptr<solver::FvMesh> mesh_;
  MotionConfig cfg_;
  solver::LoadReference ref_;
  RunSettings settings_;
  fs::path root_;
};

TEST_P(ResumedRun, StoppedAfterACheckpointItWritesWhatTheUninterruptedRunWrites) {
  const RunStats whole = run(root_ / "whole", "");
  ASSERT_GT(whole.steps_planned, 12);
  EXPECT_EQ(whole.resumed_from_step, -1);
  // Stop on a frame's step: its row and frame are written, its checkpoint is not (the
  // callback comes first), so the resume must drop both.
  const long stride = whole.steps_planned / cfg_.frames, stop = 2 * stride;
  const fs::path dir = root_ / "stopped";
  EXPECT_THROW(run(dir, "start A", stop), Stop);
  EXPECT_FALSE(fs::exists(dir / "forces.csv"));
  EXPECT_FALSE(fs::exists(dir / "solution.cgns"));
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  ASSERT_TRUE(fs::exists(AtomicOutput::resumable_temp_path(dir / "solution.cgns")));

  const RunStats resumed = run(dir, "start A");
  EXPECT_EQ(resumed.resumed_from_step, stop - 1) << resumed.resume_note;
  EXPECT_EQ(resumed.steps, whole.steps);
  EXPECT_EQ(resumed.checkpoints, whole.steps - stop);  // after every step but the last
  EXPECT_EQ(read_file(dir / "forces.csv"), read_file(root_ / "whole" / "forces.csv"));
  const std::string series = series_as_read(dir / "solution.cgns");
  const long frames = whole.steps / stride + 1 + (whole.steps % stride ? 1 : 0);  // step 0, every stride, the last
  EXPECT_EQ(series.substr(0, series.find('\n')), "steps " + std::to_string(frames)) << series;
  EXPECT_EQ(series, series_as_read(root_ / "whole" / "solution.cgns"));
  FILE* check = popen(("cgnscheck " + (dir / "solution.cgns").string() + " 2>&1").c_str(), "r");
  ASSERT_NE(check, nullptr);
  char buf[512];
  std::string checked;
  while (fgets(buf, sizeof buf, check)) checked += buf;
  EXPECT_EQ(pclose(check), 0) << checked;  // the frames removed on resume leave a valid file
  EXPECT_EQ(checked.find("WARNING"), std::string::npos) << checked;
  EXPECT_EQ(checked.find("ERROR"), std::string::npos) << checked;
  // Nothing is left behind once the run completes.
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir / "forces.csv.partial"));
  EXPECT_FALSE(fs::exists(AtomicOutput::resumable_temp_path(dir / "solution.cgns")));
}

TEST_P(ResumedRun, ACheckpointOfAnotherStartIsNotResumed) {
  const RunStats whole = run(root_ / "whole", "");
  const fs::path dir = root_ / "changed";
  EXPECT_THROW(run(dir, "start A", 5), Stop);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const RunStats fresh = run(dir, "start B");  // the steady start changed, say
  EXPECT_EQ(fresh.resumed_from_step, -1);
  EXPECT_NE(fresh.resume_note.find("another run"), std::string::npos) << fresh.resume_note;
  EXPECT_EQ(fresh.steps, whole.steps);
  EXPECT_EQ(read_file(dir / "forces.csv"), read_file(root_ / "whole" / "forces.csv"));
}

TEST_P(ResumedRun, ACheckpointWhosePartialOutputsAreGoneStartsAfresh) {
  const RunStats whole = run(root_ / "whole", "");
  const fs::path dir = root_ / "lost";
  EXPECT_THROW(run(dir, "start A", 5), Stop);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  fs::remove(AtomicOutput::resumable_temp_path(dir / "solution.cgns"));  // the series, say
  const RunStats fresh = run(dir, "start A");
  EXPECT_EQ(fresh.resumed_from_step, -1);
  EXPECT_NE(fresh.resume_note.find("no series to resume"), std::string::npos) << fresh.resume_note;
  EXPECT_EQ(fresh.steps, whole.steps);
  EXPECT_EQ(read_file(dir / "forces.csv"), read_file(root_ / "whole" / "forces.csv"));
  EXPECT_EQ(series_as_read(dir / "solution.cgns"), series_as_read(root_ / "whole" / "solution.cgns"));
}

TEST_P(ResumedRun, AStopRequestSavesACheckpointAtOnceAndTheRunContinuesFromIt) {
  const RunStats whole = run(root_ / "whole", "");
  const fs::path dir = root_ / "requested";
  // Checkpoints an hour apart: the one saved is the stop's own, at the step it was asked.
  EXPECT_THROW(run(dir, "start A", -1, 9, 3600.0), StoppedError);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const RunStats resumed = run(dir, "start A", -1, -1, 3600.0);
  EXPECT_EQ(resumed.resumed_from_step, 9) << resumed.resume_note;
  EXPECT_EQ(resumed.checkpoints, 0);
  EXPECT_EQ(read_file(dir / "forces.csv"), read_file(root_ / "whole" / "forces.csv"));
  EXPECT_EQ(series_as_read(dir / "solution.cgns"), series_as_read(root_ / "whole" / "solution.cgns"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));
}

// The iterative methods: the time-spectral instances or the rotating-frame state and the
// pseudo-time progress (CFL ramp, first residual, loads windows) go into the checkpoint, and
// a resumed solve ends on the uninterrupted one's outputs, byte for byte.
class ResumedIterations : public ::testing::TestWithParam<implicit::Method> {
 protected:
  void SetUp() override {
    um_ = test::cylinder_annulus(12, 6, 12, 3.0, 2.5, 1.2, 0.08);
    mesh_ = std::make_unique<solver::FvMesh>(solver::build_fv_mesh(um_));
    const bool spectral = GetParam() == implicit::Method::time_spectral;
    auto f = CaseFile::parse(spectral ? "[motion]\ntype = \"harmonic_pitch\"\nalpha0_deg = 2\namplitude_deg = 3\n"
                                        "reduced_frequency = 0.2\n[motion.time_spectral]\ninstances = 3\n"
                                      : "[motion]\ntype = \"constant_roll_rate\"\nrate = 0.2\nroll_angle_deg = 30\n",
                             "test.toml");
    cfg_ = motions_from_section(f.section("motion")).at(0);
    ASSERT_EQ(cfg_.method, GetParam());
    ref_.cg_body = Eigen::Vector3d(1.5, 0, 0);
    settings_.method = cfg_.method;
    settings_.instances = cfg_.instances;
    settings_.max_iterations = 24;  // short of convergence: the loads window is full by then
    settings_.residual_drop = 1e-12;  // (a roll's Cl alone may settle within its first window)
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& ch : name)
      if (ch == '/') ch = '_';
    root_ = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / ("motion_resume_" + name);
    fs::remove_all(root_);
  }

  // One run into `dir`; with `tag`, a checkpoint every `interval_s` and on a stop request.
  // Throws Stop from the iteration callback at iteration `stop_at` (≥ 0, as a kill would:
  // no checkpoint of that iteration), or asks the run to stop after iteration `request_at`.
  RunStats run(const fs::path& dir, const std::string& tag, int stop_at = -1, int request_at = -1,
               double interval_s = 1e-12) {
    const solver::FreeStream fs{1.89, solver::Gas{1.4}};
    solver::Residual residual(*mesh_, fs, solver::Scheme{});
    solver::State u = solver::uniform_state(mesh_->n_cells, fs.inertial(), fs.gas);
    RunOutputs out;
    out.forces_csv = dir / "forces.csv";
    out.solution_cgns = dir / "solution.cgns";
    out.mesh = &um_;
    RunSettings s = settings_;
    if (!tag.empty()) {
      out.checkpoint = dir / "checkpoint.bin";
      out.checkpoint_tag = tag;
      s.checkpoint_interval_s = interval_s;
    }
    int last = -1;
    s.stop_requested = [&] { return request_at >= 0 && last == request_at; };
    return run_motion(cfg_.motion(fs.mach), residual, u, ref_, s, out, {}, [&](const IterationRecord& r) {
      if (r.iteration == stop_at) throw Stop();
      last = r.iteration;
    });
  }

  void expect_outputs_of_whole(const fs::path& dir) {
    EXPECT_EQ(read_file(dir / "forces.csv"), read_file(root_ / "whole" / "forces.csv"));
    if (GetParam() == implicit::Method::time_spectral) {
      EXPECT_EQ(read_file(dir / "instances.csv"), read_file(root_ / "whole" / "instances.csv"));
    }
    EXPECT_EQ(series_as_read(dir / "solution.cgns"), series_as_read(root_ / "whole" / "solution.cgns"));
    EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));
  }

  mesh::UnstructuredMesh um_;
  std::unique_ptr<solver::FvMesh> mesh_;
  MotionConfig cfg_;
  solver::LoadReference ref_;
  RunSettings settings_;
  fs::path root_;
};

TEST_P(ResumedIterations, AStopRequestSavesACheckpointAndTheResumedSolveEndsOnTheUninterruptedOne) {
  const RunStats whole = run(root_ / "whole", "");
  ASSERT_EQ(whole.steps, settings_.max_iterations);
  const fs::path dir = root_ / "requested";
  // Checkpoints an hour apart: the one saved is the stop's own, after iteration 7.
  std::string what;
  try {
    run(dir, "start A", -1, 7, 3600.0);
  } catch (const StoppedError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("stopped on request at iteration 7"), std::string::npos) << what;
  EXPECT_NE(what.find("checkpoint is saved"), std::string::npos) << what;
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir / "forces.csv"));
  const RunStats resumed = run(dir, "start A", -1, -1, 3600.0);
  EXPECT_EQ(resumed.resumed_from_step, 7) << resumed.resume_note;
  EXPECT_EQ(resumed.steps, whole.steps);
  EXPECT_EQ(resumed.checkpoints, 0);
  expect_outputs_of_whole(dir);
}

TEST_P(ResumedIterations, KilledBetweenCheckpointsItResumesFromTheLastOne) {
  const RunStats whole = run(root_ / "whole", "");
  const fs::path dir = root_ / "killed";
  EXPECT_THROW(run(dir, "start A", 5), Stop);  // checkpoints after iterations 1..4
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  EXPECT_THROW(run(dir, "start A", 11), Stop);  // resumed once, stopped again
  const RunStats resumed = run(dir, "start A");
  EXPECT_EQ(resumed.resumed_from_step, 10) << resumed.resume_note;
  EXPECT_EQ(resumed.steps, whole.steps);
  EXPECT_EQ(resumed.checkpoints, whole.steps - 11);  // after every iteration but the last
  expect_outputs_of_whole(dir);
}

TEST_P(ResumedIterations, ACheckpointOfAnotherStartIsNotResumed) {
  const RunStats whole = run(root_ / "whole", "");
  const fs::path dir = root_ / "changed";
  EXPECT_THROW(run(dir, "start A", 5), Stop);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const RunStats fresh = run(dir, "start B");  // the steady start changed, say
  EXPECT_EQ(fresh.resumed_from_step, -1);
  EXPECT_NE(fresh.resume_note.find("another run"), std::string::npos) << fresh.resume_note;
  EXPECT_EQ(fresh.steps, whole.steps);
  expect_outputs_of_whole(dir);
}

INSTANTIATE_TEST_SUITE_P(Iterative, ResumedIterations,
                         ::testing::Values(implicit::Method::time_spectral, implicit::Method::rotating_frame),
                         [](const ::testing::TestParamInfo<implicit::Method>& p) {
                           return p.param == implicit::Method::time_spectral ? "TimeSpectral" : "RotatingFrame";
                         });

// Without a checkpoint file a stop request stops an iterative solve too, at the iteration
// it was asked, before any output is written under its name.
TEST(StoppedRun, ARotatingFrameSolveStopsAtTheIterationOfTheRequest) {
  const auto um = test::cylinder_annulus(12, 6, 12, 3.0, 2.5, 1.2, 0.08);
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  auto f = CaseFile::parse("[motion]\ntype = \"constant_roll_rate\"\nrate = 0.2\nroll_angle_deg = 30\n", "test.toml");
  const MotionConfig cfg = motions_from_section(f.section("motion")).at(0);
  ASSERT_EQ(cfg.method, implicit::Method::rotating_frame);
  const solver::FreeStream fs{1.89, solver::Gas{1.4}};
  solver::Residual residual(mesh, fs, solver::Scheme{});
  solver::State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(1.5, 0, 0);
  RunSettings s;
  s.method = cfg.method;
  int asked = 0, iterations = 0;
  s.stop_requested = [&] { return ++asked == 3; };
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_tmp" / "motion_stopped_rotating_frame";
  fs::remove_all(dir);
  RunOutputs out;
  out.forces_csv = dir / "forces.csv";
  std::string what;
  try {
    run_motion(cfg.motion(fs.mach), residual, u, ref, s, out, {}, [&](const IterationRecord&) { ++iterations; });
  } catch (const StoppedError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("stopped on request at iteration 3"), std::string::npos) << what;
  EXPECT_EQ(iterations, 3);
  EXPECT_FALSE(fs::exists(out.forces_csv));
}

INSTANTIATE_TEST_SUITE_P(TimeMarching, ResumedRun,
                         ::testing::Values(implicit::Method::explicit_time, implicit::Method::dual_time),
                         [](const ::testing::TestParamInfo<implicit::Method>& p) {
                           return p.param == implicit::Method::explicit_time ? "Explicit" : "DualTime";
                         });

}  // namespace
}  // namespace dynstab::motion
