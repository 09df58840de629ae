// The Make-like pipeline reruns exactly the tasks whose inputs changed (counted), keeps
// finished results when a task fails, and resumes after an interruption.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "pipeline.hpp"

namespace fs = std::filesystem;
using namespace dynstab;
using namespace dynstab::app;

namespace {

// A diamond: geometry -> mesh -> {steady -> motion_a, steady -> motion_b} -> derive.
struct Chain {
  fs::path root;
  std::map<std::string, std::string> params{{"geometry", "D=1"}, {"mesh", "level=0"}, {"steady", "M=1.89"},
                                            {"motion_a", "k=0.1"}, {"motion_b", "p=0.01"}, {"derive", "lsq"}};
  std::map<std::string, int> runs;
  std::string fail_stage;
  std::string stop_after;  // a stop is requested once this stage has run (a signal, say)
  std::atomic<bool> stop{false};
  std::mutex mu;  // guards runs and seen_stop

  Pipeline build() {
    Pipeline p;
    auto task = [&](const std::string& stage, std::vector<int> deps) {
      Task t;
      t.label = stage;
      t.stage = stage;
      t.dir = root / stage;
      t.parameters = params[stage];
      t.deps = std::move(deps);
      t.outputs = {"out.txt"};
      t.action = [this, stage](const TaskContext& ctx) {
        {
          const std::lock_guard<std::mutex> lock(mu);  // tasks run on worker threads at once
          ++runs[stage];
        }
        if (stage == fail_stage) throw std::runtime_error("synthetic failure");
        write_file_atomic(ctx.task.dir / "out.txt", stage);
        if (stage == stop_after) stop = true;
        const std::lock_guard<std::mutex> lock(mu);
        seen_stop[stage] = ctx.stop_requested && ctx.stop_requested();
      };
      return p.add(std::move(t));
    };
    const int g = task("geometry", {});
    const int m = task("mesh", {g});
    const int s = task("steady", {m});
    const int a = task("motion_a", {s});
    const int b = task("motion_b", {s});
    task("derive", {a, b});
    return p;
  }
  std::map<std::string, bool> seen_stop;  // what each task's TaskContext said at its end
  PipelineResult run(int jobs = 2, std::set<std::string> force = {}) {
    std::ostringstream log;
    return build().execute(jobs, 2, force, log, [this] { return stop.load(); });
  }
};

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    c.root = fs::temp_directory_path() /
             ("dynstab_pipeline_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(c.root);
  }
  void TearDown() override { fs::remove_all(c.root); }
  Chain c;
};

}  // namespace

TEST_F(PipelineTest, FirstRunRunsEveryStageOnce) {
  const auto r = c.run();
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.ran, 6);
  for (const auto& [stage, n] : c.runs) EXPECT_EQ(n, 1) << stage;
}

TEST_F(PipelineTest, SecondRunSkipsEverything) {
  c.run();
  c.runs.clear();
  const auto r = c.run();
  EXPECT_EQ(r.ran, 0);
  EXPECT_EQ(r.skipped, 6);
  EXPECT_TRUE(c.runs.empty());
}

TEST_F(PipelineTest, ChangingOneMotionRerunsOnlyThatMotionAndTheDerivation) {
  c.run();
  c.runs.clear();
  c.params["motion_a"] = "k=0.2";
  const auto r = c.run();
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"motion_a", 1}, {"derive", 1}}));
}

TEST_F(PipelineTest, ChangingTheMeshRerunsEverythingDownstreamButNotTheGeometry) {
  c.run();
  c.runs.clear();
  c.params["mesh"] = "level=1";
  c.run();
  EXPECT_EQ(c.runs.count("geometry"), 0u);
  EXPECT_EQ(c.runs.size(), 5u);
}

TEST_F(PipelineTest, ForceRerunsTheStageAndWhatDependsOnIt) {
  c.run();
  c.runs.clear();
  c.run(2, {"steady"});
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"steady", 1}, {"motion_a", 1}, {"motion_b", 1}, {"derive", 1}}));
}

TEST_F(PipelineTest, MissingOutputReruns) {
  c.run();
  c.runs.clear();
  fs::remove(c.root / "motion_b" / "out.txt");
  c.run();
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"motion_b", 1}, {"derive", 1}}));
}

TEST_F(PipelineTest, FailureKeepsFinishedResultsAndNamesTheMember) {
  c.fail_stage = "motion_a";
  const auto r = c.run(1);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.not_run, 1);  // derive
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("motion_a: synthetic failure"), std::string::npos);
  EXPECT_TRUE(fs::exists(c.root / "motion_b" / "out.txt"));
  EXPECT_FALSE(fs::exists(c.root / "derive" / "out.txt"));

  // Resume: fix the failure, rerun: only the failed member and what depends on it run.
  c.fail_stage.clear();
  c.runs.clear();
  const auto r2 = c.run(1);
  EXPECT_TRUE(r2.ok());
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"motion_a", 1}, {"derive", 1}}));
}

TEST_F(PipelineTest, SameResultWithOneOrManyJobs) {
  const auto r1 = c.run(1);
  fs::remove_all(c.root);
  c.runs.clear();
  const auto r4 = c.run(4);
  EXPECT_EQ(r1.ran, r4.ran);
  EXPECT_EQ(c.runs.size(), 6u);
}

TEST_F(PipelineTest, AStopRequestStartsNoNewTaskAndTheSameCommandContinues) {
  c.stop_after = "steady";  // one job: geometry, mesh, steady, then the stop
  const auto r = c.run(1);
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(r.not_run, 3);  // motion_a, motion_b, derive
  EXPECT_TRUE(c.seen_stop["steady"]);   // running tasks see the request
  EXPECT_FALSE(c.seen_stop["mesh"]);
  EXPECT_FALSE(fs::exists(c.root / "motion_a" / "out.txt"));
  c.stop_after.clear();
  c.stop = false;
  c.runs.clear();
  const auto r2 = c.run(1);
  EXPECT_TRUE(r2.ok());
  EXPECT_EQ(r2.skipped, 3);
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"motion_a", 1}, {"motion_b", 1}, {"derive", 1}}));
}
