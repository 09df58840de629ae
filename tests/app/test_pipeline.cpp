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
  std::string stop_after;
  fs::path store, index;  // the result store and the task index (empty: none)
  bool summary = false;   // add a task after derive that runs after failures  // a stop is requested once this stage has run (a signal, say)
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
    // The derive task's table goes to the store, with a small file from upstream.
    Task derive;
    derive.label = derive.stage = "derive";
    derive.dir = root / "derive";
    derive.parameters = params["derive"];
    derive.deps = {a, b};
    derive.outputs = {"out.txt", "table.csv"};
    derive.store_key = "member";
    derive.store_extras = {{root / "motion_a" / "out.txt", "motion_a.txt"}};
    derive.action = [this](const TaskContext& ctx) {
      {
        const std::lock_guard<std::mutex> lock(mu);
        ++runs["derive"];
      }
      if (fail_stage == "derive") throw std::runtime_error("synthetic failure");
      write_file_atomic(ctx.task.dir / "out.txt", "derive");
      write_file_atomic(ctx.task.dir / "table.csv", "quantity,value\nClp," + params["derive"] + "\n");
    };
    const int d = p.add(std::move(derive));
    if (summary) {
      Task after;
      after.label = after.stage = "summary";
      after.dir = root / "summary";
      after.deps = {d};
      after.outputs = {"out.txt"};
      after.after_failures = true;
      after.action = [this](const TaskContext& ctx) {
        {
          const std::lock_guard<std::mutex> lock(mu);
          ++runs["summary"];
        }
        write_file_atomic(ctx.task.dir / "out.txt", ctx.upstream_done.at(0) ? "all" : "gap");
      };
      p.add(std::move(after));
    }
    p.set_result_store(store);
    p.set_task_index(index);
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

TEST_F(PipelineTest, AStoredResultIsTakenOnAFreshFolderAndNothingUpstreamRuns) {
  c.store = c.root / "store";
  const fs::path work = c.root;
  c.root = work / "first";
  ASSERT_TRUE(c.run().ok());
  // The store keeps the CSV and JSON outputs, the manifest and the small upstream file.
  EXPECT_TRUE(fs::exists(c.store / "member" / "table.csv"));
  EXPECT_FALSE(fs::exists(c.store / "member" / "out.txt"));  // not a table
  EXPECT_TRUE(fs::exists(c.store / "member" / "derive.manifest.json"));
  EXPECT_EQ(read_file(c.store / "member" / "loads" / "motion_a.txt"), "motion_a");

  // A fresh folder (a fresh clone): the derive result comes from the store, its upstream
  // tasks are not needed, nothing runs, and the table is the same bytes.
  c.root = work / "second";
  c.runs.clear();
  const Pipeline p = c.build();
  const auto plan = p.plan({});
  EXPECT_EQ(plan[5].source, TaskSource::stored) << plan[5].reason;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(plan[i].source, TaskSource::not_needed) << p.tasks()[i].label;
  const auto r = c.run();
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.ran, 0);
  EXPECT_EQ(r.stored, 1);
  EXPECT_TRUE(c.runs.empty());
  EXPECT_EQ(read_file(c.root / "derive" / "table.csv"), read_file(work / "first" / "derive" / "table.csv"));

  // Other inputs do not match the stored entry; --force recomputes regardless.
  c.params["derive"] = "fourier";
  EXPECT_EQ(c.build().plan({})[5].source, TaskSource::run);
  c.params["derive"] = "lsq";
  c.runs.clear();
  c.run(2, {"derive"});  // and what it needs, which this folder never had
  EXPECT_EQ(c.runs.size(), 6u);
  EXPECT_EQ(c.runs["derive"], 1);
}

TEST_F(PipelineTest, TheSameInputsInAnotherFolderAreLinkedNotRecomputed) {
  c.index = c.root / "index";
  const fs::path work = c.root;
  c.root = work / "case_a";
  ASSERT_TRUE(c.run().ok());
  // A second case whose motions and derivation differ but whose geometry, mesh, steady and
  // first motion inputs are the same (say, another diameter): the steady solution and that
  // motion are linked, not run, and what only they read (geometry, mesh) is not needed.
  c.root = work / "case_b";
  c.params["motion_b"] = "p=0.02";
  c.params["derive"] = "fourier";
  c.runs.clear();
  const auto r = c.run();
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.linked, 2);  // steady, motion_a
  EXPECT_EQ(c.runs, (std::map<std::string, int>{{"motion_b", 1}, {"derive", 1}}));
  EXPECT_EQ(read_file(c.root / "steady" / "out.txt"), "steady");
  // The linked folder is up to date on its own afterwards.
  c.runs.clear();
  EXPECT_EQ(c.run().ran, 0);
}

TEST_F(PipelineTest, ATaskThatRunsAfterFailuresRunsWhenItsDependencyFailed) {
  c.summary = true;
  c.fail_stage = "motion_a";
  const auto r = c.run(1);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.not_run, 1);  // derive; the summary ran
  EXPECT_EQ(c.runs["summary"], 1);
  EXPECT_EQ(read_file(c.root / "summary" / "out.txt"), "gap");  // it was told derive did not finish
}

TEST_F(PipelineTest, ASummaryWrittenWithAGapIsWrittenAgainWhenTheGapIsFilledFromTheStore) {
  // The member fails here while another process (a second folder, the same store) finishes
  // it: the next run takes the member from the store without running anything upstream of
  // the summary, and the summary must still be written again, without the gap.
  c.store = c.root / "store";
  c.summary = true;
  c.fail_stage = "derive";
  c.run(1);
  ASSERT_EQ(read_file(c.root / "summary" / "out.txt"), "gap");
  Chain other;
  other.root = c.root / "other";
  other.store = c.store;
  ASSERT_TRUE(other.run(1).ok());
  c.fail_stage.clear();
  c.runs.clear();
  const auto r = c.run(1);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.stored, 1);
  EXPECT_EQ(c.runs["derive"], 0);
  EXPECT_EQ(c.runs["summary"], 1);
  EXPECT_EQ(read_file(c.root / "summary" / "out.txt"), "all");
  // Complete now, it keeps its manifest: the run after that skips it.
  c.runs.clear();
  c.run(1);
  EXPECT_EQ(c.runs["summary"], 0);
}
